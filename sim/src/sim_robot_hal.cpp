#include "sim/sim_robot_hal.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <limits>
#include <span>
#include <utility>

namespace sim {

namespace {

std::size_t idx(int i) { return static_cast<std::size_t>(i); }

}  // namespace

hal::HalStatus SimRobotHal::configure(const hal::HalConfig& config) {
  if (lifecycle_.state() != hal::LifecycleState::kUnconfigured) return hal::HalStatus::kWrongState;
  if (!world_.has_robot() || world_.status() != Status::kOk) return hal::HalStatus::kBadConfig;

  // The clock counts whole nanoseconds: the physics step must be one.
  const double step_ns = world_.time_step() * 1e9;
  const int64_t step = std::llround(step_ns);
  if (step <= 0 || std::abs(step_ns - static_cast<double>(step)) > 1e-6)
    return hal::HalStatus::kBadConfig;
  if (config.period_ns <= 0 || config.period_ns % step != 0) return hal::HalStatus::kBadConfig;

  const int n_world = world_.num_joints();
  if (config.joint_count < 1 || config.joint_count > hal::kMaxJoints ||
      config.joint_count > n_world)
    return hal::HalStatus::kBadConfig;
  std::array<bool, kMaxJoints> used{};
  for (int i = 0; i < config.joint_count; ++i) {
    const char* name = config.joint_names[idx(i)];
    if (name == nullptr) return hal::HalStatus::kBadConfig;
    const int j = world_.joint_index(name);
    if (j < 0 || used[idx(j)]) return hal::HalStatus::kBadConfig;
    used[idx(j)] = true;
    joint_map_[idx(i)] = j;
    position_min_rad_[idx(i)] = world_.joint_lower_limit(j);
    position_max_rad_[idx(i)] = world_.joint_upper_limit(j);
  }

  std::array<bool, kMaxFtSensors> ft_used{};
  for (int s = 0; s < hal::kForceSensorCount; ++s) {
    const char* name = config.force_sensor_frames[idx(s)];
    ft_map_[idx(s)] = -1;
    if (name == nullptr) continue;  // not fitted
    const int f = world_.ft_index(name);
    if (f < 0 || ft_used[idx(f)]) return hal::HalStatus::kBadConfig;
    ft_used[idx(f)] = true;
    ft_map_[idx(s)] = f;
  }

  // The world simulates one IMU, at its configured frame.
  has_imu_ = config.imu_frame != nullptr;
  if (has_imu_ &&
      (world_.config().imu_frame != config.imu_frame || world_.frame_index(config.imu_frame) < 0))
    return hal::HalStatus::kBadConfig;

  joint_count_ = config.joint_count;
  step_ns_ = step;
  period_ns_ = config.period_ns;
  sample_step_ = -1;
  world_qd_ff_rad_s_.fill(0.0);
  return lifecycle_.on_configured();
}

int64_t SimRobotHal::now_ns() const {
  const int64_t step = step_ns_ > 0 ? step_ns_ : std::llround(world_.time_step() * 1e9);
  return world_.step_count() * step;
}

bool SimRobotHal::world_healthy() {
  const Status s = world_.status();
  if (s == Status::kOk) return true;
  hal::Fault f;
  f.device = hal::Device::kBackend;
  f.index = -1;
  f.reason = hal::FaultReason::kPhysicsError;
  f.time_ns = now_ns();
  f.detail = static_cast<uint32_t>(s);
  lifecycle_.raise(f);
  return false;
}

void SimRobotHal::hold_position() {
  bool any = false;
  for (double& v : world_qd_ff_rad_s_) {
    any = any || v != 0.0;
    v = 0.0;
  }
  if (!any || world_.status() != Status::kOk) return;
  const auto n = idx(world_.num_joints());
  (void)world_.set_joint_commands(std::span<const double>(world_q_cmd_rad_.data(), n),
                                  std::span<const double>(world_qd_ff_rad_s_.data(), n));
}

hal::HalStatus SimRobotHal::activate() {
  if (lifecycle_.state() != hal::LifecycleState::kInactive) return lifecycle_.on_activated();
  if (!world_healthy()) return hal::HalStatus::kFault;
  // Every drive starts at its present angle: nothing jumps, whatever the targets were before.
  const int n = world_.num_joints();
  for (int j = 0; j < n; ++j) {
    world_q_cmd_rad_[idx(j)] = world_.joint_position(j);
    world_qd_ff_rad_s_[idx(j)] = 0.0;
  }
  if (world_.set_joint_commands(std::span<const double>(world_q_cmd_rad_.data(), idx(n)),
                                std::span<const double>(world_qd_ff_rad_s_.data(), idx(n))) !=
      Status::kOk) {
    (void)world_healthy();
    return hal::HalStatus::kFault;
  }
  return lifecycle_.on_activated();
}

void SimRobotHal::sample_if_new() {
  const int64_t step = world_.step_count();
  if (!latent_) {
    if (step == sample_step_) return;  // same instant: same sample, same stamps
    world_.read_sensors(sample_);
    sample_step_ = step;
    return;
  }
  if (step == newest_step_) return;
  world_.read_sensors(newest_);
  if (newest_step_ < 0 || sample_step_ < 0) {  // nothing older yet: the first one is shown
    sample_ = newest_;
    sample_step_ = step;
  } else {
    std::swap(sample_, newest_);  // the held-back sample is shown, the fresh one held
    std::swap(sample_step_, newest_step_);
  }
  newest_step_ = step;
}

bool SimRobotHal::set_pushes(int frame, const Push* pushes, int count) {
  if (count < 0 || count > kMaxPushes || frame < 0) return false;
  push_frame_ = frame;
  push_count_ = count;
  for (int i = 0; i < count; ++i) pushes_[idx(i)] = pushes[i];
  return true;
}

void SimRobotHal::apply_pushes() {
  const int64_t now = now_ns();
  int active = -1;
  for (int i = 0; i < push_count_; ++i) {
    const Push& p = pushes_[idx(i)];
    if (now >= p.start_ns && now < p.start_ns + p.duration_ns) active = i;
  }
  if (active == active_push_) return;
  active_push_ = active;
  const Vector3 force = active >= 0 ? pushes_[idx(active)].force_N : Vector3::Zero();
  (void)world_.set_external_force(kPushSlot, push_frame_, Vector3::Zero(), force);
}

hal::HalStatus SimRobotHal::read(hal::Readings& r) {
  if (const hal::HalStatus s = lifecycle_.require_readable(); s != hal::HalStatus::kOk) return s;
  if (!world_healthy()) return hal::HalStatus::kFault;
  sample_if_new();
  const int64_t stamp = sample_step_ * step_ns_;
  // Constraint forces exist once ODE has stepped since the world's reset().
  const bool stepped = sample_step_ > 0;
  r.time_ns = stamp;

  r.joints.count = joint_count_;
  for (int i = 0; i < joint_count_; ++i) {
    const auto j = idx(joint_map_[idx(i)]);
    r.joints.position_rad[idx(i)] = sample_.position_rad[j];
    r.joints.velocity_radps[idx(i)] = sample_.velocity_rad_s[j];
    r.joints.torque_Nm[idx(i)] = stepped ? sample_.torque_Nm[j] : 0.0;
  }
  r.joints.torque_available = stepped;
  r.joints.stamp_ns = stamp;

  // Same sign convention on both sides (physics_world.hpp, hal/types.hpp): the wrench the
  // foot / hand side applies on the robot side, about the sensor origin, sensor axes.
  for (int s = 0; s < hal::kForceSensorCount; ++s) {
    hal::ForceTorqueReading& out = r.force_torque[idx(s)];
    out = hal::ForceTorqueReading{};
    const int f = ft_map_[idx(s)];
    if (f < 0) continue;
    out.stamp_ns = stamp;
    out.valid = stepped;
    if (!stepped) continue;
    out.force_N = sample_.ft[idx(f)].force_N;
    out.torque_Nm = sample_.ft[idx(f)].torque_Nm;
  }

  r.imu = hal::ImuReading{};
  if (has_imu_) {
    r.imu.orientation = sample_.imu.orientation;
    r.imu.angular_velocity_radps = sample_.imu.angular_velocity_rad_s;
    r.imu.linear_acceleration_mps2 = sample_.imu.linear_acceleration_m_s2;
    r.imu.stamp_ns = stamp;
    r.imu.valid = true;
  }
  if (sensor_fault_ != SensorFault::kNone) apply_sensor_fault(r);
  return hal::HalStatus::kOk;
}

void SimRobotHal::inject_sensor_fault(SensorTarget target, int index, SensorFault fault,
                                      double magnitude) {
  fault_target_ = target;
  fault_index_ = std::clamp(index, 0, hal::kForceSensorCount - 1);
  sensor_fault_ = fault;
  fault_magnitude_ = magnitude;
  fault_armed_ = true;
  fault_sample_step_ = -1;
}

void SimRobotHal::apply_sensor_fault(hal::Readings& r) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  hal::ForceTorqueReading& ft = r.force_torque[idx(fault_index_)];
  const bool imu = fault_target_ == SensorTarget::kImu;
  switch (sensor_fault_) {
    case SensorFault::kNone:
      return;
    case SensorFault::kNan:
      if (imu) {
        r.imu.angular_velocity_radps.setConstant(nan);
        r.imu.linear_acceleration_mps2.setConstant(nan);
        r.imu.orientation.coeffs().setConstant(nan);
      } else {
        ft.force_N.setConstant(nan);
        ft.torque_Nm.setConstant(nan);
      }
      return;
    case SensorFault::kFrozen:
      if (fault_armed_) {
        fault_armed_ = false;
        frozen_ft_ = ft;
        frozen_imu_ = r.imu;
      }
      // The values stop, the stamps go on (a sensor still sending, stuck).
      if (imu) {
        const int64_t stamp = r.imu.stamp_ns;
        r.imu = frozen_imu_;
        r.imu.stamp_ns = stamp;
      } else {
        const int64_t stamp = ft.stamp_ns;
        ft = frozen_ft_;
        ft.stamp_ns = stamp;
      }
      return;
    case SensorFault::kSpike:
      // One sample: the first read at a new instant after the injection, repeated by later
      // reads at that instant (read()'s contract), gone at the next one.
      if (fault_armed_) {
        fault_armed_ = false;
        fault_sample_step_ = sample_step_;
      }
      if (!imu && sample_step_ == fault_sample_step_) ft.force_N.z() += fault_magnitude_;
      return;
    case SensorFault::kOffset:
      if (!imu) ft.force_N.z() += fault_magnitude_;
      return;
  }
}

