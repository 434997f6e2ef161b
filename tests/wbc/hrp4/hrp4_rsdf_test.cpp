// models/hrp4/hrp4.rsdf against the URDF frames (both read by test-side parsers: tinyxml2 for
// the RSDF, liburdfdom for the URDF): same link and placement as R_SOLE / L_SOLE / R_PALM /
// L_PALM, the force-direction convention, and the polygons (convex, counter-clockwise about z,
// centred, the sizes of the soles' collision boxes and the palms of the box-pushing stance).
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "hrp4/hrp4.hpp"
#include "urdfdom_chain.hpp"

namespace {

struct RsdfSurface {
  std::string link;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Vector2d> points;
};

std::vector<double> numbers(const char* text) {
  std::vector<double> v;
  std::istringstream in(text == nullptr ? "" : text);
  double x;
  while (in >> x) v.push_back(x);
  return v;
}

std::map<std::string, RsdfSurface> parse_rsdf(const std::string& path) {
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.LoadFile(path.c_str()), tinyxml2::XML_SUCCESS) << path;
  std::map<std::string, RsdfSurface> out;
  const auto* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) return out;
  for (const auto* s = robot->FirstChildElement("planar_surface"); s != nullptr;
       s = s->NextSiblingElement("planar_surface")) {
    RsdfSurface surface;
    surface.link = s->Attribute("link");
    const auto* o = s->FirstChildElement("origin");
    const auto xyz = numbers(o->Attribute("xyz"));
    const auto rpy = numbers(o->Attribute("rpy"));
    surface.origin.translation() = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
    // URDF / RSDF rpy: R = Rz(yaw) Ry(pitch) Rx(roll).
    surface.origin.linear() = (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    for (const auto* p = s->FirstChildElement("points")->FirstChildElement("point"); p != nullptr;
         p = p->NextSiblingElement("point")) {
      const auto xy = numbers(p->Attribute("xy"));
      surface.points.emplace_back(xy[0], xy[1]);
    }
    out[s->Attribute("name")] = surface;
  }
  return out;
}

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

TEST(Hrp4Rsdf, SurfacesCoincideWithTheUrdfContactFrames) {
  const auto surfaces = parse_rsdf(hrp4_test::rsdf_path());
  const auto model = hrp4_test::parse_hrp4();
  const std::map<std::string, std::string> frame_of = {{hrp4::kRightFootSurface, hrp4::kRightSole},
                                                       {hrp4::kLeftFootSurface, hrp4::kLeftSole},
                                                       {hrp4::kRightHandSurface, hrp4::kRightPalm},
                                                       {hrp4::kLeftHandSurface, hrp4::kLeftPalm}};
  EXPECT_EQ(surfaces.size(), 4u);
  for (const auto& [name, frame] : frame_of) {
    ASSERT_TRUE(surfaces.count(name)) << name;
    const RsdfSurface& s = surfaces.at(name);
    // Compare in the BODY frame at a posture where every joint is non-zero (so that a surface
    // attached to the wrong body of the chain cannot agree by accident).
    hrp4_test::JointMap q;
    for (const auto& [jn, j] : model->joints_) {
      if (j->type != urdf::Joint::FIXED) q[jn] = 0.5 * (j->limits->lower + j->limits->upper) + 0.05;
    }
    const Eigen::Isometry3d a = hrp4_test::link_in_root(*model, s.link, q) * s.origin;
    const Eigen::Isometry3d b = hrp4_test::link_in_root(*model, frame, q);
    EXPECT_LT((a.translation() - b.translation()).norm(), 1e-9) << name;
    EXPECT_LT((a.linear() - b.linear()).norm(), 1e-9) << name;
  }
}

TEST(Hrp4Rsdf, PolygonsAreConvexCentredAndSized) {
  const auto surfaces = parse_rsdf(hrp4_test::rsdf_path());
  const auto model = hrp4_test::parse_hrp4();
  for (const auto& [name, s] : surfaces) {
    ASSERT_GE(s.points.size(), 3u) << name;
    double area = 0.0;
    Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
    const size_t n = s.points.size();
    for (size_t i = 0; i < n; ++i) {
      const auto& p0 = s.points[i];
      const auto& p1 = s.points[(i + 1) % n];
      const auto& p2 = s.points[(i + 2) % n];
      EXPECT_GT(cross2(p1 - p0, p2 - p1), 0.0) << name << " convex, counter-clockwise";
      area += 0.5 * cross2(p0, p1);
      lo = lo.cwiseMin(p0);
      hi = hi.cwiseMax(p0);
    }
    EXPECT_LT((0.5 * (lo + hi)).norm(), 1e-12) << name << " centred on the frame";
    const Eigen::Vector2d size = hi - lo;
    if (name.ends_with("Foot")) {
      // The sole rectangle is the bottom face of the foot's collision box.
      const auto foot = model->getLink(name == "RightFoot" ? "R_ANKLE_R_LINK" : "L_ANKLE_R_LINK");
      const auto& box = dynamic_cast<const urdf::Box&>(*foot->collision_array.at(0)->geometry);
      EXPECT_NEAR(size.x(), box.dim.x, 1e-12) << name;
      EXPECT_NEAR(size.y(), box.dim.y, 1e-12) << name;
      EXPECT_NEAR(area, box.dim.x * box.dim.y, 1e-12) << name;
    } else {
      // About 0.06 m across the palm and 0.08 m along it (the box-pushing stance's palm).
      EXPECT_NEAR(size.x(), 0.06, 1e-12) << name;
      EXPECT_NEAR(size.y(), 0.08, 1e-12) << name;
      EXPECT_NEAR(area, 0.06 * 0.08, 1e-12) << name;
    }
  }
}

// The mc_rtc convention: z is the force the environment applies on the robot. At half-sitting
// the soles' z is +z world; in the box-pushing postures the right palm's z is +z (table pushes
// up) and the left palm's -x (the box pushes back); here, simply: the force enters the link,
// i.e. moving along +z from the surface goes into the link's collision box.
TEST(Hrp4Rsdf, ForceDirectionPointsIntoTheLink) {
  const auto surfaces = parse_rsdf(hrp4_test::rsdf_path());
  const auto model = hrp4_test::parse_hrp4();
  for (const auto& [name, s] : surfaces) {
    const auto link = model->getLink(s.link);
    ASSERT_EQ(link->collision_array.size(), 1u) << name;
    const auto& box = dynamic_cast<const urdf::Box&>(*link->collision_array[0]->geometry);
    const Eigen::Isometry3d box_in_link = hrp4_test::to_eigen(link->collision_array[0]->origin);
    auto inside = [&](const Eigen::Vector3d& p_link) {
      const Eigen::Vector3d p = box_in_link.inverse() * p_link;
      return std::abs(p.x()) < box.dim.x / 2 && std::abs(p.y()) < box.dim.y / 2 &&
             std::abs(p.z()) < box.dim.z / 2;
    };
    const Eigen::Vector3d z = s.origin.linear().col(2);
    for (const auto& p : s.points) {
      // Points slightly shrunk towards the centre so that they are not on the box edges.
      const Eigen::Vector3d c = s.origin * Eigen::Vector3d(0.9 * p.x(), 0.9 * p.y(), 0.0);
      EXPECT_TRUE(inside(c + 0.005 * z)) << name;
      EXPECT_FALSE(inside(c - 0.005 * z)) << name;
    }
  }
}

}  // namespace
