// hrp4::load_robot (a robot folder: <name>.urdf, <name>.rsdf, <name>.robot.xml) on the two
// bundled folders and on broken ones. Oracles: the brief's HRP-4 posture table (spelled in
// urdfdom_chain.hpp, independently of the config file), liburdfdom's parse of JVRC-1 (joint
// count, mass), upstream's file in ../shared (the bundled JVRC-1 URDF is upstream's plus an
// appended block), and the physical placement the posture promises (soles flat on z = 0).
#include "hrp4/robot_config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "hrp4/hrp4.hpp"
#include "urdfdom_chain.hpp"
#include "wbc/dynamics.hpp"

namespace {

namespace fs = std::filesystem;

struct Loaded {
  hrp4::RobotConfig config;
  wbc::Model model;
  wbc::SurfaceSet surfaces;
  hrp4::RobotError error;
  hrp4::RobotStatus status = hrp4::RobotStatus::kNoFolder;
};

std::unique_ptr<Loaded> load(const std::string& dir) {
  auto l = std::make_unique<Loaded>();
  l->status = hrp4::load_robot(dir.c_str(), l->config, l->model, l->surfaces, &l->error);
  return l;
}

// Both soles flat on z = 0 (frames parallel to the world) after set_half_sitting.
void expect_soles_flat(const Loaded& l) {
  wbc::Configuration q = wbc::neutral_configuration(l.model);
  ASSERT_TRUE(hrp4::set_half_sitting(l.model, l.config, q));
  auto data = std::make_unique<wbc::Data>();
  wbc::init_data(l.model, *data);
  ASSERT_EQ(wbc::forward_kinematics(l.model, *data, q, wbc::VectorV::Zero(l.model.nv())),
            wbc::DynamicsStatus::kOk);
  for (const std::string& sole : l.config.sole_frames) {
    const Eigen::Isometry3d s =
        wbc::frame_placement(l.model, *data, l.model.find_frame(sole.c_str()));
    EXPECT_NEAR(s.translation().z(), 0.0, 1e-12) << sole;
    EXPECT_LT((s.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-12) << sole;
  }
}

TEST(RobotConfig, BundledHrp4FolderHasTheBriefsPostureAndFrames) {
  const auto l = load(hrp4_test::models_dir() + "/hrp4");
  ASSERT_EQ(l->status, hrp4::RobotStatus::kOk) << l->error.message;
  EXPECT_EQ(l->config.name, "hrp4");
  EXPECT_TRUE(fs::equivalent(l->config.urdf_path, hrp4_test::urdf_path()));
  EXPECT_EQ(l->model.n_joints, 34);
  EXPECT_EQ(l->config.imu_frame, hrp4::kImu);
  EXPECT_EQ(l->config.sole_frames[0], hrp4::kRightSole);
  EXPECT_EQ(l->config.sole_frames[1], hrp4::kLeftSole);
  EXPECT_EQ(l->config.ft_frames[0], hrp4::kRightAnkleFt);
  EXPECT_EQ(l->config.ft_frames[3], hrp4::kLeftWristFt);
  const auto table = hrp4_test::half_sitting();  // radians, by joint name
  ASSERT_EQ(l->config.half_sitting.size(), table.size());
  for (const hrp4::PostureAngle& a : l->config.half_sitting) {
    ASSERT_EQ(table.count(a.joint), 1u) << a.joint;
    EXPECT_NEAR(a.degrees * M_PI / 180.0, table.at(a.joint), 1e-15) << a.joint;
  }
  // The posture of the config and of the C++ table (hrp4::kHalfSitting) are the same numbers.
  wbc::Configuration from_table = wbc::neutral_configuration(l->model);
  wbc::Configuration from_file = from_table;
  ASSERT_TRUE(hrp4::set_half_sitting(l->model, from_table));
  ASSERT_TRUE(hrp4::set_half_sitting(l->model, l->config, from_file));
  EXPECT_EQ(from_table.joint_positions, from_file.joint_positions);
  EXPECT_EQ(from_table.base_position_m, from_file.base_position_m);
  EXPECT_EQ(l->config.scene.table_height_m, 0.70);
  EXPECT_EQ(l->config.fall_height_m, 0.45);
  expect_soles_flat(*l);
}

TEST(RobotConfig, BundledJvrc1FolderLoadsAndStandsFlat) {
  const std::string dir = hrp4_test::models_dir() + "/jvrc1";
  const auto l = load(dir);
  ASSERT_EQ(l->status, hrp4::RobotStatus::kOk) << l->error.message;
  EXPECT_EQ(l->config.name, "jvrc1");
  const urdf::ModelInterfaceSharedPtr u = urdf::parseURDFFile(dir + "/jvrc1.urdf");
  ASSERT_TRUE(u);
  int movable = 0;
  for (const auto& [name, j] : u->joints_)
    if (j->type == urdf::Joint::REVOLUTE || j->type == urdf::Joint::CONTINUOUS) ++movable;
  double mass = 0.0;
  for (const auto& [name, link] : u->links_)
    if (link->inertial) mass += link->inertial->mass;
  EXPECT_EQ(l->model.n_joints, movable);
  EXPECT_EQ(movable, 44);
  EXPECT_NEAR(l->model.total_mass_kg, mass, 1e-9);
  EXPECT_NEAR(mass, 62.4, 1e-9);
  for (const char* s : {"RightFoot", "LeftFoot", "RightHand", "LeftHand"})
    EXPECT_GE(l->surfaces.find(s), 0) << s;
  expect_soles_flat(*l);
}

TEST(RobotConfig, Jvrc1UrdfIsUpstreamsWithAnAppendedBlock) {
  const std::string upstream = std::string(BALANCE_SHARED_DIR) + "/models/jvrc1/jvrc1.urdf";
  if (!fs::exists(upstream)) GTEST_SKIP() << "shared models not available: " << upstream;
  const std::string ours = hrp4_test::read_text(hrp4_test::models_dir() + "/jvrc1/jvrc1.urdf");
  std::string theirs = hrp4_test::read_text(upstream);
  const std::size_t end = theirs.rfind("</robot>");
  ASSERT_NE(end, std::string::npos);
  theirs.resize(end);
  while (!theirs.empty() && std::isspace(static_cast<unsigned char>(theirs.back())))
    theirs.pop_back();
  EXPECT_EQ(ours.compare(0, theirs.size(), theirs), 0);
}

TEST(RobotConfig, BrokenFoldersGiveTheirStatus) {
  const fs::path tmp = fs::temp_directory_path() / "robot_config_test" / "r1";
  fs::remove_all(tmp.parent_path());
  fs::create_directories(tmp);
  EXPECT_EQ(load((tmp / "nope").string())->status, hrp4::RobotStatus::kNoFolder);
  EXPECT_EQ(load(tmp.string())->status, hrp4::RobotStatus::kConfigError);  // no r1.robot.xml
  const std::string hrp4_dir = hrp4_test::models_dir() + "/hrp4/";
  fs::copy_file(hrp4_dir + "hrp4.urdf", tmp / "r1.urdf");
  fs::copy_file(hrp4_dir + "hrp4.rsdf", tmp / "r1.rsdf");
  std::string xml = hrp4_test::read_text(hrp4_dir + "hrp4.robot.xml");
  auto write = [&](const std::string& text) { std::ofstream(tmp / "r1.robot.xml") << text; };
  write(xml);
  EXPECT_EQ(load(tmp.string())->status, hrp4::RobotStatus::kOk);
  write(std::regex_replace(xml, std::regex("frame=\"IMU\""), "frame=\"NO_IMU\""));
  const auto missing = load(tmp.string());
  EXPECT_EQ(missing->status, hrp4::RobotStatus::kMissingFrame);
  EXPECT_NE(std::string(missing->error.message).find("NO_IMU"), std::string::npos);
  write(std::regex_replace(xml, std::regex("\"R_KNEE_P\""), "\"R_KNEE\""));
  EXPECT_EQ(load(tmp.string())->status, hrp4::RobotStatus::kMissingJoint);
  write(std::regex_replace(xml, std::regex("degrees=\"41\""), "degrees=\"forty\""));
  EXPECT_EQ(load(tmp.string())->status, hrp4::RobotStatus::kConfigError);
  write(std::regex_replace(xml, std::regex("base_height_m=\"0.45\""), "base_height_m=\"-1\""));
  EXPECT_EQ(load(tmp.string())->status, hrp4::RobotStatus::kConfigError);
  write(std::regex_replace(xml, std::regex("<soles[^>]*>"), ""));
  EXPECT_EQ(load(tmp.string())->status, hrp4::RobotStatus::kConfigError);
  fs::remove_all(tmp.parent_path());
}

}  // namespace
