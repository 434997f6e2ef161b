#pragma once
// Test-side oracle: the HRP-4 URDF as parsed by liburdfdom (independent of wbc's loader) and a
// small forward-kinematics walk over it. Test code only (exceptions allowed).
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace hrp4_test {

using JointMap = std::map<std::string, double>;  // joint name -> position (rad)

inline std::string models_dir() { return WBC_MODELS_DIR; }
inline std::string urdf_path() { return models_dir() + "/hrp4/hrp4.urdf"; }
inline std::string rsdf_path() { return models_dir() + "/hrp4/hrp4.rsdf"; }

inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The joint order of the brief (the product's joint index), spelled independently of hrp4.hpp.
inline const std::vector<std::string>& expected_joint_order() {
  static const std::vector<std::string> names = {
      "R_HIP_Y",      "R_HIP_R",      "R_HIP_P",      "R_KNEE_P",     "R_ANKLE_P",
      "R_ANKLE_R",    "L_HIP_Y",      "L_HIP_R",      "L_HIP_P",      "L_KNEE_P",
      "L_ANKLE_P",    "L_ANKLE_R",    "CHEST_P",      "CHEST_Y",      "NECK_Y",
      "NECK_P",       "R_SHOULDER_P", "R_SHOULDER_R", "R_SHOULDER_Y", "R_ELBOW_P",
      "R_WRIST_Y",    "R_WRIST_P",    "R_WRIST_R",    "R_HAND_J0",    "R_HAND_J1",
      "L_SHOULDER_P", "L_SHOULDER_R", "L_SHOULDER_Y", "L_ELBOW_P",    "L_WRIST_Y",
      "L_WRIST_P",    "L_WRIST_R",    "L_HAND_J0",    "L_HAND_J1"};
  return names;
}

// urdfdom keeps joints in a std::map, so the file order comes from the text itself.
inline std::vector<std::string> movable_joints_in_file_order(const std::string& xml) {
  std::vector<std::string> out;
  const std::regex joint_tag(R"re(<joint\s+name="([^"]+)"\s+type="([^"]+)")re");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), joint_tag);
       it != std::sregex_iterator(); ++it) {
    const std::string type = (*it)[2];
    if (type != "fixed") out.push_back((*it)[1]);
  }
  return out;
}

inline Eigen::Isometry3d to_eigen(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return t;
}

inline Eigen::Vector3d to_eigen(const urdf::Vector3& v) { return {v.x, v.y, v.z}; }

inline urdf::ModelInterfaceSharedPtr parse_hrp4() {
  urdf::ModelInterfaceSharedPtr m = urdf::parseURDFFile(urdf_path());
  if (!m) throw std::runtime_error("urdfdom failed to parse " + urdf_path());
  return m;
}

// Placement of `link` in the root (BODY) frame for the joint positions `q` (absent = 0).
inline Eigen::Isometry3d link_in_root(const urdf::ModelInterface& m, const std::string& link,
                                      const JointMap& q) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  urdf::LinkConstSharedPtr l = m.getLink(link);
  if (!l) throw std::runtime_error("no link " + link);
  while (l->parent_joint) {
    const urdf::Joint& j = *l->parent_joint;
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    if (j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS) {
      const auto it = q.find(j.name);
      const double a = it == q.end() ? 0.0 : it->second;
      motion.linear() = Eigen::AngleAxisd(a, to_eigen(j.axis).normalized()).toRotationMatrix();
    }
    t = to_eigen(j.parent_to_joint_origin_transform) * motion * t;
    l = m.getLink(j.parent_link_name);
  }
  return t;
}

inline double deg(double d) { return d * M_PI / 180.0; }

// The half-sitting posture of the brief (independent of hrp4::kHalfSitting, which a test
// compares against this).
inline JointMap half_sitting() {
  return {{"R_HIP_P", deg(-22)},   {"L_HIP_P", deg(-22)},      {"R_KNEE_P", deg(41)},
          {"L_KNEE_P", deg(41)},   {"R_ANKLE_P", deg(-19)},    {"L_ANKLE_P", deg(-19)},
          {"CHEST_P", deg(8)},     {"R_SHOULDER_R", deg(-10)}, {"L_SHOULDER_R", deg(10)},
          {"R_ELBOW_P", deg(-30)}, {"L_ELBOW_P", deg(-30)}};
}

// Root placement in the world that puts the right sole flat with the sole midpoint at the
// origin (the same rule as hrp4::set_half_sitting, computed here on the urdfdom tree).
inline Eigen::Isometry3d base_on_soles(const urdf::ModelInterface& m, const JointMap& q) {
  const Eigen::Isometry3d r = link_in_root(m, "R_SOLE", q);
  const Eigen::Isometry3d l = link_in_root(m, "L_SOLE", q);
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.linear() = r.linear().transpose();
  base.translation() = -(base.linear() * 0.5 * (r.translation() + l.translation()));
  return base;
}

}  // namespace hrp4_test
