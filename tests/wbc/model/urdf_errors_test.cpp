// URDF loader on small hand-written files: one file per error status (status, culprit named in
// the message, XML line), accepted irregularities, fixed-joint merging against a hand
// computation, topological body order, and the joint capacity.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "wbc/urdf_loader.hpp"

namespace {

using wbc::UrdfStatus;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

std::string link(
    const std::string& name, const std::string& mass = "1",
    const std::string& inertia = R"(ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01")",
    const std::string& origin = "") {
  return "<link name=\"" + name + "\"><inertial><mass value=\"" + mass + "\"/>" + origin +
         "<inertia " + inertia + "/></inertial></link>\n";
}

std::string massless(const std::string& name) { return "<link name=\"" + name + "\"/>\n"; }

std::string joint(
    const std::string& name, const std::string& type, const std::string& parent,
    const std::string& child,
    const std::string& body =
        R"(<axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/>)") {
  return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent +
         "\"/><child link=\"" + child + "\"/>" + body + "</joint>\n";
}

std::string robot(const std::string& body) {
  return "<robot name=\"test\">\n" + body + "</robot>\n";
}

int line_of(const std::string& xml, const std::string& marker) {
  const std::size_t at = xml.find(marker);
  if (at == std::string::npos) return -1;
  int line = 1;
  for (std::size_t i = 0; i < at; ++i) line += xml[i] == '\n' ? 1 : 0;
  return line;
}

struct ErrorCase {
  const char* label;
  std::string xml;
  UrdfStatus status;
  std::string culprit;  // must appear in the message
  std::string marker;   // the element whose line must be reported ("" = not checked)
};

