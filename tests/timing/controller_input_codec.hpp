#pragma once
// wbc::ControllerInput and the region it points to as fixed-length vectors of doubles (the
// channels of recording.hpp). One visitor does both directions: f(double&) reads the field into
// the vector or writes it from there; sizes come before the elements they size.
#include <cstddef>
#include <type_traits>
#include <vector>

#include "balance/region.hpp"
#include "wbc/controller.hpp"

namespace timing {

namespace codec_detail {
template <class F>
void as_int(F& f, int& x) {
  double d = x;
  f(d);
  x = static_cast<int>(d);
}
template <class F>
void as_bool(F& f, bool& x) {
  double d = x ? 1.0 : 0.0;
  f(d);
  x = d != 0.0;
}
template <class F, class V>
void fixed(F& f, V& v) {
  for (int i = 0; i < v.size(); ++i) f(v[i]);
}
// An Eigen vector with a run-time size up to its compiled maximum: size, then all slots.
template <class F, class V>
void sized(F& f, V& v) {
  int n = static_cast<int>(v.size());
  as_int(f, n);
  v.resize(n);
  for (int i = 0; i < V::MaxRowsAtCompileTime; ++i) {
    double unused = 0.0;
    f(i < n ? v[i] : unused);
  }
}
// A zeroed element for the unused slots (Eigen types are not zeroed by {}).
template <class T>
T zeroed() {
  if constexpr (std::is_base_of_v<Eigen::MatrixBase<T>, T>) {
    return T::Zero();
  } else {
    return T{};
  }
}
template <class F, class T, int N, class G>
void list(F& f, balance::FixedVector<T, N>& v, G&& each) {
  int n = v.size();
  as_int(f, n);
  (void)v.resize(n);
  for (int i = 0; i < N; ++i) {
    if (i < n) {
      each(v[i]);
    } else {
      T unused = zeroed<T>();
      each(unused);
    }
  }
}
}  // namespace codec_detail

template <class F>
void visit_input(wbc::ControllerInput& in, F&& f) {
  using namespace codec_detail;
  fixed(f, in.q.base_position_m);
  fixed(f, in.q.base_orientation.coeffs());
  sized(f, in.q.joint_positions);
  sized(f, in.v);
  list(f, in.contacts, [&f](wbc::ContactConstraint& c) {
    as_int(f, c.frame);
    list(f, c.points_m, [&f](Eigen::Vector2d& p) { fixed(f, p); });
    f(c.friction);
    f(c.min_normal_force_N);
    f(c.max_normal_force_N);
    for (bool& b : c.constrained_axes) as_bool(f, b);
    fixed(f, c.reference_velocity);
    fixed(f, c.reference_acceleration);
    f(c.velocity_gain_per_s);
  });
  for (wbc::Vector3& m : in.measured_forces_N) fixed(f, m);
  sized(f, in.posture.target_rad);
  f(in.posture.stiffness);
  f(in.posture.damping);
  f(in.posture.weight);
  as_bool(f, in.com.enabled);
  fixed(f, in.com.target_m);
  fixed(f, in.com.target_velocity_mps);
  f(in.com.stiffness);
  f(in.com.damping);
  f(in.com.weight);
  fixed(f, in.com.axis_weights);
  list(f, in.frame_tasks, [&f](wbc::FrameTask& t) {
    as_int(f, t.frame);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) f(t.target.matrix()(r, c));
    fixed(f, t.target_velocity);
    f(t.stiffness);
    f(t.damping);
    f(t.weight);
    fixed(f, t.axis_weights);
  });
  list(f, in.force_tasks, [&f](wbc::ForceAdmittanceTask& t) {
    as_int(f, t.contact);
    f(t.target_normal_force_N);
    f(t.admittance_mps_per_N);
    f(t.max_velocity_mps);
    f(t.filter_time_constant_s);
    f(t.stiffness);
    f(t.damping);
    f(t.max_lead_m);
    f(t.weight);
    f(t.force_weight);
  });
  as_bool(f, in.com_admittance.enabled);
  as_int(f, in.com_admittance.contact);
  fixed(f, in.com_admittance.target_force_N);
  f(in.com_admittance.gain);
  f(in.com_admittance.max_velocity_mps);
  f(in.com_admittance.damping);
  f(in.com_admittance.weight);
}

// What update() reads of the region: its status and half-spaces (at most kRecordedHalfspaces).
inline constexpr int kRecordedHalfspaces = 512;

template <class F>
void visit_region(balance::Region& r, F&& f) {
  using namespace codec_detail;
  int status = static_cast<int>(r.status);
  as_int(f, status);
  r.status = static_cast<balance::RegionStatus>(status);
  int n = r.halfspaces.size();
  as_int(f, n);
  (void)r.halfspaces.resize(n);
  for (int i = 0; i < kRecordedHalfspaces; ++i) {
    balance::Halfspace3 unused;
    balance::Halfspace3& h = i < n ? r.halfspaces[i] : unused;
    fixed(f, h.normal);
    f(h.offset);
  }
}

template <class T, class V>
std::size_t flat_length(T& object, V visit) {
  std::size_t n = 0;
  visit(object, [&n](double&) { ++n; });
  return n;
}
template <class T, class V>
void to_flat(T& object, V visit, std::vector<double>& out) {
  std::size_t i = 0;
  visit(object, [&](double& d) { out[i++] = d; });
}
template <class T, class V>
void from_flat(T& object, V visit, const std::vector<double>& in) {
  std::size_t i = 0;
  visit(object, [&](double& d) { d = in[i++]; });
}

}  // namespace timing
