#include "firmware/backend_factory.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

#include "firmware/sim_robot_description.hpp"
#include "hal/can/bus_layout.hpp"
#include "hrp4/robot_config.hpp"

namespace firmware {
namespace {

// The world part of a --perturb draw (perturbation.hpp) into the scene.
void apply_perturbation(const Perturbation& p, sim::SceneConfig& scene) {
  scene.box.mass_kg = p.box_mass_kg;
  scene.contact.mu_box_table *= p.box_friction_scale;
  scene.contact.mu_box_floor *= p.box_friction_scale;
  // The table moves; the box stands on it and moves with it.
  scene.table.top_z += p.table_dz_m;
  scene.table.x_min += p.table_dx_m;
  scene.table.x_max += p.table_dx_m;
  scene.table.y_min += p.table_dy_m;
  scene.table.y_max += p.table_dy_m;
  scene.box.center_m += sim::Vector3(p.table_dx_m, p.table_dy_m, p.table_dz_m);
  sim::SensorConfig& s = scene.sensors;
  s.velocity_noise_rad_s = p.noise_scale * kNominalNoise.velocity_rad_s;
  s.torque_noise_Nm = p.noise_scale * kNominalNoise.torque_Nm;
  s.ft_force_noise_N = p.noise_scale * kNominalNoise.ft_force_N;
  s.ft_torque_noise_Nm = p.noise_scale * kNominalNoise.ft_torque_Nm;
  s.gyro_noise_rad_s = p.noise_scale * kNominalNoise.gyro_rad_s;
  s.accel_noise_m_s2 = p.noise_scale * kNominalNoise.accel_m_s2;
  s.seed = p.seed;
  for (std::size_t i = 0; i < p.ft_bias_N.size() && i < s.ft_force_bias_N.size(); ++i)
    s.ft_force_bias_N[i] = p.ft_bias_N[i];
  for (std::size_t j = 0; j < p.encoder_offset_counts.size() && j < s.encoder_offset_counts.size();
       ++j)
    s.encoder_offset_counts[j] = p.encoder_offset_counts[j];
}

}  // namespace

LoopStatus SimBackend::create(const LoopConfig& config, const RobotModel& robot) {
  const wbc::Model& model = robot.model;
  const hrp4::RobotConfig& rc = robot.config;
  sim::SceneConfig scene;
  wbc::UrdfError urdf_error;
  if (read_sim_robot(rc.urdf_path.c_str(), scene.robot, &urdf_error) != wbc::UrdfStatus::kOk) {
    std::fprintf(stderr, "physics world: %s\n", urdf_error.message);
    return LoopStatus::kModelError;
  }
  scene.ft_sensor_frames.assign(rc.ft_frames.begin(), rc.ft_frames.end());
  scene.imu_frame = rc.imu_frame;
  scene.sole_frames.assign(rc.sole_frames.begin(), rc.sole_frames.end());
  // The scene where the robot's config puts it (the scenario's targets use the same numbers:
  // apply_robot_scene), the box's mass the scenario file's.
  scene.table.top_z = rc.scene.table_height_m + config.table_top_offset_m;
  scene.box.center_m = sim::Vector3(rc.scene.box_side_x_m + 0.5 * scene.box.size_m.x(),
                                    rc.scene.box_y_m, rc.scene.box_z_m);
  scene.box.mass_kg = config.scenario.world.box_mass_kg;
  scene.servo.stiffness_per_effort_per_rad = config.servo_stiffness_per_effort;
  // The FT sensors average over the control period, as a real sensor's anti-alias filter does.
  scene.sensors.ft_average_substeps = static_cast<int>(std::lround(kPeriodS / scene.time_step_s));
  const Perturbation& p = config.perturbation;
  if (p.enabled) apply_perturbation(p, scene);
  world_ = std::make_unique<sim::PhysicsWorld>();
  if (const sim::Status ss = world_->create(scene); ss != sim::Status::kOk) {
    std::fprintf(stderr, "physics world: %s\n", sim::to_string(ss));
    return LoopStatus::kSimError;
  }
  // Reset to the half-sitting of the model.
  wbc::Configuration q0 = wbc::neutral_configuration(model);
  if (!hrp4::set_half_sitting(model, rc, q0)) return LoopStatus::kModelError;
  std::vector<double> q_world(static_cast<std::size_t>(world_->num_joints()), 0.0);
  for (int j = 0; j < model.n_joints; ++j) {
    const int w = world_->joint_index(model.joint_names[static_cast<std::size_t>(j)].c_str());
    if (w < 0) return LoopStatus::kSimError;
    q_world[static_cast<std::size_t>(w)] = q0.joint_positions[j];
  }
  if (const sim::Status ss = world_->reset(q_world); ss != sim::Status::kOk) {
    std::fprintf(stderr, "physics world reset: %s\n", sim::to_string(ss));
    return LoopStatus::kSimError;
  }
  sole_frames_ = {world_->frame_index(rc.sole_frames[0].c_str()),
                  world_->frame_index(rc.sole_frames[1].c_str())};
  if (sole_frames_[0] < 0 || sole_frames_[1] < 0) return LoopStatus::kSimError;
  hal_ = std::make_unique<sim::SimRobotHal>(*world_);
  if (p.enabled) {
    hal_->set_sensor_latency(p.extra_latency_ticks > 0);
    std::array<sim::SimRobotHal::Push, kPushCount> pushes;
    for (std::size_t i = 0; i < pushes.size(); ++i) {
      pushes[i].start_ns = std::llround(p.pushes[i].start_s * 1e9);
      pushes[i].duration_ns = std::llround(p.pushes[i].duration_s * 1e9);
      pushes[i].force_N = sim::Vector3(p.pushes[i].force_N[0], p.pushes[i].force_N[1], 0.0);
    }
    // The floating base: the URDF's root link, the world's frame 0.
    if (!hal_->set_pushes(0, pushes.data(), kPushCount)) return LoopStatus::kSimError;
  }
  return LoopStatus::kOk;
}

BackendPorts SimBackend::ports() {
  BackendPorts p;
  p.hal = hal_.get();
  p.ground_truth = this;
  return p;
}

double SimBackend::box_x_m() const { return world_->box_pose().translation().x(); }

wbc::Vector3 SimBackend::base_position_m() const { return world_->base_pose().translation(); }

wbc::Vector3 SimBackend::sole_position_m(int side) const {
  return world_->frame_pose(sole_frames_[static_cast<std::size_t>(side)]).translation();
}

bool can_backend_supports(const wbc::Model& model) {
  int drives = 0;
  for (const hal::can::NodeEntry& e : hal::can::bus_layout()) {
    if (e.kind != hal::can::NodeKind::kDrive) continue;
    ++drives;
    const std::string name(e.name);
    if (model.find_joint(name.c_str()) < 0) return false;
  }
  return drives == model.n_joints;
}

LoopStatus CanBackend::create(const LoopConfig& config, const wbc::Model& model) {
  hal::can::CanMasterConfig mc;
  interfaces_ = config.can_interfaces;
  for (std::size_t b = 0; b < mc.interfaces.size(); ++b) mc.interfaces[b] = interfaces_[b].c_str();
  mc.mode = config.realtime ? hal::can::CycleMode::kRealTime : hal::can::CycleMode::kLockStep;
  for (int j = 0; j < model.n_joints; ++j) {
    const wbc::JointLimits& l = model.limits[static_cast<std::size_t>(j)];
    hal::can::CanJointSpec spec;
    spec.name = model.joint_names[static_cast<std::size_t>(j)].c_str();
    spec.lower_rad = l.position_min;
    spec.upper_rad = l.position_max;
    spec.velocity_max_radps = l.velocity_max;
    spec.effort_max_Nm = l.effort_max;
    if (!mc.add_joint(spec)) return LoopStatus::kModelError;
  }
  hal_ = std::make_unique<hal::can::CanRobotHal>(mc);
  return LoopStatus::kOk;
}

BackendPorts CanBackend::ports() {
  BackendPorts p;
  p.hal = hal_.get();
  p.diagnostics = this;
  p.paces_itself = true;
  return p;
}

FaultLocation CanBackend::fault_location() const {
  const hal::can::FaultLocation f = hal_->fault_location();
  return FaultLocation{f.bus, f.node_id};
}

void CanBackend::print_configure_error(std::FILE* out) const {
  const hal::can::ConfigureError& e = hal_->configure_error();
  std::fprintf(out,
               " at step '%s' (bus %d node 0x%02x joint %d, SDO 0x%04x:%u abort 0x%08x, bus %s)",
               hal::can::to_string(e.step), e.bus, e.node_id, e.joint_index, e.sdo_index,
               e.sdo_subindex, e.abort_code, hal::can::to_string(e.bus_status));
}

BackendPorts BackendInstance::ports() {
  if (sim) return sim->ports();
  if (can) return can->ports();
  return BackendPorts{};
}

LoopStatus make_backend(const LoopConfig& config, const RobotModel& robot, BackendInstance& out) {
  out = BackendInstance{};
  if (config.backend == Backend::kSim) {
    out.sim = std::make_unique<SimBackend>();
    return out.sim->create(config, robot);
  }
  if (!can_backend_supports(robot.model)) return LoopStatus::kModelError;
  out.can = std::make_unique<CanBackend>();
  return out.can->create(config, robot.model);
}

}  // namespace firmware
