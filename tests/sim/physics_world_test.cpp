// Tests of sim::PhysicsWorld against physical invariants and analytic answers: a standing
// HRP-4 (statics: weight on the ankle sensors, IMU at rest), Coulomb friction of the box,
// the wrist FT sensor under a known force and its averaging window, encoder quantization, the
// servo's closed form, determinism, fault handling and no allocation in the loop.
#include "sim/physics_world.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

#include "alloc_counter.hpp"
#include "hrp4/hrp4.hpp"
#include "sim_robot_fixture.hpp"
#include "wbc/model.hpp"
#include "wbc/urdf_loader.hpp"

namespace {

constexpr double kG = 9.81;

sim::SceneConfig hrp4_config() {
  sim::SceneConfig c;
  c.robot = test_support::sim_robot(SIM_HRP4_URDF);
  return c;
}

std::vector<double> half_sitting(const sim::PhysicsWorld& w) {
  std::vector<double> q(w.num_joints(), 0.0);
  for (const hrp4::JointAngleDeg& ja : hrp4::kHalfSitting) {
    const int j = w.joint_index(ja.joint);
    EXPECT_GE(j, 0) << ja.joint;
    if (j >= 0) q[j] = ja.degrees * M_PI / 180.0;
  }
  return q;
}

// The URDF through the controller's own loader (independent parser and kinematics).
std::unique_ptr<wbc::Model> load_wbc_model() {
  auto m = std::make_unique<wbc::Model>();
  EXPECT_EQ(wbc::load_urdf_file(SIM_HRP4_URDF, *m), wbc::UrdfStatus::kOk);
  return m;
}

// Mass on the far side (from the link origin) of the plane z = z_sensor (link axes) of a link
// whose inertia is that of a uniform box with axes along the link axes (models/hrp4/README.md).
double box_far_mass(const wbc::Inertia& in, double z_sensor) {
  const Eigen::Matrix3d& I = in.rotational_inertia_kgm2;
  const double m = in.mass_kg;
  const double dz = std::sqrt(6.0 / m * (I(0, 0) + I(1, 1) - I(2, 2)));
  const double bottom = in.com_m.z() - 0.5 * dz;  // far side: below the sensor
  return m * std::clamp((z_sensor - bottom) / dz, 0.0, 1.0);
}

double body_mass(const wbc::Model& m, const char* name) {
  const int b = m.find_body(name);
  EXPECT_GE(b, 0) << name;
  return b >= 0 ? m.bodies[b].inertia.mass_kg : 0.0;
}

double foot_far_mass(const wbc::Model& m, const char* ankle_link) {
  return box_far_mass(m.bodies[m.find_body(ankle_link)].inertia, -0.065);  // R/L_ANKLE_FT z
}

double hand_far_mass(const wbc::Model& m, char side) {
  const std::string s(1, side);
  return box_far_mass(m.bodies[m.find_body((s + "_WRIST_R_LINK").c_str())].inertia, -0.03) +
         body_mass(m, (s + "_HAND_J0_LINK").c_str()) + body_mass(m, (s + "_HAND_J1_LINK").c_str());
}

class StandingHrp4 : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(world.create(hrp4_config()), sim::Status::kOk);
    q0 = half_sitting(world);
    ASSERT_EQ(world.reset(q0), sim::Status::kOk);
  }
  sim::PhysicsWorld world;
  std::vector<double> q0;
};

TEST_F(StandingHrp4, ModelMatchesTheUrdf) {
  const auto m = load_wbc_model();
  EXPECT_NEAR(world.robot_mass(), m->total_mass_kg, 1e-9);
  EXPECT_NEAR(world.robot_mass(), 39.0, 1e-9);
  EXPECT_EQ(world.num_joints(), hrp4::kNumJoints);
  for (int j = 0; j < hrp4::kNumJoints; ++j)
    EXPECT_STREQ(world.joint_name(j), hrp4::kJointNames[j]);
  // One body per moving link; the FT sensors are inside bodies (no bodies of their own).
  EXPECT_EQ(world.num_bodies(), 35);
  ASSERT_EQ(world.num_ft_sensors(), 4);
  EXPECT_NEAR(world.ft_child_mass(world.ft_index("R_ANKLE_FT")),
              foot_far_mass(*m, "R_ANKLE_R_LINK"), 1e-9);
  EXPECT_NEAR(world.ft_child_mass(world.ft_index("L_ANKLE_FT")),
              foot_far_mass(*m, "L_ANKLE_R_LINK"), 1e-9);
  EXPECT_NEAR(world.ft_child_mass(world.ft_index("R_WRIST_FT")), hand_far_mass(*m, 'R'), 1e-9);
  EXPECT_NEAR(world.ft_child_mass(world.ft_index("L_WRIST_FT")), hand_far_mass(*m, 'L'), 1e-9);
  // Half-sitting placement (models/hrp4/README.md): BODY at x = -0.030, z = 0.652, level.
  const sim::Isometry3 base = world.base_pose();
  EXPECT_NEAR(base.translation().x(), -0.030, 1e-3);
  EXPECT_NEAR(base.translation().y(), 0.0, 1e-9);
  EXPECT_NEAR(base.translation().z(), 0.652, 1e-3);
  EXPECT_TRUE(base.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-9));
  for (const char* sole : {"R_SOLE", "L_SOLE"}) {
    const sim::Isometry3 s = world.frame_pose(world.frame_index(sole));
    EXPECT_NEAR(s.translation().z(), 0.0, 1e-9) << sole;
    EXPECT_NEAR(std::abs(s.translation().y()), 0.09, 1e-9) << sole;
  }
  for (int j = 0; j < world.num_joints(); ++j) EXPECT_NEAR(world.joint_position(j), q0[j], 1e-9);
}

