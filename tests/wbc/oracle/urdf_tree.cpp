#include "urdf_tree.hpp"

#include <tinyxml2.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace oracle {
namespace {

std::vector<double> parse_numbers(const char* text, size_t expected, const std::string& what) {
  std::vector<double> out;
  if (text == nullptr) throw std::runtime_error("missing attribute: " + what);
  const char* p = text;
  while (*p != '\0') {
    char* end = nullptr;
    const double x = std::strtod(p, &end);
    if (end == p) {
      while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') ++p;
      if (*p == '\0') break;
      throw std::runtime_error("bad number in " + what + ": " + text);
    }
    out.push_back(x);
    p = end;
  }
  if (out.size() != expected) throw std::runtime_error("wrong count in " + what + ": " + text);
  return out;
}

double attr_double(const tinyxml2::XMLElement* e, const char* name, double fallback) {
  const char* t = e->Attribute(name);
  if (t == nullptr) return fallback;
  return parse_numbers(t, 1, name)[0];
}

Eigen::Isometry3d parse_origin(const tinyxml2::XMLElement* parent) {
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  const tinyxml2::XMLElement* o = parent->FirstChildElement("origin");
  if (o == nullptr) return x;
  if (const char* xyz = o->Attribute("xyz")) {
    const auto v = parse_numbers(xyz, 3, "origin xyz");
    x.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  }
  if (const char* rpy = o->Attribute("rpy")) {
    const auto v = parse_numbers(rpy, 3, "origin rpy");
    x.linear() = rpy_to_matrix(v[0], v[1], v[2]);
  }
  return x;
}

UrdfTree parse_document(tinyxml2::XMLDocument& doc) {
  UrdfTree tree;
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) throw std::runtime_error("no <robot>");
  if (const char* n = robot->Attribute("name")) tree.robot_name = n;
  for (const auto* l = robot->FirstChildElement("link"); l != nullptr;
       l = l->NextSiblingElement("link")) {
    UrdfLink link;
    link.name = l->Attribute("name");
    if (const auto* in = l->FirstChildElement("inertial")) {
      link.has_inertial = true;
      link.inertial_origin = parse_origin(in);
      link.mass = attr_double(in->FirstChildElement("mass"), "value", 0.0);
      const auto* i = in->FirstChildElement("inertia");
      const double ixx = attr_double(i, "ixx", 0.0), iyy = attr_double(i, "iyy", 0.0);
      const double izz = attr_double(i, "izz", 0.0), ixy = attr_double(i, "ixy", 0.0);
      const double ixz = attr_double(i, "ixz", 0.0), iyz = attr_double(i, "iyz", 0.0);
      link.inertia << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
    }
    tree.link_index[link.name] = static_cast<int>(tree.links.size());
    tree.links.push_back(link);
  }
  for (const auto* j = robot->FirstChildElement("joint"); j != nullptr;
       j = j->NextSiblingElement("joint")) {
    UrdfJoint joint;
    joint.name = j->Attribute("name");
    const std::string type = j->Attribute("type");
    if (type == "revolute") {
      joint.type = UrdfJointType::kRevolute;
    } else if (type == "continuous") {
      joint.type = UrdfJointType::kContinuous;
    } else if (type == "prismatic") {
      joint.type = UrdfJointType::kPrismatic;
    } else if (type == "fixed") {
      joint.type = UrdfJointType::kFixed;
    } else {
      throw std::runtime_error("unsupported joint type " + type);
    }
    joint.parent = tree.link_index.at(j->FirstChildElement("parent")->Attribute("link"));
    joint.child = tree.link_index.at(j->FirstChildElement("child")->Attribute("link"));
    joint.origin = parse_origin(j);
    if (const auto* a = j->FirstChildElement("axis")) {
      const auto v = parse_numbers(a->Attribute("xyz"), 3, "axis");
      joint.axis = Eigen::Vector3d(v[0], v[1], v[2]).normalized();
    }
    if (const auto* lim = j->FirstChildElement("limit")) {
      joint.lower = attr_double(lim, "lower", 0.0);
      joint.upper = attr_double(lim, "upper", 0.0);
    }
    const int index = static_cast<int>(tree.joints.size());
    tree.joint_index[joint.name] = index;
    if (joint.movable()) tree.movable_joints.push_back(index);
    tree.links[static_cast<size_t>(joint.child)].parent_joint = index;
    tree.links[static_cast<size_t>(joint.parent)].child_joints.push_back(index);
    tree.joints.push_back(joint);
  }
  for (size_t i = 0; i < tree.links.size(); ++i) {
    if (tree.links[i].parent_joint < 0) {
      if (tree.root >= 0) throw std::runtime_error("several roots");
      tree.root = static_cast<int>(i);
    }
  }
  if (tree.root < 0) throw std::runtime_error("no root link");
  return tree;
}

