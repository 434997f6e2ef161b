#include "firmware/state_estimator.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace firmware {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kQuaternionTolerance = 1e-3;  // |norm - 1| accepted (then renormalised)
constexpr double kMinWeight_N = 1.0;           // a foot in contact counts at least this much

// The part of `body`'s mass beyond the xy plane of `sensor` (frame in the body frame), on the
// side away from the body's joint: the slab of the body's equivalent uniform box (same mass,
// same rotational inertia about the CoM) cut by the plane, plus every child body whose joint
// origin lies beyond the plane, with its whole subtree.
double mass_beyond(const wbc::Model& model, int body, const wbc::Isometry3& sensor) {
  const wbc::Vector3 p = sensor.translation();
  wbc::Vector3 n = sensor.linear().col(2);
  if (n.dot(-p) > 0.0) n = -n;  // n points away from the body's own origin (the joint)
  const auto beyond = [&](const wbc::Vector3& x) { return n.dot(x - p) > 0.0; };

  double mass = 0.0;
  const wbc::Inertia& in = model.bodies[body].inertia;
  if (in.mass_kg > 0.0) {
    const Eigen::SelfAdjointEigenSolver<wbc::Matrix3> es(in.rotational_inertia_kgm2);
    const wbc::Vector3 lam = es.eigenvalues();
    const wbc::Matrix3 axes = es.eigenvectors();
    // Uniform box: I_i = m (d_j^2 + d_k^2) / 12  =>  d_i^2 = 6 (I_j + I_k - I_i) / m.
    double half = 0.0;  // half extent of the box along n (support function)
    for (int i = 0; i < 3; ++i) {
      const double d2 =
          std::max(0.0, 6.0 / in.mass_kg * (lam[(i + 1) % 3] + lam[(i + 2) % 3] - lam[i]));
      half += 0.5 * std::sqrt(d2) * std::abs(axes.col(i).dot(n));
    }
    const double s = n.dot(p - in.com_m);  // plane from the CoM along n
    if (half > 0.0) {
      mass += in.mass_kg * std::clamp((half - s) / (2.0 * half), 0.0, 1.0);
    } else if (s < 0.0) {
      mass += in.mass_kg;  // point mass beyond the plane
    }
  }
  // Children attached beyond the plane carry their subtree (bodies are stored parents first).
  const int nb = model.bodies.size();
  std::array<bool, wbc::kMaxBodies> far{};
  for (int b = body + 1; b < nb; ++b) {
    const int parent = model.bodies[b].parent;
    if (parent == body) {
      far[b] = beyond(model.bodies[b].parent_to_joint.translation());
    } else if (parent > body) {
      far[b] = far[parent];
    }
    if (far[b]) mass += model.bodies[b].inertia.mass_kg;
  }
  return mass;
}

bool finite3(const Eigen::Vector3d& x) { return x.allFinite(); }

}  // namespace

const char* to_string(EstimatorStatus status) {
  switch (status) {
    case EstimatorStatus::kOk:
      return "ok";
    case EstimatorStatus::kNoFootContact:
      return "no foot contact";
    case EstimatorStatus::kNanInput:
      return "non-finite reading";
    case EstimatorStatus::kBadReadings:
      return "bad readings";
    case EstimatorStatus::kStale:
      return "stale readings";
    case EstimatorStatus::kNotConfigured:
      return "not configured";
    case EstimatorStatus::kBadModel:
      return "frame missing from the model";
    case EstimatorStatus::kBadSettings:
      return "bad settings";
  }
  return "unknown";
}

EstimatorStatus configure_estimator(const wbc::Model& model, const EstimatorSettings& settings,
                                    EstimatorState& state) {
  state.configured = false;
  if (!(settings.contact_on_N >= 0.0) || !(settings.contact_off_N >= 0.0) ||
      settings.contact_off_N > settings.contact_on_N || !std::isfinite(settings.contact_on_N) ||
      !std::isfinite(settings.velocity_cutoff_Hz) || !(settings.max_gap_s > 0.0)) {
    return EstimatorStatus::kBadSettings;
  }
  for (double m : settings.mass_beyond_sensor_kg) {
    if (!std::isfinite(m)) return EstimatorStatus::kBadSettings;
  }
  if (settings.imu_frame == nullptr) return EstimatorStatus::kBadModel;
  state.imu_frame = model.find_frame(settings.imu_frame);
  if (state.imu_frame < 0) return EstimatorStatus::kBadModel;
  for (int i = 0; i < kFootCount; ++i) {
    if (settings.sole_frames[i] == nullptr) return EstimatorStatus::kBadModel;
    state.sole_frames[i] = model.find_frame(settings.sole_frames[i]);
    if (state.sole_frames[i] < 0) return EstimatorStatus::kBadModel;
  }
  for (int i = 0; i < hal::kForceSensorCount; ++i) {
    if (settings.ft_frames[i] == nullptr) return EstimatorStatus::kBadModel;
    const int f = model.find_frame(settings.ft_frames[i]);
    if (f < 0) return EstimatorStatus::kBadModel;
    state.ft_frames[i] = f;
    const wbc::Frame& frame = model.frames[f];
    state.mass_beyond_sensor_kg[i] = settings.mass_beyond_sensor_kg[i] >= 0.0
                                         ? settings.mass_beyond_sensor_kg[i]
                                         : mass_beyond(model, frame.body, frame.body_to_frame);
  }
  wbc::init_data(model, state.data);
  state.q = wbc::neutral_configuration(model);
  state.v.resize(model.nv());
  state.v.setZero();
  state.jacobian.resize(6, model.nv());
  state.jacobian.setZero();
  state.stale_count = 0;
  state.configured = true;
  state.initial_anchors_given = false;
  reset_estimator(state);
  return EstimatorStatus::kOk;
}

