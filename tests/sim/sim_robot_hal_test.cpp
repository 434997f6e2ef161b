// Tests of sim::SimRobotHal (hal::RobotHal over the ODE physics): lifecycle guards, the
// configuration checks, joint-order mapping by name against the world's ground truth, a
// half-sitting hold through the HAL (statics: the ankle sensors carry the weight above them;
// exact lock-step clock), no jump at activation, command rejection without effect, deadline
// misses, physics faults, determinism and no allocation in the cyclic calls.
#include "sim/sim_robot_hal.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "hrp4/hrp4.hpp"
#include "sim_robot_fixture.hpp"
#include "wbc/model.hpp"
#include "wbc/urdf_loader.hpp"

namespace {

using hal::HalStatus;
using hal::LifecycleState;

constexpr double kG = 9.81;
constexpr int64_t kPeriodNs = 5'000'000;

sim::SceneConfig hrp4_scene() {
  sim::SceneConfig c;
  c.robot = test_support::sim_robot(SIM_HRP4_URDF);
  return c;
}

// Half-sitting in the world's joint order (hrp4::kHalfSitting, by name).
std::vector<double> half_sitting(const sim::PhysicsWorld& w) {
  std::vector<double> q(static_cast<std::size_t>(w.num_joints()), 0.0);
  for (const hrp4::JointAngleDeg& ja : hrp4::kHalfSitting) {
    const int j = w.joint_index(ja.joint);
    EXPECT_GE(j, 0) << ja.joint;
    if (j >= 0) q[static_cast<std::size_t>(j)] = ja.degrees * M_PI / 180.0;
  }
  return q;
}

std::vector<const char*> hrp4_order() {
  return std::vector<const char*>(hrp4::kJointNames.begin(), hrp4::kJointNames.end());
}

// A fixed-seed permutation of the HRP-4 joint names.
std::vector<const char*> permuted_order(uint32_t seed) {
  std::vector<const char*> names = hrp4_order();
  std::mt19937 rng(seed);
  for (std::size_t i = names.size() - 1; i > 0; --i) {
    std::uniform_int_distribution<std::size_t> pick(0, i);
    std::swap(names[i], names[pick(rng)]);
  }
  return names;
}

hal::HalConfig make_config(const std::vector<const char*>& names) {
  hal::HalConfig c;
  c.joint_count = static_cast<int>(names.size());
  for (std::size_t i = 0; i < names.size(); ++i) c.joint_names[i] = names[i];
  c.force_sensor_frames = {hrp4::kRightAnkleFt, hrp4::kLeftAnkleFt, hrp4::kRightWristFt,
                           hrp4::kLeftWristFt};
  c.imu_frame = hrp4::kImu;
  c.period_ns = kPeriodNs;
  return c;
}

// The world-order posture `q_world` as a command in the controller's order `names`.
hal::Commands command_for(const sim::PhysicsWorld& w, const std::vector<const char*>& names,
                          const std::vector<double>& q_world) {
  hal::Commands c;
  c.count = static_cast<int>(names.size());
  for (std::size_t i = 0; i < names.size(); ++i)
    c.position_rad[i] = q_world[static_cast<std::size_t>(w.joint_index(names[i]))];
  return c;
}

std::unique_ptr<wbc::Model> load_wbc_model() {
  auto m = std::make_unique<wbc::Model>();
  EXPECT_EQ(wbc::load_urdf_file(SIM_HRP4_URDF, *m), wbc::UrdfStatus::kOk);
  return m;
}

// Mass below the plane z = z_sensor (link axes) of a link whose inertia is that of a uniform box
// with axes along the link axes (models/hrp4/README.md): the foot beyond the ankle sensor.
double foot_far_mass(const wbc::Model& m, const char* ankle_link) {
  const wbc::Inertia& in = m.bodies[m.find_body(ankle_link)].inertia;
  const Eigen::Matrix3d& I = in.rotational_inertia_kgm2;
  const double dz = std::sqrt(6.0 / in.mass_kg * (I(0, 0) + I(1, 1) - I(2, 2)));
  const double bottom = in.com_m.z() - 0.5 * dz;
  return in.mass_kg * std::clamp((-0.065 - bottom) / dz, 0.0, 1.0);  // R/L_ANKLE_FT at z -0.065
}

class SimHal : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(world.create(hrp4_scene()), sim::Status::kOk);
    q0 = half_sitting(world);
    ASSERT_EQ(world.reset(q0), sim::Status::kOk);
  }
  void configure_and_activate(const std::vector<const char*>& names) {
    order = names;
    ASSERT_EQ(hal.configure(make_config(names)), HalStatus::kOk);
    ASSERT_EQ(hal.activate(), HalStatus::kOk);
  }
  // n control periods, holding the current command.
  void ticks(int n) {
    for (int k = 0; k < n; ++k)
      ASSERT_EQ(hal.wait_for_tick(hal.now_ns() + kPeriodNs), HalStatus::kOk);
  }
  double world_q(const char* name) const { return world.joint_position(world.joint_index(name)); }
  double q0_of(const char* name) const {
    return q0[static_cast<std::size_t>(world.joint_index(name))];
  }

  sim::PhysicsWorld world;
  sim::SimRobotHal hal{world};
  std::vector<double> q0;
  std::vector<const char*> order;
};

