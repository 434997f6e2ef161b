// URDF loader: parse with tinyxml2 into temporary link / joint records, check the graph, walk
// it depth first from the root to number the moving bodies parents first, merge the links of
// fixed joints into their moving body, then copy into the caller's Model only on success.
// Configure time only: it allocates (std::vector, tinyxml2), never in the control loop.
#include "wbc/urdf_loader.hpp"

#include <tinyxml2.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <vector>

#include "balance/problem.hpp"  // balance::kInfinity
#include "xml_numbers.hpp"

namespace wbc {
namespace {

using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

// Tolerance on the principal moments (sign and triangle inequality): relative to their sum,
// plus an absolute floor of 1e-6 kg m^2 (1 kg at 1 mm, negligible for a humanoid). Exported
// files round to a few digits and can be slightly indefinite: HRP-4C's wrist roll links are
// (principal moments -7e-8, 2.8e-7, 3.1e-7 kg m^2). Such values are kept as the file gives them.
constexpr double kInertiaRelTol = 1e-6;
constexpr double kInertiaAbsTol_kgm2 = 1e-6;

double inertia_tolerance(const Vector3& principal_moments) {
  return kInertiaRelTol * std::abs(principal_moments.sum()) + kInertiaAbsTol_kgm2;
}

enum class Kind : uint8_t { kRevolute, kContinuous, kPrismatic, kFixed };

struct LinkRec {
  const char* name = nullptr;
  int line = 0;
  double mass_kg = 0.0;
  Vector3 com_m = Vector3::Zero();    // link frame
  Matrix3 inertia = Matrix3::Zero();  // about the CoM, link-frame axes
  int parent_joint = -1;
  int body = -1;
  Isometry3 body_to_link = Isometry3::Identity();
};

struct JointRec {
  const char* name = nullptr;
  int line = 0;
  Kind kind = Kind::kFixed;
  int parent = -1;
  int child = -1;
  Isometry3 origin = Isometry3::Identity();
  Vector3 axis = Vector3::UnitX();
  JointLimits limits;
  int index = -1;  // movable joint index, -1 for fixed joints
};

class Loader {
 public:
  explicit Loader(UrdfError* error) : error_(error) {}

  UrdfStatus run(const XMLDocument& doc, Model& out);

  // printf-style failure report; returns the status so callers can `return fail(...)`.
  __attribute__((format(printf, 4, 5))) UrdfStatus fail(UrdfStatus s, int line, const char* fmt,
                                                        ...) {
    if (error_ != nullptr) {
      error_->status = s;
      error_->line = line;
      va_list args;
      va_start(args, fmt);
      char body[200];
      std::vsnprintf(body, sizeof body, fmt, args);
      va_end(args);
      std::snprintf(error_->message, sizeof error_->message, "%s (line %d): %s", to_string(s), line,
                    body);
    }
    return s;
  }

 private:
  UrdfStatus parse_link(const XMLElement* el);
  UrdfStatus parse_joint(const XMLElement* el);
  UrdfStatus parse_origin(const XMLElement* parent, const char* owner, Isometry3& out);
  UrdfStatus parse_inertial(const XMLElement* el, LinkRec& link);
  UrdfStatus parse_limits(const XMLElement* el, JointRec& joint);
  UrdfStatus walk(int link, Model& m);
  UrdfStatus merge_inertia(Model& m);
  [[nodiscard]] int find_link(const char* name) const;

