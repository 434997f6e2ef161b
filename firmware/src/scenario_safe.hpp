#pragma once
// One tick of the safe behaviour (private to the scenario's sources; enter_safe_mode is in
// scenario.hpp).
#include "firmware/scenario.hpp"

namespace firmware::detail {

[[nodiscard]] ScenarioEvents update_safe(const wbc::Model& model, const wbc::Data& data, double t_s,
                                         ScenarioState& st, wbc::ControllerInput& in);

}  // namespace firmware::detail