void place_subtree(const UrdfTree& tree, int link, const std::vector<double>& q,
                   std::vector<Eigen::Isometry3d>& out) {
  for (int ji : tree.links[static_cast<size_t>(link)].child_joints) {
    const UrdfJoint& j = tree.joints[static_cast<size_t>(ji)];
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    const double qi = q[static_cast<size_t>(ji)];
    if (j.type == UrdfJointType::kRevolute || j.type == UrdfJointType::kContinuous) {
      motion.linear() = Eigen::AngleAxisd(qi, j.axis).toRotationMatrix();
    } else if (j.type == UrdfJointType::kPrismatic) {
      motion.translation() = qi * j.axis;
    }
    out[static_cast<size_t>(j.child)] = out[static_cast<size_t>(link)] * j.origin * motion;
    place_subtree(tree, j.child, q, out);
  }
}

void collect_group(const UrdfTree& tree, int link, std::vector<int>& links) {
  links.push_back(link);
  for (int ji : tree.links[static_cast<size_t>(link)].child_joints) {
    const UrdfJoint& j = tree.joints[static_cast<size_t>(ji)];
    if (!j.movable()) collect_group(tree, j.child, links);
  }
}

uint64_t splitmix(uint64_t& s) {
  uint64_t z = (s += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace

Eigen::Matrix3d rpy_to_matrix(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

UrdfTree parse_urdf_file(const std::string& path) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) {
    throw std::runtime_error("cannot parse " + path);
  }
  return parse_document(doc);
}

std::string read_text_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot read " + path);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

UrdfTree parse_urdf_string(const std::string& xml) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str()) != tinyxml2::XML_SUCCESS) throw std::runtime_error("bad xml");
  return parse_document(doc);
}

std::string repair_invalid_inertias(const std::string& xml, std::vector<std::string>* repaired) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str()) != tinyxml2::XML_SUCCESS) throw std::runtime_error("bad xml");
  tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) throw std::runtime_error("no <robot>");
  for (auto* l = robot->FirstChildElement("link"); l != nullptr;
       l = l->NextSiblingElement("link")) {
    auto* in = l->FirstChildElement("inertial");
    if (in == nullptr) continue;
    auto* i = in->FirstChildElement("inertia");
    if (i == nullptr) continue;
    const double ixx = attr_double(i, "ixx", 0.0), iyy = attr_double(i, "iyy", 0.0);
    const double izz = attr_double(i, "izz", 0.0), ixy = attr_double(i, "ixy", 0.0);
    const double ixz = attr_double(i, "ixz", 0.0), iyz = attr_double(i, "iyz", 0.0);
    Eigen::Matrix3d m;
    m << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
    const Eigen::Vector3d e = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(m).eigenvalues();
    const double scale = std::max(e.cwiseAbs().maxCoeff(), 1e-300);
    const bool valid = e[0] > 1e-9 * scale && e[0] + e[1] >= e[2] * (1.0 + 1e-12);
    if (valid) continue;
    const double trace = ixx + iyy + izz;
    const double iso = trace > 0.0 ? trace / 3.0 : 1e-6;
    for (const char* k : {"ixy", "ixz", "iyz"}) i->SetAttribute(k, 0.0);
    for (const char* k : {"ixx", "iyy", "izz"}) i->SetAttribute(k, iso);
    if (repaired != nullptr) repaired->push_back(l->Attribute("name"));
  }
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return printer.CStr();
}

