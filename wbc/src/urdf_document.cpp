// The URDF reader: tinyxml2 into the file-order document, with every check the Model needs
// (wbc/urdf_document.hpp). Configure time only: it allocates (std::vector, tinyxml2).
#include "wbc/urdf_document.hpp"

#include <tinyxml2.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstring>

#include "urdf_internal.hpp"
#include "xml_numbers.hpp"

namespace wbc {
namespace {

using detail::parse_numbers;
using detail::rpy_to_matrix;
using detail::urdf_fail;
using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

const char* attr(const XMLElement* el, const char* name) { return el->Attribute(name); }

class Reader {
 public:
  Reader(UrdfDocument& doc, UrdfError* error) : doc_(doc), error_(error) {}
  UrdfStatus run(const XMLDocument& xml);

 private:
  UrdfStatus parse_link(const XMLElement* el);
  UrdfStatus parse_joint(const XMLElement* el);
  UrdfStatus parse_origin(const XMLElement* parent, const char* owner, Isometry3& out);
  UrdfStatus parse_inertial(const XMLElement* el, UrdfLink& link);
  UrdfStatus parse_collision_boxes(const XMLElement* el, UrdfLink& link);
  UrdfStatus parse_limits(const XMLElement* el, UrdfJoint& joint);
  UrdfStatus check_tree();