  UrdfError* error_;
  std::vector<LinkRec> links_;
  std::vector<JointRec> joints_;
  int n_movable_ = 0;
};

using detail::parse_numbers;
using detail::rpy_to_matrix;

const char* attr(const XMLElement* el, const char* name) { return el->Attribute(name); }

int Loader::find_link(const char* name) const {
  if (name == nullptr) return -1;
  for (std::size_t i = 0; i < links_.size(); ++i) {
    if (std::strcmp(links_[i].name, name) == 0) return static_cast<int>(i);
  }
  return -1;
}

UrdfStatus Loader::parse_origin(const XMLElement* parent, const char* owner, Isometry3& out) {
  out.setIdentity();
  const XMLElement* o = parent->FirstChildElement("origin");
  if (o == nullptr) return UrdfStatus::kOk;
  double xyz[3] = {0.0, 0.0, 0.0};
  double rpy[3] = {0.0, 0.0, 0.0};
  if (attr(o, "xyz") != nullptr && !parse_numbers(attr(o, "xyz"), xyz, 3)) {
    return fail(UrdfStatus::kBadNumber, o->GetLineNum(), "%s: origin xyz=\"%s\"", owner,
                attr(o, "xyz"));
  }
  if (attr(o, "rpy") != nullptr && !parse_numbers(attr(o, "rpy"), rpy, 3)) {
    return fail(UrdfStatus::kBadNumber, o->GetLineNum(), "%s: origin rpy=\"%s\"", owner,
                attr(o, "rpy"));
  }
  out.linear() = rpy_to_matrix(rpy[0], rpy[1], rpy[2]);
  out.translation() = Vector3(xyz[0], xyz[1], xyz[2]);
  return UrdfStatus::kOk;
}

UrdfStatus Loader::parse_inertial(const XMLElement* el, LinkRec& link) {
  const XMLElement* inertial = el->FirstChildElement("inertial");
  // No <inertial> is legal URDF (a massless link); whether that is acceptable is decided after
  // merging, per moving body.
  if (inertial == nullptr) return UrdfStatus::kOk;
  const int line = inertial->GetLineNum();
  const XMLElement* mass = inertial->FirstChildElement("mass");
  const XMLElement* inertia = inertial->FirstChildElement("inertia");
  if (mass == nullptr || inertia == nullptr) {
    return fail(UrdfStatus::kMissingInertia, line, "link '%s': <inertial> without <%s>", link.name,
                mass == nullptr ? "mass" : "inertia");
  }
  double m = 0.0;
  if (!parse_numbers(attr(mass, "value"), &m, 1)) {
    return fail(UrdfStatus::kBadNumber, mass->GetLineNum(), "link '%s': mass value=\"%s\"",
                link.name, attr(mass, "value") ? attr(mass, "value") : "(missing)");
  }
  if (m < 0.0) {
    return fail(UrdfStatus::kBadInertia, mass->GetLineNum(), "link '%s': negative mass %g",
                link.name, m);
  }
  static const char* const kNames[6] = {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"};
  double v[6];
  for (int i = 0; i < 6; ++i) {
    if (!parse_numbers(attr(inertia, kNames[i]), &v[i], 1)) {
      return fail(UrdfStatus::kBadNumber, inertia->GetLineNum(), "link '%s': inertia %s=\"%s\"",
                  link.name, kNames[i],
                  attr(inertia, kNames[i]) ? attr(inertia, kNames[i]) : "(missing)");
    }
  }
  Matrix3 inertia_c;
  inertia_c << v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5];
  // Physical validity: principal moments non-negative and satisfying the triangle inequality.
  const Eigen::SelfAdjointEigenSolver<Matrix3> eig(inertia_c, Eigen::EigenvaluesOnly);
  const Vector3 lambda = eig.eigenvalues();  // ascending
  const double tol = inertia_tolerance(lambda);
  if (lambda[0] < -tol) {
    return fail(UrdfStatus::kBadInertia, inertia->GetLineNum(),
                "link '%s': inertia not positive semi-definite (principal moment %g)", link.name,
                lambda[0]);
  }
  if (lambda[0] + lambda[1] < lambda[2] - tol) {
    return fail(UrdfStatus::kBadInertia, inertia->GetLineNum(),
                "link '%s': principal moments %g %g %g violate the triangle inequality", link.name,
                lambda[0], lambda[1], lambda[2]);
  }
  Isometry3 origin;
  const UrdfStatus s = parse_origin(inertial, link.name, origin);
  if (s != UrdfStatus::kOk) return s;
  link.mass_kg = m;
  link.com_m = origin.translation();
  // The <origin> of <inertial> places the inertia frame in the link frame: rotate into link axes.
  link.inertia = origin.linear() * inertia_c * origin.linear().transpose();
  return UrdfStatus::kOk;
}

UrdfStatus Loader::parse_link(const XMLElement* el) {
  LinkRec link;
  link.line = el->GetLineNum();
  link.name = attr(el, "name");
  if (link.name == nullptr || link.name[0] == '\0') {
    return fail(UrdfStatus::kXmlError, link.line, "<link> without a name");
  }
  if (std::strlen(link.name) >= static_cast<std::size_t>(kMaxNameLength)) {
    return fail(UrdfStatus::kNameTooLong, link.line, "link '%s' longer than %d characters",
                link.name, kMaxNameLength - 1);
  }
  if (find_link(link.name) >= 0) {
    return fail(UrdfStatus::kDuplicateName, link.line, "link '%s' defined twice", link.name);
  }
  // Every link becomes a frame.
  if (static_cast<int>(links_.size()) >= kMaxFrames) {
    return fail(UrdfStatus::kTooManyFrames, link.line, "link '%s': more than %d links", link.name,
                kMaxFrames);
  }
  const UrdfStatus s = parse_inertial(el, link);
  if (s != UrdfStatus::kOk) return s;
  links_.push_back(link);
  return UrdfStatus::kOk;
}

UrdfStatus Loader::parse_limits(const XMLElement* el, JointRec& j) {
  const XMLElement* lim = el->FirstChildElement("limit");
  j.limits.position_min = -balance::kInfinity;
  j.limits.position_max = balance::kInfinity;
  j.limits.velocity_max = balance::kInfinity;
  j.limits.effort_max = balance::kInfinity;
  // A revolute or prismatic joint without <limit> is invalid URDF; we accept it as unlimited
  // rather than reject a file other tools load.
  if (lim == nullptr) return UrdfStatus::kOk;
  const int line = lim->GetLineNum();
  double value[4] = {0.0, 0.0, 0.0, 0.0};  // lower, upper, velocity, effort
  static const char* const kNames[4] = {"lower", "upper", "velocity", "effort"};
  for (int i = 0; i < 4; ++i) {
    const char* text = attr(lim, kNames[i]);
    if (text != nullptr && !parse_numbers(text, &value[i], 1)) {
      return fail(UrdfStatus::kBadNumber, line, "joint '%s': limit %s=\"%s\"", j.name, kNames[i],
                  text);
    }
  }
  if (j.kind != Kind::kContinuous) {
    // URDF defaults lower and upper to 0 when the attributes are absent.
    if (value[0] > value[1]) {
      return fail(UrdfStatus::kBadLimits, line, "joint '%s': lower %g > upper %g", j.name, value[0],
                  value[1]);
    }
    j.limits.position_min = value[0];
    j.limits.position_max = value[1];
  }
  if (value[2] < 0.0 || value[3] < 0.0) {
    return fail(UrdfStatus::kBadLimits, line, "joint '%s': negative %s limit", j.name,
                value[2] < 0.0 ? "velocity" : "effort");
  }
  // Many files write 0 (or nothing) for "unknown": treat both as unlimited.
  j.limits.velocity_max = value[2] > 0.0 ? value[2] : balance::kInfinity;
  j.limits.effort_max = value[3] > 0.0 ? value[3] : balance::kInfinity;
  return UrdfStatus::kOk;
}

UrdfStatus Loader::parse_joint(const XMLElement* el) {
  JointRec j;
  j.line = el->GetLineNum();
  j.name = attr(el, "name");
  if (j.name == nullptr || j.name[0] == '\0') {
    return fail(UrdfStatus::kXmlError, j.line, "<joint> without a name");
  }
  if (std::strlen(j.name) >= static_cast<std::size_t>(kMaxNameLength)) {
    return fail(UrdfStatus::kNameTooLong, j.line, "joint '%s' longer than %d characters", j.name,
                kMaxNameLength - 1);
  }
  for (const JointRec& other : joints_) {
    if (std::strcmp(other.name, j.name) == 0) {
      return fail(UrdfStatus::kDuplicateName, j.line, "joint '%s' defined twice (first line %d)",
                  j.name, other.line);
    }
  }
  const char* type = attr(el, "type");
  if (type == nullptr) type = "";
  if (std::strcmp(type, "revolute") == 0) {
    j.kind = Kind::kRevolute;
  } else if (std::strcmp(type, "continuous") == 0) {
    j.kind = Kind::kContinuous;
  } else if (std::strcmp(type, "prismatic") == 0) {
    j.kind = Kind::kPrismatic;
  } else if (std::strcmp(type, "fixed") == 0) {
    j.kind = Kind::kFixed;
  } else {
    return fail(UrdfStatus::kUnsupportedJointType, j.line, "joint '%s': type \"%s\"", j.name, type);
  }
  const XMLElement* parent = el->FirstChildElement("parent");
  const XMLElement* child = el->FirstChildElement("child");
  const char* parent_name = parent != nullptr ? attr(parent, "link") : nullptr;
  const char* child_name = child != nullptr ? attr(child, "link") : nullptr;
  j.parent = find_link(parent_name);
  j.child = find_link(child_name);
  if (j.parent < 0 || j.child < 0) {
    const char* which = j.parent < 0 ? "parent" : "child";
    const char* name = j.parent < 0 ? parent_name : child_name;
    return fail(UrdfStatus::kUnknownLink, j.line, "joint '%s': %s link '%s' does not exist", j.name,
                which, name != nullptr ? name : "(missing)");
  }
  LinkRec& c = links_[static_cast<std::size_t>(j.child)];
  if (c.parent_joint >= 0) {
    return fail(UrdfStatus::kMultipleParents, j.line,
                "joint '%s': link '%s' is already the child of joint '%s'", j.name, c.name,
                joints_[static_cast<std::size_t>(c.parent_joint)].name);
  }
  UrdfStatus s = parse_origin(el, j.name, j.origin);
  if (s != UrdfStatus::kOk) return s;
  if (j.kind != Kind::kFixed) {
    if (n_movable_ >= kMaxJoints) {
      return fail(UrdfStatus::kTooManyJoints, j.line, "joint '%s': more than %d movable joints",
                  j.name, kMaxJoints);
    }
    const XMLElement* axis = el->FirstChildElement("axis");
    if (axis != nullptr && attr(axis, "xyz") != nullptr) {
      double a[3];
      if (!parse_numbers(attr(axis, "xyz"), a, 3)) {
        return fail(UrdfStatus::kBadNumber, axis->GetLineNum(), "joint '%s': axis xyz=\"%s\"",
                    j.name, attr(axis, "xyz"));
      }
      const Vector3 v(a[0], a[1], a[2]);
      if (!(v.norm() > 1e-9)) {
        return fail(UrdfStatus::kBadAxis, axis->GetLineNum(), "joint '%s': zero axis", j.name);
      }
      j.axis = v.normalized();
    }  // else the URDF default (1 0 0)
    s = parse_limits(el, j);
    if (s != UrdfStatus::kOk) return s;
    // <mimic> is accepted but not enforced: the joint is modelled as an independent DOF (the
    // controller regulates it like any other joint, e.g. JVRC-1's coupled finger joints).
    j.index = n_movable_++;
  }
  c.parent_joint = static_cast<int>(joints_.size());
  joints_.push_back(j);
  return UrdfStatus::kOk;
}

// Depth first from `link`: numbers the bodies parents first and places every link in its body.
UrdfStatus Loader::walk(int link, Model& m) {
  for (const JointRec& j : joints_) {
    if (j.parent != link) continue;
    const LinkRec& p = links_[static_cast<std::size_t>(link)];
    LinkRec& c = links_[static_cast<std::size_t>(j.child)];
    if (j.kind == Kind::kFixed) {
      c.body = p.body;
      c.body_to_link = p.body_to_link * j.origin;
    } else {
      Body b;
      (void)b.name.assign(c.name);  // length checked when parsing
      b.parent = p.body;
      b.joint = j.index;
      b.type = j.kind == Kind::kPrismatic ? JointType::kPrismatic : JointType::kRevolute;
      b.axis = j.axis;
      // Fixed joints between the parent body and this joint fold into the joint placement.
      b.parent_to_joint = p.body_to_link * j.origin;
      if (!m.bodies.push_back(b)) {
        return fail(UrdfStatus::kTooManyJoints, j.line, "joint '%s': too many bodies", j.name);
      }
      c.body = m.bodies.size() - 1;
      c.body_to_link.setIdentity();
      const auto ji = static_cast<std::size_t>(j.index);
      (void)m.joint_names[ji].assign(j.name);
      m.joint_body[ji] = c.body;
      m.limits[ji] = j.limits;
    }
    const UrdfStatus s = walk(j.child, m);
    if (s != UrdfStatus::kOk) return s;
  }
  return UrdfStatus::kOk;
}

// Combines the links of each body: CoM first, then the inertias about it (parallel axis), both
// in the body frame. Done in two passes so a single link's inertia is carried exactly.
UrdfStatus Loader::merge_inertia(Model& m) {
  m.total_mass_kg = 0.0;
  for (int b = 0; b < m.bodies.size(); ++b) {
    double mass = 0.0;
    Vector3 first_moment = Vector3::Zero();
    for (const LinkRec& l : links_) {
      if (l.body != b) continue;
      mass += l.mass_kg;
      first_moment += l.mass_kg * (l.body_to_link * l.com_m);
    }
    Inertia& in = m.bodies[b].inertia;
    in.mass_kg = mass;
    in.com_m = mass > 0.0 ? Vector3(first_moment / mass) : Vector3::Zero();
    in.rotational_inertia_kgm2.setZero();
    for (const LinkRec& l : links_) {
      if (l.body != b) continue;
      const Matrix3& r = l.body_to_link.linear();
      const Vector3 d = l.body_to_link * l.com_m - in.com_m;
      in.rotational_inertia_kgm2 +=
          r * l.inertia * r.transpose() +
          l.mass_kg * (d.squaredNorm() * Matrix3::Identity() - d * d.transpose());
    }
    // Keep it exactly symmetric.
    in.rotational_inertia_kgm2 =
        0.5 * (in.rotational_inertia_kgm2 + in.rotational_inertia_kgm2.transpose()).eval();
    m.total_mass_kg += mass;
    const Eigen::SelfAdjointEigenSolver<Matrix3> eig(in.rotational_inertia_kgm2,
                                                     Eigen::EigenvaluesOnly);
    const Vector3 lambda = eig.eigenvalues();
    // "Missing" = no mass or no rotational inertia at all (a point mass). Slightly indefinite
    // merged inertias are tolerated like the links they come from.
    if (!(mass > 0.0) || !(lambda[2] > 0.0) || lambda[0] < -inertia_tolerance(lambda)) {
      const int link = find_link(m.bodies[b].name.c_str());
      return fail(UrdfStatus::kMissingInertia, links_[static_cast<std::size_t>(link)].line,
                  "body '%s' (with its fixed links): mass %g kg, smallest principal moment %g",
                  m.bodies[b].name.c_str(), mass, lambda[0]);
    }
  }
  return UrdfStatus::kOk;
}

UrdfStatus Loader::run(const XMLDocument& doc, Model& out) {
  const XMLElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) {
    return fail(UrdfStatus::kNoRobot, 1, "no <robot> element");
  }
  // Bigger than a stack frame should hold; the caller's model is only written on success.
  auto model = std::make_unique<Model>();
  Model& m = *model;
  const char* robot_name = attr(robot, "name");
  if (robot_name != nullptr && !m.robot_name.assign(robot_name)) {
    return fail(UrdfStatus::kNameTooLong, robot->GetLineNum(), "robot name '%s'", robot_name);
  }
  // Only direct children: <transmission> also holds <joint name=...> elements.
  for (const XMLElement* el = robot->FirstChildElement("link"); el != nullptr;
       el = el->NextSiblingElement("link")) {
    const UrdfStatus s = parse_link(el);
    if (s != UrdfStatus::kOk) return s;
  }
  if (links_.empty()) return fail(UrdfStatus::kNoLinks, robot->GetLineNum(), "robot has no <link>");
  for (const XMLElement* el = robot->FirstChildElement("joint"); el != nullptr;
       el = el->NextSiblingElement("joint")) {
    const UrdfStatus s = parse_joint(el);
    if (s != UrdfStatus::kOk) return s;
  }
  int root = -1;
  for (std::size_t i = 0; i < links_.size(); ++i) {
    if (links_[i].parent_joint >= 0) continue;
    if (root >= 0) {
      return fail(UrdfStatus::kMultipleRoots, links_[i].line,
                  "links '%s' and '%s' both have no parent",
                  links_[static_cast<std::size_t>(root)].name, links_[i].name);
    }
    root = static_cast<int>(i);
  }
  if (root < 0) {
    return fail(UrdfStatus::kLoop, links_[0].line,
                "every link has a parent: the joints form a loop");
  }
  // The floating base.
  Body base;
  LinkRec& r = links_[static_cast<std::size_t>(root)];
  (void)base.name.assign(r.name);
  (void)m.bodies.push_back(base);
  r.body = 0;
  const UrdfStatus s = walk(root, m);
  if (s != UrdfStatus::kOk) return s;
  // With one parent per link, a link the walk did not reach sits on a cycle.
  for (const LinkRec& l : links_) {
    if (l.body < 0) {
      return fail(UrdfStatus::kLoop, l.line, "link '%s' is on a joint loop (unreachable from '%s')",
                  l.name, r.name);
    }
  }
  m.n_joints = n_movable_;
  const UrdfStatus si = merge_inertia(m);
  if (si != UrdfStatus::kOk) return si;
  // Frames in file order of the links (a moving link's frame is its body frame).
  for (const LinkRec& l : links_) {
    Frame f;
    (void)f.name.assign(l.name);
    f.body = l.body;
    f.body_to_frame = l.body_to_link;
    (void)m.frames.push_back(f);  // the link count was checked against kMaxFrames
  }
  out = m;
  if (error_ != nullptr) *error_ = UrdfError{};
  return UrdfStatus::kOk;
}

UrdfStatus load_document(XMLDocument& doc, tinyxml2::XMLError xml_status, Model& model,
                         UrdfError* error, const char* source) {
  Loader loader(error);
  if (xml_status == tinyxml2::XML_ERROR_FILE_NOT_FOUND ||
      xml_status == tinyxml2::XML_ERROR_FILE_COULD_NOT_BE_OPENED ||
      xml_status == tinyxml2::XML_ERROR_FILE_READ_ERROR) {
    return loader.fail(UrdfStatus::kFileNotFound, 0, "cannot read '%s'", source);
  }
  if (xml_status != tinyxml2::XML_SUCCESS) {
    return loader.fail(UrdfStatus::kXmlError, doc.ErrorLineNum(), "%s: %s", source, doc.ErrorStr());
  }
  return loader.run(doc, model);
}

}  // namespace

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

UrdfStatus load_urdf_file(const char* path, Model& model, UrdfError* error) {
  XMLDocument doc;
  const tinyxml2::XMLError xml_status = doc.LoadFile(path);
  return load_document(doc, xml_status, model, error, path);
}

UrdfStatus load_urdf_string(const char* xml, Model& model, UrdfError* error) {
  XMLDocument doc;
  const tinyxml2::XMLError xml_status =
      xml == nullptr ? tinyxml2::XML_ERROR_EMPTY_DOCUMENT : doc.Parse(xml);
  return load_document(doc, xml_status, model, error, "<string>");
}

}  // namespace wbc
