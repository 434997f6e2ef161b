// The Model from the URDF reader's document: walk the tree depth first from the root to number
// the moving bodies parents first, merge the links of fixed joints into their moving body, then
// copy into the caller's Model only on success. Configure time only: it allocates.
#include "wbc/urdf_loader.hpp"

#include <Eigen/Eigenvalues>
#include <memory>
#include <vector>

#include "balance/problem.hpp"  // balance::kInfinity
#include "urdf_internal.hpp"

namespace wbc {
namespace {

using detail::urdf_fail;

// A link placed in its body.
struct LinkPlacement {
  double mass_kg = 0.0;
  Vector3 com_m = Vector3::Zero();    // link frame
  Matrix3 inertia = Matrix3::Zero();  // about the CoM, link-frame axes
  int body = -1;
  Isometry3 body_to_link = Isometry3::Identity();
};

// The Model's limits from the file's <limit>: a continuous joint and a joint without <limit>
// have no position limits; 0 (or nothing) for velocity or effort means "unknown": unlimited.
JointLimits model_limits(const UrdfJoint& j) {
  JointLimits l;
  l.position_min = -balance::kInfinity;
  l.position_max = balance::kInfinity;
  l.velocity_max = balance::kInfinity;
  l.effort_max = balance::kInfinity;
  if (!j.has_limit) return l;
  if (j.type != UrdfJointType::kContinuous) {
    l.position_min = j.lower;
    l.position_max = j.upper;
  }
  l.velocity_max = j.velocity > 0.0 ? j.velocity : balance::kInfinity;
  l.effort_max = j.effort > 0.0 ? j.effort : balance::kInfinity;
  return l;
}

class Builder {
 public:
  Builder(const UrdfDocument& doc, UrdfError* error) : doc_(doc), error_(error) {}
  UrdfStatus run(Model& out);

 private:
  UrdfStatus walk(int link, Model& m);
  UrdfStatus merge_inertia(Model& m);

