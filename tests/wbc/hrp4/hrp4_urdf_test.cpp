// Checks of models/hrp4/hrp4.urdf against liburdfdom's parse (an independent reader) and
// physical invariants: joint order and axes, tree, masses and inertias, limits, dimensions,
// frames, the half-sitting posture and the reachability of the box-pushing hand contacts.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>
#include <set>
#include <string>

#include "hrp4/hrp4.hpp"
#include "urdfdom_chain.hpp"

namespace {

using hrp4_test::deg;
using hrp4_test::JointMap;
using hrp4_test::link_in_root;

class Hrp4Urdf : public ::testing::Test {
 protected:
  void SetUp() override { model_ = hrp4_test::parse_hrp4(); }
  urdf::ModelInterfaceSharedPtr model_;

  [[nodiscard]] std::vector<urdf::JointSharedPtr> movable() const {
    std::vector<urdf::JointSharedPtr> out;
    for (const auto& [name, j] : model_->joints_) {
      if (j->type != urdf::Joint::FIXED) out.push_back(j);
    }
    return out;
  }
  [[nodiscard]] double total_mass() const {
    double m = 0.0;
    for (const auto& [name, l] : model_->links_) {
      if (l->inertial) m += l->inertial->mass;
    }
    return m;
  }
  // World placement of a link in the given posture with the soles on z = 0.
  [[nodiscard]] Eigen::Isometry3d world(const std::string& link, const JointMap& q) const {
    return hrp4_test::base_on_soles(*model_, q) * link_in_root(*model_, link, q);
  }
};

TEST_F(Hrp4Urdf, MovableJointsInTheProductOrderAndNamedAsTheHeader) {
  const auto order =
      hrp4_test::movable_joints_in_file_order(hrp4_test::read_text(hrp4_test::urdf_path()));
  EXPECT_EQ(order, hrp4_test::expected_joint_order());
  ASSERT_EQ(static_cast<int>(order.size()), hrp4::kNumJoints);
  for (int i = 0; i < hrp4::kNumJoints; ++i) {
    EXPECT_EQ(order[i], hrp4::kJointNames[i]) << i;
  }
  EXPECT_EQ(movable().size(), 34u);
  for (const auto& j : movable()) EXPECT_EQ(j->type, urdf::Joint::REVOLUTE) << j->name;
}

TEST_F(Hrp4Urdf, TreeRootedAtBodyWithParentsBeforeChildren) {
  ASSERT_TRUE(model_->getRoot());
  EXPECT_EQ(model_->getRoot()->name, "BODY");
  // Every link but the root has exactly one parent joint (urdfdom builds the tree; a second
  // parent or a cycle would fail its parse), and every link is reachable from the root.
  std::set<std::string> reached;
  std::vector<urdf::LinkConstSharedPtr> stack{model_->getRoot()};
  while (!stack.empty()) {
    auto l = stack.back();
    stack.pop_back();
    EXPECT_TRUE(reached.insert(l->name).second) << l->name;
    for (const auto& c : l->child_links) stack.push_back(c);
  }
  EXPECT_EQ(reached.size(), model_->links_.size());
  // File order: the nearest movable ancestor joint of every movable joint comes earlier.
  const auto order = hrp4_test::expected_joint_order();
  std::map<std::string, int> index;
  for (int i = 0; i < static_cast<int>(order.size()); ++i) index[order[i]] = i;
  for (const auto& j : movable()) {
    EXPECT_EQ(j->child_link_name, j->name + "_LINK");
    urdf::LinkConstSharedPtr p = model_->getLink(j->parent_link_name);
    while (p->parent_joint && p->parent_joint->type == urdf::Joint::FIXED) {
      p = model_->getLink(p->parent_joint->parent_link_name);
    }
    if (p->parent_joint) {
      EXPECT_LT(index.at(p->parent_joint->name), index.at(j->name)) << j->name;
    }
  }
}

TEST_F(Hrp4Urdf, AxesFollowTheJointNames) {
  for (const auto& j : movable()) {
    const Eigen::Vector3d a = hrp4_test::to_eigen(j->axis);
    const std::string& n = j->name;
    Eigen::Vector3d expected;
    if (n.ends_with("_Y") || n.ends_with("_J0")) {
      expected = Eigen::Vector3d::UnitZ();
    } else if (n.ends_with("_R") || n.ends_with("_J1")) {
      expected = Eigen::Vector3d::UnitX();
    } else {
      ASSERT_TRUE(n.ends_with("_P")) << n;
      expected = Eigen::Vector3d::UnitY();
    }
    EXPECT_LT((a - expected).norm(), 1e-12) << n;
    // Joint frames are not rotated: the axes are the BODY axes at the zero pose.
    EXPECT_LT((link_in_root(*model_, j->child_link_name, {}).linear() - Eigen::Matrix3d::Identity())
                  .norm(),
              1e-12)
        << n;
  }
}

TEST_F(Hrp4Urdf, MassAndInertiasArePhysical) {
  const double m = total_mass();
  EXPECT_GT(m, 37.0);
  EXPECT_LT(m, 41.0);
  int with_inertia = 0;
  for (const auto& [name, l] : model_->links_) {
    const bool moving =
        name == "BODY" || (l->parent_joint && l->parent_joint->type != urdf::Joint::FIXED);
    EXPECT_EQ(moving, static_cast<bool>(l->inertial)) << name << " (frames are massless)";
    if (!l->inertial) continue;
    ++with_inertia;
    const urdf::Inertial& in = *l->inertial;
    EXPECT_GT(in.mass, 0.0) << name;
    Eigen::Matrix3d i;
    i << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    const Eigen::Vector3d e = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(i).eigenvalues();
    EXPECT_GT(e.minCoeff(), 0.0) << name;
    // Principal moments of a real body: each at most the sum of the other two.
    EXPECT_LE(e[2], e[0] + e[1] + 1e-12) << name;
    // Radius of gyration below the size of a humanoid segment (catches unit slips).
    EXPECT_LT(std::sqrt(e[2] / in.mass), 0.25) << name;
  }
  EXPECT_EQ(with_inertia, 35);
}

TEST_F(Hrp4Urdf, LeftIsTheMirrorOfRight) {
  for (const auto& j : movable()) {
    if (j->name[0] != 'R') continue;
    std::string left_name = j->name;  // (not "L" + substr: GCC 12 -Wrestrict false positive)
    left_name[0] = 'L';
    const auto l = model_->getJoint(left_name);
    ASSERT_TRUE(l) << left_name;
    const Eigen::Vector3d pr = hrp4_test::to_eigen(j->parent_to_joint_origin_transform.position);
    const Eigen::Vector3d pl = hrp4_test::to_eigen(l->parent_to_joint_origin_transform.position);
    EXPECT_LT((pl - Eigen::Vector3d(pr.x(), -pr.y(), pr.z())).norm(), 1e-12) << j->name;
    // Mirroring in y keeps pitch ranges and flips roll / yaw ranges.
    const bool flips = !hrp4_test::to_eigen(j->axis).isApprox(Eigen::Vector3d::UnitY());
    const double lo = flips ? -j->limits->upper : j->limits->lower;
    const double hi = flips ? -j->limits->lower : j->limits->upper;
    EXPECT_NEAR(l->limits->lower, lo, 1e-9) << j->name;
    EXPECT_NEAR(l->limits->upper, hi, 1e-9) << j->name;
    const auto cr = model_->getLink(j->child_link_name);
    const auto cl = model_->getLink(l->child_link_name);
    EXPECT_EQ(cr->inertial->mass, cl->inertial->mass) << j->name;
    EXPECT_NEAR(cr->inertial->origin.position.y, -cl->inertial->origin.position.y, 1e-12);
  }
}

TEST_F(Hrp4Urdf, LimitsAreConsistentAndContainTheHalfSitting) {
  const JointMap hs = hrp4_test::half_sitting();
  // hrp4::kHalfSitting is the same posture as the brief's.
  EXPECT_EQ(hrp4::kHalfSitting.size(), hs.size());
  for (const auto& e : hrp4::kHalfSitting) EXPECT_NEAR(deg(e.degrees), hs.at(e.joint), 1e-12);
  for (const auto& j : movable()) {
    ASSERT_TRUE(j->limits) << j->name;
    const urdf::JointLimits& lim = *j->limits;
    EXPECT_LT(lim.lower, lim.upper) << j->name;
    EXPECT_GT(lim.velocity, 0.5) << j->name;
    EXPECT_LT(lim.velocity, 30.0) << j->name;
    EXPECT_GT(lim.effort, 1.0) << j->name;
    EXPECT_LE(lim.effort, 200.0) << j->name;
    // A human-like range: below a full turn, at least 30 degrees.
    EXPECT_LT(lim.upper - lim.lower, 2.0 * M_PI) << j->name;
    EXPECT_GT(lim.upper - lim.lower, deg(30)) << j->name;
    const auto it = hs.find(j->name);
    const double q = it == hs.end() ? 0.0 : it->second;
    EXPECT_LE(lim.lower, q) << j->name;
    EXPECT_GE(lim.upper, q) << j->name;
    // The hand joints rest on a stop at 0; everything else has 5 degrees of room.
    if (j->name.find("_HAND_") == std::string::npos) {
      EXPECT_GT(q - lim.lower, deg(5)) << j->name;
      EXPECT_GT(lim.upper - q, deg(5)) << j->name;
    }
  }
}

TEST_F(Hrp4Urdf, ZeroPoseDimensions) {
  const JointMap zero;
  const Eigen::Isometry3d rs = link_in_root(*model_, "R_SOLE", zero);
  const Eigen::Isometry3d ls = link_in_root(*model_, "L_SOLE", zero);
  EXPECT_NEAR(rs.translation().z(), ls.translation().z(), 1e-12);
  const double ground = rs.translation().z();
  auto height = [&](const std::string& link) {
    return link_in_root(*model_, link, zero).translation().z() - ground;
  };
  // Top of the head: highest corner of the head's collision box.
  const auto head = model_->getLink("NECK_P_LINK");
  ASSERT_EQ(head->collision_array.size(), 1u);
  const auto& box = dynamic_cast<const urdf::Box&>(*head->collision_array[0]->geometry);
  const Eigen::Isometry3d head_box = link_in_root(*model_, "NECK_P_LINK", zero) *
                                     hrp4_test::to_eigen(head->collision_array[0]->origin);
  double top = -1.0;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner(((c & 1) ? 0.5 : -0.5) * box.dim.x,
                                 ((c & 2) ? 0.5 : -0.5) * box.dim.y,
                                 ((c & 4) ? 0.5 : -0.5) * box.dim.z);
    top = std::max(top, (head_box * corner).z() - ground);
  }
  EXPECT_NEAR(top, 1.51, 0.01);
  const double ankle = height("R_ANKLE_R_LINK");
  const double knee = height("R_KNEE_P_LINK");
  const double hip = height("R_HIP_P_LINK");
  const double shoulder = height("R_SHOULDER_P_LINK");
  EXPECT_NEAR(ankle, 0.09, 0.01);
  EXPECT_NEAR(knee - ankle, 0.30, 0.02);
  EXPECT_NEAR(hip - knee, 0.30, 0.02);
  EXPECT_GE(shoulder, 1.15);
  EXPECT_LE(shoulder, 1.20);
  const double upper_arm = shoulder - height("R_ELBOW_P_LINK");
  const double forearm = height("R_ELBOW_P_LINK") - height("R_WRIST_R_LINK");
  EXPECT_GE(upper_arm, 0.22);
  EXPECT_LE(upper_arm, 0.26);
  EXPECT_GE(forearm, 0.22);
  EXPECT_LE(forearm, 0.26);
  // Legs straight: the sole is right below the hip line (hip, knee, ankle share x and y).
  EXPECT_NEAR(link_in_root(*model_, "R_ANKLE_R_LINK", zero).translation().y(),
              link_in_root(*model_, "R_HIP_Y_LINK", zero).translation().y(), 1e-12);
}

