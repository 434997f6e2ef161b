#pragma once
// hal::Readings and hal::Commands as fixed-length vectors of doubles (the channels of
// recording.hpp), with the visitor convention of controller_input_codec.hpp: f(double&) reads
// the field into the vector or writes it from there. Every slot of the fixed arrays is visited
// (unused joints stay 0 and cost nothing in a recording). Time stamps are integers of
// nanoseconds, exact as doubles below 2^53 ns (104 days).
#include <cstdint>

#include "controller_input_codec.hpp"
#include "hal/types.hpp"

namespace timing {

namespace codec_detail {
template <class F>
void as_int64(F& f, int64_t& x) {
  double d = static_cast<double>(x);
  f(d);
  x = static_cast<int64_t>(d);
}
template <class F, class A>
void array(F& f, A& a) {
  for (double& d : a) f(d);
}
}  // namespace codec_detail

template <class F>
void visit_readings(hal::Readings& r, F&& f) {
  using namespace codec_detail;
  as_int64(f, r.time_ns);
  as_int(f, r.joints.count);
  array(f, r.joints.position_rad);
  array(f, r.joints.velocity_radps);
  array(f, r.joints.torque_Nm);
  as_bool(f, r.joints.torque_available);
  as_int64(f, r.joints.stamp_ns);
  for (hal::ForceTorqueReading& s : r.force_torque) {
    fixed(f, s.force_N);
    fixed(f, s.torque_Nm);
    as_int64(f, s.stamp_ns);
    as_bool(f, s.valid);
  }
  fixed(f, r.imu.orientation.coeffs());
  fixed(f, r.imu.angular_velocity_radps);
  fixed(f, r.imu.linear_acceleration_mps2);
  as_int64(f, r.imu.stamp_ns);
  as_bool(f, r.imu.valid);
}

template <class F>
void visit_commands(hal::Commands& c, F&& f) {
  using namespace codec_detail;
  as_int(f, c.count);
  array(f, c.position_rad);
  array(f, c.velocity_radps);
  array(f, c.torque_Nm);
  as_bool(f, c.use_velocity_feedforward);
  as_bool(f, c.use_torque_feedforward);
}

inline constexpr auto kReadings = [](hal::Readings& o, auto&& f) { visit_readings(o, f); };
inline constexpr auto kCommands = [](hal::Commands& o, auto&& f) { visit_commands(o, f); };

}  // namespace timing
