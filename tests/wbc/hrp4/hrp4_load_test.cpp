// hrp4::load_hrp4 / set_half_sitting through the product's loaders and dynamics, checked
// against liburdfdom's parse and our own chain walk (hrp4_test::link_in_root).
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <random>
#include <regex>

#include "hrp4/hrp4.hpp"
#include "urdfdom_chain.hpp"
#include "wbc/dynamics.hpp"
#include "wbc/urdf_loader.hpp"

namespace {

struct Loaded {
  wbc::Model model;
  wbc::SurfaceSet surfaces;
  hrp4::LoadStatus status = hrp4::LoadStatus::kUrdfError;
};

std::unique_ptr<Loaded> load() {
  auto l = std::make_unique<Loaded>();
  l->status = hrp4::load_hrp4(l->model, l->surfaces);
  return l;
}

TEST(Hrp4Load, BundledFilesLoadWithTheUrdfJointsAndMass) {
  EXPECT_TRUE(std::filesystem::equivalent(hrp4::default_urdf_path(), hrp4_test::urdf_path()));
  EXPECT_TRUE(std::filesystem::equivalent(hrp4::default_rsdf_path(), hrp4_test::rsdf_path()));
  const auto l = load();
  ASSERT_EQ(l->status, hrp4::LoadStatus::kOk) << hrp4::to_string(l->status);
  const wbc::Model& m = l->model;
  ASSERT_EQ(m.n_joints, 34);
  EXPECT_EQ(m.nv(), 40);
  EXPECT_EQ(m.bodies.size(), 35);
  EXPECT_TRUE(m.bodies[0].name.equals("BODY"));
  const auto& order = hrp4_test::expected_joint_order();
  for (int j = 0; j < 34; ++j) EXPECT_TRUE(m.joint_names[j].equals(order[j].c_str())) << j;
  const auto u = hrp4_test::parse_hrp4();
  double mass = 0.0;
  for (const auto& [name, link] : u->links_) {
    if (link->inertial) mass += link->inertial->mass;
  }
  EXPECT_NEAR(m.total_mass_kg, mass, 1e-9);
  double body_sum = 0.0;
  for (int b = 0; b < m.bodies.size(); ++b) body_sum += m.bodies[b].inertia.mass_kg;
  EXPECT_NEAR(body_sum, mass, 1e-9);
  // Limits as urdfdom reads them.
  for (int j = 0; j < 34; ++j) {
    const auto& lim = *u->getJoint(order[j])->limits;
    EXPECT_DOUBLE_EQ(m.limits[j].position_min, lim.lower) << order[j];
    EXPECT_DOUBLE_EQ(m.limits[j].position_max, lim.upper) << order[j];
    EXPECT_DOUBLE_EQ(m.limits[j].velocity_max, lim.velocity) << order[j];
    EXPECT_DOUBLE_EQ(m.limits[j].effort_max, lim.effort) << order[j];
  }
  EXPECT_EQ(l->surfaces.surfaces.size(), 4);
}

// Frame and surface placements of the loaded model (wbc forward kinematics) equal our urdfdom
// chain walk at random configurations (fixed seed), base pose included.
TEST(Hrp4Load, FramesAndSurfacesMatchTheUrdfdomChain) {
  const auto l = load();
  ASSERT_EQ(l->status, hrp4::LoadStatus::kOk);
  const wbc::Model& m = l->model;
  const auto u = hrp4_test::parse_hrp4();
  auto data = std::make_unique<wbc::Data>();
  wbc::init_data(m, *data);
  const std::vector<std::pair<std::string, std::string>> frames = {
      {"R_SOLE", "R_SOLE"},    {"L_SOLE", "L_SOLE"},         {"R_PALM", "R_PALM"},
      {"L_PALM", "L_PALM"},    {"R_ANKLE_FT", "R_ANKLE_FT"}, {"L_WRIST_FT", "L_WRIST_FT"},
      {"IMU", "IMU"},          {"RightFoot", "R_SOLE"},      {"LeftFoot", "L_SOLE"},
      {"RightHand", "R_PALM"}, {"LeftHand", "L_PALM"},       {"NECK_P_LINK", "NECK_P_LINK"}};
  std::mt19937 rng(20260514);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto& order = hrp4_test::expected_joint_order();
  double worst = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    wbc::Configuration q = wbc::neutral_configuration(m);
    hrp4_test::JointMap qm;
    for (int j = 0; j < 34; ++j) {
      const double a = m.limits[j].position_min +
                       unit(rng) * (m.limits[j].position_max - m.limits[j].position_min);
      q.joint_positions[j] = a;
      qm[order[j]] = a;
    }
    q.base_position_m = Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    q.base_orientation = Eigen::Quaterniond(Eigen::Vector4d::NullaryExpr([&](Eigen::Index) {
                           return unit(rng) - 0.5;
                         })).normalized();
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.linear() = q.base_orientation.toRotationMatrix();
    base.translation() = q.base_position_m;
    wbc::VectorV v = wbc::VectorV::Zero(m.nv());
    ASSERT_EQ(wbc::forward_kinematics(m, *data, q, v), wbc::DynamicsStatus::kOk);
    for (const auto& [wname, uname] : frames) {
      const int f = m.find_frame(wname.c_str());
      ASSERT_GE(f, 0) << wname;
      const Eigen::Isometry3d a = wbc::frame_placement(m, *data, f);
      const Eigen::Isometry3d b = base * hrp4_test::link_in_root(*u, uname, qm);
      worst = std::max(
          {worst, (a.translation() - b.translation()).norm(), (a.linear() - b.linear()).norm()});
    }
  }
  EXPECT_LT(worst, 1e-12);
  RecordProperty("worst_frame_error", std::to_string(worst));
}

