#include "sim/urdf_description.hpp"

#include <tinyxml2.h>

#include <cmath>
#include <cstdlib>

namespace sim {
namespace {

// Parses up to n whitespace-separated numbers; false when fewer than n or junk.
bool parse_numbers(const char* text, double* values, int n) {
  if (text == nullptr) return false;
  const char* p = text;
  for (int i = 0; i < n; ++i) {
    char* end = nullptr;
    values[i] = std::strtod(p, &end);
    if (end == p || !std::isfinite(values[i])) return false;
    p = end;
  }
  while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') ++p;
  return *p == '\0';
}

bool parse_vec3(const char* text, Vector3& v) {
  double x[3];
  if (!parse_numbers(text, x, 3)) return false;
  v = Vector3(x[0], x[1], x[2]);
  return true;
}

// <origin xyz rpy>; absent element or attribute: identity / zero.
bool parse_origin(const tinyxml2::XMLElement* parent, Isometry3& pose) {
  pose = Isometry3::Identity();
  const tinyxml2::XMLElement* origin = parent->FirstChildElement("origin");
  if (origin == nullptr) return true;
  Vector3 xyz = Vector3::Zero(), rpy = Vector3::Zero();
  if (const char* t = origin->Attribute("xyz"); t != nullptr && !parse_vec3(t, xyz)) return false;
  if (const char* t = origin->Attribute("rpy"); t != nullptr && !parse_vec3(t, rpy)) return false;
  pose.linear() = rpy_to_matrix(rpy.x(), rpy.y(), rpy.z());
  pose.translation() = xyz;
  return true;
}

bool parse_double_attribute(const tinyxml2::XMLElement* e, const char* name, double& value,
                            bool required) {
  const char* t = e->Attribute(name);
  if (t == nullptr) return !required;
  return parse_numbers(t, &value, 1);
}

Status parse_link(const tinyxml2::XMLElement* e, UrdfLink& link) {
  const char* name = e->Attribute("name");
  if (name == nullptr) return Status::kParseError;
  link.name = name;
  if (const tinyxml2::XMLElement* inertial = e->FirstChildElement("inertial")) {
    link.inertial.present = true;
    if (!parse_origin(inertial, link.inertial.origin)) return Status::kParseError;
    const tinyxml2::XMLElement* mass = inertial->FirstChildElement("mass");
    const tinyxml2::XMLElement* inertia = inertial->FirstChildElement("inertia");
    if (mass == nullptr || inertia == nullptr) return Status::kParseError;
    if (!parse_double_attribute(mass, "value", link.inertial.mass_kg, true))
      return Status::kParseError;
    double ixx = 0, ixy = 0, ixz = 0, iyy = 0, iyz = 0, izz = 0;
    if (!parse_double_attribute(inertia, "ixx", ixx, true) ||
        !parse_double_attribute(inertia, "ixy", ixy, false) ||
        !parse_double_attribute(inertia, "ixz", ixz, false) ||
        !parse_double_attribute(inertia, "iyy", iyy, true) ||
        !parse_double_attribute(inertia, "iyz", iyz, false) ||
        !parse_double_attribute(inertia, "izz", izz, true))
      return Status::kParseError;
    link.inertial.inertia << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
    if (link.inertial.mass_kg < 0.0) return Status::kParseError;
  }
  for (const tinyxml2::XMLElement* c = e->FirstChildElement("collision"); c != nullptr;
       c = c->NextSiblingElement("collision")) {
    const tinyxml2::XMLElement* geometry = c->FirstChildElement("geometry");
    if (geometry == nullptr) return Status::kParseError;
    const tinyxml2::XMLElement* box = geometry->FirstChildElement("box");
    if (box == nullptr) continue;  // only boxes are simulated
    UrdfBox b;
    if (!parse_origin(c, b.origin) || !parse_vec3(box->Attribute("size"), b.size_m))
      return Status::kParseError;
    if (b.size_m.minCoeff() <= 0.0) return Status::kParseError;
    link.collision_boxes.push_back(b);
  }
  return Status::kOk;
}

Status parse_joint(const tinyxml2::XMLElement* e, UrdfJoint& joint) {
  const char* name = e->Attribute("name");
  const char* type = e->Attribute("type");
  const tinyxml2::XMLElement* parent = e->FirstChildElement("parent");
  const tinyxml2::XMLElement* child = e->FirstChildElement("child");
  if (name == nullptr || type == nullptr || parent == nullptr || child == nullptr ||
      parent->Attribute("link") == nullptr || child->Attribute("link") == nullptr)
    return Status::kParseError;
  joint.name = name;
  joint.parent = parent->Attribute("link");
  joint.child = child->Attribute("link");
  const std::string t = type;
  if (t == "fixed")
    joint.type = UrdfJointType::kFixed;
  else if (t == "revolute")
    joint.type = UrdfJointType::kRevolute;
  else if (t == "continuous")
    joint.type = UrdfJointType::kContinuous;
  else if (t == "prismatic")
    joint.type = UrdfJointType::kPrismatic;
  else
    joint.type = UrdfJointType::kOther;
  if (!parse_origin(e, joint.origin)) return Status::kParseError;
  joint.axis = Vector3::UnitX();  // URDF default
  if (const tinyxml2::XMLElement* axis = e->FirstChildElement("axis")) {
    if (!parse_vec3(axis->Attribute("xyz"), joint.axis)) return Status::kParseError;
  }
  if (joint.axis.norm() < 1e-9) return Status::kParseError;
  joint.axis.normalize();
  if (const tinyxml2::XMLElement* limit = e->FirstChildElement("limit")) {
    joint.has_limit = true;
    if (!parse_double_attribute(limit, "lower", joint.lower, false) ||
        !parse_double_attribute(limit, "upper", joint.upper, false) ||
        !parse_double_attribute(limit, "effort", joint.effort, false) ||
        !parse_double_attribute(limit, "velocity", joint.velocity, false))
      return Status::kParseError;
  }
  return Status::kOk;
}

Status parse_document(const tinyxml2::XMLDocument& doc, UrdfDescription& out) {
  out = UrdfDescription{};
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) return Status::kParseError;
  if (const char* name = robot->Attribute("name")) out.name = name;
  for (const tinyxml2::XMLElement* e = robot->FirstChildElement("link"); e != nullptr;
       e = e->NextSiblingElement("link")) {
    UrdfLink link;
    if (const Status s = parse_link(e, link); s != Status::kOk) return s;
    if (out.link_index(link.name) >= 0) return Status::kParseError;
    out.links.push_back(std::move(link));
  }
  for (const tinyxml2::XMLElement* e = robot->FirstChildElement("joint"); e != nullptr;
       e = e->NextSiblingElement("joint")) {
    UrdfJoint joint;
    if (const Status s = parse_joint(e, joint); s != Status::kOk) return s;
    if (out.link_index(joint.parent) < 0 || out.link_index(joint.child) < 0)
      return Status::kParseError;
    out.joints.push_back(std::move(joint));
  }
  if (out.links.empty()) return Status::kParseError;
  return Status::kOk;
}

}  // namespace

