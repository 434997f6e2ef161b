#include "hrp4/hrp4.hpp"

#include <cmath>
#include <string>

#include "hrp4/data_dir.hpp"
#include "wbc/urdf_loader.hpp"

namespace hrp4 {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

// Placement of `body` in the base frame: walks the parent chain (a handful of bodies), so it
// needs no dynamics workspace.
wbc::Isometry3 body_in_base(const wbc::Model& model, const wbc::VectorJ& joints, int body) {
  wbc::Isometry3 t = wbc::Isometry3::Identity();
  while (body > 0) {
    const wbc::Body& b = model.bodies[body];
    const double qi = joints[b.joint];
    wbc::Isometry3 motion = wbc::Isometry3::Identity();
    if (b.type == wbc::JointType::kRevolute) {
      motion.linear() = Eigen::AngleAxisd(qi, b.axis).toRotationMatrix();
    } else {
      motion.translation() = qi * b.axis;
    }
    t = b.parent_to_joint * motion * t;
    body = b.parent;
  }
  return t;
}

wbc::Isometry3 frame_in_base(const wbc::Model& model, const wbc::VectorJ& joints, int frame) {
  const wbc::Frame& f = model.frames[frame];
  return body_in_base(model, joints, f.body) * f.body_to_frame;
}

}  // namespace

const char* default_urdf_path() {
  static const std::string path = data_path("models/hrp4/hrp4.urdf");
  return path.c_str();
}
const char* default_rsdf_path() {
  static const std::string path = data_path("models/hrp4/hrp4.rsdf");
  return path.c_str();
}

bool set_half_sitting(const wbc::Model& model, wbc::Configuration& q) {
  const int right = model.find_frame(kRightSole);
  const int left = model.find_frame(kLeftSole);
  if (right < 0 || left < 0) return false;
  q.joint_positions.setZero(model.n_joints);
  for (const JointAngleDeg& entry : kHalfSitting) {
    const int j = model.find_joint(entry.joint);
    if (j < 0) return false;
    q.joint_positions[j] = entry.degrees * kDegToRad;
  }
  const wbc::Isometry3 right_in_base = frame_in_base(model, q.joint_positions, right);
  const wbc::Isometry3 left_in_base = frame_in_base(model, q.joint_positions, left);
  // World = base * right_in_base must have identity rotation: base rotation = R^T.
  const wbc::Matrix3 base_rotation = right_in_base.linear().transpose();
  const wbc::Vector3 mid = 0.5 * (right_in_base.translation() + left_in_base.translation());
  q.base_orientation = wbc::Quaternion(base_rotation).normalized();
  q.base_position_m = -(base_rotation * mid);
  return true;
}

const char* to_string(LoadStatus status) {
  switch (status) {
    case LoadStatus::kOk:
      return "ok";
    case LoadStatus::kUrdfError:
      return "URDF error";
    case LoadStatus::kRsdfError:
      return "RSDF error";
    case LoadStatus::kWrongJoints:
      return "not the HRP-4 joints in order";
    case LoadStatus::kMissingFrame:
      return "missing frame";
    case LoadStatus::kMissingSurface:
      return "missing surface";
  }
  return "unknown status";
}

LoadStatus load_hrp4(wbc::Model& model, wbc::SurfaceSet& surfaces, const char* urdf_path,
                     const char* rsdf_path) {
  if (urdf_path == nullptr) urdf_path = default_urdf_path();
  if (rsdf_path == nullptr) rsdf_path = default_rsdf_path();
  if (wbc::load_urdf_file(urdf_path, model) != wbc::UrdfStatus::kOk) {
    return LoadStatus::kUrdfError;
  }
  if (model.n_joints != kNumJoints) return LoadStatus::kWrongJoints;
  for (int j = 0; j < kNumJoints; ++j) {
    if (model.find_joint(kJointNames[static_cast<std::size_t>(j)]) != j) {
      return LoadStatus::kWrongJoints;
    }
  }
  for (const char* frame : {kBody, kRightSole, kLeftSole, kRightPalm, kLeftPalm, kRightAnkleFt,
                            kLeftAnkleFt, kRightWristFt, kLeftWristFt, kImu}) {
    if (model.find_frame(frame) < 0) return LoadStatus::kMissingFrame;
  }
  if (wbc::load_rsdf_file(rsdf_path, model, surfaces) != wbc::SurfaceStatus::kOk) {
    return LoadStatus::kRsdfError;
  }
  for (const char* surface :
       {kRightFootSurface, kLeftFootSurface, kRightHandSurface, kLeftHandSurface}) {
    if (surfaces.find(surface) < 0) return LoadStatus::kMissingSurface;
  }
  return LoadStatus::kOk;
}

}  // namespace hrp4
