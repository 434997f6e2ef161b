// Tests of the floating-base state estimator against the ODE simulator's ground truth
// (sim::PhysicsWorld: base pose and twist, joint angles, CoM, applied external forces), fed
// only with the simulated sensors converted to hal::Readings; plus synthetic readings for the
// contact hysteresis and the input statuses, no allocation and determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include "alloc_counter.hpp"
#include "firmware/state_estimator.hpp"
#include "hrp4/hrp4.hpp"
#include "sim/physics_world.hpp"
#include "sim_robot_fixture.hpp"

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int kSubsteps = 5;  // 5 ms control tick over the simulator's 1 ms steps

struct Truth {
  Eigen::Vector3d base_position;
  Eigen::Matrix3d base_rotation;
  Eigen::Vector3d base_velocity;  // world
  Eigen::Vector3d base_omega;     // world
  Eigen::Vector3d com;
  std::array<double, hrp4::kNumJoints> joints;
};

struct Sample {
  hal::Readings readings;
  Truth truth;
};

void to_readings(const sim::SensorReadings& s, hal::Readings& r) {
  r = hal::Readings{};
  r.time_ns = std::llround(s.time_s * 1e9);
  r.joints.count = s.num_joints;
  for (int j = 0; j < s.num_joints; ++j) {
    r.joints.position_rad[j] = s.position_rad[j];
    r.joints.velocity_radps[j] = s.velocity_rad_s[j];
    r.joints.torque_Nm[j] = s.torque_Nm[j];
  }
  r.joints.torque_available = true;
  r.joints.stamp_ns = r.time_ns;
  for (int i = 0; i < hal::kForceSensorCount && i < s.num_ft; ++i) {
    r.force_torque[i].force_N = s.ft[i].force_N;
    r.force_torque[i].torque_Nm = s.ft[i].torque_Nm;
    r.force_torque[i].stamp_ns = r.time_ns;
    r.force_torque[i].valid = true;
  }
  r.imu.orientation = s.imu.orientation;
  r.imu.angular_velocity_radps = s.imu.angular_velocity_rad_s;
  r.imu.linear_acceleration_mps2 = s.imu.linear_acceleration_m_s2;
  r.imu.stamp_ns = r.time_ns;
  r.imu.valid = true;
}

struct Errors {
  double pos_max = 0, pos_sum = 0, rot_max = 0, rot_sum = 0, vel_max = 0, vel_sum = 0;
  double omega_max = 0, com_max = 0, joint_max = 0;
  int n = 0;
  void add(const firmware::Estimate& e, const Truth& t) {
    const Eigen::Matrix3d r = e.q.base_orientation.toRotationMatrix();
    const double dp = (e.q.base_position_m - t.base_position).norm();
    const double dr = Eigen::AngleAxisd(r.transpose() * t.base_rotation).angle();
    const double dv = (r * e.v.head<3>() - t.base_velocity).norm();
    const double dw = (r * e.v.segment<3>(3) - t.base_omega).norm();
    pos_max = std::max(pos_max, dp);
    rot_max = std::max(rot_max, dr);
    vel_max = std::max(vel_max, dv);
    omega_max = std::max(omega_max, dw);
    pos_sum += dp;
    rot_sum += dr;
    vel_sum += dv;
    com_max = std::max(com_max, (e.com_m - t.com).norm());
    for (int j = 0; j < hrp4::kNumJoints; ++j)
      joint_max = std::max(joint_max, std::abs(e.q.joint_positions[j] - t.joints[j]));
    ++n;
  }
  void print(const char* what) const {
    std::printf(
        "[%s] %d ticks: base position err mean %.3f max %.3f mm; orientation mean %.4f max %.4f "
        "deg; linear velocity mean %.2f max %.2f mm/s; angular velocity max %.2e rad/s; CoM max "
        "%.3f mm; joints max %.2e rad\n",
        what, n, 1e3 * pos_sum / n, 1e3 * pos_max, rot_sum / n / kDeg, rot_max / kDeg,
        1e3 * vel_sum / n, 1e3 * vel_max, omega_max, 1e3 * com_max, joint_max);
  }
};

