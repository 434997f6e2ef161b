// The URDF loader against an independent parser (urdfdom): joints, limits, axes, total mass,
// per-link world placement (at zero and random joint positions) and the merged mass
// properties of every body, with both forward kinematics written here from scratch.
#include <gtest/gtest.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "wbc/urdf_loader.hpp"

namespace {

using wbc::Isometry3;
using wbc::Matrix3;
using wbc::Vector3;

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Case {
  const char* label;
  std::string path;
  bool shared;  // under ../shared (skip when absent) or in the repo (must exist)
  int expected_joints;
};

std::vector<Case> cases() {
  const std::string shared = BALANCE_SHARED_DIR;
  return {
      {"hrp4c", shared + "/models/hrp4c/HRP4Cmain.urdf", true, 42},
      {"jvrc1", shared + "/models/jvrc1/jvrc1.urdf", true, 44},
      {"hrp4", std::string(WBC_MODELS_DIR) + "/hrp4/hrp4.urdf", false, 34},
  };
}

Isometry3 to_iso(const urdf::Pose& p) {
  Isometry3 x = Isometry3::Identity();
  x.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  x.translation() = Vector3(p.position.x, p.position.y, p.position.z);
  return x;
}

Vector3 to_vec(const urdf::Vector3& v) { return Vector3(v.x, v.y, v.z); }

bool movable(const urdf::Joint& j) {
  return j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS ||
         j.type == urdf::Joint::PRISMATIC;
}

Isometry3 joint_motion(bool prismatic, const Vector3& unit_axis, double q) {
  Isometry3 x = Isometry3::Identity();
  if (prismatic) {
    x.translation() = q * unit_axis;
  } else {
    x.linear() = Eigen::AngleAxisd(q, unit_axis).toRotationMatrix();
  }
  return x;
}

// World placement of every link from urdfdom's tree (root at the identity).
void urdf_fk(const urdf::ModelInterface& u, const urdf::LinkConstSharedPtr& link,
             const Isometry3& x_world_link, const std::map<std::string, double>& q,
             std::map<std::string, Isometry3>& out) {
  out[link->name] = x_world_link;
  for (const auto& child : link->child_links) {
    const urdf::Joint& j = *child->parent_joint;
    Isometry3 x = x_world_link * to_iso(j.parent_to_joint_origin_transform);
    if (movable(j)) {
      x = x *
          joint_motion(j.type == urdf::Joint::PRISMATIC, to_vec(j.axis).normalized(), q.at(j.name));
    }
    urdf_fk(u, child, x, q, out);
  }
}

// World placement of every body of our model (bodies are stored parents first).
std::vector<Isometry3> model_fk(const wbc::Model& m, const std::map<std::string, double>& q) {
  std::vector<Isometry3> x(static_cast<std::size_t>(m.bodies.size()), Isometry3::Identity());
  for (int b = 1; b < m.bodies.size(); ++b) {
    const wbc::Body& body = m.bodies[b];
    EXPECT_LT(body.parent, b);
    const double qj = q.at(m.joint_names[static_cast<std::size_t>(body.joint)].c_str());
    x[static_cast<std::size_t>(b)] =
        x[static_cast<std::size_t>(body.parent)] * body.parent_to_joint *
        joint_motion(body.type == wbc::JointType::kPrismatic, body.axis, qj);
  }
  return x;
}

// Movable joint names in the order of the file's top-level <joint> elements.
std::vector<std::string> file_joint_order(const std::string& path) {
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.LoadFile(path.c_str()), tinyxml2::XML_SUCCESS);
  std::vector<std::string> names;
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  for (const tinyxml2::XMLElement* j = robot->FirstChildElement("joint"); j != nullptr;
       j = j->NextSiblingElement("joint")) {
    if (std::string(j->Attribute("type")) != "fixed") names.emplace_back(j->Attribute("name"));
  }
  return names;
}

// Mass, first moment and inertia about the world origin, all in world axes.
struct WorldMass {
  double mass = 0.0;
  Vector3 first = Vector3::Zero();
  Matrix3 inertia = Matrix3::Zero();
  void add(double m, const Vector3& c_world, const Matrix3& i_com_world) {
    mass += m;
    first += m * c_world;
    inertia += i_com_world +
               m * (c_world.squaredNorm() * Matrix3::Identity() - c_world * c_world.transpose());
  }
};

class UrdfOracle : public ::testing::TestWithParam<int> {};

