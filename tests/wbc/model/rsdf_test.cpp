// RSDF surfaces: the shared robots' files (counted and compared point by point with a direct
// tinyxml2 reading here), surface frame placement, and one bad file per status.
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "wbc/surfaces.hpp"
#include "wbc/urdf_loader.hpp"

namespace {

namespace fs = std::filesystem;
using wbc::SurfaceStatus;

struct RefSurface {
  std::string name;
  std::string link;
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector2d> points;
};

std::vector<RefSurface> read_reference(const std::string& path) {
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.LoadFile(path.c_str()), tinyxml2::XML_SUCCESS);
  std::vector<RefSurface> out;
  for (const tinyxml2::XMLElement* s = doc.RootElement()->FirstChildElement("planar_surface");
       s != nullptr; s = s->NextSiblingElement("planar_surface")) {
    RefSurface r;
    r.name = s->Attribute("name");
    r.link = s->Attribute("link");
    std::istringstream(s->FirstChildElement("origin")->Attribute("xyz")) >> r.xyz.x() >>
        r.xyz.y() >> r.xyz.z();
    std::istringstream(s->FirstChildElement("origin")->Attribute("rpy")) >> r.rpy.x() >>
        r.rpy.y() >> r.rpy.z();
    for (const tinyxml2::XMLElement* p = s->FirstChildElement("points")->FirstChildElement("point");
         p != nullptr; p = p->NextSiblingElement("point")) {
      Eigen::Vector2d xy;
      std::istringstream(p->Attribute("xy")) >> xy.x() >> xy.y();
      r.points.push_back(xy);
    }
    out.push_back(r);
  }
  return out;
}

// Elementary rotations multiplied out by hand: R = Rz(y) Ry(p) Rx(r).
Eigen::Matrix3d rpy_matrix(const Eigen::Vector3d& rpy) {
  const double cr = std::cos(rpy.x()), sr = std::sin(rpy.x());
  const double cp = std::cos(rpy.y()), sp = std::sin(rpy.y());
  const double cy = std::cos(rpy.z()), sy = std::sin(rpy.z());
  Eigen::Matrix3d rx, ry, rz;
  rx << 1, 0, 0, 0, cr, -sr, 0, sr, cr;
  ry << cp, 0, sp, 0, 1, 0, -sp, 0, cp;
  rz << cy, -sy, 0, sy, cy, 0, 0, 0, 1;
  return rz * ry * rx;
}

struct RobotCase {
  const char* label;
  const char* dir;
  const char* urdf;
  int surfaces;
};

class SharedRsdf : public ::testing::TestWithParam<RobotCase> {};

TEST_P(SharedRsdf, LoadsEverySurface) {
  const RobotCase c = GetParam();
  const std::string dir = std::string(BALANCE_SHARED_DIR) + "/models/" + c.dir;
  if (!fs::exists(dir)) GTEST_SKIP() << "shared models not available: " << dir;
  wbc::Model m;
  wbc::UrdfError err;
  ASSERT_EQ(wbc::load_urdf_file((dir + "/" + c.urdf).c_str(), m, &err), wbc::UrdfStatus::kOk)
      << err.message;
  const int link_frames = m.frames.size();
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".rsdf") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  ASSERT_EQ(files.size(), 4u);
  wbc::SurfaceSet set;
  std::vector<RefSurface> ref;
  for (const std::string& f : files) {
    char message[256];
    ASSERT_EQ(wbc::load_rsdf_file(f.c_str(), m, set, message, sizeof message), SurfaceStatus::kOk)
        << f << ": " << message;
    for (const RefSurface& r : read_reference(f)) ref.push_back(r);
  }
  ASSERT_EQ(set.surfaces.size(), c.surfaces);
  ASSERT_EQ(static_cast<int>(ref.size()), c.surfaces);
  EXPECT_EQ(m.frames.size(), link_frames + c.surfaces);
  for (const RefSurface& r : ref) {
    const int i = set.find(r.name.c_str());
    ASSERT_GE(i, 0) << r.name;
    const wbc::Surface& s = set.surfaces[i];
    ASSERT_EQ(s.points_m.size(), static_cast<int>(r.points.size())) << r.name;
    for (int k = 0; k < s.points_m.size(); ++k) {
      EXPECT_EQ(s.points_m[k], r.points[static_cast<std::size_t>(k)]) << r.name << " point " << k;
    }
    ASSERT_GE(s.frame, link_frames);
    EXPECT_EQ(m.find_frame(r.name.c_str()), s.frame);
    const int lf = m.find_frame(r.link.c_str());
    ASSERT_GE(lf, 0);
    const wbc::Frame& sf = m.frames[s.frame];
    EXPECT_EQ(sf.body, m.frames[lf].body);
    const Eigen::Isometry3d expected = m.frames[lf].body_to_frame * Eigen::Translation3d(r.xyz) *
                                       Eigen::Isometry3d(rpy_matrix(r.rpy));
    EXPECT_NEAR((sf.body_to_frame.matrix() - expected.matrix()).norm(), 0.0, 1e-15) << r.name;
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, SharedRsdf,
                         ::testing::Values(RobotCase{"jvrc1", "jvrc1", "jvrc1.urdf", 4},
                                           RobotCase{"hrp4c", "hrp4c", "HRP4Cmain.urdf", 6}),
                         [](const ::testing::TestParamInfo<RobotCase>& p) {
                           return std::string(p.param.label);
                         });

