// Oracle set-up check (no code under test): the test's two independent converters agree with
// each other. MuJoCo's forward dynamics (free base, zero velocity, random joint torques) equal
// the accelerations of the ODE world after one dWorldStep.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "mujoco_oracle.hpp"
#include "ode_oracle.hpp"
#include "urdf_tree.hpp"

namespace {

using Eigen::VectorXd;

const auto* const g_env = ::testing::AddGlobalTestEnvironment(new oracle::OdeEnvironment);

double cross_check(const std::string& urdf, int n_poses, uint64_t seed) {
  const oracle::UrdfTree tree = oracle::parse_urdf_string(urdf);
  oracle::MujocoModel mj(oracle::urdf_to_mjcf(tree));
  const int n = static_cast<int>(tree.movable_joints.size());
  std::vector<int> dof, qadr;
  for (int tj : tree.movable_joints) {
    const int id = mj_name2id(mj.m, mjOBJ_JOINT, tree.joints[static_cast<size_t>(tj)].name.c_str());
    dof.push_back(mj.m->jnt_dofadr[id]);
    qadr.push_back(mj.m->jnt_qposadr[id]);
  }
  oracle::Rng rng(seed);
  double worst = 0.0;
  for (int k = 0; k < n_poses; ++k) {
    const Eigen::Quaterniond qb = rng.unit_quaternion();
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.linear() = qb.toRotationMatrix();
    base.translation() = Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(0, 1));
    std::vector<double> q(tree.joints.size(), 0.0), tau(static_cast<size_t>(n));
    mju_zero(mj.d->qpos, mj.m->nq);
    mju_zero(mj.d->qvel, mj.m->nv);
    mju_zero(mj.d->qfrc_applied, mj.m->nv);
    for (int i = 0; i < 3; ++i) mj.d->qpos[i] = base.translation()[i];
    mj.d->qpos[3] = qb.w();
    mj.d->qpos[4] = qb.x();
    mj.d->qpos[5] = qb.y();
    mj.d->qpos[6] = qb.z();
    for (int j = 0; j < n; ++j) {
      const size_t tj = static_cast<size_t>(tree.movable_joints[static_cast<size_t>(j)]);
      q[tj] = oracle::random_joint_position(tree.joints[tj], rng);
      tau[static_cast<size_t>(j)] = rng.uniform(-5.0, 5.0);
      mj.d->qpos[qadr[static_cast<size_t>(j)]] = q[tj];
      mj.d->qfrc_applied[dof[static_cast<size_t>(j)]] = tau[static_cast<size_t>(j)];
    }
    mj_forward(mj.m, mj.d);
    VectorXd ref(6 + n);  // our layout: base linear (base axes), angular (base axes), joints
    ref.head<3>() =
        base.linear().transpose() * Eigen::Vector3d(mj.d->qacc[0], mj.d->qacc[1], mj.d->qacc[2]);
    ref.segment<3>(3) = Eigen::Vector3d(mj.d->qacc[3], mj.d->qacc[4], mj.d->qacc[5]);
    for (int j = 0; j < n; ++j) ref[6 + j] = mj.d->qacc[dof[static_cast<size_t>(j)]];

    oracle::OdeRobot robot(tree, base, q, false);
    for (int j = 0; j < n; ++j)
      robot.add_joint_torque(tree.movable_joints[static_cast<size_t>(j)],
                             tau[static_cast<size_t>(j)]);
    robot.step(1e-3);
    VectorXd ode(6 + n);
    ode.head<6>() = robot.base_acceleration();
    for (int j = 0; j < n; ++j)
      ode[6 + j] = robot.joint_acceleration(tree.movable_joints[static_cast<size_t>(j)]);
    const double err = (ode - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff();
    EXPECT_LE(err, 1e-9) << "pose " << k << "\nmujoco " << ref.transpose() << "\node    "
                         << ode.transpose();
    worst = std::max(worst, err);
  }
  return worst;
}

TEST(OracleCrossCheck, MujocoAndOdeAgreeOnRandomModels) {
  for (uint64_t seed : {101u, 202u, 303u}) {
    const double e = cross_check(oracle::random_urdf(seed, 12), 10, seed);
    std::printf("[oracle cross] random %llu: max rel diff MuJoCo vs ODE qdd %.2e\n",
                static_cast<unsigned long long>(seed), e);
  }
}

TEST(OracleCrossCheck, MujocoAndOdeAgreeOnSharedModels) {
  const std::string shared = BALANCE_SHARED_DIR;
  for (const char* rel : {"/models/jvrc1/jvrc1.urdf", "/models/hrp4c/HRP4Cmain.urdf"}) {
    const std::string path = shared + rel;
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared models absent: " << path;
    const double e =
        cross_check(oracle::repair_invalid_inertias(oracle::read_text_file(path), nullptr), 10, 5);
    std::printf("[oracle cross] %s: max rel diff MuJoCo vs ODE qdd %.2e\n", rel, e);
  }
}

}  // namespace