std::vector<Eigen::Isometry3d> link_placements(const UrdfTree& tree, const Eigen::Isometry3d& base,
                                               const std::vector<double>& joint_q) {
  std::vector<Eigen::Isometry3d> out(tree.links.size(), Eigen::Isometry3d::Identity());
  out[static_cast<size_t>(tree.root)] = base;
  place_subtree(tree, tree.root, joint_q, out);
  return out;
}

std::vector<MergedBody> merge_fixed_links(const UrdfTree& tree) {
  std::vector<int> roots{tree.root};
  for (int ji : tree.movable_joints) roots.push_back(tree.joints[static_cast<size_t>(ji)].child);
  // Placements at q = 0 give the rigid offsets inside a group (fixed joints do not move).
  const auto x0 =
      link_placements(tree, Eigen::Isometry3d::Identity(), std::vector<double>(tree.joints.size()));
  std::vector<MergedBody> bodies;
  for (int r : roots) {
    MergedBody b;
    b.root_link = r;
    collect_group(tree, r, b.links);
    const Eigen::Isometry3d root_inv = x0[static_cast<size_t>(r)].inverse();
    Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
    for (int l : b.links) {
      const UrdfLink& link = tree.links[static_cast<size_t>(l)];
      if (!link.has_inertial) continue;
      const Eigen::Isometry3d x = root_inv * x0[static_cast<size_t>(l)] * link.inertial_origin;
      b.mass += link.mass;
      first_moment += link.mass * x.translation();
    }
    if (b.mass > 0.0) b.com = first_moment / b.mass;
    for (int l : b.links) {
      const UrdfLink& link = tree.links[static_cast<size_t>(l)];
      if (!link.has_inertial) continue;
      const Eigen::Isometry3d x = root_inv * x0[static_cast<size_t>(l)] * link.inertial_origin;
      const Eigen::Vector3d d = x.translation() - b.com;
      b.inertia += x.linear() * link.inertia * x.linear().transpose() +
                   link.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
    }
    bodies.push_back(b);
  }
  return bodies;
}

uint64_t Rng::next_u64() { return splitmix(state_); }

double Rng::uniform(double lo, double hi) {
  const double u = static_cast<double>(next_u64() >> 11) * 0x1.0p-53;
  return lo + (hi - lo) * u;
}