TEST_F(SimHal, LifecycleCallsInTheWrongStateAreRefused) {
  hal::Readings r;
  hal::Commands c;
  EXPECT_EQ(hal.state(), LifecycleState::kUnconfigured);
  EXPECT_EQ(hal.activate(), HalStatus::kWrongState);
  EXPECT_EQ(hal.read(r), HalStatus::kWrongState);
  EXPECT_EQ(hal.write(c), HalStatus::kWrongState);
  EXPECT_EQ(hal.wait_for_tick(kPeriodNs), HalStatus::kWrongState);
  EXPECT_EQ(hal.deactivate(), HalStatus::kWrongState);
  EXPECT_EQ(hal.clear_fault(), HalStatus::kWrongState);
  EXPECT_EQ(world.step_count(), 0);  // nothing stepped

  const std::vector<const char*> names = hrp4_order();
  ASSERT_EQ(hal.configure(make_config(names)), HalStatus::kOk);
  EXPECT_EQ(hal.state(), LifecycleState::kInactive);
  EXPECT_EQ(hal.configure(make_config(names)), HalStatus::kWrongState);
  EXPECT_EQ(hal.write(command_for(world, names, q0)), HalStatus::kWrongState);
  EXPECT_EQ(hal.deactivate(), HalStatus::kWrongState);
  EXPECT_EQ(hal.clear_fault(), HalStatus::kWrongState);
  EXPECT_EQ(hal.read(r), HalStatus::kOk);                   // monitoring
  EXPECT_EQ(hal.wait_for_tick(kPeriodNs), HalStatus::kOk);  // time passes
  ASSERT_EQ(hal.activate(), HalStatus::kOk);
  EXPECT_EQ(hal.state(), LifecycleState::kActive);
  EXPECT_EQ(hal.activate(), HalStatus::kWrongState);
  EXPECT_EQ(hal.configure(make_config(names)), HalStatus::kWrongState);
  EXPECT_EQ(hal.clear_fault(), HalStatus::kWrongState);
  ASSERT_EQ(hal.deactivate(), HalStatus::kOk);
  EXPECT_EQ(hal.state(), LifecycleState::kInactive);
  EXPECT_EQ(hal.write(command_for(world, names, q0)), HalStatus::kWrongState);
  hal.finalize();
  EXPECT_EQ(hal.state(), LifecycleState::kFinalized);
  EXPECT_EQ(hal.activate(), HalStatus::kWrongState);
  EXPECT_EQ(hal.read(r), HalStatus::kWrongState);
  EXPECT_EQ(hal.write(c), HalStatus::kWrongState);
  const int64_t steps = world.step_count();
  EXPECT_EQ(hal.wait_for_tick(hal.now_ns() + kPeriodNs), HalStatus::kWrongState);
  EXPECT_EQ(world.step_count(), steps);
  EXPECT_EQ(hal.configure(make_config(names)), HalStatus::kWrongState);
}

