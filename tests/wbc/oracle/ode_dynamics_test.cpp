// Oracle: our gravity torques and mass matrix against the Open Dynamics Engine, on worlds the
// test builds from the URDF itself (one ODE body per moving body with the fixed links merged
// in; ODE bodies sit at their CoM with the inertia about it in body axes).
//
//  * Holding: base welded to the world, zero velocity, our g(q) (joint rows) applied as joint
//    torques: one dWorldStep must leave every body at rest (accelerations < 1e-9 of the
//    free-fall ones without the torques).
//  * Forward dynamics: base free, zero velocity, random joint torques tau: ODE's accelerations
//    after one step equal qdd = M^-1 (S^T tau - g) from our M and g.
// At zero velocity ODE's semi-implicit step gives v1 = dt * a(q0) exactly (no velocity
// terms), so the accelerations are the velocities after one step divided by dt.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "ode_oracle.hpp"
#include "urdf_tree.hpp"
#include "wbc/dynamics.hpp"
#include "wbc/model.hpp"
#include "wbc/urdf_loader.hpp"

namespace {

using Eigen::Vector3d;
using Eigen::VectorXd;

const auto* const g_env = ::testing::AddGlobalTestEnvironment(new oracle::OdeEnvironment);

const std::string kShared = BALANCE_SHARED_DIR;
const std::string kModels = WBC_MODELS_DIR;

struct Loaded {
  oracle::UrdfTree tree;
  std::unique_ptr<wbc::Model> model = std::make_unique<wbc::Model>();
  std::unique_ptr<wbc::Data> data = std::make_unique<wbc::Data>();
  std::vector<int> tree_joint;  // our joint -> tree joint (by name)
};

Loaded load(const std::string& urdf) {
  Loaded l;
  l.tree = oracle::parse_urdf_string(urdf);
  wbc::UrdfError err;
  const wbc::UrdfStatus s = wbc::load_urdf_string(urdf.c_str(), *l.model, &err);
  EXPECT_EQ(s, wbc::UrdfStatus::kOk) << wbc::to_string(s) << ": " << err.message;
  if (s != wbc::UrdfStatus::kOk) return l;
  wbc::init_data(*l.model, *l.data);
  for (int j = 0; j < l.model->n_joints; ++j) {
    l.tree_joint.push_back(
        l.tree.joint_index.at(l.model->joint_names[static_cast<size_t>(j)].c_str()));
  }
  return l;
}

struct Pose {
  wbc::Configuration q;
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  std::vector<double> tree_q;
};

Pose random_pose(const Loaded& l, oracle::Rng& rng) {
  Pose p;
  p.q = wbc::neutral_configuration(*l.model);
  p.q.base_position_m = Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(0, 1));
  p.q.base_orientation = rng.unit_quaternion();
  p.base.linear() = p.q.base_orientation.toRotationMatrix();
  p.base.translation() = p.q.base_position_m;
  p.tree_q.assign(l.tree.joints.size(), 0.0);
  for (int j = 0; j < l.model->n_joints; ++j) {
    const int tj = l.tree_joint[static_cast<size_t>(j)];
    const double x = oracle::random_joint_position(l.tree.joints[static_cast<size_t>(tj)], rng);
    p.q.joint_positions[j] = x;
    p.tree_q[static_cast<size_t>(tj)] = x;
  }
  return p;
}

std::string model_text(const std::string& path) {
  return oracle::repair_invalid_inertias(oracle::read_text_file(path), nullptr);
}

constexpr double kDt = 1e-3;
// ODE's dWorldStep solves the joint constraints by a dense factorisation (ERP = CFM = 0):
// agreement is ~1e-11 on the humanoids (finger links make the system stiff), 1e-14 on small
// models; a convention slip gives > 1e-3.
constexpr double kTol = 1e-9;

// Fixed base: g(q) holds the pose.
void check_holding(const char* name, const std::string& urdf, int n_poses, uint64_t seed) {
  const auto t0 = std::chrono::steady_clock::now();
  Loaded l = load(urdf);
  ASSERT_GT(l.model->n_joints, 0);
  oracle::Rng rng(seed);
  double worst_ratio = 0.0, worst_joint = 0.0, min_free = 1e300;
  const int messages_before = oracle::g_ode_messages;
  for (int k = 0; k < n_poses; ++k) {
    const Pose p = random_pose(l, rng);
    wbc::VectorV v = wbc::VectorV::Zero(l.model->nv());
    ASSERT_EQ(wbc::forward_kinematics(*l.model, *l.data, p.q, v), wbc::DynamicsStatus::kOk);
    wbc::compute_nonlinear_effects(*l.model, *l.data);
    const wbc::VectorV g = l.data->gravity_torques;
    ASSERT_EQ(g.size(), l.model->nv());

    oracle::OdeRobot free_fall(l.tree, p.base, p.tree_q, true);
    free_fall.step(kDt);
    double free_max = 0.0;
    for (int tj : l.tree_joint)
      free_max = std::max(free_max, std::abs(free_fall.joint_acceleration(tj)));

    oracle::OdeRobot held(l.tree, p.base, p.tree_q, true);
    for (int j = 0; j < l.model->n_joints; ++j) {
      held.add_joint_torque(l.tree_joint[static_cast<size_t>(j)], g[6 + j]);
    }
    held.step(kDt);
    double joint_max = 0.0;
    for (int tj : l.tree_joint)
      joint_max = std::max(joint_max, std::abs(held.joint_acceleration(tj)));
    const double body_max = held.max_body_acceleration();
    const double ratio = std::max(joint_max, body_max) / free_max;
    EXPECT_LE(ratio, kTol) << name << " pose " << k << ": held joint acc " << joint_max
                           << ", body acc " << body_max << ", free-fall joint acc " << free_max;
    worst_ratio = std::max(worst_ratio, ratio);
    worst_joint = std::max(worst_joint, joint_max);
    min_free = std::min(min_free, free_max);
  }
  EXPECT_EQ(oracle::g_ode_messages, messages_before) << "ODE printed messages";
  std::printf(
      "[oracle ode] %s holding: %d poses, %.2f s; max held acc / free-fall acc %.2e (held joint "
      "acc <= %.2e rad/s^2, free-fall max joint acc >= %.2f rad/s^2)\n",
      name, n_poses, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
      worst_ratio, worst_joint, min_free);
}

