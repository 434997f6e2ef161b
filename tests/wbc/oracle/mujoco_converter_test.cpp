// Oracle set-up check (no code under test): the test's URDF -> MJCF converter reproduces
// the test-side forward kinematics and the URDF's total mass in MuJoCo.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "mujoco_oracle.hpp"
#include "urdf_tree.hpp"

namespace {

using Eigen::Vector3d;

Eigen::Matrix3d mj_rotation(const mjData* d, int body) {
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) r(i, k) = d->xmat[9 * body + 3 * i + k];
  }
  return r;
}

// The converter itself (no code under test): MuJoCo's link placements equal the test's own
// forward kinematics, and its total mass the URDF's.
TEST(MujocoConverter, MatchesTestSideKinematicsAndMass) {
  for (uint64_t seed : {11u, 12u}) {
    const oracle::UrdfTree tree = oracle::parse_urdf_string(oracle::random_urdf(seed, 12));
    oracle::MujocoModel mj(oracle::urdf_to_mjcf(tree));
    oracle::Rng rng(seed);
    double total = 0.0;
    for (const auto& l : tree.links) total += l.mass;
    std::vector<double> q(tree.joints.size(), 0.0);
    for (size_t i = 0; i < tree.joints.size(); ++i)
      q[i] = oracle::random_joint_position(tree.joints[i], rng);
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    const Eigen::Quaterniond qb = rng.unit_quaternion();
    base.linear() = qb.toRotationMatrix();
    base.translation() = Vector3d(0.1, -0.2, 0.3);
    mju_zero(mj.d->qpos, mj.m->nq);
    for (int i = 0; i < 3; ++i) mj.d->qpos[i] = base.translation()[i];
    mj.d->qpos[3] = qb.w();
    mj.d->qpos[4] = qb.x();
    mj.d->qpos[5] = qb.y();
    mj.d->qpos[6] = qb.z();
    for (size_t i = 0; i < tree.joints.size(); ++i) {
      if (!tree.joints[i].movable()) continue;
      const int id = mj_name2id(mj.m, mjOBJ_JOINT, tree.joints[i].name.c_str());
      ASSERT_GE(id, 0);
      mj.d->qpos[mj.m->jnt_qposadr[id]] = q[i];
    }
    mj_forward(mj.m, mj.d);
    const auto x = oracle::link_placements(tree, base, q);
    for (size_t l = 0; l < tree.links.size(); ++l) {
      const int b = mj_name2id(mj.m, mjOBJ_BODY, tree.links[l].name.c_str());
      EXPECT_LE((x[l].translation() - Vector3d(mj.d->xpos + 3 * b)).norm(), 1e-12);
      EXPECT_LE((x[l].linear() - mj_rotation(mj.d, b)).norm(), 1e-12);
    }
    EXPECT_NEAR(mj.m->body_subtreemass[1], total, 1e-12);
  }
}

// The real models compile in MuJoCo (massless root and fixed links included) with the URDF's
// total mass.
TEST(MujocoConverter, SharedModelsCompile) {
  const std::string shared = BALANCE_SHARED_DIR;
  for (const char* rel : {"/models/jvrc1/jvrc1.urdf", "/models/hrp4c/HRP4Cmain.urdf"}) {
    const std::string path = shared + rel;
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared models absent: " << path;
    std::vector<std::string> repaired;
    const oracle::UrdfTree tree = oracle::parse_urdf_string(
        oracle::repair_invalid_inertias(oracle::read_text_file(path), &repaired));
    std::printf("%s: %zu invalid inertias repaired\n", rel, repaired.size());
    oracle::MujocoModel mj(oracle::urdf_to_mjcf(tree));
    double total = 0.0;
    for (const auto& l : tree.links) total += l.mass;
    EXPECT_NEAR(mj.m->body_subtreemass[1], total, 1e-12) << path;
    EXPECT_EQ(mj.m->nv, 6 + static_cast<int>(tree.movable_joints.size())) << path;
  }
}

}  // namespace