TEST_P(UrdfOracle, MatchesUrdfdom) {
  const Case c = cases()[static_cast<std::size_t>(GetParam())];
  if (!std::filesystem::exists(c.path)) {
    if (c.shared) GTEST_SKIP() << "shared models not available: " << c.path;
    FAIL() << "repository model missing: " << c.path;
  }
  const urdf::ModelInterfaceSharedPtr u = urdf::parseURDFFile(c.path);
  ASSERT_TRUE(u) << "urdfdom cannot parse " << c.path;

  wbc::Model m;
  wbc::UrdfError err;
  ASSERT_EQ(wbc::load_urdf_file(c.path.c_str(), m, &err), wbc::UrdfStatus::kOk) << err.message;
  EXPECT_EQ(err.status, wbc::UrdfStatus::kOk);
  EXPECT_STREQ(m.robot_name.c_str(), u->getName().c_str());

  // Joints: count, names and file order.
  std::set<std::string> urdf_movable;
  for (const auto& [name, j] : u->joints_) {
    if (movable(*j)) urdf_movable.insert(name);
  }
  EXPECT_EQ(m.n_joints, c.expected_joints);
  ASSERT_EQ(m.n_joints, static_cast<int>(urdf_movable.size()));
  const std::vector<std::string> order = file_joint_order(c.path);
  ASSERT_EQ(order.size(), urdf_movable.size());
  ASSERT_EQ(m.bodies.size(), m.n_joints + 1);
  for (int j = 0; j < m.n_joints; ++j) {
    const std::string name = m.joint_names[static_cast<std::size_t>(j)].c_str();
    EXPECT_EQ(name, order[static_cast<std::size_t>(j)]) << "joint index " << j;
    ASSERT_EQ(urdf_movable.count(name), 1u) << name;
    EXPECT_EQ(m.find_joint(name.c_str()), j);
    const urdf::Joint& uj = *u->getJoint(name);
    const int b = m.joint_body[static_cast<std::size_t>(j)];
    ASSERT_GT(b, 0);
    ASSERT_LT(b, m.bodies.size());
    const wbc::Body& body = m.bodies[b];
    EXPECT_EQ(body.joint, j);
    EXPECT_STREQ(body.name.c_str(), uj.child_link_name.c_str());
    EXPECT_EQ(body.type == wbc::JointType::kPrismatic, uj.type == urdf::Joint::PRISMATIC);
    EXPECT_NEAR((body.axis - to_vec(uj.axis).normalized()).norm(), 0.0, 1e-15) << name;
    // Limits (urdfdom keeps 0 for "unknown" velocity / effort; we store +inf).
    const wbc::JointLimits& l = m.limits[static_cast<std::size_t>(j)];
    ASSERT_TRUE(uj.limits) << name;
    if (uj.type == urdf::Joint::CONTINUOUS) {
      EXPECT_EQ(l.position_min, -kInf);
      EXPECT_EQ(l.position_max, kInf);
    } else {
      EXPECT_EQ(l.position_min, uj.limits->lower) << name;
      EXPECT_EQ(l.position_max, uj.limits->upper) << name;
    }
    EXPECT_EQ(l.velocity_max, uj.limits->velocity > 0.0 ? uj.limits->velocity : kInf) << name;
    EXPECT_EQ(l.effort_max, uj.limits->effort > 0.0 ? uj.limits->effort : kInf) << name;
  }
  // The root link is the floating base.
  EXPECT_STREQ(m.bodies[0].name.c_str(), u->getRoot()->name.c_str());
  EXPECT_EQ(m.bodies[0].parent, -1);
  EXPECT_EQ(m.bodies[0].joint, -1);

  // Total mass.
  double mass = 0.0;
  for (const auto& [name, link] : u->links_) {
    if (link->inertial) mass += link->inertial->mass;
  }
  EXPECT_NEAR(m.total_mass_kg, mass, 1e-12 * mass);
  double body_mass = 0.0;
  for (const wbc::Body& b : m.bodies) body_mass += b.inertia.mass_kg;
  EXPECT_NEAR(body_mass, mass, 1e-12 * mass);

  // Every link is a frame.
  ASSERT_EQ(m.frames.size(), static_cast<int>(u->links_.size()));

  // Which moving body each urdfdom link belongs to: climb through fixed joints.
  std::map<std::string, std::string> owner;
  for (const auto& [name, link] : u->links_) {
    urdf::LinkConstSharedPtr l = link;
    while (l->parent_joint && l->parent_joint->type == urdf::Joint::FIXED) l = l->getParent();
    owner[name] = l->name;
  }

  std::mt19937 rng(20240611u + static_cast<unsigned>(GetParam()));
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  double worst_pos = 0.0;
  double worst_rot = 0.0;
  double worst_mass_rel = 0.0;
  for (int trial = 0; trial < 21; ++trial) {
    std::map<std::string, double> q;
    for (const std::string& name : urdf_movable) q[name] = trial == 0 ? 0.0 : angle(rng);
    std::map<std::string, Isometry3> x_urdf;
    urdf_fk(*u, u->getRoot(), Isometry3::Identity(), q, x_urdf);
    const std::vector<Isometry3> x_body = model_fk(m, q);
    // Placement of every link.
    for (const auto& [name, x_ref] : x_urdf) {
      const int f = m.find_frame(name.c_str());
      ASSERT_GE(f, 0) << name;
      const wbc::Frame& fr = m.frames[f];
      EXPECT_EQ(m.bodies[fr.body].name.c_str(), owner[name]) << name;
      const Isometry3 x = x_body[static_cast<std::size_t>(fr.body)] * fr.body_to_frame;
      const double dp = (x.translation() - x_ref.translation()).norm();
      const double dr = (x.linear() - x_ref.linear()).norm();
      worst_pos = std::max(worst_pos, dp);
      worst_rot = std::max(worst_rot, dr);
      EXPECT_LT(dp, 1e-12) << name << " trial " << trial;
      EXPECT_LT(dr, 1e-12) << name << " trial " << trial;
    }
    // Merged mass properties per body, in the world frame.
    std::map<std::string, WorldMass> ref;
    for (const auto& [name, link] : u->links_) {
      if (!link->inertial) continue;
      const urdf::Inertial& in = *link->inertial;
      const Isometry3 x_inertial = x_urdf[name] * to_iso(in.origin);
      Matrix3 i_c;
      i_c << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      ref[owner[name]].add(in.mass, x_inertial.translation(),
                           x_inertial.linear() * i_c * x_inertial.linear().transpose());
    }
    for (int b = 0; b < m.bodies.size(); ++b) {
      const wbc::Inertia& in = m.bodies[b].inertia;
      const Isometry3& x = x_body[static_cast<std::size_t>(b)];
      WorldMass ours;
      ours.add(in.mass_kg, x * in.com_m,
               x.linear() * in.rotational_inertia_kgm2 * x.linear().transpose());
      const WorldMass& r = ref[m.bodies[b].name.c_str()];
      const double scale = std::max(1.0, r.inertia.norm());
      const double e_mass = std::abs(ours.mass - r.mass) / r.mass;
      const double e_first = (ours.first - r.first).norm() / r.mass;
      const double e_inertia = (ours.inertia - r.inertia).norm() / scale;
      worst_mass_rel = std::max({worst_mass_rel, e_mass, e_first, e_inertia});
      EXPECT_LT(e_mass, 1e-12) << m.bodies[b].name.c_str();
      EXPECT_LT(e_first, 1e-12) << m.bodies[b].name.c_str();
      EXPECT_LT(e_inertia, 1e-12) << m.bodies[b].name.c_str();
      EXPECT_LT((in.rotational_inertia_kgm2 - in.rotational_inertia_kgm2.transpose()).norm(),
                1e-15);
    }
  }
  RecordProperty("worst_position_error_m", std::to_string(worst_pos));
  std::printf(
      "[%s] worst link placement error: %.3g m, %.3g (rotation); worst mass-property "
      "error %.3g; total mass %.6f kg\n",
      c.label, worst_pos, worst_rot, worst_mass_rel, m.total_mass_kg);
}