TEST_F(StandingHrp4, StandsStillForFiveSecondsWithStaticSensorReadings) {
  const auto m = load_wbc_model();
  const double z0 = world.base_pose().translation().z();
  double max_joint_error = 0.0, max_dz = 0.0;
  for (int k = 0; k < 5000; ++k) {
    ASSERT_EQ(world.step(1), sim::Status::kOk) << world.fault_message();
    max_dz = std::max(max_dz, std::abs(world.base_pose().translation().z() - z0));
    for (int j = 0; j < world.num_joints(); ++j)
      max_joint_error = std::max(max_joint_error, std::abs(world.joint_position(j) - q0[j]));
  }
  EXPECT_LT(max_dz, 5e-3);
  EXPECT_LT(max_joint_error, 0.01);
  EXPECT_LT(world.base_linear_velocity().norm(), 1e-3);
  RecordProperty("base_height_change_m", std::to_string(max_dz));
  RecordProperty("max_joint_error_rad", std::to_string(max_joint_error));
  std::printf("standing: max |dz| = %.3g m, max joint error = %.3g rad\n", max_dz, max_joint_error);

  sim::SensorReadings r;
  world.read_sensors(r);
  EXPECT_NEAR(r.time_s, 5.0, 1e-9);
  // Statics: the floor carries the weight; the ankle sensors carry all but the feet's far parts.
  const double weight = m->total_mass_kg * kG;
  EXPECT_NEAR(world.contact_force(sim::ContactPair::kRobotFloor).z(), weight, 1e-3 * weight);
  const double above = (m->total_mass_kg - foot_far_mass(*m, "R_ANKLE_R_LINK") -
                        foot_far_mass(*m, "L_ANKLE_R_LINK")) *
                       kG;
  const int rf = world.ft_index("R_ANKLE_FT"), lf = world.ft_index("L_ANKLE_FT");
  const double fz = r.ft[rf].force_N.z() + r.ft[lf].force_N.z();
  EXPECT_NEAR(fz, above, 0.01 * above);
  std::printf("standing: ankle Fz sum %.4f N, weight above the sensors %.4f N (%.3g %%)\n", fz,
              above, 100.0 * (fz - above) / above);
  // Symmetric posture: the two feet share the load.
  EXPECT_NEAR(r.ft[rf].force_N.z(), r.ft[lf].force_N.z(), 0.02 * above);
  // IMU: specific force = +g up, rotated into the sensor frame; orientation = ground truth.
  const sim::Isometry3 imu = world.frame_pose(world.frame_index("IMU"));
  const Eigen::Vector3d expected = imu.linear().transpose() * Eigen::Vector3d(0, 0, kG);
  EXPECT_LT((r.imu.linear_acceleration_m_s2 - expected).norm(), 1e-3)
      << r.imu.linear_acceleration_m_s2.transpose();
  EXPECT_LT(r.imu.orientation.angularDistance(Eigen::Quaterniond(imu.linear())), 1e-9);
  // IMU = BODY orientation (fixed, no rotation in the URDF) and BODY stays level.
  EXPECT_LT(r.imu.orientation.angularDistance(Eigen::Quaterniond(world.base_pose().linear())),
            1e-9);
  EXPECT_LT(r.imu.orientation.angularDistance(Eigen::Quaterniond::Identity()), 1e-3);
  EXPECT_LT(r.imu.angular_velocity_rad_s.norm(), 1e-3);
}

