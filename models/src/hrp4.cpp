#include "hrp4/hrp4.hpp"

#include <string>

#include "hrp4/data_dir.hpp"
#include "hrp4/robot_config.hpp"
#include "wbc/urdf_loader.hpp"

namespace hrp4 {

const char* default_urdf_path() {
  static const std::string path = data_path("models/hrp4/hrp4.urdf");
  return path.c_str();
}
const char* default_rsdf_path() {
  static const std::string path = data_path("models/hrp4/hrp4.rsdf");
  return path.c_str();
}

bool set_half_sitting(const wbc::Model& model, wbc::Configuration& q) {
  RobotConfig config;
  config.sole_frames = {kRightSole, kLeftSole};
  for (const JointAngleDeg& entry : kHalfSitting)
    config.half_sitting.push_back(PostureAngle{entry.joint, entry.degrees});
  return set_half_sitting(model, config, q);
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