// The reader's document (what the simulator's robot is filled from) against urdfdom: every
// link in file order with its inertial (mass, origin, inertia as written) and its collision
// boxes (origin, size), every joint with its type, links, origin, axis and raw <limit>.
TEST_P(UrdfOracle, DocumentMatchesUrdfdom) {
  const Case c = cases()[static_cast<std::size_t>(GetParam())];
  if (!std::filesystem::exists(c.path)) {
    if (c.shared) GTEST_SKIP() << "shared models not available: " << c.path;
    FAIL() << "missing " << c.path;
  }
  const urdf::ModelInterfaceSharedPtr u = urdf::parseURDFFile(c.path);
  ASSERT_TRUE(u);
  wbc::UrdfDocument doc;
  wbc::UrdfError error;
  ASSERT_EQ(wbc::read_urdf_file(c.path.c_str(), doc, &error), wbc::UrdfStatus::kOk)
      << error.message;
  // File order, from the XML itself (urdfdom keeps maps).
  tinyxml2::XMLDocument xml;
  ASSERT_EQ(xml.LoadFile(c.path.c_str()), tinyxml2::XML_SUCCESS);
  std::vector<std::string> link_order, joint_order;
  const tinyxml2::XMLElement* robot = xml.FirstChildElement("robot");
  for (auto* e = robot->FirstChildElement("link"); e; e = e->NextSiblingElement("link"))
    link_order.emplace_back(e->Attribute("name"));
  for (auto* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint"))
    joint_order.emplace_back(e->Attribute("name"));
  ASSERT_EQ(doc.links.size(), link_order.size());
  ASSERT_EQ(doc.joints.size(), joint_order.size());
  EXPECT_EQ(doc.links[static_cast<std::size_t>(doc.root_link)].name, u->getRoot()->name);
  int boxes = 0;
  for (std::size_t i = 0; i < doc.links.size(); ++i) {
    const wbc::UrdfLink& l = doc.links[i];
    ASSERT_EQ(l.name, link_order[i]);
    const urdf::LinkConstSharedPtr ul = u->getLink(l.name);
    ASSERT_TRUE(ul);
    ASSERT_EQ(l.inertial.present, static_cast<bool>(ul->inertial)) << l.name;
    if (ul->inertial) {
      const urdf::Inertial& in = *ul->inertial;
      EXPECT_EQ(l.inertial.mass_kg, in.mass) << l.name;
      EXPECT_LT((l.inertial.origin.matrix() - to_iso(in.origin).matrix()).norm(), 1e-12) << l.name;
      Matrix3 i_c;
      i_c << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      EXPECT_EQ(l.inertial.inertia_kgm2, i_c) << l.name;
    }
    std::vector<const urdf::Collision*> ub;
    for (const auto& col : ul->collision_array)
      if (col && col->geometry && col->geometry->type == urdf::Geometry::BOX)
        ub.push_back(col.get());
    ASSERT_EQ(l.collision_boxes.size(), ub.size()) << l.name;
    for (std::size_t k = 0; k < ub.size(); ++k) {
      const auto& box = static_cast<const urdf::Box&>(*ub[k]->geometry);
      EXPECT_EQ(l.collision_boxes[k].size_m, Vector3(box.dim.x, box.dim.y, box.dim.z)) << l.name;
      EXPECT_LT((l.collision_boxes[k].origin.matrix() - to_iso(ub[k]->origin).matrix()).norm(),
                1e-12)
          << l.name;
      ++boxes;
    }
  }
  for (std::size_t i = 0; i < doc.joints.size(); ++i) {
    const wbc::UrdfJoint& j = doc.joints[i];
    ASSERT_EQ(j.name, joint_order[i]);
    const urdf::JointConstSharedPtr uj = u->getJoint(j.name);
    ASSERT_TRUE(uj);
    EXPECT_EQ(doc.links[static_cast<std::size_t>(j.parent_link)].name, uj->parent_link_name);
    EXPECT_EQ(doc.links[static_cast<std::size_t>(j.child_link)].name, uj->child_link_name);
    EXPECT_EQ(j.movable(), movable(*uj)) << j.name;
    EXPECT_LT((j.origin.matrix() - to_iso(uj->parent_to_joint_origin_transform).matrix()).norm(),
              1e-12)
        << j.name;
    if (!j.movable()) continue;
    EXPECT_LT((j.axis - to_vec(uj->axis).normalized()).norm(), 1e-15) << j.name;
    ASSERT_EQ(j.has_limit, static_cast<bool>(uj->limits)) << j.name;
    if (uj->limits) {
      EXPECT_EQ(j.effort, uj->limits->effort) << j.name;
      EXPECT_EQ(j.velocity, uj->limits->velocity) << j.name;
      if (j.type != wbc::UrdfJointType::kContinuous) {
        EXPECT_EQ(j.lower, uj->limits->lower) << j.name;
        EXPECT_EQ(j.upper, uj->limits->upper) << j.name;
      }
    }
  }
  std::printf("[%s] document: %zu links, %zu joints, %d collision boxes\n", c.label,
              doc.links.size(), doc.joints.size(), boxes);
}

INSTANTIATE_TEST_SUITE_P(Robots, UrdfOracle, ::testing::Values(0, 1, 2),
                         [](const ::testing::TestParamInfo<int>& p) {
                           return std::string(cases()[static_cast<std::size_t>(p.param)].label);
                         });

}  // namespace
