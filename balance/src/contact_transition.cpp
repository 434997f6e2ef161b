#include "balance/contact_transition.hpp"

#include <algorithm>

namespace balance {

ForceBoundRamp ramp_in(double start_s, double duration_s, double fmax_N) {
  ForceBoundRamp r;
  r.start_s = start_s;
  r.duration_s = duration_s;
  r.fmax_from_N = 0.0;
  r.fmax_to_N = fmax_N;
  return r;
}

ForceBoundRamp ramp_out(double start_s, double duration_s, double fmin_N, double fmax_N) {
  ForceBoundRamp r;
  r.start_s = start_s;
  r.duration_s = duration_s;
  r.fmin_from_N = fmin_N;
  r.fmax_from_N = fmax_N;
  return r;
}

ForceBounds ramp_bounds(const ForceBoundRamp& ramp, double time_s) {
  double tau = ramp.duration_s > 0.0 ? (time_s - ramp.start_s) / ramp.duration_s
                                     : (time_s >= ramp.start_s ? 1.0 : 0.0);
  tau = std::clamp(tau, 0.0, 1.0);
  const double s = tau * tau * (3.0 - 2.0 * tau);
  ForceBounds b;
  b.fmin_N = ramp.fmin_from_N + s * (ramp.fmin_to_N - ramp.fmin_from_N);
  b.fmax_N = ramp.fmax_from_N + s * (ramp.fmax_to_N - ramp.fmax_from_N);
  b.fmin_N = std::max(0.0, b.fmin_N);
  b.fmax_N = std::max(b.fmin_N, b.fmax_N);
  return b;
}

bool apply_ramp(BalanceProblem& problem, int first, int count, const ForceBoundRamp& ramp,
                double time_s) {
  if (first < 0 || count < 0 || first + count > problem.contacts.size()) return false;
  const ForceBounds b = ramp_bounds(ramp, time_s);
  for (int i = first; i < first + count; ++i) {
    problem.contacts[i].fmin_N = b.fmin_N;
    problem.contacts[i].fmax_N = b.fmax_N;
  }
  return true;
}

}  // namespace balance