TEST_F(SimHal, BadConfigurationsAreRejectedAndLeaveItUnconfigured) {
  const std::vector<const char*> names = hrp4_order();
  auto expect_bad = [&](const hal::HalConfig& c, const char* what) {
    EXPECT_EQ(hal.configure(c), HalStatus::kBadConfig) << what;
    EXPECT_EQ(hal.state(), LifecycleState::kUnconfigured) << what;
  };
  hal::HalConfig c = make_config(names);
  c.joint_names[7] = "R_KNEE";  // not a joint of the world
  expect_bad(c, "unknown joint");
  c = make_config(names);
  c.joint_names[7] = c.joint_names[3];
  expect_bad(c, "repeated joint");
  c = make_config(names);
  c.joint_names[0] = nullptr;
  expect_bad(c, "null joint name");
  c = make_config(names);
  c.joint_count = 0;
  expect_bad(c, "no joints");
  c = make_config(names);
  c.joint_count = 35;
  c.joint_names[34] = "R_HIP_Y";
  expect_bad(c, "more joints than the world");
  c = make_config(names);
  c.force_sensor_frames[2] = "R_WRIST_R_LINK";  // a frame, but no FT sensor there
  expect_bad(c, "unknown FT frame");
  c = make_config(names);
  c.force_sensor_frames[1] = hrp4::kRightAnkleFt;
  expect_bad(c, "repeated FT frame");
  c = make_config(names);
  c.imu_frame = "BODY";  // the world's IMU is at "IMU"
  expect_bad(c, "wrong IMU frame");
  for (int64_t period : {int64_t{0}, int64_t{-5'000'000}, int64_t{2'500'000}, int64_t{999'999}}) {
    c = make_config(names);
    c.period_ns = period;
    expect_bad(c, ("period " + std::to_string(period)).c_str());
  }
  {
    sim::PhysicsWorld fresh;  // created, never reset
    ASSERT_EQ(fresh.create(hrp4_scene()), sim::Status::kOk);
    sim::SimRobotHal h(fresh);
    EXPECT_EQ(h.configure(make_config(names)), HalStatus::kBadConfig);
    sim::PhysicsWorld empty;  // no robot
    ASSERT_EQ(empty.create(sim::SceneConfig{}), sim::Status::kOk);
    ASSERT_EQ(empty.reset({}), sim::Status::kOk);
    sim::SimRobotHal h2(empty);
    EXPECT_EQ(h2.configure(make_config(names)), HalStatus::kBadConfig);
  }
  // After all that, a good configuration (10 ms = 10 substeps) goes through.
  c = make_config(names);
  c.period_ns = 10'000'000;
  EXPECT_EQ(hal.configure(c), HalStatus::kOk);
  EXPECT_EQ(hal.period_ns(), 10'000'000);
  EXPECT_EQ(hal.step_ns(), 1'000'000);
}

TEST_F(SimHal, PermutedJointOrderMapsByNameToTheWorldsGroundTruth) {
  const std::vector<const char*> names = permuted_order(20240607u);
  ASSERT_NE(std::string(names[0]), std::string(hrp4::kJointNames[0]));  // really permuted
  configure_and_activate(names);
  ASSERT_EQ(hal.write(command_for(world, names, q0)), HalStatus::kOk);
  ticks(20);
  hal::Readings r;
  ASSERT_EQ(hal.read(r), HalStatus::kOk);
  const double half_count = 0.5 * 2.0 * M_PI / static_cast<double>(int64_t{1} << 18);
  ASSERT_EQ(r.joints.count, hrp4::kNumJoints);
  EXPECT_TRUE(r.joints.torque_available);
  double max_torque = 0.0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const int j = world.joint_index(names[i]);
    EXPECT_EQ(hal.world_joint(static_cast<int>(i)), j);
    EXPECT_LE(std::abs(r.joints.position_rad[i] - world.joint_position(j)),
              half_count * (1.0 + 1e-9))
        << names[i];
    EXPECT_EQ(r.joints.velocity_radps[i], world.joint_velocity(j)) << names[i];
    EXPECT_EQ(r.joints.torque_Nm[i], world.joint_torque(j)) << names[i];
    max_torque = std::max(max_torque, std::abs(r.joints.torque_Nm[i]));
  }
  EXPECT_GT(max_torque, 1.0);  // the legs carry the robot: torques are not all zero
  const char* frames[4] = {"R_ANKLE_FT", "L_ANKLE_FT", "R_WRIST_FT", "L_WRIST_FT"};
  for (int s = 0; s < 4; ++s) {
    const hal::ForceTorqueReading& ft = r.force_torque[static_cast<std::size_t>(s)];
    const sim::FtReading truth = world.ft_true(world.ft_index(frames[s]));
    EXPECT_TRUE(ft.valid);
    EXPECT_EQ(ft.force_N, truth.force_N) << frames[s];
    EXPECT_EQ(ft.torque_Nm, truth.torque_Nm) << frames[s];
  }
  const sim::Isometry3 imu = world.frame_pose(world.frame_index(hrp4::kImu));
  EXPECT_TRUE(r.imu.valid);
  EXPECT_LT(r.imu.orientation.angularDistance(Eigen::Quaterniond(imu.linear())), 1e-12);

  // A command in the permuted order moves the joint of that name, and only it.
  std::vector<double> target = q0;
  const auto elbow = static_cast<std::size_t>(world.joint_index("R_ELBOW_P"));
  target[elbow] += 0.1;
  ASSERT_EQ(hal.write(command_for(world, names, target)), HalStatus::kOk);
  ticks(60);
  for (int j = 0; j < world.num_joints(); ++j)
    EXPECT_NEAR(world.joint_position(j), target[static_cast<std::size_t>(j)], 2e-3)
        << world.joint_name(j);
}

TEST_F(SimHal, ASubsetOfJointsIsControlledAndTheOthersHold) {
  const std::vector<const char*> legs(hrp4::kJointNames.begin(), hrp4::kJointNames.begin() + 12);
  configure_and_activate(legs);
  EXPECT_EQ(hal.write(command_for(world, hrp4_order(), q0)), HalStatus::kBadCommand);  // 34
  std::vector<double> target = q0;
  target[static_cast<std::size_t>(world.joint_index("R_HIP_Y"))] += 0.05;
  ASSERT_EQ(hal.write(command_for(world, legs, target)), HalStatus::kOk);
  ticks(60);
  EXPECT_NEAR(world_q("R_HIP_Y"), q0_of("R_HIP_Y") + 0.05, 2e-3);
  for (const char* arm : {"R_ELBOW_P", "L_SHOULDER_R", "CHEST_P", "NECK_Y"})
    EXPECT_NEAR(world_q(arm), q0_of(arm), 2e-3) << arm;
  hal::Readings r;
  ASSERT_EQ(hal.read(r), HalStatus::kOk);
  EXPECT_EQ(r.joints.count, 12);
}

TEST_F(SimHal, HalfSittingHoldsForFiveSecondsInLockStep) {
  const auto m = load_wbc_model();
  const std::vector<const char*> names = hrp4_order();
  configure_and_activate(names);
  const hal::Commands hold = command_for(world, names, q0);
  const double z0 = world.base_pose().translation().z();
  int64_t deadline = hal.now_ns();
  ASSERT_EQ(deadline, 0);
  hal::Readings r;
  int64_t last_stamp = -kPeriodNs;
  double max_dz = 0.0, max_joint_error = 0.0;
  const int n_ticks = 1000;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < n_ticks; ++k) {
    ASSERT_EQ(hal.read(r), HalStatus::kOk);
    ASSERT_EQ(r.time_ns, int64_t{k} * kPeriodNs);
    ASSERT_EQ(r.time_ns - last_stamp, kPeriodNs);
    ASSERT_EQ(r.joints.stamp_ns, r.time_ns);
    ASSERT_EQ(r.imu.stamp_ns, r.time_ns);
    for (const hal::ForceTorqueReading& ft : r.force_torque) ASSERT_EQ(ft.stamp_ns, r.time_ns);
    last_stamp = r.time_ns;
    for (std::size_t i = 0; i < names.size(); ++i)
      max_joint_error = std::max(max_joint_error, std::abs(r.joints.position_rad[i] - q0[i]));
    ASSERT_EQ(hal.write(hold), HalStatus::kOk);
    deadline += kPeriodNs;
    ASSERT_EQ(hal.wait_for_tick(deadline), HalStatus::kOk);
    ASSERT_EQ(hal.now_ns(), deadline);
    max_dz = std::max(max_dz, std::abs(world.base_pose().translation().z() - z0));
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(hal.now_ns(), int64_t{n_ticks} * kPeriodNs);
  EXPECT_EQ(world.step_count(), int64_t{n_ticks} * 5);
  EXPECT_NEAR(world.time(), 5.0, 1e-9);
  EXPECT_LT(max_dz, 5e-3);  // no fall
  EXPECT_LT(max_joint_error, 0.01);
  EXPECT_LT(world.base_linear_velocity().norm(), 1e-3);

  ASSERT_EQ(hal.read(r), HalStatus::kOk);
  EXPECT_EQ(r.time_ns, int64_t{n_ticks} * kPeriodNs);
  const double above = (m->total_mass_kg - foot_far_mass(*m, "R_ANKLE_R_LINK") -
                        foot_far_mass(*m, "L_ANKLE_R_LINK")) *
                       kG;
  const auto rf = static_cast<std::size_t>(hal::ForceSensor::kRightAnkle);
  const auto lf = static_cast<std::size_t>(hal::ForceSensor::kLeftAnkle);
  ASSERT_TRUE(r.force_torque[rf].valid && r.force_torque[lf].valid);
  const double fz = r.force_torque[rf].force_N.z() + r.force_torque[lf].force_N.z();
  EXPECT_NEAR(fz, above, 0.01 * above);
  EXPECT_GT(r.force_torque[rf].force_N.z(), 0.3 * above);  // +z: the weight above, each foot
  EXPECT_GT(r.force_torque[lf].force_N.z(), 0.3 * above);
  const sim::Isometry3 imu = world.frame_pose(world.frame_index(hrp4::kImu));
  EXPECT_LT((r.imu.linear_acceleration_mps2 - imu.linear().transpose() * Eigen::Vector3d(0, 0, kG))
                .norm(),
            1e-3);
  std::printf(
      "hal hold: %d ticks, max |dz| %.3g m, max joint error %.3g rad, ankle Fz %.4f N vs %.4f N "
      "(%.3g %%), %.3f ms wall per 5 ms tick\n",
      n_ticks, max_dz, max_joint_error, fz, above, 100.0 * (fz - above) / above,
      1e3 * wall_s / n_ticks);
}

TEST_F(SimHal, ActivationStartsAtTheMeasuredPositionsWithoutAJump) {
  // The world's servo targets are far from the posture (all zero): a backend that kept them,
  // or started from zero, would throw the robot towards the zero posture.
  const std::vector<double> zero(q0.size(), 0.0);
  ASSERT_EQ(world.set_joint_commands(zero), sim::Status::kOk);
  configure_and_activate(hrp4_order());
  double max_rate = 0.0, max_dq = 0.0;
  for (int k = 0; k < 100; ++k) {
    ASSERT_EQ(hal.wait_for_tick(hal.now_ns() + kPeriodNs), HalStatus::kOk);
    for (int j = 0; j < world.num_joints(); ++j) {
      max_rate = std::max(max_rate, std::abs(world.joint_velocity(j)));
      max_dq =
          std::max(max_dq, std::abs(world.joint_position(j) - q0[static_cast<std::size_t>(j)]));
    }
  }
  EXPECT_LT(max_rate, 0.05);
  EXPECT_LT(max_dq, 2e-3);
  // Control: the same world state stepped with those targets does move fast.
  sim::PhysicsWorld other;
  ASSERT_EQ(other.create(hrp4_scene()), sim::Status::kOk);
  ASSERT_EQ(other.reset(q0), sim::Status::kOk);
  ASSERT_EQ(other.set_joint_commands(zero), sim::Status::kOk);
  double other_rate = 0.0;
  for (int k = 0; k < 50; ++k) {
    ASSERT_EQ(other.step(1), sim::Status::kOk);
    for (int j = 0; j < other.num_joints(); ++j)
      other_rate = std::max(other_rate, std::abs(other.joint_velocity(j)));
  }
  EXPECT_GT(other_rate, 1.0);
  std::printf("activation: max joint rate %.3g rad/s (without the reset of targets: %.3g)\n",
              max_rate, other_rate);
}

TEST_F(SimHal, BadCommandsAreRejectedAndTheHeldCommandStays) {
  const auto m = load_wbc_model();
  const std::vector<const char*> names = hrp4_order();
  configure_and_activate(names);
  const auto elbow = static_cast<std::size_t>(world.joint_index("R_ELBOW_P"));
  std::vector<double> good = q0;
  good[elbow] += 0.1;
  ASSERT_EQ(hal.write(command_for(world, names, good)), HalStatus::kOk);
  ticks(40);
  std::vector<double> other = q0;
  other[elbow] -= 0.2;  // what each bad command would also have done
  const hal::Commands base = command_for(world, names, other);
  const auto neck = static_cast<std::size_t>(m->find_joint("NECK_Y"));
  const auto knee = static_cast<std::size_t>(m->find_joint("R_KNEE_P"));
  ASSERT_EQ(neck, static_cast<std::size_t>(world.joint_index("NECK_Y")));
  struct Case {
    const char* what;
    hal::Commands c;
  };
  std::vector<Case> cases;
  cases.push_back({"NaN position", base});
  cases.back().c.position_rad[3] = std::nan("");
  cases.push_back({"infinite position", base});
  cases.back().c.position_rad[20] = -INFINITY;
  cases.push_back({"above the URDF upper limit", base});
  cases.back().c.position_rad[neck] = m->limits[neck].position_max + 1e-6;
  cases.push_back({"below the URDF lower limit", base});
  cases.back().c.position_rad[knee] = m->limits[knee].position_min - 1e-6;
  cases.push_back({"one joint short", base});
  cases.back().c.count = hrp4::kNumJoints - 1;
  cases.push_back({"one joint too many", base});
  cases.back().c.count = hrp4::kNumJoints + 1;
  cases.push_back({"NaN velocity feed-forward", base});
  cases.back().c.use_velocity_feedforward = true;
  cases.back().c.velocity_radps[5] = std::nan("");
  cases.push_back({"torque feed-forward (not supported by position servos)", base});
  cases.back().c.use_torque_feedforward = true;
  for (const Case& k : cases) {
    EXPECT_EQ(hal.write(k.c), HalStatus::kBadCommand) << k.what;
    EXPECT_EQ(hal.state(), LifecycleState::kActive) << k.what;  // faults nothing
  }
  ticks(40);
  EXPECT_NEAR(world.joint_position(static_cast<int>(elbow)), good[elbow], 1e-3);
  // The limits themselves are accepted (closed range).
  hal::Commands at_limit = command_for(world, names, good);
  at_limit.position_rad[neck] = m->limits[neck].position_max;
  EXPECT_EQ(hal.write(at_limit), HalStatus::kOk);
  hal::Commands with_ff = command_for(world, names, good);
  with_ff.use_velocity_feedforward = true;  // finite (zero) feed-forward is fine
  EXPECT_EQ(hal.write(with_ff), HalStatus::kOk);
}

TEST_F(SimHal, TicksAdvanceToTheDeadlineAndAPastDeadlineIsAMiss) {
  configure_and_activate(hrp4_order());
  ASSERT_EQ(hal.wait_for_tick(kPeriodNs), HalStatus::kOk);
  EXPECT_EQ(hal.now_ns(), kPeriodNs);
  EXPECT_EQ(world.step_count(), 5);
  EXPECT_EQ(hal.wait_for_tick(kPeriodNs - 1), HalStatus::kDeadlineMiss);
  EXPECT_EQ(hal.wait_for_tick(0), HalStatus::kDeadlineMiss);
  EXPECT_EQ(world.step_count(), 5);  // not stepped
  EXPECT_EQ(hal.state(), LifecycleState::kActive);
  EXPECT_EQ(hal.wait_for_tick(kPeriodNs), HalStatus::kOk);  // deadline == now: no wait
  EXPECT_EQ(world.step_count(), 5);
  // Off-grid deadline: the first substep boundary at or after it.
  EXPECT_EQ(hal.wait_for_tick(kPeriodNs + 2'500'000), HalStatus::kOk);
  EXPECT_EQ(hal.now_ns(), kPeriodNs + 3'000'000);
  EXPECT_EQ(hal.wait_for_tick(hal.now_ns() + 1), HalStatus::kOk);
  EXPECT_EQ(hal.now_ns(), kPeriodNs + 4'000'000);
}

TEST_F(SimHal, PhysicsErrorsRaiseABackendFault) {
  configure_and_activate(hrp4_order());
  ticks(2);
  world.debug_set_nan_velocity();  // ODE is then stepped on a NaN state
  EXPECT_EQ(hal.wait_for_tick(hal.now_ns() + kPeriodNs), HalStatus::kFault);
  EXPECT_EQ(hal.state(), LifecycleState::kFault);
  const hal::Fault f = hal.fault();
  EXPECT_EQ(f.device, hal::Device::kBackend);
  EXPECT_EQ(f.reason, hal::FaultReason::kPhysicsError);
  EXPECT_EQ(f.index, -1);
  EXPECT_EQ(f.time_ns, hal.now_ns());
  EXPECT_EQ(f.detail, static_cast<uint32_t>(sim::Status::kFault));
  hal::Readings r;
  EXPECT_EQ(hal.read(r), HalStatus::kFault);
  EXPECT_EQ(hal.write(command_for(world, order, q0)), HalStatus::kFault);
  EXPECT_EQ(hal.activate(), HalStatus::kFault);
  EXPECT_EQ(hal.wait_for_tick(hal.now_ns() + kPeriodNs), HalStatus::kFault);
  EXPECT_EQ(hal.clear_fault(), HalStatus::kFault);  // the world is still broken
  // The caller resets the world: the cause is gone, the clock restarts with the world.
  ASSERT_EQ(world.reset(q0), sim::Status::kOk);
  ASSERT_EQ(hal.clear_fault(), HalStatus::kOk);
  EXPECT_EQ(hal.state(), LifecycleState::kInactive);
  EXPECT_EQ(hal.fault().reason, hal::FaultReason::kNone);
  EXPECT_EQ(hal.now_ns(), 0);
  ASSERT_EQ(hal.activate(), HalStatus::kOk);
  ticks(2);
  // ODE's own error path, noticed by the next call without any step.
  world.debug_raise_ode_error();
  EXPECT_EQ(hal.read(r), HalStatus::kFault);
  EXPECT_EQ(hal.fault().reason, hal::FaultReason::kPhysicsError);
}

TEST_F(SimHal, InjectedFaultsBehaveAsADriversFault) {
  configure_and_activate(hrp4_order());
  ticks(3);
  hal::Fault drive;
  drive.device = hal::Device::kJoint;
  drive.index = 9;
  drive.reason = hal::FaultReason::kDriveFault;
  drive.detail = 0x2310;
  hal.inject_fault(drive, /*cause_persists=*/true);
  EXPECT_EQ(hal.state(), LifecycleState::kFault);
  hal::Fault second;
  second.device = hal::Device::kImu;
  second.reason = hal::FaultReason::kStale;
  hal.inject_fault(second);  // the first cause is kept
  const hal::Fault f = hal.fault();
  EXPECT_EQ(f.device, hal::Device::kJoint);
  EXPECT_EQ(f.index, 9);
  EXPECT_EQ(f.reason, hal::FaultReason::kDriveFault);
  EXPECT_EQ(f.detail, 0x2310u);
  EXPECT_EQ(f.time_ns, 3 * kPeriodNs);
  // The physics goes on (the drives hold): time advances, the call reports the fault.
  EXPECT_EQ(hal.wait_for_tick(hal.now_ns() + kPeriodNs), HalStatus::kFault);
  EXPECT_EQ(hal.now_ns(), 4 * kPeriodNs);
  EXPECT_EQ(hal.clear_fault(), HalStatus::kFault);  // cause still there
  hal.remove_injected_cause();
  ASSERT_EQ(hal.clear_fault(), HalStatus::kOk);
  EXPECT_EQ(hal.state(), LifecycleState::kInactive);
  ASSERT_EQ(hal.activate(), HalStatus::kOk);
  ticks(20);
  for (int j = 0; j < world.num_joints(); ++j)
    EXPECT_NEAR(world.joint_position(j), q0[static_cast<std::size_t>(j)], 2e-3);
}

TEST_F(SimHal, RepeatedReadsReturnTheSameSampleWithItsOldStamps) {
  sim::SceneConfig c = hrp4_scene();
  c.sensors.encoder_noise_rad = 1e-3;
  c.sensors.ft_force_noise_N = 1.0;
  c.sensors.gyro_noise_rad_s = 1e-2;
  sim::PhysicsWorld noisy;
  ASSERT_EQ(noisy.create(c), sim::Status::kOk);
  ASSERT_EQ(noisy.reset(q0), sim::Status::kOk);
  sim::SimRobotHal h(noisy);
  hal::HalConfig cfg = make_config(hrp4_order());
  cfg.force_sensor_frames[3] = nullptr;  // left wrist sensor not fitted
  ASSERT_EQ(h.configure(cfg), HalStatus::kOk);
  hal::Readings a, b;
  // Before the first step: no constraint forces computed yet.
  ASSERT_EQ(h.read(a), HalStatus::kOk);  // allowed while inactive
  EXPECT_EQ(a.time_ns, 0);
  EXPECT_FALSE(a.force_torque[0].valid);
  EXPECT_FALSE(a.joints.torque_available);
  EXPECT_TRUE(a.imu.valid);
  ASSERT_EQ(h.activate(), HalStatus::kOk);
  ASSERT_EQ(h.wait_for_tick(kPeriodNs), HalStatus::kOk);
  ASSERT_EQ(h.read(a), HalStatus::kOk);
  ASSERT_EQ(h.read(b), HalStatus::kOk);
  EXPECT_EQ(a.time_ns, kPeriodNs);
  EXPECT_EQ(b.time_ns, kPeriodNs);
  EXPECT_EQ(std::memcmp(a.joints.position_rad.data(), b.joints.position_rad.data(),
                        sizeof(a.joints.position_rad)),
            0);
  EXPECT_EQ(a.force_torque[0].force_N, b.force_torque[0].force_N);
  EXPECT_EQ(a.imu.angular_velocity_radps, b.imu.angular_velocity_radps);
  EXPECT_TRUE(a.force_torque[0].valid);
  EXPECT_TRUE(a.joints.torque_available);
  EXPECT_FALSE(a.force_torque[3].valid);  // not fitted
  ASSERT_EQ(h.wait_for_tick(2 * kPeriodNs), HalStatus::kOk);
  ASSERT_EQ(h.read(b), HalStatus::kOk);
  EXPECT_EQ(b.time_ns, 2 * kPeriodNs);
  EXPECT_EQ(b.force_torque[0].stamp_ns, 2 * kPeriodNs);
  EXPECT_NE(a.force_torque[0].force_N, b.force_torque[0].force_N);  // a new noisy sample
}

// A scripted run through the HAL (arm waving, a push on the box), readings recorded.
std::vector<double> scripted_run(sim::PhysicsWorld& w, const std::vector<double>& q0, int n) {
  sim::SimRobotHal h(w);
  const std::vector<const char*> names = permuted_order(7u);
  EXPECT_EQ(h.configure(make_config(names)), HalStatus::kOk);
  EXPECT_EQ(h.activate(), HalStatus::kOk);
  std::vector<double> q = q0, trace;
  const auto sp = static_cast<std::size_t>(w.joint_index("L_SHOULDER_P"));
  hal::Readings r;
  for (int k = 0; k < n; ++k) {
    EXPECT_EQ(h.read(r), HalStatus::kOk);
    trace.insert(trace.end(), r.joints.position_rad.begin(), r.joints.position_rad.end());
    trace.insert(trace.end(), r.joints.torque_Nm.begin(), r.joints.torque_Nm.end());
    for (const hal::ForceTorqueReading& ft : r.force_torque) {
      trace.insert(trace.end(), ft.force_N.data(), ft.force_N.data() + 3);
      trace.insert(trace.end(), ft.torque_Nm.data(), ft.torque_Nm.data() + 3);
    }
    trace.push_back(r.imu.linear_acceleration_mps2.x());
    q[sp] = q0[sp] - 0.4 * std::sin(2.0 * M_PI * 0.5 * k * 5e-3);
    EXPECT_EQ(h.write(command_for(w, names, q)), HalStatus::kOk);
    EXPECT_EQ(w.set_box_force(Eigen::Vector3d(k > 100 ? 35.0 : 0.0, 0, 0)), sim::Status::kOk);
    EXPECT_EQ(h.wait_for_tick((k + 1) * kPeriodNs), HalStatus::kOk);
  }
  std::vector<double> state;
  w.state_vector(state);
  trace.insert(trace.end(), state.begin(), state.end());
  return trace;
}

TEST(SimHalDeterminism, TwoRunsAreBitIdentical) {
  sim::SceneConfig c = hrp4_scene();
  c.sensors.encoder_noise_rad = 1e-4;
  c.sensors.ft_force_noise_N = 0.5;
  c.sensors.gyro_noise_rad_s = 1e-3;
  sim::PhysicsWorld a, b;
  ASSERT_EQ(a.create(c), sim::Status::kOk);
  ASSERT_EQ(b.create(c), sim::Status::kOk);
  const std::vector<double> q0 = half_sitting(a);
  ASSERT_EQ(a.reset(q0), sim::Status::kOk);
  ASSERT_EQ(b.reset(q0), sim::Status::kOk);
  const std::vector<double> ta = scripted_run(a, q0, 300);
  const std::vector<double> tb = scripted_run(b, q0, 300);
  ASSERT_EQ(ta.size(), tb.size());
  EXPECT_EQ(std::memcmp(ta.data(), tb.data(), ta.size() * sizeof(double)), 0);
  EXPECT_GT(a.box_pose().translation().x(), 0.55 + 1e-3);  // the run did something
}

TEST_F(SimHal, CyclicCallsDoNotAllocate) {
  const std::vector<const char*> names = permuted_order(3u);
  ASSERT_EQ(hal.configure(make_config(names)), HalStatus::kOk);
  hal::Commands cmd = command_for(world, names, q0);
  hal::Commands bad = cmd;
  bad.position_rad[0] = std::nan("");
  hal::Readings r;
  hal::Fault f;
  f.device = hal::Device::kBus;
  f.reason = hal::FaultReason::kBusOff;
  int failures = 0;
  balance::test::AllocationGuard guard;
  failures += hal.read(r) != HalStatus::kOk;
  failures += hal.activate() != HalStatus::kOk;
  for (int k = 0; k < 200; ++k) {
    failures += hal.read(r) != HalStatus::kOk;
    cmd.position_rad[5] =
        q0[static_cast<std::size_t>(world.joint_index(names[5]))] + 0.05 * std::sin(0.05 * k);
    failures += hal.write(cmd) != HalStatus::kOk;
    failures += hal.write(bad) != HalStatus::kBadCommand;
    failures += hal.wait_for_tick(hal.now_ns() + kPeriodNs) != HalStatus::kOk;
  }
  failures += hal.wait_for_tick(0) != HalStatus::kDeadlineMiss;
  failures += hal.deactivate() != HalStatus::kOk;
  hal.inject_fault(f);
  failures += hal.clear_fault() != HalStatus::kOk;
  failures += hal.now_ns() != 200 * kPeriodNs;
  guard.release();
  EXPECT_EQ(failures, 0);
  EXPECT_EQ(guard.count(), 0u) << guard.report();
}

}  // namespace