hal::HalStatus SimRobotHal::write(const hal::Commands& c) {
  if (const hal::HalStatus s = lifecycle_.require_active(); s != hal::HalStatus::kOk) return s;
  if (!world_healthy()) return hal::HalStatus::kFault;
  if (hal::check_commands(c, joint_count_, position_min_rad_.data(), position_max_rad_.data()) !=
      hal::HalStatus::kOk)
    return hal::HalStatus::kBadCommand;
  if (c.use_torque_feedforward) return hal::HalStatus::kBadCommand;  // position servos only

  // Built aside: the held command changes only if the world takes the new one.
  const int n = world_.num_joints();
  std::array<double, kMaxJoints> q = world_q_cmd_rad_;
  std::array<double, kMaxJoints> qd = world_qd_ff_rad_s_;
  for (int i = 0; i < joint_count_; ++i) {
    const auto j = idx(joint_map_[idx(i)]);
    q[j] = c.position_rad[idx(i)];
    qd[j] = c.use_velocity_feedforward ? c.velocity_radps[idx(i)] : 0.0;
  }
  if (world_.set_joint_commands(std::span<const double>(q.data(), idx(n)),
                                std::span<const double>(qd.data(), idx(n))) != Status::kOk)
    return hal::HalStatus::kBadCommand;
  world_q_cmd_rad_ = q;
  world_qd_ff_rad_s_ = qd;
  return hal::HalStatus::kOk;
}