// Free base: ODE's accelerations under random torques vs M^-1 (S^T tau - g).
void check_forward_dynamics(const char* name, const std::string& urdf, int n_poses, uint64_t seed) {
  const auto t0 = std::chrono::steady_clock::now();
  Loaded l = load(urdf);
  ASSERT_GT(l.model->n_joints, 0);
  const int nv = l.model->nv();
  oracle::Rng rng(seed);
  double worst = 0.0;
  const int messages_before = oracle::g_ode_messages;
  for (int k = 0; k < n_poses; ++k) {
    const Pose p = random_pose(l, rng);
    wbc::VectorV v = wbc::VectorV::Zero(nv);
    ASSERT_EQ(wbc::forward_kinematics(*l.model, *l.data, p.q, v), wbc::DynamicsStatus::kOk);
    wbc::compute_mass_matrix(*l.model, *l.data);
    wbc::compute_nonlinear_effects(*l.model, *l.data);
    VectorXd tau = VectorXd::Zero(nv);
    for (int j = 0; j < l.model->n_joints; ++j) tau[6 + j] = rng.uniform(-5.0, 5.0);
    const Eigen::MatrixXd m = l.data->mass_matrix;
    const VectorXd rhs = tau - VectorXd(l.data->gravity_torques);
    const VectorXd qdd = m.ldlt().solve(rhs);

    oracle::OdeRobot robot(l.tree, p.base, p.tree_q, false);
    for (int j = 0; j < l.model->n_joints; ++j)
      robot.add_joint_torque(l.tree_joint[static_cast<size_t>(j)], tau[6 + j]);
    robot.step(kDt);
    VectorXd ode(nv);
    ode.head<6>() = robot.base_acceleration();
    for (int j = 0; j < l.model->n_joints; ++j)
      ode[6 + j] = robot.joint_acceleration(l.tree_joint[static_cast<size_t>(j)]);
    const double err = (qdd - ode).cwiseAbs().maxCoeff() / ode.cwiseAbs().maxCoeff();
    EXPECT_LE(err, kTol) << name << " pose " << k << "\nours " << qdd.transpose() << "\node  "
                         << ode.transpose();
    worst = std::max(worst, err);
  }
  EXPECT_EQ(oracle::g_ode_messages, messages_before) << "ODE printed messages";
  std::printf("[oracle ode] %s forward dynamics: %d poses, %.2f s; max rel err of qdd %.2e\n", name,
              n_poses, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
              worst);
}

TEST(OdeOracle, Hrp4Holding) {
  const std::string path = kModels + "/hrp4/hrp4.urdf";
  ASSERT_TRUE(std::filesystem::exists(path)) << "our HRP-4 model is missing: " << path;
  check_holding("HRP-4", model_text(path), 25, 41);
}

TEST(OdeOracle, Hrp4ForwardDynamics) {
  const std::string path = kModels + "/hrp4/hrp4.urdf";
  ASSERT_TRUE(std::filesystem::exists(path)) << "our HRP-4 model is missing: " << path;
  check_forward_dynamics("HRP-4", model_text(path), 25, 42);
}

TEST(OdeOracle, Jvrc1Holding) {
  const std::string path = kShared + "/models/jvrc1/jvrc1.urdf";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared models absent: " << path;
  check_holding("JVRC-1", model_text(path), 25, 43);
}

TEST(OdeOracle, Jvrc1ForwardDynamics) {
  const std::string path = kShared + "/models/jvrc1/jvrc1.urdf";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared models absent: " << path;
  check_forward_dynamics("JVRC-1", model_text(path), 25, 44);
}

TEST(OdeOracle, Hrp4cHoldingAndForwardDynamics) {
  const std::string path = kShared + "/models/hrp4c/HRP4Cmain.urdf";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared models absent: " << path;
  check_holding("HRP-4C", model_text(path), 20, 45);
  check_forward_dynamics("HRP-4C", model_text(path), 20, 46);
}

// Rotated origins and inertials, oblique axes, a prismatic joint, merged fixed links.
TEST(OdeOracle, RandomSyntheticModels) {
  for (uint64_t seed : {101u, 202u, 303u}) {
    const std::string urdf = oracle::random_urdf(seed, 12);
    check_holding("random synthetic", urdf, 20, seed + 1);
    check_forward_dynamics("random synthetic", urdf, 20, seed + 2);
  }
}

}  // namespace