// One simulated robot (table and box out of the way), the controller's model and estimator.
class EstimatorSim : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(hrp4::load_hrp4(model, surfaces), hrp4::LoadStatus::kOk);
    sim::SceneConfig c;
    c.robot = test_support::sim_robot(SIM_HRP4_URDF);
    c.table.enabled = false;
    c.box.enabled = false;
    ASSERT_EQ(world.create(c), sim::Status::kOk);
    ASSERT_EQ(world.num_joints(), model.n_joints);
    for (int j = 0; j < model.n_joints; ++j)
      ASSERT_STREQ(world.joint_name(j), model.joint_names[j].c_str());
    q0.assign(world.num_joints(), 0.0);
    for (const hrp4::JointAngleDeg& ja : hrp4::kHalfSitting)
      q0[world.joint_index(ja.joint)] = ja.degrees * kDeg;
    ASSERT_EQ(world.reset(q0), sim::Status::kOk);
    ASSERT_EQ(firmware::configure_estimator(model, settings, state),
              firmware::EstimatorStatus::kOk);
  }

  Truth truth() const {
    Truth t;
    const Eigen::Isometry3d b = world.base_pose();
    t.base_position = b.translation();
    t.base_rotation = b.linear();
    t.base_velocity = world.base_linear_velocity();
    t.base_omega = world.base_angular_velocity();
    t.com = world.robot_com();
    for (int j = 0; j < hrp4::kNumJoints; ++j) t.joints[j] = world.joint_position(j);
    return t;
  }

  // One control tick: step, sample (truth at the same instant as the sensors).
  Sample tick() {
    EXPECT_EQ(world.step(kSubsteps), sim::Status::kOk);
    sim::SensorReadings s;
    world.read_sensors(s);
    Sample out;
    to_readings(s, out.readings);
    out.truth = truth();
    return out;
  }

  wbc::Model model;
  wbc::SurfaceSet surfaces;
  sim::PhysicsWorld world;
  std::vector<double> q0;
  firmware::EstimatorSettings settings;
  firmware::EstimatorState state;
  firmware::ContactHints hints;
  firmware::Estimate est;
};

TEST_F(EstimatorSim, MassBeyondSensorsMatchesTheSimulatorsSplit) {
  // The simulator cuts the sensor links itself (its own code): the masses must agree.
  for (int i = 0; i < hal::kForceSensorCount; ++i) {
    const int s = world.ft_index(settings.ft_frames[i]);
    ASSERT_GE(s, 0);
    EXPECT_NEAR(state.mass_beyond_sensor_kg[i], world.ft_child_mass(s), 1e-9) << i;
  }
  // A setting overrides the model.
  firmware::EstimatorSettings s2 = settings;
  s2.mass_beyond_sensor_kg[2] = 0.5;
  firmware::EstimatorState st2;
  ASSERT_EQ(firmware::configure_estimator(model, s2, st2), firmware::EstimatorStatus::kOk);
  EXPECT_EQ(st2.mass_beyond_sensor_kg[2], 0.5);
}

TEST_F(EstimatorSim, StandingHalfSitting2s) {
  Errors err;
  for (int k = 0; k < 400; ++k) {
    const Sample s = tick();
    const firmware::EstimatorStatus st =
        firmware::estimate(model, settings, state, s.readings, hints, est);
    ASSERT_EQ(st, firmware::EstimatorStatus::kOk) << k;
    EXPECT_TRUE(est.foot_contact[0] && est.foot_contact[1]);
    err.add(est, s.truth);
    // Statics once the touchdown transient of reset() is over: the feet carry the weight.
    if (k >= 100) {
      EXPECT_NEAR(est.foot_contact_force_N[0].z() + est.foot_contact_force_N[1].z(),
                  world.robot_mass() * 9.81, 0.01 * world.robot_mass() * 9.81);
    }
  }
  err.print("standing");
  EXPECT_LT(err.pos_max, 2e-3);
  EXPECT_LT(err.rot_max, 0.2 * kDeg);
  EXPECT_LT(err.vel_max, 1e-2);
  EXPECT_LT(err.com_max, 2e-3);
  EXPECT_LT(err.joint_max, 2.0 * M_PI / (1 << 18));  // encoder quantum
}

