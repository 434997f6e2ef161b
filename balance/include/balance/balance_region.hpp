#pragma once
// Entry points: compute the balance region of a problem with one of the three methods.
// The workspace is created once at configure time (over caller memory or by the owning helper,
// the only allocation); compute_region() neither allocates nor throws.
#include <cstddef>
#include <memory>

#include "balance/problem.hpp"
#include "balance/region.hpp"

namespace balance {

struct BalanceData;  // workspace: LPs, hulls, polygons; sized from the compiled capacities

// The workspace over caller memory, HPIPM style like every workspace here (lp_memsize /
// lp_create, hull_memsize / hull_create): balance_data_memsize() bytes (about 15.7 MB), any
// alignment. Returns the workspace (inside the memory), nullptr if the memory is null or too
// small. It needs no destruction: it ends with the memory.
[[nodiscard]] std::size_t balance_data_memsize();
[[nodiscard]] BalanceData* balance_data_create(void* memory, std::size_t bytes);

// The owning helper for programs: balance_data_create() over memory from the heap (once, at
// configure time), freed with the pointer. nullptr if out of memory.
struct BalanceDataDeleter {
  void operator()(BalanceData* data) const;
};
using BalanceDataPtr = std::unique_ptr<BalanceData, BalanceDataDeleter>;
[[nodiscard]] BalanceDataPtr make_balance_data();

// check_problem() plus what the method needs (the static polygon needs gravity along -z).
[[nodiscard]] ProblemCheck check_region_inputs(const BalanceProblem& problem, RegionMethod method);

// kStaticPolygon ignores the accelerations (CoM acceleration zero), needs gravity along -z,
// and clips the polygon by the projection of the CoM bounds on the x, y plane.
[[nodiscard]] RegionStatus compute_region(const BalanceProblem& problem, RegionMethod method,
                                          const RegionSettings& settings, BalanceData& data,
                                          Region& out);

}  // namespace balance