// Slowly increasing push at the box centre (no robot): the onset of sliding is mu m g.
double slide_onset_force(double mass_kg, double hold_force_N, double* hold_displacement_m) {
  sim::SceneConfig c;
  c.box.mass_kg = mass_kg;
  sim::PhysicsWorld w;
  EXPECT_EQ(w.create(c), sim::Status::kOk);
  EXPECT_EQ(w.reset({}), sim::Status::kOk);
  EXPECT_EQ(w.step(500), sim::Status::kOk);  // settle on the table
  const Eigen::Vector3d x0 = w.box_pose().translation();
  if (hold_displacement_m != nullptr) {
    EXPECT_EQ(w.set_box_force(Eigen::Vector3d(hold_force_N, 0, 0)), sim::Status::kOk);
    EXPECT_EQ(w.step(3000), sim::Status::kOk);
    *hold_displacement_m = (w.box_pose().translation() - x0).norm();
  }
  EXPECT_EQ(w.reset({}), sim::Status::kOk);
  EXPECT_EQ(w.step(500), sim::Status::kOk);
  const double x_start = w.box_pose().translation().x();
  const double f0 = 0.5 * hold_force_N, rate = 2.0;  // N, N/s
  for (int k = 0; k < 20000; ++k) {
    const double f = f0 + rate * k * 1e-3;
    EXPECT_EQ(w.set_box_force(Eigen::Vector3d(f, 0, 0)), sim::Status::kOk);
    EXPECT_EQ(w.step(1), sim::Status::kOk);
    if (w.box_linear_velocity().x() > 1e-3 || w.box_pose().translation().x() - x_start > 1e-3)
      return f;
  }
  return -1.0;
}

TEST(BoxFriction, SlidesAtMuMgAndHoldsBelow) {
  const double mu = sim::ContactConfig{}.mu_box_table;
  double hold = 1.0;
  const double f_heavy = slide_onset_force(12.5, 26.0, &hold);
  EXPECT_NEAR(f_heavy, mu * 12.5 * kG, 0.05 * mu * 12.5 * kG);
  EXPECT_LT(hold, 1e-4);  // the paper's 26 N does not move the 12.5 kg box
  const double f_light = slide_onset_force(7.5, 0.0, nullptr);
  EXPECT_NEAR(f_light, mu * 7.5 * kG, 0.05 * mu * 7.5 * kG);
  std::printf(
      "box: 12.5 kg slides at %.3f N (mu m g = %.3f), 26 N moves it %.3g m; 7.5 kg at "
      "%.3f N (%.3f)\n",
      f_heavy, mu * 12.5 * kG, hold, f_light, mu * 7.5 * kG);
}

TEST(BoxFriction, BoxRestsOnTheTableWithItsFaceAtThePalmTarget) {
  sim::PhysicsWorld w;
  ASSERT_EQ(w.create(sim::SceneConfig{}), sim::Status::kOk);
  ASSERT_EQ(w.reset({}), sim::Status::kOk);
  ASSERT_EQ(w.step(1000), sim::Status::kOk);
  const Eigen::Vector3d c = w.box_pose().translation();
  EXPECT_NEAR(c.x() - 0.15, 0.40, 1e-4);  // -x face
  EXPECT_NEAR(c.z(), 0.85, 1e-3);         // centre at the palm height, bottom on the 0.70 top
  EXPECT_NEAR(w.contact_force(sim::ContactPair::kBoxTable).z(), 12.5 * kG, 1e-3 * 12.5 * kG);
}

TEST_F(StandingHrp4, WristSensorMeasuresAKnownForceOnThePalm) {
  const auto m = load_wbc_model();
  ASSERT_EQ(world.step(1000), sim::Status::kOk);
  const int rw = world.ft_index("R_WRIST_FT");
  const int palm = world.frame_index("R_PALM"), sensor = world.frame_index("R_WRIST_FT");
  sim::SensorReadings before, after;
  world.read_sensors(before);
  const Eigen::Vector3d f_ext(6.0, -4.0, -25.0);
  ASSERT_EQ(world.set_external_force(0, palm, Eigen::Vector3d::Zero(), f_ext), sim::Status::kOk);
  ASSERT_EQ(world.step(1000), sim::Status::kOk);
  world.read_sensors(after);
  const sim::Isometry3 s = world.frame_pose(sensor);
  const Eigen::Vector3d lever = world.frame_pose(palm).translation() - s.translation();
  const Eigen::Matrix3d rt = s.linear().transpose();
  // The change of the reading is the external force and its moment about the sensor.
  const Eigen::Vector3d df = after.ft[rw].force_N - before.ft[rw].force_N;
  const Eigen::Vector3d dt = after.ft[rw].torque_Nm - before.ft[rw].torque_Nm;
  EXPECT_LT((df - rt * f_ext).norm(), 0.01 * f_ext.norm()) << df.transpose();
  const Eigen::Vector3d tau_expected = rt * lever.cross(f_ext);
  EXPECT_LT((dt - tau_expected).norm(), 0.01 * lever.norm() * f_ext.norm()) << dt.transpose();
  // Absolute: external force plus the weight of the hand beyond the sensor.
  const Eigen::Vector3d f_abs = rt * (f_ext + Eigen::Vector3d(0, 0, -hand_far_mass(*m, 'R') * kG));
  EXPECT_LT((after.ft[rw].force_N - f_abs).norm(), 0.01 * f_abs.norm());
  std::printf("wrist FT: |dF - F| = %.3g N of %.3g N, |dtau - r x F| = %.3g N m of %.3g N m\n",
              (df - rt * f_ext).norm(), f_ext.norm(), (dt - tau_expected).norm(),
              tau_expected.norm());
}

