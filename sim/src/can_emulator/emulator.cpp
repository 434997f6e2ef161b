#include "sim/can_emulator/emulator.hpp"

#include <algorithm>
#include <cmath>
#include <span>
#include <string>

#include "hal/can/pdo.hpp"

namespace sim::canemu {

namespace hc = hal::can;

namespace {
std::size_t idx(int i) { return static_cast<std::size_t>(i); }
}  // namespace

const char* to_string(EmulatorStatus status) {
  switch (status) {
    case EmulatorStatus::kOk:
      return "ok";
    case EmulatorStatus::kBadConfig:
      return "bad configuration (world lacks a joint or sensor of the bus layout, or not reset)";
    case EmulatorStatus::kNotConfigured:
      return "not configured";
    case EmulatorStatus::kPhysicsFault:
      return "physics fault";
  }
  return "unknown";
}

namespace {
// The physics world as the node set's plant.
struct WorldPlant {
  const PhysicsWorld& w;
  [[nodiscard]] int joint_index(const std::string& name) const {
    return w.joint_index(name.c_str());
  }
  [[nodiscard]] double lower(int j) const { return w.joint_lower_limit(j); }
  [[nodiscard]] double upper(int j) const { return w.joint_upper_limit(j); }
  [[nodiscard]] double effort(int j) const { return w.joint_effort_limit(j); }
  [[nodiscard]] double position(int j) const { return w.joint_position(j); }
  [[nodiscard]] int ft_index(const std::string& name) const { return w.ft_index(name.c_str()); }
  [[nodiscard]] bool has_imu(const std::string& name) const {
    return w.config().imu_frame == name && w.frame_index(name.c_str()) >= 0;
  }
};

// The layout's four FT frames in the HAL's sensor order (hal::ForceSensor); the first two are
// the ankles.
constexpr std::array<const char*, 4> kFtFrames = {"R_ANKLE_FT", "L_ANKLE_FT", "R_WRIST_FT",
                                                  "L_WRIST_FT"};

struct KinematicPlant {
  const KinematicPlantConfig& c;
  [[nodiscard]] int joint_index(const std::string& name) const {
    for (std::size_t j = 0; j < c.joints.size() && j < idx(kMaxJoints); ++j)
      if (c.joints[j].name == name) return static_cast<int>(j);
    return -1;
  }
  [[nodiscard]] double lower(int j) const { return c.joints[idx(j)].lower_rad; }
  [[nodiscard]] double upper(int j) const { return c.joints[idx(j)].upper_rad; }
  [[nodiscard]] double effort(int j) const { return c.joints[idx(j)].effort_Nm; }
  [[nodiscard]] double position(int j) const { return c.joints[idx(j)].initial_rad; }
  [[nodiscard]] int ft_index(const std::string& name) const {
    for (std::size_t f = 0; f < kFtFrames.size(); ++f)
      if (name == kFtFrames[f]) return static_cast<int>(f);
    return -1;
  }
  [[nodiscard]] bool has_imu(const std::string& name) const { return name == "IMU"; }
};

// The encoder reading of a position (the physics quantises the same way).
double encoder_rad(double q_rad) {
  int32_t counts = 0;
  if (hc::radians_to_counts(q_rad, counts) != hc::ProtocolStatus::kOk) return q_rad;
  return hc::counts_to_radians(counts);
}
}  // namespace

template <typename Plant>
EmulatorStatus Emulator::configure_nodes(const Plant& plant, const EmulatorConfig& config,
                                         const BusQueues& out) {
  for (FrameQueue* q : out)
    if (q == nullptr) return EmulatorStatus::kBadConfig;
  config_ = config;
  for (auto& r : route_) r.fill(kNoNode);
  drive_count_ = sensor_count_ = 0;
  for (const hc::NodeEntry& e : hc::bus_layout()) {
    const std::string name(e.name);
    if (e.kind == hc::NodeKind::kDrive) {
      const int j = plant.joint_index(name);
      if (j < 0 || drive_count_ >= static_cast<int>(drives_.size()))
        return EmulatorStatus::kBadConfig;
      DriveSlot& s = drives_[idx(drive_count_)];
      s.bus = e.bus;
      s.joint = j;
      DriveConfig dc;
      dc.node_id = e.node_id;
      dc.lower_rad = plant.lower(j);
      dc.upper_rad = plant.upper(j);
      dc.effort_Nm = plant.effort(j);
      dc.initial_position_rad = plant.position(j);
      s.node.configure(dc, *out[e.bus]);
      route_[e.bus][e.node_id] = static_cast<int16_t>(drive_count_++);
    } else {
      if (sensor_count_ >= static_cast<int>(sensors_.size())) return EmulatorStatus::kBadConfig;
      SensorSlot& s = sensors_[idx(sensor_count_)];
      s.bus = e.bus;
      if (e.kind == hc::NodeKind::kForceTorqueSensor) {
        s.ft = plant.ft_index(name);
        if (s.ft < 0) return EmulatorStatus::kBadConfig;
        s.node.configure(SensorKind::kForceTorque, e.node_id, *out[e.bus]);
      } else {
        if (!plant.has_imu(name)) return EmulatorStatus::kBadConfig;
        s.ft = -1;
        s.node.configure(SensorKind::kImu, e.node_id, *out[e.bus]);
      }
      route_[e.bus][e.node_id] = static_cast<int16_t>(kSensorBase + sensor_count_++);
    }
  }
  injector_.configure(config.faults);
  pending_sync_.fill(0);
  cycle_ = 0;
  summary_ = EmulatorSummary{};
  return EmulatorStatus::kOk;
}

EmulatorStatus Emulator::configure(PhysicsWorld& world, const EmulatorConfig& config,
                                   const BusQueues& out) {
  world_ = nullptr;
  configured_ = kinematic_ = false;
  if (!world.has_robot() || world.status() != Status::kOk || config.substeps_per_cycle < 1)
    return EmulatorStatus::kBadConfig;
  for (int j = 0; j < world.num_joints(); ++j) {
    q_cmd_[idx(j)] = world.joint_position(j);
    qd_ff_[idx(j)] = 0.0;
  }
  world.read_sensors(sample_);
  if (const EmulatorStatus s = configure_nodes(WorldPlant{world}, config, out);
      s != EmulatorStatus::kOk)
    return s;
  const BoxConfig& box = world.config().box;
  summary_.box_present = box.enabled;
  if (box.enabled)
    summary_.box_start_x_m = summary_.box_end_x_m = world.box_pose().translation().x();
  const auto& soles = world.config().sole_frames;
  for (std::size_t f = 0; f < 2; ++f) {
    sole_frames_[f] = f < soles.size() ? world.frame_index(soles[f].c_str()) : -1;
    if (sole_frames_[f] >= 0) sole_start_[f] = world.frame_pose(sole_frames_[f]).translation();
  }
  world_ = &world;
  configured_ = true;
  update_ground_truth();
  return EmulatorStatus::kOk;
}

EmulatorStatus Emulator::configure(const KinematicPlantConfig& plant, const EmulatorConfig& config,
                                   const BusQueues& out) {
  world_ = nullptr;
  configured_ = kinematic_ = false;
  const int n = static_cast<int>(plant.joints.size());
  if (n < 1 || n > kMaxJoints || !(plant.time_constant_s > 0.0) || !(plant.period_s > 0.0) ||
      !(plant.robot_mass_kg >= 0.0) || !std::isfinite(plant.gravity_m_s2))
    return EmulatorStatus::kBadConfig;
  for (const KinematicJoint& j : plant.joints)
    if (!std::isfinite(j.initial_rad)) return EmulatorStatus::kBadConfig;
  if (const EmulatorStatus s = configure_nodes(KinematicPlant{plant}, config, out);
      s != EmulatorStatus::kOk)
    return s;
  kin_joint_count_ = n;
  kin_alpha_ = -std::expm1(-plant.period_s / plant.time_constant_s);
  kin_period_s_ = plant.period_s;
  sample_ = SensorReadings{};
  sample_.num_joints = n;
  for (int j = 0; j < n; ++j) {
    kin_q_rad_[idx(j)] = plant.joints[idx(j)].initial_rad;
    sample_.position_rad[idx(j)] = encoder_rad(kin_q_rad_[idx(j)]);
  }
  // A robot standing still on both feet: each ankle sensor carries half the weight (+z).
  const double half_weight_N = 0.5 * plant.robot_mass_kg * plant.gravity_m_s2;
  sample_.num_ft = static_cast<int>(kFtFrames.size());
  sample_.ft[0].force_N = Vector3(0.0, 0.0, half_weight_N);
  sample_.ft[1].force_N = Vector3(0.0, 0.0, half_weight_N);
  sample_.imu.orientation = Quaternion::Identity();
  sample_.imu.linear_acceleration_m_s2 = Vector3(0.0, 0.0, plant.gravity_m_s2);
  summary_.base_min_height_m = 0.0;  // no robot: no ground truth
  kinematic_ = true;
  configured_ = true;
  return EmulatorStatus::kOk;
}

void Emulator::step_kinematic() {
  for (int i = 0; i < drive_count_; ++i) {
    const DriveSlot& s = drives_[idx(i)];
    const auto j = idx(s.joint);
    const double q0 = kin_q_rad_[j];
    const double q1 = q0 + kin_alpha_ * (s.node.servo_target_rad() - q0);
    kin_q_rad_[j] = q1;
    sample_.position_rad[j] = encoder_rad(q1);
    sample_.velocity_rad_s[j] = (q1 - q0) / kin_period_s_;
    sample_.torque_Nm[j] = 0.0;
  }
  sample_.time_s += kin_period_s_;
}

EmulatedDrive* Emulator::drive(int bus, uint8_t node_id) {
  if (bus < 0 || bus >= hc::kBusCount || node_id > 127) return nullptr;
  const int r = route_[idx(bus)][node_id];
  return r >= 0 && r < kSensorBase ? &drives_[idx(r)].node : nullptr;
}

EmulatedSensorNode* Emulator::sensor(int bus, uint8_t node_id) {
  if (bus < 0 || bus >= hc::kBusCount || node_id > 127) return nullptr;
  const int r = route_[idx(bus)][node_id];
  return r >= kSensorBase ? &sensors_[idx(r - kSensorBase)].node : nullptr;
}

int Emulator::drive_world_joint(int bus, uint8_t node_id) const {
  if (bus < 0 || bus >= hc::kBusCount || node_id > 127) return -1;
  const int r = route_[idx(bus)][node_id];
  return r >= 0 && r < kSensorBase ? drives_[idx(r)].joint : -1;
}

void Emulator::on_frame(int bus, const CanFrame& frame, const BusQueues& out) {
  if (!configured_ || bus < 0 || bus >= hc::kBusCount || frame.is_error()) return;
  if ((frame.flags & (CanFrame::kExtended | CanFrame::kRemote)) != 0) return;
  FrameQueue& q = *out[idx(bus)];
  const hc::CobIdClass c = hc::classify_cob_id(frame.id);
  const auto& route = route_[idx(bus)];
  switch (c.kind) {
    case hc::CobIdKind::kNmt: {
      hc::NmtMessage m;
      if (hc::decode_nmt(frame, m) != hc::ProtocolStatus::kOk) return;
      // A reset of every node restarts the bus's cycle: a SYNC left pending from before (an
      // overloaded emulator that fell a SYNC behind on this bus) must not answer the next boot's
      // first cycle with an old counter.
      if (m.node_id == hc::kNmtAllNodes && (m.command == hc::NmtCommand::kResetCommunication ||
                                            m.command == hc::NmtCommand::kResetNode))
        pending_sync_[idx(bus)] = 0;
      for (int i = 0; i < drive_count_; ++i) {
        DriveSlot& s = drives_[idx(i)];
        if (s.bus == bus && hc::nmt_addresses(m, s.node.node_id())) s.node.on_nmt(m.command, q);
      }
      for (int i = 0; i < sensor_count_; ++i) {
        SensorSlot& s = sensors_[idx(i)];
        if (s.bus == bus && hc::nmt_addresses(m, s.node.node_id())) s.node.on_nmt(m.command, q);
      }
      return;
    }
    case hc::CobIdKind::kSync: {
      uint8_t counter = 0;
      if (hc::decode_sync(frame, counter) != hc::ProtocolStatus::kOk) return;
      if (pending_sync_[idx(bus)] != 0) ++summary_.sync_overruns;
      pending_sync_[idx(bus)] = counter;
      // The master sends SYNC(k) on every bus at once. A bus still holding an older counter
      // (an overloaded emulator read its SYNC(k - 1) only after the others' cycle ran) would
      // answer every later cycle one SYNC late: drop it, so that bus waits for its SYNC(k) and
      // the buses are in step again (the skipped cycle is lost feedback for the master).
      for (int b = 0; b < hc::kBusCount; ++b) {
        const uint8_t p = pending_sync_[idx(b)];
        const int age = (counter - p + 240) % 240;  // 1..239: p is older than counter
        if (b != bus && p != 0 && age >= 1 && age < 120) {
          pending_sync_[idx(b)] = 0;
          ++summary_.sync_overruns;
        }
      }
      return;
    }
    case hc::CobIdKind::kRpdo1:
      if (route[c.node_id] >= 0 && route[c.node_id] < kSensorBase)
        drives_[idx(route[c.node_id])].node.on_rpdo(frame);
      return;
    case hc::CobIdKind::kSdoRx: {
      const int r = route[c.node_id];
      if (r >= kSensorBase)
        sensors_[idx(r - kSensorBase)].node.on_sdo_request(frame, q);
      else if (r >= 0)
        drives_[idx(r)].node.on_sdo_request(frame, q);
      return;
    }
    case hc::CobIdKind::kHeartbeat: {
      hc::Heartbeat hb;
      if (c.node_id != hc::kMasterNodeId ||
          hc::decode_heartbeat(frame, hb) != hc::ProtocolStatus::kOk)
        return;
      for (int i = 0; i < drive_count_; ++i)
        if (drives_[idx(i)].bus == bus) drives_[idx(i)].node.on_master_heartbeat();
      for (int i = 0; i < sensor_count_; ++i)
        if (sensors_[idx(i)].bus == bus) sensors_[idx(i)].node.on_master_heartbeat();
      return;
    }
    default:
      return;  // not for the nodes (other nodes' frames, floods)
  }
}

bool Emulator::cycle_due() const {
  if (!configured_) return false;
  for (uint8_t c : pending_sync_)
    if (c == 0) return false;
  return true;
}

void Emulator::update_ground_truth() {
  const double z = world_->base_pose().translation().z();
  summary_.base_min_height_m = std::min(summary_.base_min_height_m, z);
  for (std::size_t f = 0; f < 2; ++f) {
    if (sole_frames_[f] < 0) continue;
    const Vector3 d = world_->frame_pose(sole_frames_[f]).translation() - sole_start_[f];
    summary_.foot_slip_max_m = std::max(summary_.foot_slip_max_m, d.head<2>().norm());
  }
  if (summary_.box_present) summary_.box_end_x_m = world_->box_pose().translation().x();
}

EmulatorStatus Emulator::run_cycle(const BusQueues& out) {
  if (!configured_) return EmulatorStatus::kNotConfigured;
  ++cycle_;
  const std::array<uint8_t, hc::kBusCount> counter = pending_sync_;
  pending_sync_.fill(0);
  const FaultPlan& plan = injector_.plan();
  for (int i = 0; i < plan.kill_count; ++i) {
    const NodeEvent& e = plan.kills[idx(i)];
    if (e.at_cycle != cycle_) continue;
    if (EmulatedDrive* d = drive(e.bus, static_cast<uint8_t>(e.node_id))) d->kill();
    if (EmulatedSensorNode* s = sensor(e.bus, static_cast<uint8_t>(e.node_id))) s->kill();
  }
  for (int b = 0; b < hc::kBusCount; ++b) injector_.release_delayed(b, *out[idx(b)]);

  // SYNC: latch and apply the commands against the present encoder positions.
  for (int i = 0; i < drive_count_; ++i) {
    DriveSlot& s = drives_[idx(i)];
    int32_t actual = 0;
    if (hc::radians_to_counts(sample_.position_rad[idx(s.joint)], actual) !=
        hc::ProtocolStatus::kOk)
      actual = 0;
    s.node.on_sync(counter[idx(s.bus)] == 0 ? uint8_t{1} : counter[idx(s.bus)], actual,
                   *out[idx(s.bus)]);
  }
  for (int i = 0; i < plan.drive_fault_count; ++i) {
    const NodeEvent& e = plan.drive_faults[idx(i)];
    if (e.at_cycle != cycle_) continue;
    if (EmulatedDrive* d = drive(e.bus, static_cast<uint8_t>(e.node_id)))
      d->raise_fault(DriveFaultCause::kInjected, e.code, 0, *out[idx(e.bus)]);
  }

  // The physics period with the servo set-points (or the bench's lag).
  bool healthy = kinematic_ || world_->status() == Status::kOk;
  if (kinematic_) {
    step_kinematic();
  } else if (healthy) {
    for (int i = 0; i < drive_count_; ++i) {
      const DriveSlot& s = drives_[idx(i)];
      q_cmd_[idx(s.joint)] = s.node.servo_target_rad();
      qd_ff_[idx(s.joint)] = s.node.servo_velocity_ff_radps();
    }
    const auto n = idx(world_->num_joints());
    healthy =
        world_->set_joint_commands(std::span<const double>(q_cmd_.data(), n),
                                   std::span<const double>(qd_ff_.data(), n)) == Status::kOk &&
        world_->step(config_.substeps_per_cycle) == Status::kOk;
    if (healthy) {
      world_->read_sensors(sample_);
      update_ground_truth();
    }
  }
  if (!healthy && !summary_.physics_fault) {
    summary_.physics_fault = true;
    for (int i = 0; i < drive_count_; ++i)
      drives_[idx(i)].node.raise_fault(DriveFaultCause::kInjected, hc::kEmcyGenericError, 0,
                                       *out[idx(drives_[idx(i)].bus)]);
  }

  // Feedback: every node's TPDO1 carrying its bus's counter, through the fault injector.
  for (int i = 0; i < drive_count_; ++i) {
    DriveSlot& s = drives_[idx(i)];
    const auto j = idx(s.joint);
    scratch_.clear();
    s.node.send_tpdo(counter[idx(s.bus)] == 0 ? uint8_t{1} : counter[idx(s.bus)],
                     sample_.position_rad[j], sample_.velocity_rad_s[j], sample_.torque_Nm[j],
                     scratch_);
    CanFrame f;
    while (scratch_.pop(f)) injector_.emit(s.bus, s.node.node_id(), cycle_, f, *out[idx(s.bus)]);
  }
  for (int i = 0; i < sensor_count_; ++i) {
    SensorSlot& s = sensors_[idx(i)];
    const uint8_t k = counter[idx(s.bus)] == 0 ? uint8_t{1} : counter[idx(s.bus)];
    scratch_.clear();
    if (s.ft >= 0) {
      const FtReading& r = sample_.ft[idx(s.ft)];
      s.node.send_ft(k, healthy, {r.force_N.x(), r.force_N.y(), r.force_N.z()},
                     {r.torque_Nm.x(), r.torque_Nm.y(), r.torque_Nm.z()}, scratch_);
    } else {
      const ImuReading& m = sample_.imu;
      s.node.send_imu(k, healthy,
                      {m.orientation.w(), m.orientation.x(), m.orientation.y(), m.orientation.z()},
                      {m.angular_velocity_rad_s.x(), m.angular_velocity_rad_s.y(),
                       m.angular_velocity_rad_s.z()},
                      {m.linear_acceleration_m_s2.x(), m.linear_acceleration_m_s2.y(),
                       m.linear_acceleration_m_s2.z()},
                      scratch_);
    }
    CanFrame f;
    while (scratch_.pop(f)) injector_.emit(s.bus, s.node.node_id(), cycle_, f, *out[idx(s.bus)]);
  }
  for (int i = 0; i < drive_count_; ++i)
    drives_[idx(i)].node.send_heartbeat_if_due(cycle_, *out[idx(drives_[idx(i)].bus)]);
  for (int i = 0; i < sensor_count_; ++i)
    sensors_[idx(i)].node.send_heartbeat_if_due(cycle_, *out[idx(sensors_[idx(i)].bus)]);
  for (int b = 0; b < hc::kBusCount; ++b) injector_.flood(b, cycle_, *out[idx(b)]);
  return healthy ? EmulatorStatus::kOk : EmulatorStatus::kPhysicsFault;
}

bool Emulator::all_stopped() const {
  if (!configured_) return false;
  for (int i = 0; i < drive_count_; ++i)
    if (drives_[idx(i)].node.comm().state != hc::NmtState::kStopped) return false;
  for (int i = 0; i < sensor_count_; ++i)
    if (sensors_[idx(i)].node.comm().state != hc::NmtState::kStopped) return false;
  return true;
}

const EmulatorSummary& Emulator::summary() {
  summary_.cycles = cycle_;
  summary_.missed_commands = summary_.corrupt_commands = summary_.faults_raised = 0;
  for (int i = 0; i < drive_count_; ++i) {
    const DriveStats& st = drives_[idx(i)].node.stats();
    summary_.missed_commands += st.missed_commands;
    summary_.corrupt_commands += st.corrupt_rpdos;
    summary_.faults_raised += st.faults;
  }
  summary_.injected = injector_.stats();
  return summary_;
}

}  // namespace sim::canemu
