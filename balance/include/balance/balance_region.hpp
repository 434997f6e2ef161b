#pragma once
// Entry points: compute the balance region of a problem with one of the three methods.
// The workspace is created once at configure time (the only allocation); compute_region()
// neither allocates nor throws.
#include <memory>

#include "balance/problem.hpp"
#include "balance/region.hpp"

namespace balance {

struct BalanceData;  // workspace: LPs, hulls, polygons; sized from the compiled capacities
struct BalanceDataDeleter {
  void operator()(BalanceData* data) const;
};
using BalanceDataPtr = std::unique_ptr<BalanceData, BalanceDataDeleter>;

// Configure time: allocates the workspace (about 20 MB at full capacity); nullptr if out of
// memory.
[[nodiscard]] BalanceDataPtr make_balance_data();

// check_problem() plus what the method needs (the static polygon needs gravity along -z).
[[nodiscard]] ProblemCheck check_region_inputs(const BalanceProblem& problem, RegionMethod method);

// kStaticPolygon ignores the accelerations (CoM acceleration zero), needs gravity along -z,
// and clips the polygon by the x, y extent of the CoM bounds.
[[nodiscard]] RegionStatus compute_region(const BalanceProblem& problem, RegionMethod method,
                                          const RegionSettings& settings, BalanceData& data,
                                          Region& out);

}  // namespace balance