  UrdfDocument& doc_;
  UrdfError* error_;
};

UrdfStatus Reader::parse_origin(const XMLElement* parent, const char* owner, Isometry3& out) {
  out.setIdentity();
  const XMLElement* o = parent->FirstChildElement("origin");
  if (o == nullptr) return UrdfStatus::kOk;
  double xyz[3] = {0.0, 0.0, 0.0};
  double rpy[3] = {0.0, 0.0, 0.0};
  if (attr(o, "xyz") != nullptr && !parse_numbers(attr(o, "xyz"), xyz, 3)) {
    return urdf_fail(error_, UrdfStatus::kBadNumber, o->GetLineNum(), "%s: origin xyz=\"%s\"",
                     owner, attr(o, "xyz"));
  }
  if (attr(o, "rpy") != nullptr && !parse_numbers(attr(o, "rpy"), rpy, 3)) {
    return urdf_fail(error_, UrdfStatus::kBadNumber, o->GetLineNum(), "%s: origin rpy=\"%s\"",
                     owner, attr(o, "rpy"));
  }
  out.linear() = rpy_to_matrix(rpy[0], rpy[1], rpy[2]);
  out.translation() = Vector3(xyz[0], xyz[1], xyz[2]);
  return UrdfStatus::kOk;
}

UrdfStatus Reader::parse_inertial(const XMLElement* el, UrdfLink& link) {
  const XMLElement* inertial = el->FirstChildElement("inertial");
  // No <inertial> is legal URDF (a massless link); whether that is acceptable is decided when
  // the Model merges the links of each moving body.
  if (inertial == nullptr) return UrdfStatus::kOk;
  const char* name = link.name.c_str();
  const int line = inertial->GetLineNum();
  const XMLElement* mass = inertial->FirstChildElement("mass");
  const XMLElement* inertia = inertial->FirstChildElement("inertia");
  if (mass == nullptr || inertia == nullptr) {
    return urdf_fail(error_, UrdfStatus::kMissingInertia, line,
                     "link '%s': <inertial> without <%s>", name,
                     mass == nullptr ? "mass" : "inertia");
  }
  double m = 0.0;
  if (!parse_numbers(attr(mass, "value"), &m, 1)) {
    return urdf_fail(error_, UrdfStatus::kBadNumber, mass->GetLineNum(),
                     "link '%s': mass value=\"%s\"", name,
                     attr(mass, "value") ? attr(mass, "value") : "(missing)");
  }
  if (m < 0.0) {
    return urdf_fail(error_, UrdfStatus::kBadInertia, mass->GetLineNum(),
                     "link '%s': negative mass %g", name, m);
  }
  static const char* const kNames[6] = {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"};
  double v[6];
  for (int i = 0; i < 6; ++i) {
    if (!parse_numbers(attr(inertia, kNames[i]), &v[i], 1)) {
      return urdf_fail(error_, UrdfStatus::kBadNumber, inertia->GetLineNum(),
                       "link '%s': inertia %s=\"%s\"", name, kNames[i],
                       attr(inertia, kNames[i]) ? attr(inertia, kNames[i]) : "(missing)");
    }
  }
  Matrix3 inertia_c;
  inertia_c << v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5];
  // Physical validity: principal moments non-negative and satisfying the triangle inequality.
  const Eigen::SelfAdjointEigenSolver<Matrix3> eig(inertia_c, Eigen::EigenvaluesOnly);
  const Vector3 lambda = eig.eigenvalues();  // ascending
  const double tol = detail::inertia_tolerance(lambda);
  if (lambda[0] < -tol) {
    return urdf_fail(error_, UrdfStatus::kBadInertia, inertia->GetLineNum(),
                     "link '%s': inertia not positive semi-definite (principal moment %g)", name,
                     lambda[0]);
  }
  if (lambda[0] + lambda[1] < lambda[2] - tol) {
    return urdf_fail(error_, UrdfStatus::kBadInertia, inertia->GetLineNum(),
                     "link '%s': principal moments %g %g %g violate the triangle inequality", name,
                     lambda[0], lambda[1], lambda[2]);
  }
  Isometry3 origin;
  const UrdfStatus s = parse_origin(inertial, name, origin);
  if (s != UrdfStatus::kOk) return s;
  link.inertial.present = true;
  link.inertial.mass_kg = m;
  link.inertial.origin = origin;
  link.inertial.inertia_kgm2 = inertia_c;
  return UrdfStatus::kOk;
}

// <collision><origin/><geometry><box size/></geometry></collision>: boxes only (the shapes the
// simulator collides); other shapes and meshes are skipped.
UrdfStatus Reader::parse_collision_boxes(const XMLElement* el, UrdfLink& link) {
  for (const XMLElement* c = el->FirstChildElement("collision"); c != nullptr;
       c = c->NextSiblingElement("collision")) {
    const XMLElement* geometry = c->FirstChildElement("geometry");
    const XMLElement* box = geometry != nullptr ? geometry->FirstChildElement("box") : nullptr;
    if (box == nullptr) continue;
    UrdfCollisionBox b;
    const UrdfStatus s = parse_origin(c, link.name.c_str(), b.origin);
    if (s != UrdfStatus::kOk) return s;
    double size[3];
    if (!parse_numbers(attr(box, "size"), size, 3) || !(size[0] > 0.0) || !(size[1] > 0.0) ||
        !(size[2] > 0.0)) {
      return urdf_fail(error_, UrdfStatus::kBadNumber, box->GetLineNum(),
                       "link '%s': collision box size=\"%s\" (three positive lengths)",
                       link.name.c_str(), attr(box, "size") ? attr(box, "size") : "(missing)");
    }
    b.size_m = Vector3(size[0], size[1], size[2]);
    link.collision_boxes.push_back(b);
  }
  return UrdfStatus::kOk;
}

UrdfStatus Reader::parse_link(const XMLElement* el) {
  UrdfLink link;
  link.line = el->GetLineNum();
  const char* name = attr(el, "name");
  if (name == nullptr || name[0] == '\0') {
    return urdf_fail(error_, UrdfStatus::kXmlError, link.line, "<link> without a name");
  }
  if (std::strlen(name) >= static_cast<std::size_t>(kMaxNameLength)) {
    return urdf_fail(error_, UrdfStatus::kNameTooLong, link.line,
                     "link '%s' longer than %d characters", name, kMaxNameLength - 1);
  }
  if (doc_.find_link(name) >= 0) {
    return urdf_fail(error_, UrdfStatus::kDuplicateName, link.line, "link '%s' defined twice",
                     name);
  }
  // Every link becomes a frame of the Model.
  if (static_cast<int>(doc_.links.size()) >= kMaxFrames) {
    return urdf_fail(error_, UrdfStatus::kTooManyFrames, link.line, "link '%s': more than %d links",
                     name, kMaxFrames);
  }
  link.name = name;
  UrdfStatus s = parse_inertial(el, link);
  if (s != UrdfStatus::kOk) return s;
  s = parse_collision_boxes(el, link);
  if (s != UrdfStatus::kOk) return s;
  doc_.links.push_back(std::move(link));
  return UrdfStatus::kOk;
}

UrdfStatus Reader::parse_limits(const XMLElement* el, UrdfJoint& j) {
  const XMLElement* lim = el->FirstChildElement("limit");
  // A revolute or prismatic joint without <limit> is invalid URDF; it is accepted (the Model
  // takes it as unlimited) rather than reject a file other tools load.
  if (lim == nullptr) return UrdfStatus::kOk;
  const int line = lim->GetLineNum();
  double value[4] = {0.0, 0.0, 0.0, 0.0};  // lower, upper, velocity, effort
  static const char* const kNames[4] = {"lower", "upper", "velocity", "effort"};
  for (int i = 0; i < 4; ++i) {
    const char* text = attr(lim, kNames[i]);
    if (text != nullptr && !parse_numbers(text, &value[i], 1)) {
      return urdf_fail(error_, UrdfStatus::kBadNumber, line, "joint '%s': limit %s=\"%s\"",
                       j.name.c_str(), kNames[i], text);
    }
  }
  // URDF defaults lower and upper to 0 when the attributes are absent; a continuous joint has
  // no position limits.
  if (j.type != UrdfJointType::kContinuous && value[0] > value[1]) {
    return urdf_fail(error_, UrdfStatus::kBadLimits, line, "joint '%s': lower %g > upper %g",
                     j.name.c_str(), value[0], value[1]);
  }
  if (value[2] < 0.0 || value[3] < 0.0) {
    return urdf_fail(error_, UrdfStatus::kBadLimits, line, "joint '%s': negative %s limit",
                     j.name.c_str(), value[2] < 0.0 ? "velocity" : "effort");
  }
  j.has_limit = true;
  j.lower = value[0];
  j.upper = value[1];
  j.velocity = value[2];
  j.effort = value[3];
  return UrdfStatus::kOk;
}

UrdfStatus Reader::parse_joint(const XMLElement* el) {
  UrdfJoint j;
  j.line = el->GetLineNum();
  const char* name = attr(el, "name");
  if (name == nullptr || name[0] == '\0') {
    return urdf_fail(error_, UrdfStatus::kXmlError, j.line, "<joint> without a name");
  }
  if (std::strlen(name) >= static_cast<std::size_t>(kMaxNameLength)) {
    return urdf_fail(error_, UrdfStatus::kNameTooLong, j.line,
                     "joint '%s' longer than %d characters", name, kMaxNameLength - 1);
  }
  for (const UrdfJoint& other : doc_.joints) {
    if (other.name == name) {
      return urdf_fail(error_, UrdfStatus::kDuplicateName, j.line,
                       "joint '%s' defined twice (first line %d)", name, other.line);
    }
  }
  j.name = name;
  const char* type = attr(el, "type");
  if (type == nullptr) type = "";
  if (std::strcmp(type, "revolute") == 0) {
    j.type = UrdfJointType::kRevolute;
  } else if (std::strcmp(type, "continuous") == 0) {
    j.type = UrdfJointType::kContinuous;
  } else if (std::strcmp(type, "prismatic") == 0) {
    j.type = UrdfJointType::kPrismatic;
  } else if (std::strcmp(type, "fixed") == 0) {
    j.type = UrdfJointType::kFixed;
  } else {
    return urdf_fail(error_, UrdfStatus::kUnsupportedJointType, j.line, "joint '%s': type \"%s\"",
                     name, type);
  }
  const XMLElement* parent = el->FirstChildElement("parent");
  const XMLElement* child = el->FirstChildElement("child");
  const char* parent_name = parent != nullptr ? attr(parent, "link") : nullptr;
  const char* child_name = child != nullptr ? attr(child, "link") : nullptr;
  j.parent_link = doc_.find_link(parent_name);
  j.child_link = doc_.find_link(child_name);
  if (j.parent_link < 0 || j.child_link < 0) {
    const char* which = j.parent_link < 0 ? "parent" : "child";
    const char* missing = j.parent_link < 0 ? parent_name : child_name;
    return urdf_fail(error_, UrdfStatus::kUnknownLink, j.line,
                     "joint '%s': %s link '%s' does not exist", name, which,
                     missing != nullptr ? missing : "(missing)");
  }
  UrdfLink& c = doc_.links[static_cast<std::size_t>(j.child_link)];
  if (c.parent_joint >= 0) {
    return urdf_fail(error_, UrdfStatus::kMultipleParents, j.line,
                     "joint '%s': link '%s' is already the child of joint '%s'", name,
                     c.name.c_str(),
                     doc_.joints[static_cast<std::size_t>(c.parent_joint)].name.c_str());
  }
  UrdfStatus s = parse_origin(el, name, j.origin);
  if (s != UrdfStatus::kOk) return s;
  if (j.movable()) {
    if (doc_.n_movable >= kMaxJoints) {
      return urdf_fail(error_, UrdfStatus::kTooManyJoints, j.line,
                       "joint '%s': more than %d movable joints", name, kMaxJoints);
    }
    const XMLElement* axis = el->FirstChildElement("axis");
    if (axis != nullptr && attr(axis, "xyz") != nullptr) {
      double a[3];
      if (!parse_numbers(attr(axis, "xyz"), a, 3)) {
        return urdf_fail(error_, UrdfStatus::kBadNumber, axis->GetLineNum(),
                         "joint '%s': axis xyz=\"%s\"", name, attr(axis, "xyz"));
      }
      const Vector3 v(a[0], a[1], a[2]);
      if (!(v.norm() > 1e-9)) {
        return urdf_fail(error_, UrdfStatus::kBadAxis, axis->GetLineNum(), "joint '%s': zero axis",
                         name);
      }
      j.axis = v.normalized();
    }  // else the URDF default (1 0 0)
    s = parse_limits(el, j);
    if (s != UrdfStatus::kOk) return s;
    // <mimic> is accepted but not enforced: the joint is an independent DOF (the controller
    // regulates it like any other joint, e.g. JVRC-1's coupled finger joints).
    j.index = doc_.n_movable++;
  }
  c.parent_joint = static_cast<int>(doc_.joints.size());
  doc_.joints.push_back(std::move(j));
  return UrdfStatus::kOk;
}

// One root, and every link reachable from it (with one parent per link, a link that does not
// reach the root through its parents sits on a cycle).
UrdfStatus Reader::check_tree() {
  const std::size_t n = doc_.links.size();
  int root = -1;
  for (std::size_t i = 0; i < n; ++i) {
    if (doc_.links[i].parent_joint >= 0) continue;
    if (root >= 0) {
      return urdf_fail(error_, UrdfStatus::kMultipleRoots, doc_.links[i].line,
                       "links '%s' and '%s' both have no parent",
                       doc_.links[static_cast<std::size_t>(root)].name.c_str(),
                       doc_.links[i].name.c_str());
    }
    root = static_cast<int>(i);
  }
  if (root < 0) {
    return urdf_fail(error_, UrdfStatus::kLoop, doc_.links[0].line,
                     "every link has a parent: the joints form a loop");
  }
  for (const UrdfLink& l : doc_.links) {
    int at = l.parent_joint;
    std::size_t steps = 0;
    while (at >= 0 && steps <= n) {
      at = doc_.links[static_cast<std::size_t>(
                          doc_.joints[static_cast<std::size_t>(at)].parent_link)]
               .parent_joint;
      ++steps;
    }
    if (at >= 0) {
      return urdf_fail(error_, UrdfStatus::kLoop, l.line,
                       "link '%s' is on a joint loop (unreachable from '%s')", l.name.c_str(),
                       doc_.links[static_cast<std::size_t>(root)].name.c_str());
    }
  }
  doc_.root_link = root;
  return UrdfStatus::kOk;
}

UrdfStatus Reader::run(const XMLDocument& xml) {
  const XMLElement* robot = xml.FirstChildElement("robot");
  if (robot == nullptr) {
    return urdf_fail(error_, UrdfStatus::kNoRobot, 1, "no <robot> element");
  }
  const char* robot_name = attr(robot, "name");
  if (robot_name != nullptr) {
    if (std::strlen(robot_name) >= static_cast<std::size_t>(kMaxNameLength)) {
      return urdf_fail(error_, UrdfStatus::kNameTooLong, robot->GetLineNum(), "robot name '%s'",
                       robot_name);
    }
    doc_.robot_name = robot_name;
  }
  // Only direct children: <transmission> also holds <joint name=...> elements.
  for (const XMLElement* el = robot->FirstChildElement("link"); el != nullptr;
       el = el->NextSiblingElement("link")) {
    const UrdfStatus s = parse_link(el);
    if (s != UrdfStatus::kOk) return s;
  }
  if (doc_.links.empty()) {
    return urdf_fail(error_, UrdfStatus::kNoLinks, robot->GetLineNum(), "robot has no <link>");
  }
  for (const XMLElement* el = robot->FirstChildElement("joint"); el != nullptr;
       el = el->NextSiblingElement("joint")) {
    const UrdfStatus s = parse_joint(el);
    if (s != UrdfStatus::kOk) return s;
  }
  return check_tree();
}

UrdfStatus read_document(XMLDocument& xml, tinyxml2::XMLError xml_status, UrdfDocument& document,
                         UrdfError* error, const char* source) {
  UrdfDocument doc;
  if (xml_status == tinyxml2::XML_ERROR_FILE_NOT_FOUND ||
      xml_status == tinyxml2::XML_ERROR_FILE_COULD_NOT_BE_OPENED ||
      xml_status == tinyxml2::XML_ERROR_FILE_READ_ERROR) {
    return urdf_fail(error, UrdfStatus::kFileNotFound, 0, "cannot read '%s'", source);
  }
  if (xml_status != tinyxml2::XML_SUCCESS) {
    return urdf_fail(error, UrdfStatus::kXmlError, xml.ErrorLineNum(), "%s: %s", source,
                     xml.ErrorStr());
  }
  Reader reader(doc, error);
  const UrdfStatus s = reader.run(xml);
  if (s != UrdfStatus::kOk) return s;
  document = std::move(doc);
  if (error != nullptr) *error = UrdfError{};
  return UrdfStatus::kOk;
}

}  // namespace

int UrdfDocument::find_link(const char* name) const {
  if (name == nullptr) return -1;
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (links[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

const char* to_string(UrdfStatus status) {
  switch (status) {
    case UrdfStatus::kOk:
      return "ok";
    case UrdfStatus::kFileNotFound:
      return "file not found";
    case UrdfStatus::kXmlError:
      return "XML error";
    case UrdfStatus::kNoRobot:
      return "no <robot> element";
    case UrdfStatus::kNoLinks:
      return "no links";
    case UrdfStatus::kMissingInertia:
      return "missing inertia";
    case UrdfStatus::kBadInertia:
      return "bad inertia";
    case UrdfStatus::kBadNumber:
      return "bad number";
    case UrdfStatus::kUnknownLink:
      return "unknown link";
    case UrdfStatus::kDuplicateName:
      return "duplicate name";
    case UrdfStatus::kMultipleParents:
      return "link with several parents";
    case UrdfStatus::kLoop:
      return "joint loop";
    case UrdfStatus::kMultipleRoots:
      return "several root links";
    case UrdfStatus::kUnsupportedJointType:
      return "unsupported joint type";
    case UrdfStatus::kBadAxis:
      return "bad joint axis";
    case UrdfStatus::kTooManyJoints:
      return "too many joints";
    case UrdfStatus::kTooManyFrames:
      return "too many frames";
    case UrdfStatus::kNameTooLong:
      return "name too long";
    case UrdfStatus::kBadLimits:
      return "bad joint limits";
  }
  return "unknown status";
}

UrdfStatus read_urdf_file(const char* path, UrdfDocument& document, UrdfError* error) {
  XMLDocument xml;
  const tinyxml2::XMLError xml_status = xml.LoadFile(path);
  return read_document(xml, xml_status, document, error, path);
}

UrdfStatus read_urdf_string(const char* xml_text, UrdfDocument& document, UrdfError* error) {
  XMLDocument xml;
  const tinyxml2::XMLError xml_status =
      xml_text == nullptr ? tinyxml2::XML_ERROR_EMPTY_DOCUMENT : xml.Parse(xml_text);
  return read_document(xml, xml_status, document, error, "<string>");
}

}  // namespace wbc