// The frames of the brief: parents, massless, and the contact frames on the collision faces.
TEST_F(Hrp4Urdf, FramesSitOnTheirBodies) {
  const std::map<std::string, std::string> parent = {{"R_SOLE", "R_ANKLE_R_LINK"},
                                                     {"L_SOLE", "L_ANKLE_R_LINK"},
                                                     {"R_ANKLE_FT", "R_ANKLE_R_LINK"},
                                                     {"L_ANKLE_FT", "L_ANKLE_R_LINK"},
                                                     {"R_WRIST_FT", "R_WRIST_R_LINK"},
                                                     {"L_WRIST_FT", "L_WRIST_R_LINK"},
                                                     {"R_PALM", "R_WRIST_R_LINK"},
                                                     {"L_PALM", "L_WRIST_R_LINK"},
                                                     {"IMU", "BODY"}};
  for (const auto& [frame, body] : parent) {
    const auto l = model_->getLink(frame);
    ASSERT_TRUE(l) << frame;
    ASSERT_TRUE(l->parent_joint) << frame;
    EXPECT_EQ(l->parent_joint->type, urdf::Joint::FIXED) << frame;
    EXPECT_EQ(l->parent_joint->parent_link_name, body) << frame;
    EXPECT_FALSE(l->inertial) << frame;
  }
  // Each contact frame lies on a face of its body's collision box with z pointing into it.
  for (const std::string frame : {"R_SOLE", "L_SOLE", "R_PALM", "L_PALM"}) {
    const auto body = model_->getLink(parent.at(frame));
    ASSERT_EQ(body->collision_array.size(), 1u) << frame;
    const auto& box = dynamic_cast<const urdf::Box&>(*body->collision_array[0]->geometry);
    const Eigen::Isometry3d box_in_body = hrp4_test::to_eigen(body->collision_array[0]->origin);
    const Eigen::Isometry3d f_in_body =
        hrp4_test::to_eigen(model_->getLink(frame)->parent_joint->parent_to_joint_origin_transform);
    const Eigen::Vector3d f_in_box = box_in_body.inverse() * f_in_body.translation();
    const Eigen::Vector3d z_in_box = box_in_body.linear().transpose() * f_in_body.linear().col(2);
    const Eigen::Vector3d half(box.dim.x / 2, box.dim.y / 2, box.dim.z / 2);
    // z is a box axis; the origin is at the centre of the face that z enters through.
    int axis = -1;
    z_in_box.cwiseAbs().maxCoeff(&axis);
    EXPECT_NEAR(std::abs(z_in_box[axis]), 1.0, 1e-9) << frame;
    EXPECT_NEAR(f_in_box[axis], -z_in_box[axis] * half[axis], 1e-9) << frame;
    for (int k = 0; k < 3; ++k) {
      if (k != axis) {
        EXPECT_NEAR(f_in_box[k], 0.0, 1e-9) << frame;
      }
    }
  }
  // Palm normals at the zero pose: the palms face the body (right palm +y, left -y), so the
  // force direction z is -y on the right and +y on the left. Soles: z up.
  const JointMap zero;
  EXPECT_LT(
      (link_in_root(*model_, "R_PALM", zero).linear().col(2) + Eigen::Vector3d::UnitY()).norm(),
      1e-9);
  EXPECT_LT(
      (link_in_root(*model_, "L_PALM", zero).linear().col(2) - Eigen::Vector3d::UnitY()).norm(),
      1e-9);
  EXPECT_LT(
      (link_in_root(*model_, "R_SOLE", zero).linear().col(2) - Eigen::Vector3d::UnitZ()).norm(),
      1e-9);
}