TEST_F(StandingHrp4, EncoderReadingsAreQuantizedToHalfACount) {
  for (int64_t counts : {int64_t{1} << 18, int64_t{1} << 10}) {
    sim::SceneConfig c = hrp4_config();
    c.sensors.encoder_counts_per_rev = counts;
    sim::PhysicsWorld w;
    ASSERT_EQ(w.create(c), sim::Status::kOk);
    ASSERT_EQ(w.reset(q0), sim::Status::kOk);
    const double res = 2.0 * M_PI / static_cast<double>(counts);
    double max_err = 0.0;
    for (int k = 0; k < 20; ++k) {
      ASSERT_EQ(w.step(10), sim::Status::kOk);
      sim::SensorReadings r;
      w.read_sensors(r);
      for (int j = 0; j < w.num_joints(); ++j) {
        const double n = r.position_rad[j] / res;
        EXPECT_NEAR(n, std::round(n), 1e-6);
        const double err = std::abs(r.position_rad[j] - w.joint_position(j));
        EXPECT_LE(err, 0.5 * res * (1.0 + 1e-9));
        max_err = std::max(max_err, err);
      }
    }
    if (counts == (int64_t{1} << 10)) {
      EXPECT_GT(max_err, 0.1 * res);  // the quantization is visible
    }
  }
}

TEST_F(StandingHrp4, ServoStepFollowsTheClosedFormAndSaturatesAtTheEffortLimit) {
  ASSERT_EQ(world.step(500), sim::Status::kOk);
  const int elbow = world.joint_index("R_ELBOW_P");
  const double gain = world.config().servo.gain_per_s, dt = world.time_step();
  std::vector<double> cmd = q0;
  // gain * step well below the velocity limit, and the first step's acceleration within the
  // effort limit: the servo is in its linear regime.
  const double step = 0.005;
  cmd[elbow] += step;
  ASSERT_EQ(world.set_joint_commands(cmd), sim::Status::kOk);
  const double e0 = cmd[elbow] - world.joint_position(elbow);
  for (int n = 1; n <= 100; ++n) {
    ASSERT_EQ(world.step(1), sim::Status::kOk);
    // Velocity-level servo: e_n = (1 - gain dt)^n e_0.
    const double expected = std::pow(1.0 - gain * dt, n) * e0;
    EXPECT_NEAR(cmd[elbow] - world.joint_position(elbow), expected, 0.02 * std::abs(e0) + 1e-6)
        << "n = " << n;
  }
  EXPECT_LT(std::abs(cmd[elbow] - world.joint_position(elbow)), 1e-4);  // settled in 0.1 s

  // Far command without the velocity clamp: the drive saturates at the URDF effort.
  sim::SceneConfig c = hrp4_config();
  c.servo.clamp_to_velocity_limit = false;
  sim::PhysicsWorld w;
  ASSERT_EQ(w.create(c), sim::Status::kOk);
  ASSERT_EQ(w.reset(q0), sim::Status::kOk);
  ASSERT_EQ(w.step(200), sim::Status::kOk);
  std::vector<double> far = q0;
  far[elbow] -= 1.0;
  ASSERT_EQ(w.set_joint_commands(far), sim::Status::kOk);
  ASSERT_EQ(w.step(1), sim::Status::kOk);
  EXPECT_NEAR(w.joint_torque(elbow), -w.joint_effort_limit(elbow),
              1e-4 * w.joint_effort_limit(elbow));
  EXPECT_DOUBLE_EQ(w.joint_effort_limit(elbow), 40.0);
  // With the clamp (default) the same command never exceeds the velocity limit.
  ASSERT_EQ(world.set_joint_commands(far), sim::Status::kOk);
  double max_rate = 0.0;
  for (int n = 0; n < 200; ++n) {
    ASSERT_EQ(world.step(1), sim::Status::kOk);
    max_rate = std::max(max_rate, std::abs(world.joint_velocity(elbow)));
  }
  EXPECT_LE(max_rate, world.joint_velocity_limit(elbow) * (1.0 + 1e-6));
  EXPECT_GT(max_rate, 0.99 * world.joint_velocity_limit(elbow));
}