void reset_estimator(EstimatorState& state) {
  state.initialized = false;
  state.last_time_ns = 0;
  state.contact = {};
  state.anchored = {};
  state.base_position_m.setZero();
  state.filtered_velocity_world_mps.setZero();
  state.no_contact_ticks = 0;
}

void set_initial_anchors(EstimatorState& state,
                         const std::array<wbc::Vector3, kFootCount>& sole_positions_m) {
  state.anchor_m = sole_positions_m;
  state.initial_anchors_given = true;
}

namespace {

// What pass 1 (joint kinematics with the base at the origin, base axes = world axes) gives.
struct Pass1 {
  wbc::Matrix3 rot;         // R_world_base
  wbc::Vector3 omega_base;  // base angular velocity, base frame
  wbc::Vector3 gravity;
  wbc::Vector3 up;  // against gravity
  // Sensor wrenches in world axes and contact forces (far-side weight removed).
  std::array<wbc::Vector6, hal::kForceSensorCount> wrench{};
  std::array<wbc::Vector3, hal::kForceSensorCount> contact_force{};
  std::array<wbc::Vector3, kFootCount> sole_world_offset{};  // R s_i
};

// The input checks (nothing is modified before they pass). qnorm: the IMU quaternion's norm.
EstimatorStatus check_readings(const wbc::Model& model, EstimatorState& state,
                               const hal::Readings& readings, double& qnorm) {
  const int nj = model.n_joints;
  const hal::JointFeedback& joints = readings.joints;
  if (joints.count != nj || !readings.imu.valid) return EstimatorStatus::kBadReadings;
  for (int i = 0; i < kFootCount; ++i) {
    if (!readings.force_torque[i].valid) return EstimatorStatus::kBadReadings;
  }
  for (int j = 0; j < nj; ++j) {
    if (!std::isfinite(joints.position_rad[j]) || !std::isfinite(joints.velocity_radps[j])) {
      return EstimatorStatus::kNanInput;
    }
  }
  for (const hal::ForceTorqueReading& ft : readings.force_torque) {
    if (ft.valid && (!finite3(ft.force_N) || !finite3(ft.torque_Nm))) {
      return EstimatorStatus::kNanInput;
    }
  }
  if (!readings.imu.orientation.coeffs().allFinite() ||
      !finite3(readings.imu.angular_velocity_radps)) {
    return EstimatorStatus::kNanInput;
  }
  qnorm = readings.imu.orientation.coeffs().norm();
  if (!(std::abs(qnorm - 1.0) <= kQuaternionTolerance)) return EstimatorStatus::kBadReadings;
  if (state.initialized && readings.time_ns <= state.last_time_ns) {
    ++state.stale_count;
    return EstimatorStatus::kStale;
  }
  return EstimatorStatus::kOk;
}

// Pass 1: orientation and angular velocity from the IMU, sensor wrenches and contact forces
// in world axes, soles in world axes about the base.
bool pass1(const wbc::Model& model, EstimatorState& state, const hal::Readings& readings,
           double qnorm, Pass1& p) {
  const int nj = model.n_joints;
  wbc::Configuration& q = state.q;
  q.base_position_m.setZero();
  q.base_orientation.setIdentity();
  for (int j = 0; j < nj; ++j) q.joint_positions[j] = readings.joints.position_rad[j];
  state.v.setZero();
  if (wbc::forward_kinematics(model, state.data, q, state.v) != wbc::DynamicsStatus::kOk) {
    return false;  // unreachable after the checks
  }
  const wbc::Matrix3 r_base_imu = wbc::frame_placement(model, state.data, state.imu_frame).linear();
  const wbc::Quaternion q_world_imu(readings.imu.orientation.coeffs() / qnorm);
  const wbc::Matrix3 r_world_imu = q_world_imu.toRotationMatrix();
  p.rot = r_world_imu * r_base_imu.transpose();
  p.omega_base = r_base_imu * readings.imu.angular_velocity_radps;
  p.gravity = model.gravity_mps2;
  const double g_norm = p.gravity.norm();
  p.up = g_norm > 0.0 ? wbc::Vector3(-p.gravity / g_norm) : wbc::Vector3::UnitZ();
  for (int i = 0; i < hal::kForceSensorCount; ++i) {
    const hal::ForceTorqueReading& ft = readings.force_torque[i];
    p.wrench[i].setZero();
    p.contact_force[i].setZero();
    if (!ft.valid) continue;
    const wbc::Matrix3 r_ws =
        p.rot * wbc::frame_placement(model, state.data, state.ft_frames[i]).linear();
    p.wrench[i].head<3>() = r_ws * ft.force_N;
    p.wrench[i].tail<3>() = r_ws * ft.torque_Nm;
    p.contact_force[i] = p.wrench[i].head<3>() - state.mass_beyond_sensor_kg[i] * p.gravity;
  }
  for (int i = 0; i < kFootCount; ++i) {
    p.sole_world_offset[i] =
        p.rot * wbc::frame_placement(model, state.data, state.sole_frames[i]).translation();
  }
  return true;
}

// Base position: force-weighted fit of the anchored feet still in contact; then the feet that
// touch down are anchored and the ones that left lose their anchor.
wbc::Vector3 fit_base_position(const EstimatorState& state, const Pass1& p, bool first,
                               const std::array<bool, kFootCount>& contact,
                               const std::array<double, kFootCount>& normal,
                               std::array<wbc::Vector3, kFootCount>& anchor,
                               std::array<bool, kFootCount>& anchored) {
  const auto& sole = p.sole_world_offset;
  wbc::Vector3 position = state.base_position_m;
  double weight_sum = 0.0;
  wbc::Vector3 weighted = wbc::Vector3::Zero();
  for (int i = 0; i < kFootCount; ++i) {
    if (!(contact[i] && anchored[i])) continue;
    const double w = std::max(normal[i], kMinWeight_N);
    weighted += w * (anchor[i] - sole[i]);
    weight_sum += w;
  }
  if (weight_sum > 0.0) {
    position = weighted / weight_sum;
  } else if (first) {
    // No contact at the first call: the initial anchors alone place the base.
    position = 0.5 * (anchor[0] - sole[0] + anchor[1] - sole[1]);
  }
  // Otherwise (touchdown after a flight, or still no contact) the last position is kept: the
  // touching feet are anchored from it below.
  for (int i = 0; i < kFootCount; ++i) {
    if (contact[i] && !(anchored[i] && state.contact[i]) && !first) {
      anchor[i] = position + sole[i];
    }
    anchored[i] = contact[i];
  }
  return position;
}

// Base linear velocity (world axes): J_lin,i v = 0 for the feet in contact (pass-1 Jacobians,
// whose world axes are the base axes), least squares over the feet for v_base.
wbc::Vector3 base_velocity_world(const wbc::Model& model, EstimatorState& state,
                                 const hal::Readings& readings, const Pass1& p,
                                 const std::array<bool, kFootCount>& contact,
                                 const std::array<double, kFootCount>& normal) {
  const int nj = model.n_joints;
  wbc::Matrix3 normal_matrix = wbc::Matrix3::Zero();
  wbc::Vector3 rhs = wbc::Vector3::Zero();
  double wsum = 0.0;
  for (int i = 0; i < kFootCount; ++i) {
    if (!contact[i]) continue;
    const double w = std::max(normal[i], kMinWeight_N);
    wbc::frame_jacobian(model, state.data, state.sole_frames[i], state.jacobian);
    const auto jl = state.jacobian.topRows<3>();
    const wbc::Matrix3 b = jl.leftCols<3>();
    wbc::Vector3 rest = jl.middleCols<3>(3) * p.omega_base;
    for (int j = 0; j < nj; ++j) rest += jl.col(6 + j) * readings.joints.velocity_radps[j];
    normal_matrix += w * b.transpose() * b;
    rhs -= w * b.transpose() * rest;
    wsum += w;
  }
  if (!(wsum > 0.0)) return wbc::Vector3::Zero();
  const wbc::Vector3 v_base = normal_matrix.ldlt().solve(rhs);
  return p.rot * v_base;
}

void write_estimate(const wbc::Model& model, const EstimatorState& state, const Pass1& p,
                    const hal::Readings& readings, const std::array<bool, kFootCount>& contact,
                    const std::array<double, kFootCount>& normal, bool held, Estimate& out) {
  out.time_ns = readings.time_ns;
  out.q.base_position_m = state.q.base_position_m;
  out.q.base_orientation = state.q.base_orientation;
  out.q.joint_positions.resize(model.n_joints);
  out.q.joint_positions = state.q.joint_positions;
  out.v.resize(model.nv());
  out.v = state.v;
  for (int i = 0; i < kFootCount; ++i) {
    out.foot_contact[i] = contact[i];
    out.foot_normal_force_N[i] = normal[i];
    out.foot_contact_force_N[i] = p.contact_force[i];
  }
  for (int i = 0; i < hal::kForceSensorCount; ++i) {
    out.sensor_wrench_world[i] = p.wrench[i];
    out.sensor_valid[i] = readings.force_torque[i].valid;
  }
  for (int h = 0; h < kHandCount; ++h)
    out.hand_contact_force_N[h] = p.contact_force[kFootCount + h];
  out.com_m = state.data.com_m;
  out.com_velocity_mps = state.data.com_velocity_mps;
  out.position_held = held;
}

}  // namespace