std::vector<ErrorCase> error_cases() {
  const std::string base = link("base");
  const std::string arm = link("arm");
  const std::string long_name(wbc::kMaxNameLength, 'n');
  std::vector<ErrorCase> c;
  c.push_back({"malformed", "<robot name=\"r\">\n<link name=\"a\">\n</robot>\n",
               UrdfStatus::kXmlError, "<string>", ""});
  c.push_back({"no_robot", "<model name=\"m\"/>", UrdfStatus::kNoRobot, "robot", ""});
  c.push_back({"no_links", robot(""), UrdfStatus::kNoLinks, "link", ""});
  c.push_back({"massless_moving",
               robot(base + massless("hand") + joint("j1", "revolute", "base", "hand")),
               UrdfStatus::kMissingInertia, "hand", "<link name=\"hand\""});
  c.push_back(
      {"zero_inertia",
       robot(base + link("point", "1", R"(ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0")") +
             joint("j1", "revolute", "base", "point")),
       UrdfStatus::kMissingInertia, "point", "<link name=\"point\""});
  c.push_back(
      {"massless_base",
       robot(massless("torso") + massless("imu") + arm + joint("f", "fixed", "torso", "imu", "") +
             joint("j1", "revolute", "torso", "arm")),
       UrdfStatus::kMissingInertia, "torso", "<link name=\"torso\""});
  c.push_back({"inertial_without_inertia",
               robot(base + "<link name=\"odd\"><inertial><mass value=\"1\"/></inertial></link>\n"),
               UrdfStatus::kMissingInertia, "odd", "<link name=\"odd\""});
  c.push_back({"negative_mass",
               robot(base + link("neg", "-1") + joint("j1", "revolute", "base", "neg")),
               UrdfStatus::kBadInertia, "neg", "<mass value=\"-1\""});
  c.push_back({"triangle",
               robot(base + link("tri", "1",
                                 R"(ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.03")")),
               UrdfStatus::kBadInertia, "tri",
               "<inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.03\""});
  // Just beyond the 1e-6 kg m^2 absolute tolerance (violation 2.1e-6).
  c.push_back({"triangle_small_link",
               robot(base + link("tiny", "0.01",
                                 R"(ixx="1e-7" ixy="0" ixz="0" iyy="1e-7" iyz="0" izz="2.3e-6")")),
               UrdfStatus::kBadInertia, "tiny", "<link name=\"tiny\""});
  c.push_back({"indefinite",
               robot(base + link("ind", "1",
                                 R"(ixx="0.01" ixy="0.02" ixz="0" iyy="0.01" iyz="0" izz="0.01")")),
               UrdfStatus::kBadInertia, "ind", "<inertia ixx=\"0.01\" ixy=\"0.02\""});
  c.push_back({"bad_origin",
               robot(base + arm + joint("j1", "revolute", "base", "arm", "<origin xyz=\"1 2\"/>")),
               UrdfStatus::kBadNumber, "j1", "<origin xyz=\"1 2\""});
  c.push_back(
      {"bad_rpy",
       robot(base + arm + joint("j1", "revolute", "base", "arm", "<origin rpy=\"0 0 x\"/>")),
       UrdfStatus::kBadNumber, "j1", "<origin rpy"});
  // Collision boxes are read (the simulator's robot): a size must be three positive lengths.
  c.push_back({"collision_box_size",
               robot(base + "<link name=\"boxy\"><collision><geometry><box size=\"0.1 0 "
                            "0.1\"/></geometry></collision></link>\n"),
               UrdfStatus::kBadNumber, "boxy", "<link name=\"boxy\""});
  c.push_back({"collision_origin",
               robot(base + "<link name=\"boxo\"><collision><origin xyz=\"1 2\"/><geometry><box "
                            "size=\"1 1 1\"/></geometry></collision></link>\n"),
               UrdfStatus::kBadNumber, "boxo", "<link name=\"boxo\""});
  c.push_back({"bad_mass", robot(base + link("heavy", "abc")), UrdfStatus::kBadNumber, "heavy",
               "<mass value=\"abc\""});
  c.push_back({"trailing_junk", robot(base + link("junk", "1.5kg")), UrdfStatus::kBadNumber, "junk",
               "<mass value=\"1.5kg\""});
  c.push_back({"missing_ixx",
               robot(base + link("noixx", "1", R"(ixy="0" ixz="0" iyy="1" iyz="0" izz="1")")),
               UrdfStatus::kBadNumber, "noixx", "<inertia ixy"});
  c.push_back({"bad_limit",
               robot(base + arm +
                     joint("j1", "revolute", "base", "arm", R"(<limit lower="one" upper="1"/>)")),
               UrdfStatus::kBadNumber, "j1", "<limit lower=\"one\""});
  c.push_back(
      {"bad_axis_number",
       robot(base + arm + joint("j1", "revolute", "base", "arm", R"(<axis xyz="0 0 1 0"/>)")),
       UrdfStatus::kBadNumber, "j1", "<axis xyz=\"0 0 1 0\""});
  c.push_back({"unknown_child", robot(base + joint("j1", "revolute", "base", "ghost")),
               UrdfStatus::kUnknownLink, "ghost", "<joint name=\"j1\""});
  c.push_back({"unknown_parent", robot(base + arm + joint("j1", "revolute", "spirit", "arm")),
               UrdfStatus::kUnknownLink, "spirit", "<joint name=\"j1\""});
  c.push_back({"duplicate_link", robot(base + arm + link("arm", "2")), UrdfStatus::kDuplicateName,
               "arm", "<link name=\"arm\"><inertial><mass value=\"2\""});
  c.push_back({"duplicate_joint",
               robot(base + arm + link("leg") + joint("j1", "revolute", "base", "arm") +
                     joint("j1", "revolute", "base", "leg")),
               UrdfStatus::kDuplicateName, "j1",
               "<joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"leg\""});
  c.push_back({"two_parents",
               robot(base + arm + link("leg") + joint("j1", "revolute", "base", "arm") +
                     joint("j2", "revolute", "leg", "arm")),
               UrdfStatus::kMultipleParents, "arm", "<joint name=\"j2\""});
  c.push_back(
      {"loop",
       robot(base + link("loop_a") + link("loop_b") + joint("ja", "revolute", "loop_b", "loop_a") +
             joint("jb", "revolute", "loop_a", "loop_b")),
       UrdfStatus::kLoop, "loop_a", "<link name=\"loop_a\""});
  c.push_back({"loop_without_root",
               robot(link("loop_a") + link("loop_b") + joint("ja", "revolute", "loop_b", "loop_a") +
                     joint("jb", "revolute", "loop_a", "loop_b")),
               UrdfStatus::kLoop, "loop", ""});
  c.push_back({"two_roots", robot(base + link("orphan")), UrdfStatus::kMultipleRoots, "orphan",
               "<link name=\"orphan\""});
  c.push_back({"floating", robot(base + arm + joint("jf", "floating", "base", "arm", "")),
               UrdfStatus::kUnsupportedJointType, "jf", "<joint name=\"jf\""});
  c.push_back({"planar", robot(base + arm + joint("jp", "planar", "base", "arm")),
               UrdfStatus::kUnsupportedJointType, "planar", "<joint name=\"jp\""});
  c.push_back(
      {"no_type",
       "<robot name=\"r\">\n" + base + arm +
           "<joint name=\"jn\"><parent link=\"base\"/><child link=\"arm\"/></joint>\n</robot>",
       UrdfStatus::kUnsupportedJointType, "jn", "<joint name=\"jn\""});
  c.push_back(
      {"zero_axis",
       robot(base + arm +
             joint("j1", "revolute", "base", "arm",
                   R"(<axis xyz="0 0 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/>)")),
       UrdfStatus::kBadAxis, "j1", "<axis xyz=\"0 0 0\""});
  c.push_back({"long_link", robot(base + link(long_name)), UrdfStatus::kNameTooLong, long_name,
               "<link name=\"" + long_name});
  c.push_back({"long_joint", robot(base + arm + joint(long_name, "revolute", "base", "arm")),
               UrdfStatus::kNameTooLong, long_name, "<joint name=\"" + long_name});
  c.push_back({"long_robot", "<robot name=\"" + long_name + "\">\n" + base + "</robot>",
               UrdfStatus::kNameTooLong, long_name, "<robot"});
  c.push_back({"lower_above_upper",
               robot(base + arm +
                     joint("j1", "revolute", "base", "arm",
                           R"(<limit lower="1" upper="-1" velocity="1" effort="1"/>)")),
               UrdfStatus::kBadLimits, "j1", "<limit"});
  c.push_back({"negative_velocity",
               robot(base + arm +
                     joint("j1", "revolute", "base", "arm",
                           R"(<limit lower="-1" upper="1" velocity="-1" effort="1"/>)")),
               UrdfStatus::kBadLimits, "velocity", "<limit"});
  c.push_back({"negative_effort",
               robot(base + arm +
                     joint("j1", "prismatic", "base", "arm",
                           R"(<limit lower="-1" upper="1" velocity="1" effort="-2"/>)")),
               UrdfStatus::kBadLimits, "effort", "<limit"});
  {
    // One link more than the frame capacity, all merged into the base by fixed joints.
    std::string body = base;
    std::string joints;
    for (int i = 1; i <= wbc::kMaxFrames; ++i) {
      body += massless("s" + std::to_string(i));
      joints += joint("f" + std::to_string(i), "fixed",
                      i == 1 ? "base" : "s" + std::to_string(i - 1), "s" + std::to_string(i), "");
    }
    c.push_back({"too_many_frames", robot(body + joints), UrdfStatus::kTooManyFrames,
                 "s" + std::to_string(wbc::kMaxFrames),
                 "<link name=\"s" + std::to_string(wbc::kMaxFrames) + "\""});
  }
  return c;
}

class UrdfErrors : public ::testing::TestWithParam<int> {};

TEST_P(UrdfErrors, StatusMessageAndLine) {
  const ErrorCase c = error_cases()[static_cast<std::size_t>(GetParam())];
  wbc::Model m;
  wbc::UrdfError err;
  const UrdfStatus s = wbc::load_urdf_string(c.xml.c_str(), m, &err);
  EXPECT_EQ(s, c.status) << c.label << ": " << err.message << "\n" << c.xml;
  EXPECT_EQ(err.status, c.status);
  EXPECT_NE(std::strstr(err.message, c.culprit.c_str()), nullptr)
      << c.label << ": message \"" << err.message << "\" does not name " << c.culprit;
  EXPECT_NE(std::strstr(err.message, wbc::to_string(c.status)), nullptr) << err.message;
  if (!c.marker.empty()) {
    const int expected = line_of(c.xml, c.marker);
    ASSERT_GT(expected, 0) << "marker not in the test file: " << c.marker;
    EXPECT_EQ(err.line, expected) << c.label << ": " << err.message;
  } else if (c.status == UrdfStatus::kXmlError) {
    EXPECT_GT(err.line, 0);
  }
  // The caller's model is untouched on failure.
  EXPECT_EQ(m.bodies.size(), 0);
  EXPECT_EQ(m.frames.size(), 0);
  // Without an error report the status is the same.
  wbc::Model m2;
  EXPECT_EQ(wbc::load_urdf_string(c.xml.c_str(), m2), c.status);
}

INSTANTIATE_TEST_SUITE_P(Cases, UrdfErrors,
                         ::testing::Range(0, static_cast<int>(error_cases().size())),
                         [](const ::testing::TestParamInfo<int>& p) {
                           return std::string(
                               error_cases()[static_cast<std::size_t>(p.param)].label);
                         });

TEST(UrdfErrors, EveryStatusIsCovered) {
  // kFileNotFound and kTooManyJoints have their own tests below.
  bool seen[32] = {};
  seen[static_cast<int>(UrdfStatus::kOk)] = true;
  seen[static_cast<int>(UrdfStatus::kFileNotFound)] = true;
  seen[static_cast<int>(UrdfStatus::kTooManyJoints)] = true;
  for (const ErrorCase& c : error_cases()) seen[static_cast<int>(c.status)] = true;
  for (int s = 0; s <= static_cast<int>(UrdfStatus::kBadLimits); ++s) {
    EXPECT_TRUE(seen[s]) << "no case for " << wbc::to_string(static_cast<UrdfStatus>(s));
    EXPECT_STRNE(wbc::to_string(static_cast<UrdfStatus>(s)), "unknown status");
  }
}

TEST(UrdfErrors, FileNotFound) {
  wbc::Model m;
  wbc::UrdfError err;
  EXPECT_EQ(wbc::load_urdf_file("/nonexistent/dir/robot.urdf", m, &err), UrdfStatus::kFileNotFound);
  EXPECT_NE(std::strstr(err.message, "/nonexistent/dir/robot.urdf"), nullptr) << err.message;
}

TEST(UrdfErrors, FailureLeavesAPreviousModelIntact) {
  wbc::Model m;
  const std::string good =
      robot(link("base") + link("arm") + joint("j1", "revolute", "base", "arm"));
  ASSERT_EQ(wbc::load_urdf_string(good.c_str(), m), UrdfStatus::kOk);
  const std::string bad = robot(link("base") + joint("j1", "revolute", "base", "ghost"));
  EXPECT_EQ(wbc::load_urdf_string(bad.c_str(), m), UrdfStatus::kUnknownLink);
  EXPECT_EQ(m.n_joints, 1);
  EXPECT_EQ(m.find_joint("j1"), 0);
}

// Accepted irregularities and URDF defaults.
TEST(UrdfLoader, LimitsAxisAndJointKinds) {
  const std::string xml = robot(
      link("base") + link("a") + link("b") + link("c") + link("d") + link("e") +
      joint("no_limit", "revolute", "base", "a", R"(<axis xyz="0 0 2"/>)") +
      joint("zero_vel", "revolute", "a", "b",
            R"(<axis xyz="0 3 4"/><limit lower="-0.5" upper="0.25" velocity="0" effort="0"/>)") +
      joint("cont", "continuous", "b", "c",
            R"(<limit lower="-1" upper="1" velocity="2" effort="3"/>)") +
      joint("slide", "prismatic", "c", "d",
            R"(<axis xyz="1 0 0"/><limit lower="0" upper="0.1" velocity="0.5" effort="100"/>)") +
      joint(
          "mimic", "revolute", "d", "e",
          R"(<axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/><mimic joint="slide" multiplier="2" offset="0.1"/>)"));
  wbc::Model m;
  wbc::UrdfError err;
  ASSERT_EQ(wbc::load_urdf_string(xml.c_str(), m, &err), UrdfStatus::kOk) << err.message;
  ASSERT_EQ(m.n_joints, 5);
  const auto& l = m.limits;
  // Missing <limit>: unlimited.
  EXPECT_EQ(l[0].position_min, -kInf);
  EXPECT_EQ(l[0].position_max, kInf);
  EXPECT_EQ(l[0].velocity_max, kInf);
  EXPECT_EQ(l[0].effort_max, kInf);
  EXPECT_EQ(m.bodies[m.joint_body[0]].axis, Eigen::Vector3d(0, 0, 1));
  // 0 velocity / effort means unknown.
  EXPECT_EQ(l[1].position_min, -0.5);
  EXPECT_EQ(l[1].position_max, 0.25);
  EXPECT_EQ(l[1].velocity_max, kInf);
  EXPECT_EQ(l[1].effort_max, kInf);
  EXPECT_NEAR((m.bodies[m.joint_body[1]].axis - Eigen::Vector3d(0, 0.6, 0.8)).norm(), 0.0, 1e-16);
  // Continuous: position unlimited, rates kept; no <axis>: URDF default x.
  EXPECT_EQ(l[2].position_min, -kInf);
  EXPECT_EQ(l[2].position_max, kInf);
  EXPECT_EQ(l[2].velocity_max, 2.0);
  EXPECT_EQ(l[2].effort_max, 3.0);
  EXPECT_EQ(m.bodies[m.joint_body[2]].axis, Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(m.bodies[m.joint_body[2]].type, wbc::JointType::kRevolute);
  EXPECT_EQ(m.bodies[m.joint_body[3]].type, wbc::JointType::kPrismatic);
  EXPECT_EQ(l[3].effort_max, 100.0);
  // The mimic joint is an independent DOF.
  EXPECT_EQ(m.find_joint("mimic"), 4);
  EXPECT_EQ(m.bodies[m.joint_body[4]].type, wbc::JointType::kRevolute);
  EXPECT_NEAR(m.total_mass_kg, 6.0, 1e-15);
}

TEST(UrdfLoader, MasslessLinkMergedIntoAMassiveBodyIsFine) {
  const std::string xml =
      robot(link("base") + massless("imu") + link("arm") + massless("tip") +
            joint("fi", "fixed", "base", "imu", "") + joint("j1", "revolute", "imu", "arm") +
            joint("ft", "fixed", "arm", "tip", R"(<origin xyz="0 0 0.5"/>)"));
  wbc::Model m;
  wbc::UrdfError err;
  ASSERT_EQ(wbc::load_urdf_string(xml.c_str(), m, &err), UrdfStatus::kOk) << err.message;
  EXPECT_EQ(m.n_joints, 1);
  EXPECT_EQ(m.bodies.size(), 2);
  EXPECT_EQ(m.frames.size(), 4);
  const int tip = m.find_frame("tip");
  ASSERT_GE(tip, 0);
  EXPECT_EQ(m.frames[tip].body, 1);
  EXPECT_EQ(m.frames[tip].body_to_frame.translation(), Eigen::Vector3d(0, 0, 0.5));
  EXPECT_EQ(m.bodies[1].inertia.mass_kg, 1.0);
  EXPECT_EQ(m.bodies[1].inertia.com_m, Eigen::Vector3d::Zero());
}

// Rounded CAD exports are slightly off: within 1e-6 kg m^2 the file's values are kept as is.
TEST(UrdfLoader, ToleratesSlightlyUnphysicalInertiaAndKeepsIt) {
  const std::string xml =
      robot(link("base") +
            // HRP-4C's wrist roll link: principal moments -7e-8, 2.8e-7, 3.1e-7 kg m^2.
            link("wrist", "0.0134204",
                 R"(ixx="0" ixy="0" ixz="1.4e-07" iyy="3.1e-07" iyz="0" izz="2.1e-07")") +
            // Triangle inequality violated by 9e-7.
            link("tip", "0.01", R"(ixx="1e-7" ixy="0" ixz="0" iyy="1e-7" iyz="0" izz="1.1e-6")") +
            joint("j1", "revolute", "base", "wrist") + joint("j2", "revolute", "wrist", "tip"));
  wbc::Model m;
  wbc::UrdfError err;
  ASSERT_EQ(wbc::load_urdf_string(xml.c_str(), m, &err), UrdfStatus::kOk) << err.message;
  EXPECT_EQ(m.bodies[1].inertia.rotational_inertia_kgm2(0, 2), 1.4e-7);
  EXPECT_EQ(m.bodies[1].inertia.rotational_inertia_kgm2(0, 0), 0.0);
  EXPECT_EQ(m.bodies[2].inertia.rotational_inertia_kgm2(2, 2), 1.1e-6);
}

TEST(UrdfLoader, InertialOriginRotatesTheInertia) {
  const std::string diag = R"(ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.025")";
  const std::string xml =
      robot(link("base", "2", diag, R"(<origin xyz="0.1 0.2 0.3" rpy="0 0 1.5707963267948966"/>)") +
            link("arm", "1", diag, R"(<origin rpy="1.5707963267948966 0 0"/>)") +
            joint("j1", "revolute", "base", "arm"));
  wbc::Model m;
  wbc::UrdfError err;
  ASSERT_EQ(wbc::load_urdf_string(xml.c_str(), m, &err), UrdfStatus::kOk) << err.message;
  const wbc::Inertia& b = m.bodies[0].inertia;
  EXPECT_EQ(b.mass_kg, 2.0);
  EXPECT_NEAR((b.com_m - Eigen::Vector3d(0.1, 0.2, 0.3)).norm(), 0.0, 1e-16);
  // Yaw by 90 degrees swaps the x and y moments.
  EXPECT_NEAR(
      (b.rotational_inertia_kgm2 - Eigen::Vector3d(0.02, 0.01, 0.025).asDiagonal().toDenseMatrix())
          .norm(),
      0.0, 1e-15);
  // Roll by 90 degrees swaps the y and z moments.
  const wbc::Inertia& a = m.bodies[1].inertia;
  EXPECT_NEAR(
      (a.rotational_inertia_kgm2 - Eigen::Vector3d(0.01, 0.025, 0.02).asDiagonal().toDenseMatrix())
          .norm(),
      0.0, 1e-15);
}

// Two boxes joined by a fixed joint, against the parallel-axis theorem worked out by hand.
TEST(UrdfLoader, FixedJointMergeMatchesHandComputation) {
  // arm: 1 kg box 0.2 x 0.04 x 0.04 m centred at (0.1, 0, 0).
  const double ma = 1.0;
  const double a_xx = ma * (0.04 * 0.04 + 0.04 * 0.04) / 12.0;
  const double a_yy = ma * (0.2 * 0.2 + 0.04 * 0.04) / 12.0;
  const double a_zz = a_yy;
  // hand: 3 kg box 0.06 x 0.1 x 0.02 m, centred at (0, 0.05, 0.02) in the hand frame, which
  // sits at (0.3, 0, 0) in the arm frame, yawed by +90 degrees.
  const double mh = 3.0;
  const double h_xx = mh * (0.1 * 0.1 + 0.02 * 0.02) / 12.0;
  const double h_yy = mh * (0.06 * 0.06 + 0.02 * 0.02) / 12.0;
  const double h_zz = mh * (0.06 * 0.06 + 0.1 * 0.1) / 12.0;
  char arm_inertia[200];
  char hand_inertia[200];
  std::snprintf(arm_inertia, sizeof arm_inertia,
                "ixx=\"%.17g\" ixy=\"0\" ixz=\"0\" iyy=\"%.17g\" iyz=\"0\" izz=\"%.17g\"", a_xx,
                a_yy, a_zz);
  std::snprintf(hand_inertia, sizeof hand_inertia,
                "ixx=\"%.17g\" ixy=\"0\" ixz=\"0\" iyy=\"%.17g\" iyz=\"0\" izz=\"%.17g\"", h_xx,
                h_yy, h_zz);
  const std::string xml = robot(
      link("base", "2") + link("arm", "1", arm_inertia, R"(<origin xyz="0.1 0 0"/>)") +
      link("hand", "3", hand_inertia, R"(<origin xyz="0 0.05 0.02"/>)") + link("finger", "0.1") +
      joint("shoulder", "revolute", "base", "arm",
            R"(<origin xyz="0 0 -0.1"/><axis xyz="0 1 0"/>)") +
      joint("wrist_fixed", "fixed", "arm", "hand",
            R"(<origin xyz="0.3 0 0" rpy="0 0 1.5707963267948966"/>)") +
      joint("knuckle", "revolute", "hand", "finger",
            R"(<origin xyz="0 0.1 0"/><axis xyz="1 0 0"/>)"));
  wbc::Model m;
  wbc::UrdfError err;
  ASSERT_EQ(wbc::load_urdf_string(xml.c_str(), m, &err), UrdfStatus::kOk) << err.message;
  ASSERT_EQ(m.bodies.size(), 3);
  const int arm = m.find_body("arm");
  const int finger = m.find_body("finger");
  ASSERT_EQ(arm, 1);
  ASSERT_EQ(finger, 2);
  EXPECT_EQ(m.find_body("hand"), -1);  // merged

  // Hand CoM in the arm frame: (0.3, 0, 0) + Rz(90) (0, 0.05, 0.02) = (0.25, 0, 0.02).
  // Total 4 kg, CoM (1 * 0.1 + 3 * 0.25, 0, 3 * 0.02) / 4 = (0.2125, 0, 0.015).
  const wbc::Inertia& in = m.bodies[arm].inertia;
  EXPECT_NEAR(in.mass_kg, 4.0, 1e-15);
  EXPECT_NEAR((in.com_m - Eigen::Vector3d(0.2125, 0.0, 0.015)).norm(), 0.0, 1e-15);
  // Offsets from the merged CoM: arm (-0.1125, 0, -0.015), hand (0.0375, 0, 0.005). The yaw
  // swaps the hand's x and y moments.
  const double ixx = a_xx + h_yy + ma * (0.015 * 0.015) + mh * (0.005 * 0.005);
  const double iyy =
      a_yy + h_xx + ma * (0.1125 * 0.1125 + 0.015 * 0.015) + mh * (0.0375 * 0.0375 + 0.005 * 0.005);
  const double izz = a_zz + h_zz + ma * (0.1125 * 0.1125) + mh * (0.0375 * 0.0375);
  const double ixz = -ma * (-0.1125) * (-0.015) - mh * 0.0375 * 0.005;
  Eigen::Matrix3d expected;
  expected << ixx, 0, ixz, 0, iyy, 0, ixz, 0, izz;
  EXPECT_NEAR((in.rotational_inertia_kgm2 - expected).norm(), 0.0, 1e-15)
      << in.rotational_inertia_kgm2 << "\nexpected\n"
      << expected;
  EXPECT_NEAR(m.total_mass_kg, 6.1, 1e-15);

  // The hand frame and the joint that hangs from it.
  const int hand = m.find_frame("hand");
  ASSERT_GE(hand, 0);
  EXPECT_EQ(m.frames[hand].body, arm);
  const Eigen::Isometry3d& xh = m.frames[hand].body_to_frame;
  EXPECT_NEAR((xh.translation() - Eigen::Vector3d(0.3, 0, 0)).norm(), 0.0, 1e-16);
  Eigen::Matrix3d rz90;
  rz90 << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  EXPECT_NEAR((xh.linear() - rz90).norm(), 0.0, 1e-15);
  const wbc::Body& f = m.bodies[finger];
  EXPECT_EQ(f.parent, arm);
  // (0.3, 0, 0) + Rz(90) (0, 0.1, 0) = (0.2, 0, 0); the yaw is carried over.
  EXPECT_NEAR((f.parent_to_joint.translation() - Eigen::Vector3d(0.2, 0, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((f.parent_to_joint.linear() - rz90).norm(), 0.0, 1e-15);
  EXPECT_EQ(f.axis, Eigen::Vector3d(1, 0, 0));  // in the joint (finger) frame
  EXPECT_NEAR((m.bodies[arm].parent_to_joint.translation() - Eigen::Vector3d(0, 0, -0.1)).norm(),
              0.0, 0.0);
}

TEST(UrdfLoader, BodiesAreParentsFirstWhateverTheJointOrder) {
  // Joints listed leaf first: joint index follows the file, body order the tree.
  const std::string xml =
      robot(link("base") + link("a") + link("b") + link("c") + joint("jc", "revolute", "b", "c") +
            joint("jb", "revolute", "a", "b") + joint("ja", "revolute", "base", "a"));
  wbc::Model m;
  wbc::UrdfError err;
  ASSERT_EQ(wbc::load_urdf_string(xml.c_str(), m, &err), UrdfStatus::kOk) << err.message;
  ASSERT_EQ(m.n_joints, 3);
  EXPECT_STREQ(m.joint_names[0].c_str(), "jc");
  EXPECT_STREQ(m.joint_names[2].c_str(), "ja");
  for (int b = 1; b < m.bodies.size(); ++b) {
    EXPECT_LT(m.bodies[b].parent, b);
    EXPECT_EQ(m.joint_body[m.bodies[b].joint], b);
  }
  EXPECT_STREQ(m.bodies[m.joint_body[0]].name.c_str(), "c");
  EXPECT_EQ(m.bodies[m.joint_body[0]].parent, m.joint_body[1]);
  EXPECT_EQ(m.bodies[m.joint_body[1]].parent, m.joint_body[2]);
  EXPECT_EQ(m.bodies[m.joint_body[2]].parent, 0);
}

std::string chain(int n_joints) {
  std::string links = link("l0");
  std::string joints;
  for (int i = 0; i < n_joints; ++i) {
    links += link("l" + std::to_string(i + 1));
    joints += joint("j" + std::to_string(i), i % 2 ? "prismatic" : "revolute",
                    "l" + std::to_string(i), "l" + std::to_string(i + 1));
  }
  return robot(links + joints);
}

TEST(UrdfCapacity, ExactlyMaxJointsLoads) {
  wbc::Model m;
  wbc::UrdfError err;
  ASSERT_EQ(wbc::load_urdf_string(chain(wbc::kMaxJoints).c_str(), m, &err), UrdfStatus::kOk)
      << err.message;
  EXPECT_EQ(m.n_joints, wbc::kMaxJoints);
  EXPECT_EQ(m.nv(), wbc::kMaxDof);
  EXPECT_EQ(m.bodies.size(), wbc::kMaxBodies);
  EXPECT_EQ(m.frames.size(), wbc::kMaxJoints + 1);
  for (int b = 1; b < m.bodies.size(); ++b) EXPECT_EQ(m.bodies[b].parent, b - 1);
}

TEST(UrdfCapacity, OneJointMoreIsRejected) {
  wbc::Model m;
  wbc::UrdfError err;
  const std::string xml = chain(wbc::kMaxJoints + 1);
  EXPECT_EQ(wbc::load_urdf_string(xml.c_str(), m, &err), UrdfStatus::kTooManyJoints);
  const std::string culprit = "j" + std::to_string(wbc::kMaxJoints);
  EXPECT_NE(std::strstr(err.message, ("'" + culprit + "'").c_str()), nullptr) << err.message;
  EXPECT_EQ(err.line, line_of(xml, "<joint name=\"" + culprit + "\""));
}

TEST(UrdfCapacity, ExactlyMaxFramesLoads) {
  std::string body = link("s0");
  std::string joints;
  for (int i = 1; i < wbc::kMaxFrames; ++i) {
    body += massless("s" + std::to_string(i));
    joints += joint("f" + std::to_string(i), "fixed", "s" + std::to_string(i - 1),
                    "s" + std::to_string(i), "");
  }
  wbc::Model m;
  wbc::UrdfError err;
  ASSERT_EQ(wbc::load_urdf_string(robot(body + joints).c_str(), m, &err), UrdfStatus::kOk)
      << err.message;
  EXPECT_EQ(m.frames.size(), wbc::kMaxFrames);
  EXPECT_EQ(m.bodies.size(), 1);
  EXPECT_EQ(m.n_joints, 0);
}

}  // namespace