TEST_F(EstimatorSim, StandingWithSensorNoise) {
  sim::SceneConfig c = world.config();
  c.sensors.encoder_noise_rad = 2e-5;
  c.sensors.velocity_noise_rad_s = 2e-3;
  c.sensors.ft_force_noise_N = 1.0;
  c.sensors.ft_torque_noise_Nm = 0.05;
  c.sensors.gyro_noise_rad_s = 2e-3;
  ASSERT_EQ(world.create(c), sim::Status::kOk);
  ASSERT_EQ(world.reset(q0), sim::Status::kOk);
  Errors err;
  for (int k = 0; k < 200; ++k) {
    const Sample s = tick();
    ASSERT_EQ(firmware::estimate(model, settings, state, s.readings, hints, est),
              firmware::EstimatorStatus::kOk);
    err.add(est, s.truth);
  }
  err.print("standing, noisy sensors");
  EXPECT_LT(err.pos_max, 2e-3);
  EXPECT_LT(err.rot_max, 0.2 * kDeg);
  EXPECT_LT(err.vel_max, 1e-2);
}

// Squats, sways sideways, leans the trunk forward and swings the arms (smooth start from rest): the
// base moves by several centimetres with the feet flat.
std::vector<double> sway_command(const std::vector<double>& q0, const sim::PhysicsWorld& w,
                                 double t) {
  std::vector<double> q = q0;
  const double ramp = 0.5 * (1.0 - std::cos(2.0 * M_PI * 0.5 * t));  // 0 -> 1 -> 0, 0.5 Hz
  const double squat = 8.0 * kDeg * ramp;
  const double roll = 4.0 * kDeg * std::sin(2.0 * M_PI * 0.4 * t) * std::min(1.0, t);
  const double arm = 25.0 * kDeg * 0.5 * (1.0 - std::cos(2.0 * M_PI * 0.8 * t));
  // Trunk lean: the hips alone pitch the base forward (yawing the hips instead twists the
  // feet on the floor: they slip, which breaks the still-foot assumption).
  const double lean = 8.0 * kDeg * 0.5 * (1.0 - std::cos(2.0 * M_PI * 0.3 * t));
  for (const char* side : {"R_", "L_"}) {
    auto idx = [&](const char* name) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%s%s", side, name);
      return w.joint_index(buf);
    };
    q[idx("HIP_P")] -= squat;
    q[idx("KNEE_P")] += 2.0 * squat;
    q[idx("ANKLE_P")] -= squat;
    q[idx("HIP_R")] += roll;
    q[idx("ANKLE_R")] -= roll;
    q[idx("SHOULDER_P")] -= arm;
    q[idx("HIP_P")] -= lean;
  }
  return q;
}

TEST_F(EstimatorSim, SwayingBase3s) {
  Errors err;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  double speed_max = 0.0, tilt_max = 0.0;
  for (int k = 0; k < 600; ++k) {
    const double t = 0.005 * k;
    ASSERT_EQ(world.set_joint_commands(sway_command(q0, world, t)), sim::Status::kOk);
    const Sample s = tick();
    ASSERT_EQ(firmware::estimate(model, settings, state, s.readings, hints, est),
              firmware::EstimatorStatus::kOk)
        << k;
    err.add(est, s.truth);
    lo = lo.cwiseMin(s.truth.base_position);
    hi = hi.cwiseMax(s.truth.base_position);
    speed_max = std::max(speed_max, s.truth.base_velocity.norm());
    tilt_max = std::max(tilt_max, Eigen::AngleAxisd(s.truth.base_rotation).angle());
  }
  err.print("sway");
  std::printf(
      "[sway] true base range x %.1f y %.1f z %.1f mm, peak speed %.1f mm/s, peak rotation "
      "%.1f deg\n",
      1e3 * (hi.x() - lo.x()), 1e3 * (hi.y() - lo.y()), 1e3 * (hi.z() - lo.z()), 1e3 * speed_max,
      tilt_max / kDeg);
  // The motion is real (else the bounds say nothing).
  EXPECT_GT((hi - lo).y(), 0.02);
  EXPECT_GT((hi - lo).z(), 0.01);
  EXPECT_GT(speed_max, 0.05);
  EXPECT_GT(tilt_max, 5.0 * kDeg);
  // Averages within the standing bounds; stated maxima.
  EXPECT_LT(err.pos_sum / err.n, 2e-3);
  EXPECT_LT(err.rot_sum / err.n, 0.2 * kDeg);
  EXPECT_LT(err.vel_sum / err.n, 1e-2);
  // Maxima: the velocity bound is looser because the soles vibrate slightly (a few mm/s
  // vertically at the sampling instant) under the 5 ms steps of the servo targets, which
  // the still-foot assumption cannot see.
  EXPECT_LT(err.pos_max, 2e-3);
  EXPECT_LT(err.rot_max, 0.2 * kDeg);
  EXPECT_LT(err.vel_max, 1.5e-2);
  EXPECT_LT(err.com_max, 2e-3);
}