EstimatorStatus estimate(const wbc::Model& model, const EstimatorSettings& settings,
                         EstimatorState& state, const hal::Readings& readings,
                         const ContactHints& hints, Estimate& out) {
  if (!state.configured) return EstimatorStatus::kNotConfigured;
  double qnorm = 1.0;
  if (const EstimatorStatus st = check_readings(model, state, readings, qnorm);
      st != EstimatorStatus::kOk)
    return st;
  const bool first = !state.initialized;
  Pass1 p;
  if (!pass1(model, state, readings, qnorm, p)) return EstimatorStatus::kBadReadings;

  // Contact hysteresis.
  std::array<bool, kFootCount> contact = state.contact;
  std::array<double, kFootCount> normal{};
  for (int i = 0; i < kFootCount; ++i) {
    normal[i] = p.contact_force[i].dot(p.up);
    if (!hints.foot_may_touch[i]) {
      contact[i] = false;
    } else if (contact[i]) {
      contact[i] = normal[i] >= settings.contact_off_N;
    } else {
      contact[i] = normal[i] > settings.contact_on_N;
    }
  }
  // Anchors: at the first call both soles, centred on the origin unless given.
  std::array<wbc::Vector3, kFootCount> anchor = state.anchor_m;
  std::array<bool, kFootCount> anchored = state.anchored;
  if (first) {
    if (!state.initial_anchors_given) {
      const wbc::Vector3 mid = 0.5 * (p.sole_world_offset[0] + p.sole_world_offset[1]);
      for (int i = 0; i < kFootCount; ++i) anchor[i] = p.sole_world_offset[i] - mid;
    }
    anchored = {true, true};
  }
  const wbc::Vector3 position =
      fit_base_position(state, p, first, contact, normal, anchor, anchored);
  const bool held = !(contact[0] || contact[1]);

  // Base linear velocity, then a first-order low-pass (world axes: the base frame rotates).
  const wbc::Vector3 velocity_world =
      base_velocity_world(model, state, readings, p, contact, normal);
  const double dt_s =
      first ? 0.0 : 1e-9 * static_cast<double>(readings.time_ns - state.last_time_ns);
  wbc::Vector3 filtered = velocity_world;
  if (!first && dt_s <= settings.max_gap_s && settings.velocity_cutoff_Hz > 0.0) {
    const double alpha = 1.0 - std::exp(-2.0 * kPi * settings.velocity_cutoff_Hz * dt_s);
    filtered = state.filtered_velocity_world_mps +
               alpha * (velocity_world - state.filtered_velocity_world_mps);
  }

  // --- Pass 2: the estimated state, CoM, sensor placements.
  wbc::Configuration& q = state.q;
  wbc::VectorV& v = state.v;
  q.base_position_m = position;
  q.base_orientation = wbc::Quaternion(p.rot);
  q.base_orientation.normalize();
  v.head<3>() = p.rot.transpose() * filtered;
  v.segment<3>(3) = p.omega_base;
  for (int j = 0; j < model.n_joints; ++j) v[6 + j] = readings.joints.velocity_radps[j];
  if (wbc::forward_kinematics(model, state.data, q, v) != wbc::DynamicsStatus::kOk) {
    return EstimatorStatus::kBadReadings;  // unreachable: q and v are finite and normalised
  }
  wbc::compute_com(model, state.data);

  // --- Commit.
  state.initialized = true;
  state.last_time_ns = readings.time_ns;
  state.contact = contact;
  state.anchored = anchored;
  state.anchor_m = anchor;
  state.base_position_m = position;
  state.filtered_velocity_world_mps = filtered;
  state.no_contact_ticks = held ? state.no_contact_ticks + 1 : 0;
  write_estimate(model, state, p, readings, contact, normal, held, out);
  return held ? EstimatorStatus::kNoFootContact : EstimatorStatus::kOk;
}

}  // namespace firmware