int UrdfDescription::link_index(const std::string& link_name) const {
  for (std::size_t i = 0; i < links.size(); ++i)
    if (links[i].name == link_name) return static_cast<int>(i);
  return -1;
}

Matrix3 rpy_to_matrix(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Vector3::UnitZ()) * Eigen::AngleAxisd(pitch, Vector3::UnitY()) *
          Eigen::AngleAxisd(roll, Vector3::UnitX()))
      .toRotationMatrix();
}

Status parse_urdf_file(const char* path, UrdfDescription& out) {
  tinyxml2::XMLDocument doc;
  if (path == nullptr || doc.LoadFile(path) != tinyxml2::XML_SUCCESS) return Status::kFileError;
  return parse_document(doc, out);
}

Status parse_urdf_string(const char* xml, UrdfDescription& out) {
  tinyxml2::XMLDocument doc;
  if (xml == nullptr || doc.Parse(xml) != tinyxml2::XML_SUCCESS) return Status::kFileError;
  return parse_document(doc, out);
}

const char* to_string(Status status) {
  switch (status) {
    case Status::kOk:
      return "ok";
    case Status::kFileError:
      return "file error";
    case Status::kParseError:
      return "URDF parse error";
    case Status::kUnsupportedModel:
      return "unsupported model";
    case Status::kBadConfig:
      return "bad config";
    case Status::kOdeUnavailable:
      return "ODE unavailable (double precision required)";
    case Status::kCapacityExceeded:
      return "capacity exceeded";
    case Status::kNotReady:
      return "not ready";
    case Status::kInvalidArgument:
      return "invalid argument";
    case Status::kFault:
      return "fault";
  }
  return "unknown";
}

}  // namespace sim