// An IMU mounted rotated and offset on the base: readings synthesised from the simulator's
// true base pose and twist (R_world_imu = R_world_base R_base_imu, gyro in IMU axes).
TEST_F(EstimatorSim, RotatedImuMount) {
  const Eigen::Matrix3d r_bi =
      (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, -1).normalized())).toRotationMatrix();
  Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();
  mount.linear() = r_bi;
  mount.translation() = Eigen::Vector3d(0.05, -0.02, 0.1);
  ASSERT_GE(wbc::add_frame(model, "IMU_TILTED", 0, mount), 0);
  settings.imu_frame = "IMU_TILTED";
  ASSERT_EQ(firmware::configure_estimator(model, settings, state), firmware::EstimatorStatus::kOk);
  Errors err;
  for (int k = 0; k < 300; ++k) {
    ASSERT_EQ(world.set_joint_commands(sway_command(q0, world, 0.005 * k)), sim::Status::kOk);
    Sample s = tick();
    s.readings.imu.orientation = Eigen::Quaterniond(s.truth.base_rotation * r_bi);
    s.readings.imu.angular_velocity_radps =
        r_bi.transpose() * s.truth.base_rotation.transpose() * s.truth.base_omega;
    ASSERT_EQ(firmware::estimate(model, settings, state, s.readings, hints, est),
              firmware::EstimatorStatus::kOk);
    err.add(est, s.truth);
  }
  err.print("rotated IMU");
  EXPECT_LT(err.pos_max, 2e-3);
  EXPECT_LT(err.rot_max, 1e-6);
  EXPECT_LT(err.omega_max, 1e-9);
  EXPECT_LT(err.vel_max, 1.5e-2);
}

TEST_F(EstimatorSim, CallerGivenAnchorsShiftTheWorld) {
  const Eigen::Vector3d offset(1.0, -2.0, 0.3);
  std::array<wbc::Vector3, firmware::kFootCount> anchors;
  for (int i = 0; i < firmware::kFootCount; ++i)
    anchors[i] =
        world.frame_pose(world.frame_index(settings.sole_frames[i])).translation() + offset;
  firmware::set_initial_anchors(state, anchors);
  double worst = 0.0;
  for (int k = 0; k < 100; ++k) {
    const Sample s = tick();
    ASSERT_EQ(firmware::estimate(model, settings, state, s.readings, hints, est),
              firmware::EstimatorStatus::kOk);
    worst = std::max(worst, (est.q.base_position_m - (s.truth.base_position + offset)).norm());
  }
  EXPECT_LT(worst, 2e-3);
}

