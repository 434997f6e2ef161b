#pragma once
// Declared worst case, in instructions, of the firmware's balance region (exact method, one
// CoM acceleration, tolerance 1 mm) for a contact set of a given number of contact points: what
// RegionMode::kAuto compares with its budget to compute a region in the tick or leave it to
// the worker. Declared from counts, not proven: the largest count of the push-box run's regions
// under callgrind (tests/timing, control_tick: 0.51 M with 8 points, 1.42 M with 12, 3.02 M with
// 16; GCC 12 -O3, x86-64) plus 50 %. The LP has become faster since: today 0.32 / 1.03 /
// 2.08 M, so the declarations are now about twice the counts. A larger contact set, a tolerance finer than 1 mm or more
// accelerations has no declaration: 0, the worker computes it.
#include <cstdint>

namespace firmware {

struct RegionInlineBound {
  int max_points;        // contact sets of up to this many points
  int64_t instructions;  // cost at most this
};

inline constexpr RegionInlineBound kRegionInlineBounds[] = {
    {8, 770'000},
    {12, 2'130'000},
    {16, 4'530'000},
};

// 0: no declaration for this problem (the worker's).
[[nodiscard]] constexpr int64_t region_inline_bound(int points, int accelerations,
                                                    double tolerance_m) {
  if (accelerations != 1 || tolerance_m < 1e-3 || points <= 0) return 0;
  for (const RegionInlineBound& b : kRegionInlineBounds)
    if (points <= b.max_points) return b.instructions;
  return 0;
}

}  // namespace firmware