hal::HalStatus SimRobotHal::wait_for_tick(int64_t deadline_ns) {
  const hal::LifecycleState st = lifecycle_.state();
  if (st == hal::LifecycleState::kUnconfigured || st == hal::LifecycleState::kFinalized)
    return hal::HalStatus::kWrongState;
  if (!world_healthy()) return hal::HalStatus::kFault;
  const int64_t now = now_ns();
  if (deadline_ns < now)
    return st == hal::LifecycleState::kFault ? hal::HalStatus::kFault
                                             : hal::HalStatus::kDeadlineMiss;
  if (push_count_ > 0) apply_pushes();
  // Up to the first substep boundary at or after the deadline.
  int64_t n = (deadline_ns - now + step_ns_ - 1) / step_ns_;
  while (n > 0) {
    const int chunk = static_cast<int>(std::min<int64_t>(n, INT_MAX));
    if (world_.step(chunk) != Status::kOk) {
      (void)world_healthy();
      return hal::HalStatus::kFault;
    }
    n -= chunk;
  }
  return lifecycle_.state() == hal::LifecycleState::kFault ? hal::HalStatus::kFault
                                                           : hal::HalStatus::kOk;
}

hal::HalStatus SimRobotHal::deactivate() {
  const hal::HalStatus s = lifecycle_.on_deactivated();
  if (s == hal::HalStatus::kOk) hold_position();
  return s;
}

hal::HalStatus SimRobotHal::clear_fault() {
  if (lifecycle_.state() != hal::LifecycleState::kFault) return hal::HalStatus::kWrongState;
  if (world_.status() != Status::kOk || injected_cause_) return hal::HalStatus::kFault;
  sample_step_ = -1;  // the world may have been reset: resample
  newest_step_ = -1;
  return lifecycle_.on_fault_cleared();
}

void SimRobotHal::finalize() { lifecycle_.on_finalized(); }

void SimRobotHal::inject_fault(const hal::Fault& fault, bool cause_persists) {
  hal::Fault f = fault;
  f.time_ns = now_ns();
  lifecycle_.raise(f);
  if (lifecycle_.state() != hal::LifecycleState::kFault) return;  // not configured / finalized
  injected_cause_ = injected_cause_ || cause_persists;
  hold_position();
}

}  // namespace sim
