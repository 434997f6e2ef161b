#pragma once
// The two 3D methods (internal; compute_region() dispatches to them after scale_problem).
#include "balance/region.hpp"
#include "balance_data.hpp"

namespace balance::detail {

// Method 4: intersection of the per-acceleration prisms with the CoM bounds.
[[nodiscard]] RegionStatus compute_exact_region(const RegionSettings& settings, BalanceData& data,
                                                Region& out);

// Method 3: the paper's iterative projection with support functions and warm-started updates.
[[nodiscard]] RegionStatus compute_projection_region(const RegionSettings& settings,
                                                     BalanceData& data, Region& out);

}  // namespace balance::detail