double Rng::normal() {
  const double u1 = uniform(0.0, 1.0);
  const double u2 = uniform(0.0, 1.0);
  return std::sqrt(-2.0 * std::log(1.0 - u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

Eigen::Quaterniond Rng::unit_quaternion() {
  Eigen::Quaterniond q(normal(), normal(), normal(), normal());
  q.normalize();
  return q;
}

Eigen::Vector3d Rng::unit_vector() {
  const Eigen::Vector3d v(normal(), normal(), normal());
  return v.normalized();
}

double random_joint_position(const UrdfJoint& joint, Rng& rng) {
  if (joint.type == UrdfJointType::kContinuous || joint.upper <= joint.lower) {
    return rng.uniform(-std::numbers::pi, std::numbers::pi);
  }
  return rng.uniform(joint.lower, joint.upper);
}

std::string random_urdf(uint64_t seed, int n_links) {
  Rng rng(seed);
  auto num = [](double x) {
    char buf[40];
    std::snprintf(buf, sizeof(buf), "%.17g", x);
    return std::string(buf);
  };
  auto vec = [&](const Eigen::Vector3d& v) {
    return num(v.x()) + " " + num(v.y()) + " " + num(v.z());
  };
  auto rand_vec = [&](double r) {
    return Eigen::Vector3d(rng.uniform(-r, r), rng.uniform(-r, r), rng.uniform(-r, r));
  };
  std::ostringstream links;
  std::ostringstream joints_xml;
  std::vector<std::string> joint_elements;
  auto inertial = [&](double mass) {
    // A box-like principal inertia, rotated by a random matrix in the <inertia> values AND by
    // a random inertial rpy: both conventions must be honoured.
    const Eigen::Vector3d dims(rng.uniform(0.05, 0.4), rng.uniform(0.05, 0.4),
                               rng.uniform(0.05, 0.4));
    const Eigen::Vector3d principal(mass * (dims.y() * dims.y() + dims.z() * dims.z()) / 12.0,
                                    mass * (dims.x() * dims.x() + dims.z() * dims.z()) / 12.0,
                                    mass * (dims.x() * dims.x() + dims.y() * dims.y()) / 12.0);
    const Eigen::Matrix3d r0 = rng.unit_quaternion().toRotationMatrix();
    const Eigen::Matrix3d i = r0 * principal.asDiagonal() * r0.transpose();
    std::ostringstream s;
    s << "    <inertial>\n      <origin xyz=\"" << vec(rand_vec(0.2)) << "\" rpy=\""
      << vec(rand_vec(3.0)) << "\"/>\n      <mass value=\"" << num(mass) << "\"/>\n"
      << "      <inertia ixx=\"" << num(i(0, 0)) << "\" ixy=\"" << num(i(0, 1)) << "\" ixz=\""
      << num(i(0, 2)) << "\" iyy=\"" << num(i(1, 1)) << "\" iyz=\"" << num(i(1, 2)) << "\" izz=\""
      << num(i(2, 2)) << "\"/>\n    </inertial>\n";
    return s.str();
  };
  links << "  <link name=\"base\">\n" << inertial(rng.uniform(2.0, 8.0)) << "  </link>\n";
  for (int i = 1; i < n_links; ++i) {
    const int parent = static_cast<int>(rng.next_u64() % static_cast<uint64_t>(i));
    std::string type = "revolute";
    if (i == 3) type = "prismatic";
    if (i == 5) type = "continuous";
    if (i == 4 || i == 7) type = "fixed";
    const bool massless = (i == 7);  // a sensor-like frame link
    const std::string name = "link" + std::to_string(i);
    links << "  <link name=\"" << name << "\">\n"
          << (massless ? std::string() : inertial(rng.uniform(0.3, 3.0))) << "  </link>\n";
    std::ostringstream j;
    j << "  <joint name=\"joint" << i << "\" type=\"" << type << "\">\n"
      << "    <parent link=\""
      << (parent == 0 ? std::string("base") : "link" + std::to_string(parent))
      << "\"/>\n    <child link=\"" << name << "\"/>\n"
      << "    <origin xyz=\"" << vec(rand_vec(0.3)) << "\" rpy=\"" << vec(rand_vec(3.0))
      << "\"/>\n";
    if (type != "fixed") {
      j << "    <axis xyz=\"" << vec(rng.unit_vector()) << "\"/>\n";
    }
    if (type == "revolute")
      j << "    <limit lower=\"-2.5\" upper=\"2\" effort=\"50\" velocity=\"5\"/>\n";
    if (type == "prismatic")
      j << "    <limit lower=\"-0.2\" upper=\"0.3\" effort=\"50\" velocity=\"1\"/>\n";
    j << "  </joint>\n";
    joint_elements.push_back(j.str());
  }
  // File order of the joints: reversed, then a deterministic swap, so that it differs from
  // any depth-first order of the tree.
  std::reverse(joint_elements.begin(), joint_elements.end());
  if (joint_elements.size() > 3) std::swap(joint_elements[1], joint_elements[3]);
  for (const auto& e : joint_elements) joints_xml << e;
  return "<?xml version=\"1.0\"?>\n<robot name=\"random" + std::to_string(seed) + "\">\n" +
         links.str() + joints_xml.str() + "</robot>\n";
}

}  // namespace oracle