// A scripted run: arm waving, a push on the box.
void scripted_run(sim::PhysicsWorld& w, const std::vector<double>& q0, int steps) {
  std::vector<double> cmd = q0;
  const int sp = w.joint_index("L_SHOULDER_P");
  for (int k = 0; k < steps; ++k) {
    cmd[sp] = q0[sp] - 0.4 * std::sin(2.0 * M_PI * 0.5 * k * 1e-3);
    ASSERT_EQ(w.set_joint_commands(cmd), sim::Status::kOk);
    ASSERT_EQ(w.set_box_force(Eigen::Vector3d(k > 1000 ? 35.0 : 0.0, 0, 0)), sim::Status::kOk);
    ASSERT_EQ(w.step(1), sim::Status::kOk);
  }
}

// The servo-state shortcut against the plain LCP (every servo a bounded row, ODE's pivoting
// finds the states): the same scripted runs, compared step by step. Rigid servos standing on
// flat feet, so the motion is well-posed and the two may differ by rounding only.
struct Discrepancy {
  double joint_rad = 0.0, torque_Nm = 0.0, ft_rel = 0.0, base_m = 0.0;  // max differences
  double min_elbow_torque_Nm = 0.0;                                     // predicted run
  int plain_bounded_rows = 0, fast_bounded_rows = 0;                    // at the end
};

// wave: the left shoulder swings; step_at >= 0: the right elbow is commanded 1 rad away then
// back 1 s later (it saturates at its effort limit).
Discrepancy run_both(bool wave, int step_at, int steps) {
  sim::SceneConfig c = hrp4_config();
  c.predict_servo_states = false;
  sim::PhysicsWorld plain;
  EXPECT_EQ(plain.create(c), sim::Status::kOk);
  c.predict_servo_states = true;
  sim::PhysicsWorld fast;
  EXPECT_EQ(fast.create(c), sim::Status::kOk);
  const std::vector<double> q0 = half_sitting(plain);
  EXPECT_EQ(plain.reset(q0), sim::Status::kOk);
  EXPECT_EQ(fast.reset(q0), sim::Status::kOk);
  std::vector<double> cmd = q0;
  const int sp = plain.joint_index("L_SHOULDER_P"), elbow = plain.joint_index("R_ELBOW_P");
  Discrepancy d;
  sim::SensorReadings ra, rb;
  for (int k = 0; k < steps; ++k) {
    if (wave) cmd[sp] = q0[sp] - 0.4 * std::sin(2.0 * M_PI * 0.5 * k * 1e-3);
    if (k == step_at) cmd[elbow] = q0[elbow] - 1.0;
    if (k == step_at + 1000) cmd[elbow] = q0[elbow];
    EXPECT_EQ(plain.set_joint_commands(cmd), sim::Status::kOk);
    EXPECT_EQ(fast.set_joint_commands(cmd), sim::Status::kOk);
    EXPECT_EQ(plain.step(1), sim::Status::kOk);
    EXPECT_EQ(fast.step(1), sim::Status::kOk);
    plain.read_sensors(ra);
    fast.read_sensors(rb);
    for (int j = 0; j < plain.num_joints(); ++j) {
      d.joint_rad = std::max(d.joint_rad, std::abs(ra.position_rad[j] - rb.position_rad[j]));
      d.torque_Nm = std::max(d.torque_Nm, std::abs(ra.torque_Nm[j] - rb.torque_Nm[j]));
    }
    for (int i = 0; i < ra.num_ft; ++i)
      d.ft_rel = std::max(d.ft_rel, (ra.ft[i].force_N - rb.ft[i].force_N).norm() /
                                        std::max(1.0, ra.ft[i].force_N.norm()));
    d.base_m = std::max(d.base_m,
                        (plain.base_pose().translation() - fast.base_pose().translation()).norm());
    d.min_elbow_torque_Nm = std::min(d.min_elbow_torque_Nm, fast.joint_torque(elbow));
  }
  d.plain_bounded_rows = plain.bounded_constraint_rows();
  d.fast_bounded_rows = fast.bounded_constraint_rows();
  EXPECT_EQ(plain.solver_redo_count(), 0);
  EXPECT_LT(fast.solver_redo_count(), steps / 20);
  return d;
}

TEST(ServoStatePrediction, MatchesThePlainLcpWhileWavingAnArm) {
  const Discrepancy d = run_both(true, -1, 2000);
  // Same encoder counts (2^18 per revolution: 2.4e-5 rad); torques and FT readings to
  // rounding (the feet's load split is only fixed by ODE's tiny global CFM: 0.1 % of it).
  EXPECT_LT(d.joint_rad, 1e-9);
  EXPECT_LT(d.base_m, 1e-9);
  EXPECT_LT(d.torque_Nm, 0.2);
  EXPECT_LT(d.ft_rel, 2e-3);
  // The shortcut was taken: the servos' rows left the LCP's pivoting (only contact rows stay).
  EXPECT_LT(d.fast_bounded_rows, d.plain_bounded_rows);
  std::printf(
      "prediction vs plain, arm wave: |dq| %.3g rad, |dtau| %.3g N m, FT rel %.3g; "
      "bounded rows %d vs %d\n",
      d.joint_rad, d.torque_Nm, d.ft_rel, d.fast_bounded_rows, d.plain_bounded_rows);
}