TEST_F(EstimatorSim, HandContactForcesMatchAppliedForces) {
  const Eigen::Vector3d f_right(4.0, -3.0, -8.0), f_left(-2.0, 5.0, 6.0);
  ASSERT_EQ(
      world.set_external_force(0, world.frame_index("R_PALM"), Eigen::Vector3d::Zero(), f_right),
      sim::Status::kOk);
  ASSERT_EQ(
      world.set_external_force(1, world.frame_index("L_PALM"), Eigen::Vector3d(0, 0.01, 0), f_left),
      sim::Status::kOk);
  double worst_r = 0.0, worst_l = 0.0;
  for (int k = 0; k < 300; ++k) {
    const Sample s = tick();
    ASSERT_EQ(firmware::estimate(model, settings, state, s.readings, hints, est),
              firmware::EstimatorStatus::kOk);
    if (k < 200) continue;  // the arms settle under the load
    worst_r = std::max(worst_r, (est.hand_contact_force_N[0] - f_right).norm());
    worst_l = std::max(worst_l, (est.hand_contact_force_N[1] - f_left).norm());
  }
  std::printf("[hands] worst force error right %.2e N, left %.2e N\n", worst_r, worst_l);
  EXPECT_LT(worst_r, 1.0);
  EXPECT_LT(worst_l, 1.0);
}

TEST_F(EstimatorSim, NoHandForceWithoutContact) {
  double worst = 0.0;
  for (int k = 0; k < 100; ++k) {
    const Sample s = tick();
    ASSERT_EQ(firmware::estimate(model, settings, state, s.readings, hints, est),
              firmware::EstimatorStatus::kOk);
    if (k < 20) continue;  // touchdown transient of reset(): the hands accelerate
    for (int h = 0; h < firmware::kHandCount; ++h)
      worst = std::max(worst, est.hand_contact_force_N[h].norm());
  }
  EXPECT_LT(worst, 1.0);
}

// A synthetic ramp of the right ankle force (the left foot stays in contact with its real
// reading): up through the on threshold and down through the off one.
TEST_F(EstimatorSim, ContactHysteresisTogglesOnceEachWay) {
  const Sample s0 = tick();
  ASSERT_EQ(firmware::estimate(model, settings, state, s0.readings, hints, est),
            firmware::EstimatorStatus::kOk);
  // Contact force = reading + weight beyond the sensor (the simulator's number, the ankle
  // frame is level in half-sitting).
  const double beyond_N = world.ft_child_mass(world.ft_index("R_ANKLE_FT")) * 9.81;
  hal::Readings r = s0.readings;
  std::vector<double> ramp;
  for (double f = 0.0; f <= 60.0; f += 0.5) ramp.push_back(f - beyond_N);
  for (double f = 60.0; f >= 0.0; f -= 0.5) ramp.push_back(f - beyond_N);
  int rises = 0, falls = 0;
  double rise_at = -1.0, fall_at = -1.0;
  bool prev = false;
  // Start from "no contact": a strongly unloaded tick.
  r.force_torque[0].force_N = Eigen::Vector3d(0, 0, -beyond_N);
  r.time_ns += 5'000'000;
  ASSERT_EQ(firmware::estimate(model, settings, state, r, hints, est),
            firmware::EstimatorStatus::kOk);
  prev = est.foot_contact[0];
  ASSERT_FALSE(prev);
  for (std::size_t k = 0; k < ramp.size(); ++k) {
    r.force_torque[0].force_N = Eigen::Vector3d(0.3, -0.2, ramp[k]);
    r.time_ns += 5'000'000;
    ASSERT_EQ(firmware::estimate(model, settings, state, r, hints, est),
              firmware::EstimatorStatus::kOk);
    ASSERT_TRUE(est.foot_contact[1]);
    if (est.foot_contact[0] != prev) {
      if (est.foot_contact[0]) {
        ++rises;
        rise_at = ramp[k] + beyond_N;
      } else {
        ++falls;
        fall_at = ramp[k] + beyond_N;
      }
    }
    prev = est.foot_contact[0];
  }
  EXPECT_EQ(rises, 1);
  EXPECT_EQ(falls, 1);
  EXPECT_NEAR(rise_at, settings.contact_on_N + 0.5, 0.6);   // first sample above 30 N
  EXPECT_NEAR(fall_at, settings.contact_off_N - 0.5, 0.6);  // first sample below 15 N

  // A hint vetoes the contact whatever the force.
  firmware::ContactHints veto;
  veto.foot_may_touch[0] = false;
  r.force_torque[0].force_N = Eigen::Vector3d(0, 0, 100.0);
  r.time_ns += 5'000'000;
  ASSERT_EQ(firmware::estimate(model, settings, state, r, veto, est),
            firmware::EstimatorStatus::kOk);
  EXPECT_FALSE(est.foot_contact[0]);
  r.time_ns += 5'000'000;
  ASSERT_EQ(firmware::estimate(model, settings, state, r, hints, est),
            firmware::EstimatorStatus::kOk);
  EXPECT_TRUE(est.foot_contact[0]);
}

