#pragma once
// Contact transitions: ramp a contact's normal-force bounds [fmin, fmax] in or out over a
// duration so that the balance region evolves continuously (a contact with fmax = 0 carries no
// force: the region is as if it were absent). The profile is the smooth step
// s(t) = 3 tau^2 - 2 tau^3 (zero slope at both ends), tau = (t - t0) / duration clamped to [0, 1].
#include "balance/problem.hpp"

namespace balance {

struct ForceBoundRamp {
  double start_s = 0.0;
  double duration_s = 1.0;
  double fmin_from_N = 0.0, fmin_to_N = 0.0;
  double fmax_from_N = 0.0, fmax_to_N = 0.0;  // finite: ramp towards a real bound
};

struct ForceBounds {
  double fmin_N = 0.0;
  double fmax_N = 0.0;
};

// Bringing a contact in: fmax from 0 to fmax_N, fmin 0 throughout.
[[nodiscard]] ForceBoundRamp ramp_in(double start_s, double duration_s, double fmax_N);
// Taking it out: fmax from fmax_N to 0 and fmin from fmin_N to 0.
[[nodiscard]] ForceBoundRamp ramp_out(double start_s, double duration_s, double fmin_N,
                                      double fmax_N);

[[nodiscard]] ForceBounds ramp_bounds(const ForceBoundRamp& ramp, double time_s);

// Applies the bounds at time_s to contact points [first, first + count) of the problem.
// Returns false if the range is outside the problem's contacts.
[[nodiscard]] bool apply_ramp(BalanceProblem& problem, int first, int count,
                              const ForceBoundRamp& ramp, double time_s);

}  // namespace balance