TEST(ServoStatePrediction, MatchesThePlainLcpThroughASaturation) {
  // The elbow saturates at its effort limit (an explicit torque in the predicted formulation)
  // while it swings, and comes back inside it.
  const Discrepancy d = run_both(false, 500, 2000);
  EXPECT_LE(d.min_elbow_torque_Nm, -40.0 * (1.0 - 1e-9));  // R_ELBOW_P effort
  EXPECT_LT(d.joint_rad, 1e-9);
  EXPECT_LT(d.torque_Nm, 0.2);
  EXPECT_LT(d.ft_rel, 2e-3);
  std::printf("prediction vs plain, saturation: |dq| %.3g rad, |dtau| %.3g N m, FT rel %.3g\n",
              d.joint_rad, d.torque_Nm, d.ft_rel);
}

TEST(ServoStatePrediction, MatchesThePlainLcpWithCompliantServosStanding) {
  // Finite stiffness (the firmware's K = 100): loaded joints stand at their torque bound.
  sim::SceneConfig c = hrp4_config();
  c.servo.stiffness_per_effort_per_rad = 100.0;
  sim::SceneConfig still = c;
  sim::PhysicsWorld plain, fast;
  still.predict_servo_states = false;
  ASSERT_EQ(plain.create(still), sim::Status::kOk);
  ASSERT_EQ(fast.create(c), sim::Status::kOk);
  const std::vector<double> q0 = half_sitting(plain);
  ASSERT_EQ(plain.reset(q0), sim::Status::kOk);
  ASSERT_EQ(fast.reset(q0), sim::Status::kOk);
  ASSERT_EQ(plain.step(2000), sim::Status::kOk);
  ASSERT_EQ(fast.step(2000), sim::Status::kOk);
  for (int j = 0; j < plain.num_joints(); ++j) {
    EXPECT_NEAR(plain.joint_position(j), fast.joint_position(j), 1e-8) << plain.joint_name(j);
    EXPECT_NEAR(plain.joint_torque(j), fast.joint_torque(j), 0.2) << plain.joint_name(j);
  }
  for (int i = 0; i < plain.num_ft_sensors(); ++i) {
    const sim::FtReading a = plain.ft_true(i), b = fast.ft_true(i);
    EXPECT_LT((a.force_N - b.force_N).norm(), 2e-3 * std::max(1.0, a.force_N.norm())) << i;
  }
  EXPECT_LT(fast.bounded_constraint_rows(), plain.bounded_constraint_rows());
}

// Newton-Euler of the feet: with the soles flat, the two ankle readings (world axes) add up to
// the floor's force on the robot minus the feet's weight, also while an arm swings. What is
// left is the feet's own momentum (they bounce by micrometres on the soft contacts: ~2 N at
// the worst instant, the same with the former split-body model).
TEST_F(StandingHrp4, AnkleSensorsCarryTheFloorForceMinusTheFeetWeight) {
  std::vector<double> cmd = q0;
  const int sp = world.joint_index("R_SHOULDER_P");
  const int rf = world.ft_index("R_ANKLE_FT"), lf = world.ft_index("L_ANKLE_FT");
  const double feet_weight_N = (world.ft_child_mass(rf) + world.ft_child_mass(lf)) * kG;
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    cmd[sp] = q0[sp] - 0.4 * std::sin(2.0 * M_PI * 0.25 * k * 1e-3);  // feet stay flat
    ASSERT_EQ(world.set_joint_commands(cmd), sim::Status::kOk);
    ASSERT_EQ(world.step(1), sim::Status::kOk);
    if (k < 100) continue;  // settling on the soft contacts
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int i : {rf, lf}) {
      const sim::Isometry3 s =
          world.frame_pose(world.frame_index(i == rf ? "R_ANKLE_FT" : "L_ANKLE_FT"));
      sum += s.linear() * world.ft_true(i).force_N;
    }
    const Eigen::Vector3d expected =
        world.contact_force(sim::ContactPair::kRobotFloor) - Eigen::Vector3d(0, 0, feet_weight_N);
    worst = std::max(worst, (sum - expected).norm());
  }
  EXPECT_LT(worst, 0.01 * world.robot_mass() * kG);  // the feet weigh 3 % of it
  std::printf("ankle FT sum vs floor force - feet weight: max |error| %.3g N\n", worst);
}

