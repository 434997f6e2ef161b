// The robot folder (hrp4/robot_config.hpp): its config file with tinyxml2, then the URDF and
// RSDF with the project's readers, and the checks that tie them together. Configure time only.
#include "hrp4/robot_config.hpp"

#include <tinyxml2.h>

#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "hrp4/data_dir.hpp"
#include "wbc/urdf_loader.hpp"

namespace hrp4 {
namespace {

using tinyxml2::XMLElement;

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

// The controller's four contact surfaces (firmware/scenario.cpp uses these names).
constexpr const char* kSurfaceNames[4] = {"RightFoot", "LeftFoot", "RightHand", "LeftHand"};

__attribute__((format(printf, 3, 4))) RobotStatus fail(RobotError* error, RobotStatus s,
                                                       const char* fmt, ...) {
  if (error != nullptr) {
    error->status = s;
    char body[256];
    va_list args;
    va_start(args, fmt);
    std::vsnprintf(body, sizeof body, fmt, args);
    va_end(args);
    std::snprintf(error->message, sizeof error->message, "%s: %s", to_string(s), body);
  }
  return s;
}

// A required attribute with a non-empty value.
bool text_attribute(const XMLElement* e, const char* name, std::string& out) {
  const char* v = e != nullptr ? e->Attribute(name) : nullptr;
  if (v == nullptr || v[0] == '\0') return false;
  out = v;
  return true;
}

// An optional numeric attribute (absent: `out` unchanged); false when present but not a finite
// number.
bool number_attribute(const XMLElement* e, const char* name, double& out) {
  const char* v = e != nullptr ? e->Attribute(name) : nullptr;
  if (v == nullptr) return true;
  char* end = nullptr;
  const double x = std::strtod(v, &end);
  if (end == v || *end != '\0' || !std::isfinite(x)) return false;
  out = x;
  return true;
}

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

const char* to_string(RobotStatus status) {
  switch (status) {
    case RobotStatus::kOk:
      return "ok";
    case RobotStatus::kNoFolder:
      return "not a robot folder";
    case RobotStatus::kConfigError:
      return "robot config error";
    case RobotStatus::kUrdfError:
      return "URDF error";
    case RobotStatus::kRsdfError:
      return "RSDF error";
    case RobotStatus::kMissingFrame:
      return "missing frame";
    case RobotStatus::kMissingJoint:
      return "missing joint";
    case RobotStatus::kMissingSurface:
      return "missing surface";
  }
  return "unknown status";
}

std::string default_robot_dir() { return data_path("models/hrp4"); }

std::string find_robot_dir(const std::string& dir) {
  std::error_code ec;
  if (std::filesystem::is_directory(dir, ec)) return dir;
  for (const std::string& candidate : {data_path(dir), data_path("models/" + dir)}) {
    if (std::filesystem::is_directory(candidate, ec)) return candidate;
  }
  return dir;
}

RobotStatus read_robot_config(const char* dir, RobotConfig& config, RobotError* error) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (dir == nullptr || !fs::is_directory(dir, ec)) {
    return fail(error, RobotStatus::kNoFolder, "'%s' is not a folder", dir ? dir : "(null)");
  }
  RobotConfig c;
  fs::path folder = fs::path(dir).lexically_normal();
  if (folder.filename().empty()) folder = folder.parent_path();  // "models/jvrc1/"
  c.name = folder.filename().string();
  if (c.name.empty() || c.name == "." || c.name == "..") {
    folder = fs::absolute(folder, ec).lexically_normal();
    c.name = folder.filename().string();
  }
  c.urdf_path = (folder / (c.name + ".urdf")).string();
  c.rsdf_path = (folder / (c.name + ".rsdf")).string();
  c.config_path = (folder / (c.name + ".robot.xml")).string();
  const char* path = c.config_path.c_str();
  tinyxml2::XMLDocument xml;
  if (xml.LoadFile(path) != tinyxml2::XML_SUCCESS) {
    return fail(error, RobotStatus::kConfigError, "%s: %s", path, xml.ErrorStr());
  }
  const XMLElement* root = xml.FirstChildElement("robot_config");
  if (root == nullptr) return fail(error, RobotStatus::kConfigError, "%s: no <robot_config>", path);
  const XMLElement* imu = root->FirstChildElement("imu");
  if (!text_attribute(imu, "frame", c.imu_frame)) {
    return fail(error, RobotStatus::kConfigError, "%s: <imu frame=...> missing", path);
  }
  const XMLElement* soles = root->FirstChildElement("soles");
  if (!text_attribute(soles, "right", c.sole_frames[0]) ||
      !text_attribute(soles, "left", c.sole_frames[1])) {
    return fail(error, RobotStatus::kConfigError, "%s: <soles right=... left=...> missing", path);
  }
  const XMLElement* ft = root->FirstChildElement("force_sensors");
  static const char* const kFt[4] = {"right_ankle", "left_ankle", "right_wrist", "left_wrist"};
  for (int i = 0; i < 4; ++i) {
    if (!text_attribute(ft, kFt[i], c.ft_frames[static_cast<std::size_t>(i)])) {
      return fail(error, RobotStatus::kConfigError, "%s: <force_sensors %s=...> missing", path,
                  kFt[i]);
    }
  }
  const XMLElement* posture = root->FirstChildElement("half_sitting");
  if (posture == nullptr) {
    return fail(error, RobotStatus::kConfigError, "%s: <half_sitting> missing", path);
  }
  for (const XMLElement* j = posture->FirstChildElement("joint"); j != nullptr;
       j = j->NextSiblingElement("joint")) {
    PostureAngle a;
    a.degrees = std::nan("");
    if (!text_attribute(j, "name", a.joint) || !number_attribute(j, "degrees", a.degrees) ||
        !std::isfinite(a.degrees)) {
      return fail(error, RobotStatus::kConfigError,
                  "%s (line %d): <joint name=... degrees=...> of <half_sitting>", path,
                  j->GetLineNum());
    }
    c.half_sitting.push_back(a);
  }
  if (const XMLElement* scene = root->FirstChildElement("scene")) {
    SceneLayout& s = c.scene;
    if (!number_attribute(scene, "table_height_m", s.table_height_m) ||
        !number_attribute(scene, "right_palm_x_m", s.right_palm_x_m) ||
        !number_attribute(scene, "right_palm_y_m", s.right_palm_y_m) ||
        !number_attribute(scene, "box_side_x_m", s.box_side_x_m) ||
        !number_attribute(scene, "box_y_m", s.box_y_m) ||
        !number_attribute(scene, "box_z_m", s.box_z_m) ||
        !number_attribute(scene, "palm_approach_offset_m", s.palm_approach_offset_m) ||
        !(s.table_height_m > 0.0) || !(s.palm_approach_offset_m >= 0.0)) {
      return fail(error, RobotStatus::kConfigError, "%s (line %d): a bad number in <scene>", path,
                  scene->GetLineNum());
    }
  }
  if (const XMLElement* fall = root->FirstChildElement("fall")) {
    if (!number_attribute(fall, "base_height_m", c.fall_height_m) || !(c.fall_height_m > 0.0)) {
      return fail(error, RobotStatus::kConfigError, "%s (line %d): <fall base_height_m=...>", path,
                  fall->GetLineNum());
    }
  }
  config = std::move(c);
  return RobotStatus::kOk;
}

RobotStatus load_robot(const char* dir, RobotConfig& config, wbc::Model& model,
                       wbc::SurfaceSet& surfaces, RobotError* error) {
  if (const RobotStatus s = read_robot_config(dir, config, error); s != RobotStatus::kOk) return s;
  wbc::UrdfError urdf_error;
  if (wbc::load_urdf_file(config.urdf_path.c_str(), model, &urdf_error) != wbc::UrdfStatus::kOk) {
    return fail(error, RobotStatus::kUrdfError, "%s: %s", config.urdf_path.c_str(),
                urdf_error.message);
  }
  std::vector<const std::string*> frames = {&config.imu_frame};
  for (const std::string& f : config.sole_frames) frames.push_back(&f);
  for (const std::string& f : config.ft_frames) frames.push_back(&f);
  for (const std::string* f : frames) {
    if (model.find_frame(f->c_str()) < 0) {
      return fail(error, RobotStatus::kMissingFrame, "%s names frame '%s', not in %s",
                  config.config_path.c_str(), f->c_str(), config.urdf_path.c_str());
    }
  }
  for (const PostureAngle& a : config.half_sitting) {
    if (model.find_joint(a.joint.c_str()) < 0) {
      return fail(error, RobotStatus::kMissingJoint, "%s names joint '%s', not in %s",
                  config.config_path.c_str(), a.joint.c_str(), config.urdf_path.c_str());
    }
  }
  char message[256] = {};
  if (wbc::load_rsdf_file(config.rsdf_path.c_str(), model, surfaces, message,
                          static_cast<int>(sizeof message)) != wbc::SurfaceStatus::kOk) {
    return fail(error, RobotStatus::kRsdfError, "%s: %s", config.rsdf_path.c_str(), message);
  }
  for (const char* surface : kSurfaceNames) {
    if (surfaces.find(surface) < 0) {
      return fail(error, RobotStatus::kMissingSurface, "%s has no planar surface '%s'",
                  config.rsdf_path.c_str(), surface);
    }
  }
  return RobotStatus::kOk;
}

bool set_half_sitting(const wbc::Model& model, const RobotConfig& config, wbc::Configuration& q) {
  const int right = model.find_frame(config.sole_frames[0].c_str());
  const int left = model.find_frame(config.sole_frames[1].c_str());
  if (right < 0 || left < 0) return false;
  q.joint_positions.setZero(model.n_joints);
  for (const PostureAngle& entry : config.half_sitting) {
    const int j = model.find_joint(entry.joint.c_str());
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

}  // namespace hrp4
