#pragma once
// The scenario's CoM tasks (private to the scenario's sources): the recentring (kRecentre and
// the safe behaviour), the paper's CoM admittance on a regulated hand, else a damping-only CoM
// task.
#include "firmware/scenario.hpp"

namespace firmware::detail {

// Starts the CoM's recentring: from the command CoM to above the feet centre,
// recentre_forward_offset_m ahead, height unchanged.
void start_recentring(const wbc::Model& model, const wbc::Data& data,
                      const ScenarioMeasurements& measured, double t_s, ScenarioState& st);
// The recentring's horizontal CoM task at `t_s`: a smooth-step from where the CoM was to above
// the feet, then held there.
void set_recentre_task(const ScenarioState& st, double t_s, wbc::ControllerInput& in);
// The CoM task of this tick: the recentring when it runs; else the CoM admittance on hand
// `admittance_hand` (0 right, 1 left) when it has a force task; else the damping-only task.
void set_com_tasks(const wbc::Model& model, const wbc::Data& data,
                   const ScenarioMeasurements& measured, const ScenarioState& st,
                   int admittance_hand, double t_s, wbc::ControllerInput& in);

}  // namespace firmware::detail