// The anti-alias window: a world whose FT sensors average 5 substeps reads the mean of the
// last 5 substeps' readings of the same world without a window (the physics is the same, bit for
// bit: the readings do not act on it), here under a command stepped every 5 ms, as the control
// loop sends it, whose palm and feet forces swing within each period.
TEST(FtAverage, ReadingIsTheMeanOfTheLastSubstepsReadings) {
  sim::SceneConfig c = hrp4_config();
  sim::PhysicsWorld plain, averaged;
  ASSERT_EQ(plain.create(c), sim::Status::kOk);
  c.sensors.ft_average_substeps = 5;
  ASSERT_EQ(averaged.create(c), sim::Status::kOk);
  const std::vector<double> q0 = half_sitting(plain);
  ASSERT_EQ(plain.reset(q0), sim::Status::kOk);
  ASSERT_EQ(averaged.reset(q0), sim::Status::kOk);
  std::vector<double> cmd = q0;
  const int sp = plain.joint_index("R_SHOULDER_P");
  const int n = plain.num_ft_sensors();
  std::vector<std::vector<sim::FtReading>> history;  // per substep, per sensor (plain world)
  double worst = 0.0, swing = 0.0;
  for (int k = 0; k < 1000; ++k) {
    if (k % 5 == 0) cmd[sp] = q0[sp] - 0.4 * std::sin(2.0 * M_PI * 1.0 * k * 1e-3);
    ASSERT_EQ(plain.set_joint_commands(cmd), sim::Status::kOk);
    ASSERT_EQ(averaged.set_joint_commands(cmd), sim::Status::kOk);
    ASSERT_EQ(plain.step(1), sim::Status::kOk);
    ASSERT_EQ(averaged.step(1), sim::Status::kOk);
    history.emplace_back();
    for (int i = 0; i < n; ++i) history.back().push_back(plain.ft_true(i));
    const int window = std::min(5, k + 1);  // fewer right after reset()
    for (int i = 0; i < n; ++i) {
      Eigen::Vector3d f = Eigen::Vector3d::Zero(), t = Eigen::Vector3d::Zero();
      for (int m = 0; m < window; ++m) {
        f += history[history.size() - 1 - m][i].force_N;
        t += history[history.size() - 1 - m][i].torque_Nm;
      }
      const sim::FtReading r = averaged.ft_true(i);
      worst = std::max({worst, (r.force_N - f / window).norm(), (r.torque_Nm - t / window).norm()});
      if (k >= 5)
        swing = std::max(
            swing, (history.back()[i].force_N - history[history.size() - 2][i].force_N).norm());
    }
    sim::SensorReadings readings;
    averaged.read_sensors(readings);  // the HAL's reading is the averaged one
    for (int i = 0; i < n; ++i)
      ASSERT_EQ(readings.ft[i].force_N, averaged.ft_true(i).force_N) << k << " " << i;
  }
  EXPECT_EQ(plain.joint_position(sp), averaged.joint_position(sp));  // same physics
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(swing, 1.0);  // the substep readings do swing: the window has something to average
  std::printf("largest substep-to-substep FT swing %.3g N; mean vs window %.3g\n", swing, worst);
}

TEST(Determinism, SameCommandsGiveBitIdenticalStates) {
  sim::SceneConfig c = hrp4_config();
  c.sensors.encoder_noise_rad = 1e-4;
  c.sensors.ft_force_noise_N = 0.5;
  sim::PhysicsWorld a, b;
  ASSERT_EQ(a.create(c), sim::Status::kOk);
  ASSERT_EQ(b.create(c), sim::Status::kOk);
  const std::vector<double> q0 = half_sitting(a);
  ASSERT_EQ(a.reset(q0), sim::Status::kOk);
  ASSERT_EQ(b.reset(q0), sim::Status::kOk);
  scripted_run(a, q0, 2000);
  scripted_run(b, q0, 2000);
  std::vector<double> sa, sb;
  a.state_vector(sa);
  b.state_vector(sb);
  ASSERT_EQ(sa.size(), sb.size());
  EXPECT_EQ(std::memcmp(sa.data(), sb.data(), sa.size() * sizeof(double)), 0);
  sim::SensorReadings ra, rb;
  a.read_sensors(ra);
  b.read_sensors(rb);
  EXPECT_EQ(std::memcmp(ra.position_rad.data(), rb.position_rad.data(), sizeof(ra.position_rad)),
            0);
  EXPECT_EQ(std::memcmp(&ra.ft[0], &rb.ft[0], sizeof(sim::FtReading)), 0);
  // The box was pushed (35 N > mu m g): the run did something.
  EXPECT_GT(a.box_pose().translation().x(), 0.55 + 1e-3);
  // reset() restarts the same run.
  ASSERT_EQ(a.reset(q0), sim::Status::kOk);
  scripted_run(a, q0, 2000);
  std::vector<double> sa2;
  a.state_vector(sa2);
  EXPECT_EQ(std::memcmp(sa.data(), sa2.data(), sa.size() * sizeof(double)), 0);
}