TEST_F(EstimatorSim, NoFootContactHoldsThePositionAndReanchors) {
  Sample s;
  for (int k = 0; k < 20; ++k) {
    s = tick();
    ASSERT_EQ(firmware::estimate(model, settings, state, s.readings, hints, est),
              firmware::EstimatorStatus::kOk);
  }
  const Eigen::Vector3d before = est.q.base_position_m;
  hal::Readings r = tick().readings;
  for (int i = 0; i < firmware::kFootCount; ++i) r.force_torque[i].force_N.setZero();
  ASSERT_EQ(firmware::estimate(model, settings, state, r, hints, est),
            firmware::EstimatorStatus::kNoFootContact);
  EXPECT_TRUE(est.position_held);
  EXPECT_FALSE(est.foot_contact[0] || est.foot_contact[1]);
  EXPECT_EQ(est.q.base_position_m, before);
  // Back on the ground: re-anchored where the held base puts the soles, still on the truth.
  for (int k = 0; k < 20; ++k) {
    s = tick();
    ASSERT_EQ(firmware::estimate(model, settings, state, s.readings, hints, est),
              firmware::EstimatorStatus::kOk);
    EXPECT_FALSE(est.position_held);
    EXPECT_LT((est.q.base_position_m - s.truth.base_position).norm(), 2e-3);
  }
}

TEST_F(EstimatorSim, InputStatusesLeaveTheStateUntouched) {
  firmware::EstimatorState fresh;
  const Sample s = tick();
  EXPECT_EQ(firmware::estimate(model, settings, fresh, s.readings, hints, est),
            firmware::EstimatorStatus::kNotConfigured);
  ASSERT_EQ(firmware::estimate(model, settings, state, s.readings, hints, est),
            firmware::EstimatorStatus::kOk);
  const firmware::Estimate good = est;
  const int64_t t0 = s.readings.time_ns;
  auto unchanged = [&](const char* what) {
    EXPECT_EQ(est.time_ns, good.time_ns) << what;
    EXPECT_EQ(est.q.base_position_m, good.q.base_position_m) << what;
    EXPECT_EQ(state.last_time_ns, t0) << what;
  };
  auto expect = [&](hal::Readings r, firmware::EstimatorStatus want, const char* what) {
    if (r.time_ns == s.readings.time_ns) r.time_ns += 5'000'000;
    EXPECT_EQ(firmware::estimate(model, settings, state, r, hints, est), want) << what;
    unchanged(what);
  };
  const double nan = std::nan("");
  hal::Readings r = s.readings;
  r.joints.count = model.n_joints - 1;
  expect(r, firmware::EstimatorStatus::kBadReadings, "joint count");
  r = s.readings;
  r.imu.valid = false;
  expect(r, firmware::EstimatorStatus::kBadReadings, "imu invalid");
  r = s.readings;
  r.force_torque[1].valid = false;
  expect(r, firmware::EstimatorStatus::kBadReadings, "ankle ft invalid");
  r = s.readings;
  r.imu.orientation.coeffs() *= 1.1;
  expect(r, firmware::EstimatorStatus::kBadReadings, "quaternion norm");
  r = s.readings;
  r.joints.position_rad[5] = nan;
  expect(r, firmware::EstimatorStatus::kNanInput, "joint nan");
  r = s.readings;
  r.joints.velocity_radps[30] = INFINITY;
  expect(r, firmware::EstimatorStatus::kNanInput, "velocity inf");
  r = s.readings;
  r.force_torque[3].torque_Nm.y() = nan;
  expect(r, firmware::EstimatorStatus::kNanInput, "wrist ft nan");
  r = s.readings;
  r.imu.angular_velocity_radps.x() = nan;
  expect(r, firmware::EstimatorStatus::kNanInput, "gyro nan");
  // Stale: the same stamp again, then an older one.
  EXPECT_EQ(firmware::estimate(model, settings, state, s.readings, hints, est),
            firmware::EstimatorStatus::kStale);
  unchanged("same stamp");
  r = s.readings;
  r.time_ns -= 1;
  EXPECT_EQ(firmware::estimate(model, settings, state, r, hints, est),
            firmware::EstimatorStatus::kStale);
  unchanged("older stamp");
  EXPECT_EQ(state.stale_count, 2u);
  // An invalid wrist sensor is not an error: its force is zero and flagged.
  r = s.readings;
  r.force_torque[2].valid = false;
  r.time_ns += 5'000'000;
  EXPECT_EQ(firmware::estimate(model, settings, state, r, hints, est),
            firmware::EstimatorStatus::kOk);
  EXPECT_FALSE(est.sensor_valid[2]);
  EXPECT_EQ(est.hand_contact_force_N[0], Eigen::Vector3d::Zero());
  // Configure-time statuses.
  firmware::EstimatorSettings bad = settings;
  bad.contact_off_N = 40.0;
  EXPECT_EQ(firmware::configure_estimator(model, bad, fresh),
            firmware::EstimatorStatus::kBadSettings);
  bad = settings;
  bad.sole_frames[1] = "NO_SUCH_FRAME";
  EXPECT_EQ(firmware::configure_estimator(model, bad, fresh), firmware::EstimatorStatus::kBadModel);
}