TEST(Hrp4Load, HalfSittingPutsTheSolesFlatOnTheGround) {
  const auto l = load();
  ASSERT_EQ(l->status, hrp4::LoadStatus::kOk);
  const wbc::Model& m = l->model;
  wbc::Configuration q = wbc::neutral_configuration(m);
  ASSERT_TRUE(hrp4::set_half_sitting(m, q));
  // Joint values as the brief's table.
  const auto hs = hrp4_test::half_sitting();
  for (int j = 0; j < 34; ++j) {
    const auto it = hs.find(hrp4_test::expected_joint_order()[j]);
    EXPECT_NEAR(q.joint_positions[j], it == hs.end() ? 0.0 : it->second, 1e-12) << j;
  }
  // With the product's dynamics (forward kinematics) ...
  auto data = std::make_unique<wbc::Data>();
  wbc::init_data(m, *data);
  ASSERT_EQ(wbc::forward_kinematics(m, *data, q, wbc::VectorV::Zero(m.nv())),
            wbc::DynamicsStatus::kOk);
  const Eigen::Isometry3d rs = wbc::frame_placement(m, *data, m.find_frame(hrp4::kRightSole));
  const Eigen::Isometry3d ls = wbc::frame_placement(m, *data, m.find_frame(hrp4::kLeftSole));
  for (const auto& s : {rs, ls}) {
    EXPECT_NEAR(s.translation().z(), 0.0, 1e-12);
    EXPECT_NEAR(s.translation().x(), 0.0, 1e-12);
    EXPECT_LT((s.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  }
  EXPECT_NEAR(rs.translation().y(), -0.09, 1e-12);
  EXPECT_NEAR(ls.translation().y(), 0.09, 1e-12);
  // ... and with the urdfdom chain: the same base pose.
  const auto u = hrp4_test::parse_hrp4();
  const Eigen::Isometry3d base = hrp4_test::base_on_soles(*u, hs);
  EXPECT_LT((base.translation() - q.base_position_m).norm(), 1e-12);
  EXPECT_LT((base.linear() - q.base_orientation.toRotationMatrix()).norm(), 1e-12);
  wbc::compute_com(m, *data);
  EXPECT_LT(std::abs(data->com_m.x()), 0.10);
  EXPECT_NEAR(data->com_m.y(), 0.0, 1e-9);
  RecordProperty("base_z_m", std::to_string(q.base_position_m.z()));
  RecordProperty("com_m", std::to_string(data->com_m.x()) + " " + std::to_string(data->com_m.z()));
}

TEST(Hrp4Load, FailuresAreReported) {
  auto l = std::make_unique<Loaded>();
  EXPECT_EQ(hrp4::load_hrp4(l->model, l->surfaces, "/nonexistent/hrp4.urdf"),
            hrp4::LoadStatus::kUrdfError);
  l = std::make_unique<Loaded>();
  EXPECT_EQ(hrp4::load_hrp4(l->model, l->surfaces, nullptr, "/nonexistent/hrp4.rsdf"),
            hrp4::LoadStatus::kRsdfError);
  // A model without R_KNEE_P: set_half_sitting refuses; load_hrp4 on it reports the joints.
  const std::string xml = std::regex_replace(hrp4_test::read_text(hrp4_test::urdf_path()),
                                             std::regex("\"R_KNEE_P\""), "\"R_KNEE_PITCH\"");
  auto renamed = std::make_unique<wbc::Model>();
  ASSERT_EQ(wbc::load_urdf_string(xml.c_str(), *renamed), wbc::UrdfStatus::kOk);
  wbc::Configuration q = wbc::neutral_configuration(*renamed);
  EXPECT_FALSE(hrp4::set_half_sitting(*renamed, q));
  const std::string path = std::filesystem::temp_directory_path() / "hrp4_renamed_knee.urdf";
  { std::ofstream(path) << xml; }
  l = std::make_unique<Loaded>();
  EXPECT_EQ(hrp4::load_hrp4(l->model, l->surfaces, path.c_str()), hrp4::LoadStatus::kWrongJoints);
  std::filesystem::remove(path);
  // Another robot (JVRC-1, 44 joints) is not HRP-4.
  const std::string jvrc = std::string(BALANCE_SHARED_DIR) + "/models/jvrc1/jvrc1.urdf";
  if (!std::filesystem::exists(jvrc)) GTEST_SKIP() << "shared models absent: " << jvrc;
  l = std::make_unique<Loaded>();
  EXPECT_EQ(hrp4::load_hrp4(l->model, l->surfaces, jvrc.c_str()), hrp4::LoadStatus::kWrongJoints);
}

}  // namespace