TEST(SharedRsdf, Hrp4cHandSurfaceIsAnalytic) {
  const std::string dir = std::string(BALANCE_SHARED_DIR) + "/models/hrp4c";
  if (!fs::exists(dir)) GTEST_SKIP() << "shared models not available: " << dir;
  wbc::Model m;
  ASSERT_EQ(wbc::load_urdf_file((dir + "/HRP4Cmain.urdf").c_str(), m), wbc::UrdfStatus::kOk);
  wbc::SurfaceSet set;
  ASSERT_EQ(wbc::load_rsdf_file((dir + "/L_WRIST_R_LINK.rsdf").c_str(), m, set),
            SurfaceStatus::kOk);
  ASSERT_EQ(set.surfaces.size(), 1);
  const wbc::Surface& s = set.surfaces[0];
  EXPECT_STREQ(s.name.c_str(), "LeftHand");
  EXPECT_EQ(s.points_m.size(), 5);
  EXPECT_EQ(s.points_m[2], Eigen::Vector2d(-0.022, -0.0076));
  const wbc::Frame& f = m.frames[s.frame];
  EXPECT_EQ(f.body, m.find_body("L_WRIST_R_LINK"));
  // rpy (-pi/2, 0, 0): the contact normal (surface z) is the link's +y.
  EXPECT_NEAR((f.body_to_frame.linear().col(2) - Eigen::Vector3d(0, 1, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((f.body_to_frame.linear().col(0) - Eigen::Vector3d(1, 0, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((f.body_to_frame.translation() - Eigen::Vector3d(-0.018, -0.01, -0.0713)).norm(), 0.0,
              1e-17);
}

// Our own model (in the repository: never skipped).
TEST(Hrp4Model, UrdfAndSurfacesLoad) {
  const std::string dir = std::string(WBC_MODELS_DIR) + "/hrp4";
  wbc::Model m;
  wbc::UrdfError err;
  ASSERT_EQ(wbc::load_urdf_file((dir + "/hrp4.urdf").c_str(), m, &err), wbc::UrdfStatus::kOk)
      << err.message;
  EXPECT_EQ(m.n_joints, 34);
  EXPECT_EQ(m.nv(), 40);
  wbc::SurfaceSet set;
  char msg[256];
  ASSERT_EQ(wbc::load_rsdf_file((dir + "/hrp4.rsdf").c_str(), m, set, msg, sizeof msg),
            SurfaceStatus::kOk)
      << msg;
  ASSERT_EQ(set.surfaces.size(), 4);
  // The RSDF states that its surfaces coincide with the URDF's sole and palm frames.
  const char* pairs[4][2] = {{"RightFoot", "R_SOLE"},
                             {"LeftFoot", "L_SOLE"},
                             {"RightHand", "R_PALM"},
                             {"LeftHand", "L_PALM"}};
  for (const auto& pair : pairs) {
    const int si = set.find(pair[0]);
    const int fi = m.find_frame(pair[1]);
    ASSERT_GE(si, 0) << pair[0];
    ASSERT_GE(fi, 0) << pair[1];
    EXPECT_EQ(set.surfaces[si].points_m.size(), 4);
    const wbc::Frame& s_frame = m.frames[set.surfaces[si].frame];
    const wbc::Frame& u_frame = m.frames[fi];
    EXPECT_EQ(s_frame.body, u_frame.body) << pair[0];
    EXPECT_NEAR((s_frame.body_to_frame.matrix() - u_frame.body_to_frame.matrix()).norm(), 0.0,
                1e-12)
        << pair[0] << " vs " << pair[1];
  }
}

// A small model: base, a revolute arm and a sensor link merged into the arm.
wbc::Model small_model() {
  const char* xml = R"(<robot name="r">
<link name="base"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
<link name="arm"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
<link name="sensor"/>
<joint name="j" type="revolute"><parent link="base"/><child link="arm"/><limit lower="-1" upper="1"/></joint>
<joint name="f" type="fixed"><parent link="arm"/><child link="sensor"/><origin xyz="0.1 0.2 0.3" rpy="0 0 1.5707963267948966"/></joint>
</robot>)";
  wbc::Model m;
  wbc::UrdfError err;
  EXPECT_EQ(wbc::load_urdf_string(xml, m, &err), wbc::UrdfStatus::kOk) << err.message;
  return m;
}

std::string surface(const std::string& name, const std::string& link, int n_points,
                    const std::string& origin = R"(xyz="0 0 -0.1" rpy="0 0 0")",
                    const std::string& first_point = "0.1 0.1") {
  std::string s = "<planar_surface name=\"" + name + "\" link=\"" + link + "\"><origin " + origin +
                  "/><points>";
  for (int i = 0; i < n_points; ++i) {
    s += "<point xy=\"" +
         (i == 0 ? first_point : std::to_string(0.01 * i) + " " + std::to_string(0.02 * i * i)) +
         "\"/>";
  }
  return s + "</points></planar_surface>\n";
}

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/wbc_rsdf_" + name + ".rsdf";
  std::ofstream(path) << text;
  return path;
}

std::string rsdf(const std::string& body) { return "<robot name=\"r\">\n" + body + "</robot>\n"; }

TEST(Rsdf, SurfaceOnAMergedLinkAndSkippedKinds) {
  wbc::Model m = small_model();
  const std::string path = write_file(
      "merged",
      rsdf(surface("Pad", "sensor", 4, R"(xyz="0 0 0.05" rpy="3.141592653589793 0 0")") +
           "<gripper_surface name=\"G\" link=\"arm\"><origin xyz=\"0 0 0\"/></gripper_surface>\n"
           "<cylindrical_surface name=\"C\" link=\"nowhere\" radius=\"0.1\"/>\n"));
  wbc::SurfaceSet set;
  char msg[256];
  ASSERT_EQ(wbc::load_rsdf_file(path.c_str(), m, set, msg, sizeof msg), SurfaceStatus::kOk) << msg;
  ASSERT_EQ(set.surfaces.size(), 1);
  EXPECT_EQ(set.find("G"), -1);
  EXPECT_EQ(set.find("Pad"), 0);
  const wbc::Frame& f = m.frames[set.surfaces[0].frame];
  EXPECT_EQ(f.body, 1);
  // Sensor at (0.1, 0.2, 0.3), yawed 90 degrees; the pad 5 cm along its z, flipped about x.
  EXPECT_NEAR((f.body_to_frame.translation() - Eigen::Vector3d(0.1, 0.2, 0.35)).norm(), 0.0, 1e-16);
  Eigen::Matrix3d r;
  r << 0, 1, 0, 1, 0, 0, 0, 0, -1;  // Rz(90) Rx(180)
  EXPECT_NEAR((f.body_to_frame.linear() - r).norm(), 0.0, 1e-15);
}

struct BadCase {
  const char* label;
  std::string text;  // file contents ("" = the file does not exist)
  SurfaceStatus status;
  std::string culprit;
};

class BadRsdf : public ::testing::TestWithParam<int> {};

std::vector<BadCase> bad_cases() {
  std::string many;
  for (int i = 0; i <= wbc::kMaxSurfaces; ++i) many += surface("S" + std::to_string(i), "arm", 3);
  return {
      {"missing", "", SurfaceStatus::kFileNotFound, "wbc_rsdf_missing"},
      {"malformed", "<robot><planar_surface name=\"A\" link=\"arm\">\n</robot>",
       SurfaceStatus::kXmlError, "line"},
      {"no_robot", "<surfaces/>", SurfaceStatus::kXmlError, "robot"},
      {"unknown_link", rsdf(surface("Foot", "ghost", 4)), SurfaceStatus::kUnknownLink, "ghost"},
      {"bad_point", rsdf(surface("Foot", "arm", 4, R"(xyz="0 0 0")", "0.1")),
       SurfaceStatus::kBadNumber, "Foot"},
      {"bad_origin", rsdf(surface("Foot", "arm", 4, R"(xyz="0 zero 0")")),
       SurfaceStatus::kBadNumber, "Foot"},
      {"too_many_points", rsdf(surface("Foot", "arm", wbc::kMaxSurfacePoints + 1)),
       SurfaceStatus::kTooManyPoints, "Foot"},
      {"too_few_points", rsdf(surface("Foot", "arm", 2)), SurfaceStatus::kTooFewPoints, "Foot"},
      {"duplicate_in_file", rsdf(surface("Foot", "arm", 3) + surface("Foot", "base", 3)),
       SurfaceStatus::kDuplicateName, "Foot"},
      {"named_as_a_link", rsdf(surface("sensor", "arm", 3)), SurfaceStatus::kDuplicateName,
       "sensor"},
      {"too_many_surfaces", rsdf(many), SurfaceStatus::kTooManySurfaces,
       "S" + std::to_string(wbc::kMaxSurfaces)},
  };
}

TEST_P(BadRsdf, StatusAndMessage) {
  const BadCase c = bad_cases()[static_cast<std::size_t>(GetParam())];
  wbc::Model m = small_model();
  const int frames = m.frames.size();
  std::string path = ::testing::TempDir() + "/wbc_rsdf_missing.rsdf";
  if (c.text.empty()) {
    fs::remove(path);
  } else {
    path = write_file(c.label, c.text);
  }
  wbc::SurfaceSet set;
  char msg[256] = "unset";
  EXPECT_EQ(wbc::load_rsdf_file(path.c_str(), m, set, msg, sizeof msg), c.status) << msg;
  EXPECT_NE(std::strstr(msg, c.culprit.c_str()), nullptr) << c.label << ": " << msg;
  // All or nothing.
  EXPECT_EQ(set.surfaces.size(), 0);
  EXPECT_EQ(m.frames.size(), frames);
}

INSTANTIATE_TEST_SUITE_P(Cases, BadRsdf, ::testing::Range(0, static_cast<int>(bad_cases().size())),
                         [](const ::testing::TestParamInfo<int>& p) {
                           return std::string(bad_cases()[static_cast<std::size_t>(p.param)].label);
                         });

TEST(Rsdf, SecondLoadOfTheSameFileIsADuplicate) {
  wbc::Model m = small_model();
  const std::string path = write_file("twice", rsdf(surface("Foot", "arm", 4)));
  wbc::SurfaceSet set;
  ASSERT_EQ(wbc::load_rsdf_file(path.c_str(), m, set), SurfaceStatus::kOk);
  char msg[256];
  EXPECT_EQ(wbc::load_rsdf_file(path.c_str(), m, set, msg, sizeof msg),
            SurfaceStatus::kDuplicateName);
  EXPECT_NE(std::strstr(msg, "Foot"), nullptr) << msg;
  EXPECT_EQ(set.surfaces.size(), 1);
}

TEST(Rsdf, NoRoomForTheSurfaceFrame) {
  wbc::Model m = small_model();
  while (m.frames.size() < wbc::kMaxFrames) {
    ASSERT_GE(wbc::add_frame(m, ("user" + std::to_string(m.frames.size())).c_str(), 0,
                             Eigen::Isometry3d::Identity()),
              0);
  }
  const std::string path = write_file("full", rsdf(surface("Foot", "arm", 4)));
  wbc::SurfaceSet set;
  char msg[256];
  EXPECT_EQ(wbc::load_rsdf_file(path.c_str(), m, set, msg, sizeof msg),
            SurfaceStatus::kTooManyFrames);
  EXPECT_NE(std::strstr(msg, "full"), nullptr) << msg;
  EXPECT_EQ(set.surfaces.size(), 0);
}

TEST(Rsdf, EveryStatusHasAName) {
  for (int s = 0; s <= static_cast<int>(SurfaceStatus::kTooManyFrames); ++s) {
    EXPECT_STRNE(wbc::to_string(static_cast<SurfaceStatus>(s)), "unknown status");
  }
}

}  // namespace