TEST_F(EstimatorSim, NoAllocationAndDeterministic) {
  std::vector<Sample> samples;
  samples.reserve(200);
  for (int k = 0; k < 200; ++k) {
    ASSERT_EQ(world.set_joint_commands(sway_command(q0, world, 0.005 * k)), sim::Status::kOk);
    samples.push_back(tick());
  }
  // Run 1 under the allocation guard (the first call included: all sizing is in configure).
  std::vector<firmware::Estimate> run1(samples.size()), run2(samples.size());
  for (auto& e : run1) e.v.resize(model.nv()), e.q.joint_positions.resize(model.n_joints);
  for (auto& e : run2) e.v.resize(model.nv()), e.q.joint_positions.resize(model.n_joints);
  std::size_t allocations = 0;
  {
    balance::test::AllocationGuard guard;
    for (std::size_t k = 0; k < samples.size(); ++k)
      if (firmware::estimate(model, settings, state, samples[k].readings, hints, run1[k]) !=
          firmware::EstimatorStatus::kOk)
        break;
    allocations = guard.count();
    guard.release();
    EXPECT_EQ(allocations, 0u) << guard.report();
  }
  // Run 2 on a fresh state, after the first was reset: bit-for-bit the same estimates.
  firmware::EstimatorState other;
  ASSERT_EQ(firmware::configure_estimator(model, settings, other), firmware::EstimatorStatus::kOk);
  firmware::reset_estimator(state);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    ASSERT_EQ(firmware::estimate(model, settings, other, samples[k].readings, hints, run2[k]),
              firmware::EstimatorStatus::kOk);
    firmware::Estimate again;
    ASSERT_EQ(firmware::estimate(model, settings, state, samples[k].readings, hints, again),
              firmware::EstimatorStatus::kOk);
    for (const firmware::Estimate* e : {&run2[k], &again}) {
      ASSERT_EQ(std::memcmp(run1[k].v.data(), e->v.data(), sizeof(double) * model.nv()), 0) << k;
      ASSERT_EQ(std::memcmp(run1[k].q.base_position_m.data(), e->q.base_position_m.data(),
                            sizeof(double) * 3),
                0);
      ASSERT_EQ(std::memcmp(run1[k].q.base_orientation.coeffs().data(),
                            e->q.base_orientation.coeffs().data(), sizeof(double) * 4),
                0);
      ASSERT_EQ(std::memcmp(run1[k].com_m.data(), e->com_m.data(), sizeof(double) * 3), 0);
    }
  }
}

}  // namespace