TEST_F(Hrp4Urdf, HalfSittingIsPhysicallyMeaningful) {
  const JointMap hs = hrp4_test::half_sitting();
  const Eigen::Isometry3d rs = world("R_SOLE", hs);
  const Eigen::Isometry3d ls = world("L_SOLE", hs);
  // Feet flat on z = 0 at x = 0, y = -+0.09.
  EXPECT_LT((rs.translation() - Eigen::Vector3d(0, -0.09, 0)).norm(), 1e-3);
  EXPECT_LT((ls.translation() - Eigen::Vector3d(0, 0.09, 0)).norm(), 1e-3);
  EXPECT_LT((ls.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-9);
  // Hip pitch -22 moves the knee forward of the hip, the knee bends backwards (ankle behind
  // the knee), the waist is lower than when standing straight and stays upright.
  const Eigen::Vector3d hip = world("R_HIP_P_LINK", hs).translation();
  const Eigen::Vector3d knee = world("R_KNEE_P_LINK", hs).translation();
  const Eigen::Vector3d ankle = world("R_ANKLE_R_LINK", hs).translation();
  EXPECT_GT(knee.x() - hip.x(), 0.08);
  EXPECT_GT(knee.x() - ankle.x(), 0.08);
  EXPECT_LT(hip.z(), 0.69 - 0.02);
  EXPECT_GT(hip.z(), 0.60);
  EXPECT_LT((world("BODY", hs).linear() - Eigen::Matrix3d::Identity()).norm(), 1e-9);
  // Chest pitch +8 leans the trunk forward: the neck is ahead of the chest joint.
  EXPECT_GT(world("NECK_Y_LINK", hs).translation().x(),
            world("CHEST_P_LINK", hs).translation().x());
  // Statics: the CoM projects inside the support (the convex hull of the two soles).
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  double mass = 0.0;
  for (const auto& [name, l] : model_->links_) {
    if (!l->inertial) continue;
    com +=
        l->inertial->mass * (world(name, hs) * hrp4_test::to_eigen(l->inertial->origin.position));
    mass += l->inertial->mass;
  }
  com /= mass;
  EXPECT_LT(std::abs(com.x()), 0.10);  // the soles span x in [-0.1125, 0.1125]
  EXPECT_LT(std::abs(com.y()), 1e-9);
  EXPECT_GT(com.z(), 0.6);
  EXPECT_LT(com.z(), 0.9);
  // Arms relaxed away from the body: the hands are outside the shoulders' y.
  EXPECT_LT(world("R_WRIST_R_LINK", hs).translation().y(),
            world("R_SHOULDER_P_LINK", hs).translation().y());
  EXPECT_GT(world("L_WRIST_R_LINK", hs).translation().y(),
            world("L_SHOULDER_P_LINK", hs).translation().y());
  RecordProperty("com_x_m", std::to_string(com.x()));
  RecordProperty("com_z_m", std::to_string(com.z()));
}

// The box-pushing stance: from half-sitting legs, the chest and arm joints reach the right palm
// facing down on a 0.70 m table at (0.40, -0.30) and the left palm facing +x on a box side at
// (0.40, 0.30, 0.85), at least 5 degrees inside every joint limit. Damped least squares on our
// urdfdom chain (limits by an active set, a null-space pull to mid-range, several fixed-seed
// starts); the palm's rotation about its normal is left free.
TEST_F(Hrp4Urdf, BoxPushingContactsAreReachableWithinLimits) {
  const std::vector<std::string> vars = {
      "CHEST_P",   "CHEST_Y",   "R_SHOULDER_P", "R_SHOULDER_R", "R_SHOULDER_Y", "R_ELBOW_P",
      "R_WRIST_Y", "R_WRIST_P", "R_WRIST_R",    "L_SHOULDER_P", "L_SHOULDER_R", "L_SHOULDER_Y",
      "L_ELBOW_P", "L_WRIST_Y", "L_WRIST_P",    "L_WRIST_R"};
  struct Target {
    std::string frame;
    Eigen::Vector3d position;
    Eigen::Vector3d z;  // the surface frame's z = the environment's force direction
  };
  const std::vector<Target> targets = {{"R_PALM", {0.40, -0.30, 0.70}, Eigen::Vector3d::UnitZ()},
                                       {"L_PALM", {0.40, 0.30, 0.85}, -Eigen::Vector3d::UnitX()}};
  const JointMap hs = hrp4_test::half_sitting();
  const Eigen::Isometry3d base = hrp4_test::base_on_soles(*model_, hs);  // legs stay half-sitting
  const int n = static_cast<int>(vars.size());
  auto residual = [&](const JointMap& q) {
    Eigen::VectorXd e(12);
    for (int t = 0; t < 2; ++t) {
      const Eigen::Isometry3d f = base * link_in_root(*model_, targets[t].frame, q);
      e.segment<3>(6 * t) = targets[t].position - f.translation();
      // Zero only when aligned (a cross product would also vanish for the opposite normal).
      e.segment<3>(6 * t + 3) = targets[t].z - f.linear().col(2);
    }
    return e;
  };
  constexpr double kMarginDeg = 5.0;
  auto solve = [&](JointMap q) {
    for (int it = 0; it < 1500; ++it) {
      const Eigen::VectorXd e = residual(q);
      if (e.norm() < 1e-10) break;
      Eigen::MatrixXd jac(12, n);
      for (int k = 0; k < n; ++k) {
        // q itself nudged and restored (a copy of the map per column was most of the test's
        // time under the sanitizers, whose allocator is slow): the same numbers.
        double& qk = q[vars[k]];
        const double saved = qk;
        qk += 1e-7;
        jac.col(k) = -(residual(q) - e) / 1e-7;  // d(pose)/dq
        qk = saved;
      }
      Eigen::VectorXd pull(n);
      for (int k = 0; k < n; ++k) {
        // Towards the middle of the range: keeps the solution away from the limits.
        const auto& lim = *model_->getJoint(vars[k])->limits;
        pull[k] = 0.1 * (0.5 * (lim.lower + lim.upper) - q[vars[k]]);
      }
      // Joint limits by an active set: a joint that would leave [lower + 1, upper - 1] deg is
      // put on its bound and its column removed, then the step is recomputed.
      std::vector<bool> locked(n, false);
      Eigen::VectorXd dq(n);
      for (int pass = 0; pass <= n; ++pass) {
        Eigen::MatrixXd jl = jac;
        Eigen::MatrixXd free_sel = Eigen::MatrixXd::Identity(n, n);
        for (int k = 0; k < n; ++k) {
          if (locked[k]) {
            jl.col(k).setZero();
            free_sel(k, k) = 0.0;
          }
        }
        const Eigen::MatrixXd jjt = jl * jl.transpose() + 1e-6 * Eigen::MatrixXd::Identity(12, 12);
        const Eigen::MatrixXd pinv = jl.transpose() * jjt.inverse();
        dq = pinv * e + (free_sel - pinv * jl) * free_sel * pull;
        bool changed = false;
        for (int k = 0; k < n; ++k) {
          const auto& lim = *model_->getJoint(vars[k])->limits;
          const double lo = lim.lower + deg(kMarginDeg), hi = lim.upper - deg(kMarginDeg);
          if (locked[k]) {
            dq[k] = 0.0;
          } else if (q[vars[k]] + dq[k] < lo || q[vars[k]] + dq[k] > hi) {
            locked[k] = true;
            changed = true;
            q[vars[k]] = std::clamp(q[vars[k]] + dq[k], lo, hi);
          }
        }
        if (!changed) break;
      }
      // Small steps: the linearisation holds and the active set changes slowly.
      const double scale = std::min(1.0, 0.1 / std::max(1e-12, dq.cwiseAbs().maxCoeff()));
      for (int k = 0; k < n; ++k) q[vars[k]] += scale * dq[k];
    }
    return q;
  };
  auto margin = [&](const JointMap& q) {
    double m = 1e9;
    for (const auto& v : vars) {
      const auto& lim = *model_->getJoint(v)->limits;
      m = std::min({m, q.at(v) - lim.lower, lim.upper - q.at(v)});
    }
    return m;
  };
  auto converged = [&](const JointMap& q) {
    const Eigen::VectorXd e = residual(q);
    return e.segment<3>(0).norm() < 1e-4 && e.segment<3>(6).norm() < 1e-4 &&
           e.segment<3>(3).norm() < deg(0.1) && e.segment<3>(9).norm() < deg(0.1);
  };
  // IK is local: a few deterministic starts (half-sitting, then random ones with a fixed seed),
  // keeping the converged solution farthest from the joint limits.
  std::mt19937 rng(7);
  JointMap best;
  int solved = 0;
  for (int start = 0; start < 12; ++start) {
    JointMap q0 = hs;
    if (start > 0) {
      for (const auto& v : vars) {
        const auto& lim = *model_->getJoint(v)->limits;
        q0[v] = std::uniform_real_distribution<double>(lim.lower, lim.upper)(rng);
      }
    }
    const JointMap q = solve(q0);
    if (!converged(q)) continue;
    ++solved;
    if (best.empty() || margin(q) > margin(best)) best = q;
  }
  ASSERT_GT(solved, 0) << "no IK start reached both contacts " << kMarginDeg
                       << " deg inside the joint limits";
  JointMap q = best;
  const double min_margin = margin(q);
  EXPECT_GE(min_margin, deg(kMarginDeg) - 1e-9);
  // Arm reach margin: shoulder-to-wrist distance below 95 % of the stretched arm.
  for (const std::string side : {"R", "L"}) {
    const double stretched = (link_in_root(*model_, side + "_SHOULDER_P_LINK", {}).translation() -
                              link_in_root(*model_, side + "_WRIST_R_LINK", {}).translation())
                                 .norm();
    const double used = (link_in_root(*model_, side + "_SHOULDER_P_LINK", q).translation() -
                         link_in_root(*model_, side + "_WRIST_R_LINK", q).translation())
                            .norm();
    EXPECT_LT(used, 0.95 * stretched) << side;
    RecordProperty(side + "_reach_ratio", std::to_string(used / stretched));
  }
  RecordProperty("chest_pitch_deg", std::to_string(q["CHEST_P"] * 180 / M_PI));
  RecordProperty("min_limit_margin_deg", std::to_string(min_margin * 180 / M_PI));
}

}  // namespace