TEST_F(StandingHrp4, OdeErrorsAndNonFiniteInputsGiveStatusesNotAborts) {
  std::vector<double> cmd = q0;
  cmd[3] = std::nan("");
  EXPECT_EQ(world.set_joint_commands(cmd), sim::Status::kInvalidArgument);
  EXPECT_EQ(
      world.set_external_force(0, 0, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, std::nan(""), 0)),
      sim::Status::kInvalidArgument);
  EXPECT_EQ(world.step(10), sim::Status::kOk);  // the rejected command changed nothing
  // ODE's own error path (dError): recorded, world faulted, process alive.
  world.debug_raise_ode_error();
  EXPECT_EQ(world.status(), sim::Status::kFault);
  EXPECT_EQ(world.step(1), sim::Status::kFault);
  EXPECT_NE(std::strstr(world.fault_message(), "ODE error"), nullptr) << world.fault_message();
  // reset() rebuilds the world and runs again.
  ASSERT_EQ(world.reset(q0), sim::Status::kOk);
  EXPECT_EQ(world.step(100), sim::Status::kOk);
  // A non-finite state (e.g. from a NaN force inside ODE) is caught before it spreads.
  world.debug_set_nan_velocity();
  EXPECT_EQ(world.step(1), sim::Status::kFault);
  EXPECT_EQ(world.step(1), sim::Status::kFault);
  ASSERT_EQ(world.reset(q0), sim::Status::kOk);
  EXPECT_EQ(world.step(10), sim::Status::kOk);
}

TEST_F(StandingHrp4, StepDoesNotAllocate) {
  sim::SensorReadings r;
  std::vector<double> cmd = q0;
  const int palm = world.frame_index("R_PALM");
  balance::test::AllocationGuard guard;
  for (int k = 0; k < 2000; ++k) {
    cmd[world.joint_index("R_SHOULDER_P")] = q0[16] - 0.3 * std::sin(k * 1e-3);
    // A step the elbow servo cannot follow: its state changes, a substep is redone.
    if (k == 1000) cmd[world.joint_index("R_ELBOW_P")] -= 0.5;
    (void)world.set_joint_commands(cmd);
    (void)world.set_external_force(0, palm, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, -5));
    (void)world.set_box_force(Eigen::Vector3d(k > 500 ? 40.0 : 0.0, 0, 0));
    if (world.step(1) != sim::Status::kOk) break;
    world.read_sensors(r);
  }
  guard.release();
  EXPECT_EQ(world.status(), sim::Status::kOk);
  EXPECT_EQ(guard.count(), 0u) << guard.report();
  EXPECT_GT(world.solver_redo_count(), 0);  // the redo path ran inside the guard
  // The hook does see ODE's allocations (libode's malloc / new resolve to the counted ones):
  // building a world allocates.
  if (balance::test::malloc_is_counted()) {
    sim::PhysicsWorld other;
    balance::test::AllocationGuard create_guard;
    ASSERT_EQ(other.create(hrp4_config()), sim::Status::kOk);
    create_guard.release();
    EXPECT_GT(create_guard.count(), 100u);
  }
}

TEST(Config, RejectsBadDescriptionsAndMissingFrames) {
  sim::PhysicsWorld w;
  sim::SceneConfig c = hrp4_config();
  c.robot.joints[3].child_link = static_cast<int>(c.robot.links.size());  // out of range
  EXPECT_EQ(w.create(c), sim::Status::kBadDescription);
  c = hrp4_config();
  c.robot.joints[3].child_link = c.robot.joints[2].child_link;  // a link with two parents
  EXPECT_EQ(w.create(c), sim::Status::kBadDescription);
  c = hrp4_config();
  c.ft_sensor_frames.push_back("NO_SUCH_FRAME");
  EXPECT_EQ(w.create(c), sim::Status::kBadConfig);
  c = hrp4_config();
  c.imu_frame = "NO_IMU";
  EXPECT_EQ(w.create(c), sim::Status::kBadConfig);
  c = hrp4_config();
  c.servo.gain_per_s = 5000.0;  // gain * dt >= 2: the discrete servo would diverge
  EXPECT_EQ(w.create(c), sim::Status::kBadConfig);
  for (int window : {0, sim::kMaxFtAverageSubsteps + 1}) {
    c = hrp4_config();
    c.sensors.ft_average_substeps = window;
    EXPECT_EQ(w.create(c), sim::Status::kBadConfig) << window;
  }
  c = hrp4_config();
  ASSERT_EQ(w.create(c), sim::Status::kOk);
  EXPECT_EQ(w.step(1), sim::Status::kNotReady);
  EXPECT_EQ(w.reset(std::vector<double>(3, 0.0)), sim::Status::kInvalidArgument);
}

}  // namespace
