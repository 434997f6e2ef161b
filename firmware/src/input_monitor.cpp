#include "firmware/input_monitor.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>

namespace firmware {
namespace {

constexpr double kNeverExpectedRatio = 1e9;

std::size_t idx(int i) { return static_cast<std::size_t>(i); }

// Keeps the first fault of the tick in check order (the enum's order) and counts every
// detection.
class Reporter {
 public:
  Reporter(MonitorStats& stats, int64_t time_ns) : stats_(stats), time_ns_(time_ns) {}

  void report(MonitorFault fault, MonitorDevice device, int index, double value) {
    ++stats_.detections[static_cast<std::size_t>(fault)];
    if (first_.fault != MonitorFault::kNone &&
        static_cast<uint8_t>(first_.fault) <= static_cast<uint8_t>(fault))
      return;
    first_ = MonitorEvent{fault, device, index, time_ns_, value};
  }

  MonitorFault finish(MonitorEvent* event) const {
    if (event != nullptr) *event = first_;
    return first_.fault;
  }

 private:
  MonitorStats& stats_;
  int64_t time_ns_;
  MonitorEvent first_{MonitorFault::kNone, MonitorDevice::kNone, -1, 0, 0.0};
};

MonitorFault not_configured(int64_t time_ns, MonitorEvent* event) {
  if (event != nullptr)
    *event = MonitorEvent{MonitorFault::kNotConfigured, MonitorDevice::kNone, -1, time_ns, 0.0};
  return MonitorFault::kNotConfigured;
}

bool positive(double x) { return std::isfinite(x) && x > 0.0; }

// Returns the first non-finite value of v (or 0 with false).
template <typename Vec>
bool first_non_finite(const Vec& v, double* bad) {
  for (int k = 0; k < static_cast<int>(v.size()); ++k) {
    if (!std::isfinite(v(k))) {
      *bad = v(k);
      return true;
    }
  }
  return false;
}

bool same_bits(double a, double b) {
  return std::bit_cast<uint64_t>(a) == std::bit_cast<uint64_t>(b);
}

template <typename Vec>
bool same_bits(const Vec& a, const Vec& b) {
  for (int k = 0; k < static_cast<int>(a.size()); ++k)
    if (!same_bits(a(k), b(k))) return false;
  return true;
}

// Stamp bookkeeping of one device: the number of consecutive ticks the stamp did not advance,
// and the stale checks (run length and age).
void check_stamp(const MonitorSettings& s, int64_t stamp_ns, int64_t now_ns, bool* have_stamp,
                 int64_t* last_stamp_ns, int* stale_ticks, int* max_stale_ticks,
                 MonitorStats& stats, Reporter& rep, MonitorDevice device, int index) {
  if (*have_stamp && stamp_ns <= *last_stamp_ns)
    ++*stale_ticks;
  else
    *stale_ticks = 0;
  *last_stamp_ns = stamp_ns;
  *have_stamp = true;
  *max_stale_ticks = std::max(*max_stale_ticks, *stale_ticks);
  const int64_t age_ns = now_ns - stamp_ns;
  stats.max_stamp_age_ns = std::max(stats.max_stamp_age_ns, age_ns);
  if (*stale_ticks >= s.stale_ticks)
    rep.report(MonitorFault::kStaleStamp, device, index, static_cast<double>(*stale_ticks));
  else if (age_ns > s.max_stamp_age_ns)
    rep.report(MonitorFault::kStaleStamp, device, index, static_cast<double>(age_ns) * 1e-9);
}

void check_joints(const MonitorSettings& s, MonitorState& st, const hal::Readings& r,
                  Reporter& rep) {
  const hal::JointFeedback& j = r.joints;
  if (j.count < 0 || j.count > hal::kMaxJoints || (s.joint_count > 0 && j.count != s.joint_count))
    rep.report(MonitorFault::kBadJointCount, MonitorDevice::kJoint, -1,
               static_cast<double>(j.count));
  const int n = std::clamp(j.count, 0, hal::kMaxJoints);
  for (int i = 0; i < n; ++i) {
    const double values[3] = {j.position_rad[idx(i)], j.velocity_radps[idx(i)],
                              j.torque_available ? j.torque_Nm[idx(i)] : 0.0};
    for (const double v : values) {
      if (!std::isfinite(v)) {
        rep.report(MonitorFault::kNanReading, MonitorDevice::kJoint, i, v);
        break;
      }
    }
  }
  bool have = st.have_previous;
  check_stamp(s, j.stamp_ns, r.time_ns, &have, &st.joint_stamp_ns, &st.joint_stale_ticks,
              &st.stats.max_joint_stale_ticks, st.stats, rep, MonitorDevice::kJoint, -1);
}

void check_force_sensor(const MonitorSettings& s, MonitorState& st, const hal::Readings& r, int i,
                        Reporter& rep) {
  const hal::ForceTorqueReading& f = r.force_torque[idx(i)];
  MonitorStats& stats = st.stats;
  const auto k = idx(i);
  constexpr MonitorDevice dev = MonitorDevice::kForceSensor;
  if (!f.valid) {
    // Not a sample: no history across the gap; the stamp of an invalid reading means nothing.
    st.ft_have_sample[k] = false;
    st.ft_repeat_ticks[k] = 0;
    st.ft_stale_ticks[k] = 0;
    ++st.ft_invalid_ticks[k];
    if (st.ft_invalid_ticks[k] >= s.invalid_ticks)
      rep.report(MonitorFault::kSensorInvalid, dev, i, static_cast<double>(st.ft_invalid_ticks[k]));
    return;
  }
  st.ft_invalid_ticks[k] = 0;
  check_stamp(s, f.stamp_ns, r.time_ns, &st.ft_have_stamp[k], &st.ft_stamp_ns[k],
              &st.ft_stale_ticks[k], &stats.max_ft_stale_ticks[k], stats, rep, dev, i);

  double bad = 0.0;
  if (first_non_finite(f.force_N, &bad) || first_non_finite(f.torque_Nm, &bad)) {
    rep.report(MonitorFault::kNanReading, dev, i, bad);
    st.ft_have_sample[k] = false;
    st.ft_repeat_ticks[k] = 0;
    return;
  }

  // Range, per component (a strain-gauge channel saturates on its own).
  for (int c = 0; c < 3; ++c) {
    const double fc = f.force_N(c), tc = f.torque_Nm(c);
    stats.max_force_abs_N[k] = std::max(stats.max_force_abs_N[k], std::abs(fc));
    stats.max_torque_abs_Nm[k] = std::max(stats.max_torque_abs_Nm[k], std::abs(tc));
    if (std::abs(fc) > s.force_range_N[k])
      rep.report(MonitorFault::kForceOutOfRange, dev, i, fc);
    else if (std::abs(tc) > s.torque_range_Nm[k])
      rep.report(MonitorFault::kForceOutOfRange, dev, i, tc);
  }

  if (st.ft_have_sample[k]) {
    const hal::ForceTorqueReading& p = st.ft_previous[k];
    const double step_N = (f.force_N - p.force_N).norm();
    stats.max_force_step_N[k] = std::max(stats.max_force_step_N[k], step_N);
    if (step_N > s.spike_N[k]) rep.report(MonitorFault::kForceSpike, dev, i, step_N);

    if (same_bits(f.force_N, p.force_N) && same_bits(f.torque_Nm, p.torque_Nm))
      ++st.ft_repeat_ticks[k];
    else
      st.ft_repeat_ticks[k] = 0;
    stats.max_ft_repeat_ticks[k] = std::max(stats.max_ft_repeat_ticks[k], st.ft_repeat_ticks[k]);
    if (st.ft_repeat_ticks[k] >= s.frozen_ticks)
      rep.report(MonitorFault::kFrozenSensor, dev, i, static_cast<double>(st.ft_repeat_ticks[k]));
  }
  st.ft_previous[k] = f;
  st.ft_have_sample[k] = true;
}

void check_imu(const MonitorSettings& s, MonitorState& st, const hal::Readings& r, Reporter& rep) {
  const hal::ImuReading& m = r.imu;
  MonitorStats& stats = st.stats;
  constexpr MonitorDevice dev = MonitorDevice::kImu;
  if (!m.valid) {
    st.imu_have_sample = false;
    st.imu_repeat_ticks = 0;
    st.imu_stale_ticks = 0;
    ++st.imu_invalid_ticks;
    if (st.imu_invalid_ticks >= s.invalid_ticks)
      rep.report(MonitorFault::kSensorInvalid, dev, -1, static_cast<double>(st.imu_invalid_ticks));
    return;
  }
  st.imu_invalid_ticks = 0;
  check_stamp(s, m.stamp_ns, r.time_ns, &st.imu_have_stamp, &st.imu_stamp_ns, &st.imu_stale_ticks,
              &stats.max_imu_stale_ticks, stats, rep, dev, -1);

  double bad = 0.0;
  if (first_non_finite(m.orientation.coeffs(), &bad) ||
      first_non_finite(m.angular_velocity_radps, &bad) ||
      first_non_finite(m.linear_acceleration_mps2, &bad)) {
    rep.report(MonitorFault::kNanReading, dev, -1, bad);
    st.imu_have_sample = false;
    st.imu_repeat_ticks = 0;
    return;
  }

  const double q_norm = m.orientation.norm();
  const double gyro = m.angular_velocity_radps.norm();
  const double accel = m.linear_acceleration_mps2.norm();
  stats.max_quaternion_norm_error =
      std::max(stats.max_quaternion_norm_error, std::abs(q_norm - 1.0));
  stats.max_gyro_radps = std::max(stats.max_gyro_radps, gyro);
  stats.max_accel_mps2 = std::max(stats.max_accel_mps2, accel);
  if (std::abs(q_norm - 1.0) > s.quaternion_norm_tolerance)
    rep.report(MonitorFault::kImuOutOfRange, dev, -1, q_norm);
  else if (gyro > s.gyro_range_radps)
    rep.report(MonitorFault::kImuOutOfRange, dev, -1, gyro);
  else if (accel > s.accel_range_mps2)
    rep.report(MonitorFault::kImuOutOfRange, dev, -1, accel);

  if (st.imu_have_sample) {
    const hal::ImuReading& p = st.imu_previous;
    if (same_bits(m.orientation.coeffs(), p.orientation.coeffs()) &&
        same_bits(m.angular_velocity_radps, p.angular_velocity_radps) &&
        same_bits(m.linear_acceleration_mps2, p.linear_acceleration_mps2))
      ++st.imu_repeat_ticks;
    else
      st.imu_repeat_ticks = 0;
    stats.max_imu_repeat_ticks = std::max(stats.max_imu_repeat_ticks, st.imu_repeat_ticks);
    if (st.imu_repeat_ticks >= s.frozen_ticks)
      rep.report(MonitorFault::kFrozenSensor, dev, -1, static_cast<double>(st.imu_repeat_ticks));
  }
  st.imu_previous = m;
  st.imu_have_sample = true;
}

}  // namespace

const char* to_string(MonitorStatus status) {
  switch (status) {
    case MonitorStatus::kOk:
      return "ok";
    case MonitorStatus::kBadSettings:
      return "bad_settings";
  }
  return "unknown";
}

const char* to_string(MonitorFault fault) {
  switch (fault) {
    case MonitorFault::kNone:
      return "none";
    case MonitorFault::kNotConfigured:
      return "not_configured";
    case MonitorFault::kBadJointCount:
      return "bad_joint_count";
    case MonitorFault::kNanReading:
      return "nan_reading";
    case MonitorFault::kStaleStamp:
      return "stale_stamp";
    case MonitorFault::kSensorInvalid:
      return "sensor_invalid";
    case MonitorFault::kForceOutOfRange:
      return "force_out_of_range";
    case MonitorFault::kImuOutOfRange:
      return "imu_out_of_range";
    case MonitorFault::kForceSpike:
      return "force_spike";
    case MonitorFault::kFrozenSensor:
      return "frozen_sensor";
    case MonitorFault::kContactLost:
      return "contact_lost";
    case MonitorFault::kUnexpectedContact:
      return "unexpected_contact";
    case MonitorFault::kQpFailure:
      return "qp_failure";
    case MonitorFault::kContactNotFound:
      return "contact_not_found";
  }
  return "unknown";
}

const char* to_string(MonitorDevice device) {
  switch (device) {
    case MonitorDevice::kNone:
      return "none";
    case MonitorDevice::kJoint:
      return "joint";
    case MonitorDevice::kForceSensor:
      return "force_sensor";
    case MonitorDevice::kImu:
      return "imu";
    case MonitorDevice::kContact:
      return "contact";
    case MonitorDevice::kController:
      return "controller";
  }
  return "unknown";
}

void reset_monitor(MonitorState& state) {
  const bool configured = state.configured;
  state = MonitorState{};
  state.configured = configured;
  state.stats.min_contact_ratio.fill(kNeverExpectedRatio);
}

MonitorStatus configure_monitor(const MonitorSettings& s, MonitorState& state) {
  state.configured = false;
  reset_monitor(state);
  bool ok = s.joint_count >= 0 && s.joint_count <= hal::kMaxJoints && s.stale_ticks >= 1 &&
            s.max_stamp_age_ns > 0 && s.invalid_ticks >= 1 && s.frozen_ticks >= 1 &&
            positive(s.quaternion_norm_tolerance) && positive(s.gyro_range_radps) &&
            positive(s.accel_range_mps2) && std::isfinite(s.contact_lost_fraction) &&
            s.contact_lost_fraction > 0.0 && s.contact_lost_fraction < 1.0 &&
            s.contact_lost_ticks >= 1 && s.unexpected_contact_ticks >= 1 &&
            s.qp_failure_ticks >= 1 && s.qp_continued_ticks >= 1;
  for (int i = 0; i < hal::kForceSensorCount; ++i)
    ok = ok && positive(s.spike_N[idx(i)]) && positive(s.force_range_N[idx(i)]) &&
         positive(s.torque_range_Nm[idx(i)]);
  for (int i = 0; i < kMonitorContactSlots; ++i)
    ok = ok && positive(s.unexpected_contact_N[idx(i)]);
  if (!ok) return MonitorStatus::kBadSettings;
  state.configured = true;
  return MonitorStatus::kOk;
}

MonitorFault monitor_readings(const MonitorSettings& settings, MonitorState& state,
                              const hal::Readings& readings, MonitorEvent* event) {
  if (!state.configured) return not_configured(readings.time_ns, event);
  Reporter rep(state.stats, readings.time_ns);
  ++state.stats.reading_ticks;
  check_joints(settings, state, readings, rep);
  for (int i = 0; i < hal::kForceSensorCount; ++i)
    check_force_sensor(settings, state, readings, i, rep);
  check_imu(settings, state, readings, rep);
  state.have_previous = true;
  return rep.finish(event);
}

MonitorFault monitor_contacts(
    const MonitorSettings& settings, MonitorState& state,
    const std::array<ContactExpectation, kMonitorContactSlots>& expected,
    const std::array<double, kMonitorContactSlots>& measured_normal_force_N, int64_t time_ns,
    MonitorEvent* event) {
  if (!state.configured) return not_configured(time_ns, event);
  Reporter rep(state.stats, time_ns);
  MonitorStats& stats = state.stats;
  ++stats.contact_ticks;
  constexpr MonitorDevice dev = MonitorDevice::kContact;
  for (int i = 0; i < kMonitorContactSlots; ++i) {
    const auto k = idx(i);
    const double f = measured_normal_force_N[k];
    int& low = state.contact_low_ticks[k];
    int& unexpected = state.unexpected_ticks[k];
    if (!std::isfinite(f)) {
      rep.report(MonitorFault::kNanReading, dev, i, f);  // counters left as they were
      continue;
    }
    const ContactExpectation& e = expected[k];
    if (e.expected) {
      unexpected = 0;
      const double need = e.min_normal_force_N;
      if (!positive(need)) {  // expected with no force requirement (e.g. ramping in)
        low = 0;
        continue;
      }
      stats.min_contact_ratio[k] = std::min(stats.min_contact_ratio[k], f / need);
      low = f < settings.contact_lost_fraction * need ? low + 1 : 0;
      stats.max_contact_low_ticks[k] = std::max(stats.max_contact_low_ticks[k], low);
      if (low >= settings.contact_lost_ticks) rep.report(MonitorFault::kContactLost, dev, i, f);
    } else {
      low = 0;
      stats.max_unexpected_force_N[k] = std::max(stats.max_unexpected_force_N[k], f);
      unexpected = f > settings.unexpected_contact_N[k] ? unexpected + 1 : 0;
      stats.max_unexpected_ticks[k] = std::max(stats.max_unexpected_ticks[k], unexpected);
      if (unexpected >= settings.unexpected_contact_ticks)
        rep.report(MonitorFault::kUnexpectedContact, dev, i, f);
    }
  }
  return rep.finish(event);
}

MonitorFault monitor_controller(const MonitorSettings& settings, MonitorState& state,
                                QpOutcome outcome, uint8_t status_code, int64_t time_ns,
                                MonitorEvent* event) {
  if (!state.configured) return not_configured(time_ns, event);
  Reporter rep(state.stats, time_ns);
  ++state.stats.controller_ticks;
  switch (outcome) {
    case QpOutcome::kSolved:
      state.qp_failure_ticks = 0;
      state.qp_continued_ticks = 0;
      break;
    case QpOutcome::kContinued:
      ++state.qp_continued_ticks;
      break;
    case QpOutcome::kFailed:
      ++state.qp_failure_ticks;
      state.qp_continued_ticks = 0;
      break;
  }
  state.stats.max_qp_failure_ticks =
      std::max(state.stats.max_qp_failure_ticks, state.qp_failure_ticks);
  state.stats.max_qp_continued_ticks =
      std::max(state.stats.max_qp_continued_ticks, state.qp_continued_ticks);
  if (state.qp_failure_ticks >= settings.qp_failure_ticks ||
      state.qp_continued_ticks >= settings.qp_continued_ticks)
    rep.report(MonitorFault::kQpFailure, MonitorDevice::kController, -1,
               static_cast<double>(status_code));
  return rep.finish(event);
}

}  // namespace firmware