  const UrdfDocument& doc_;
  UrdfError* error_;
  std::vector<LinkPlacement> links_;
};

// Depth first from `link`: numbers the bodies parents first and places every link in its body.
UrdfStatus Builder::walk(int link, Model& m) {
  for (const UrdfJoint& j : doc_.joints) {
    if (j.parent_link != link) continue;
    const LinkPlacement& p = links_[static_cast<std::size_t>(link)];
    LinkPlacement& c = links_[static_cast<std::size_t>(j.child_link)];
    if (!j.movable()) {
      c.body = p.body;
      c.body_to_link = p.body_to_link * j.origin;
    } else {
      Body b;
      (void)b.name.assign(doc_.links[static_cast<std::size_t>(j.child_link)].name.c_str());
      b.parent = p.body;
      b.joint = j.index;
      b.type = j.type == UrdfJointType::kPrismatic ? JointType::kPrismatic : JointType::kRevolute;
      b.axis = j.axis;
      // Fixed joints between the parent body and this joint fold into the joint placement.
      b.parent_to_joint = p.body_to_link * j.origin;
      if (!m.bodies.push_back(b)) {
        return urdf_fail(error_, UrdfStatus::kTooManyJoints, j.line, "joint '%s': too many bodies",
                         j.name.c_str());
      }
      c.body = m.bodies.size() - 1;
      c.body_to_link.setIdentity();
      const auto ji = static_cast<std::size_t>(j.index);
      (void)m.joint_names[ji].assign(j.name.c_str());  // lengths checked by the reader
      m.joint_body[ji] = c.body;
      m.limits[ji] = model_limits(j);
    }
    const UrdfStatus s = walk(j.child_link, m);
    if (s != UrdfStatus::kOk) return s;
  }
  return UrdfStatus::kOk;
}

// Combines the links of each body: CoM first, then the inertias about it (parallel axis), both
// in the body frame. Done in two passes so a single link's inertia is carried exactly.
UrdfStatus Builder::merge_inertia(Model& m) {
  m.total_mass_kg = 0.0;
  for (int b = 0; b < m.bodies.size(); ++b) {
    double mass = 0.0;
    Vector3 first_moment = Vector3::Zero();
    for (const LinkPlacement& l : links_) {
      if (l.body != b) continue;
      mass += l.mass_kg;
      first_moment += l.mass_kg * (l.body_to_link * l.com_m);
    }
    Inertia& in = m.bodies[b].inertia;
    in.mass_kg = mass;
    in.com_m = mass > 0.0 ? Vector3(first_moment / mass) : Vector3::Zero();
    in.rotational_inertia_kgm2.setZero();
    for (const LinkPlacement& l : links_) {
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
    if (!(mass > 0.0) || !(lambda[2] > 0.0) || lambda[0] < -detail::inertia_tolerance(lambda)) {
      const int link = doc_.find_link(m.bodies[b].name.c_str());
      return urdf_fail(error_, UrdfStatus::kMissingInertia,
                       doc_.links[static_cast<std::size_t>(link)].line,
                       "body '%s' (with its fixed links): mass %g kg, smallest principal moment %g",
                       m.bodies[b].name.c_str(), mass, lambda[0]);
    }
  }
  return UrdfStatus::kOk;
}

UrdfStatus Builder::run(Model& out) {
  if (doc_.root_link < 0 || doc_.links.empty()) {
    return urdf_fail(error_, UrdfStatus::kNoLinks, 0, "empty document (not read successfully)");
  }
  // Bigger than a stack frame should hold; the caller's model is only written on success.
  auto model = std::make_unique<Model>();
  Model& m = *model;
  if (!m.robot_name.assign(doc_.robot_name.c_str())) {
    return urdf_fail(error_, UrdfStatus::kNameTooLong, 0, "robot name '%s'",
                     doc_.robot_name.c_str());
  }
  links_.assign(doc_.links.size(), LinkPlacement{});
  for (std::size_t i = 0; i < doc_.links.size(); ++i) {
    const UrdfInertial& in = doc_.links[i].inertial;
    if (!in.present) continue;
    links_[i].mass_kg = in.mass_kg;
    links_[i].com_m = in.origin.translation();
    // The <origin> of <inertial> places the inertia frame in the link frame: rotate into link
    // axes.
    links_[i].inertia = in.origin.linear() * in.inertia_kgm2 * in.origin.linear().transpose();
  }
  // The floating base.
  Body base;
  const auto root = static_cast<std::size_t>(doc_.root_link);
  (void)base.name.assign(doc_.links[root].name.c_str());
  (void)m.bodies.push_back(base);
  links_[root].body = 0;
  const UrdfStatus s = walk(doc_.root_link, m);
  if (s != UrdfStatus::kOk) return s;
  m.n_joints = doc_.n_movable;
  const UrdfStatus si = merge_inertia(m);
  if (si != UrdfStatus::kOk) return si;
  // Frames in file order of the links (a moving link's frame is its body frame).
  for (std::size_t i = 0; i < doc_.links.size(); ++i) {
    Frame f;
    (void)f.name.assign(doc_.links[i].name.c_str());
    f.body = links_[i].body;
    f.body_to_frame = links_[i].body_to_link;
    (void)m.frames.push_back(f);  // the link count was checked against kMaxFrames
  }
  out = m;
  if (error_ != nullptr) *error_ = UrdfError{};
  return UrdfStatus::kOk;
}

}  // namespace

UrdfStatus build_model(const UrdfDocument& document, Model& model, UrdfError* error) {
  Builder builder(document, error);
  return builder.run(model);
}

UrdfStatus load_urdf_file(const char* path, Model& model, UrdfError* error) {
  UrdfDocument document;
  const UrdfStatus s = read_urdf_file(path, document, error);
  if (s != UrdfStatus::kOk) return s;
  return build_model(document, model, error);
}

UrdfStatus load_urdf_string(const char* xml, Model& model, UrdfError* error) {
  UrdfDocument document;
  const UrdfStatus s = read_urdf_string(xml, document, error);
  if (s != UrdfStatus::kOk) return s;
  return build_model(document, model, error);
}

}  // namespace wbc
