#pragma once
// Test-side URDF reader for the oracle tests: parses the file with tinyxml2 on its own
// (independent of wbc::load_urdf_file), builds the link tree, and offers the helpers the
// MuJoCo / ODE converters share (poses along the tree, fixed-joint merging, random states).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace oracle {

struct UrdfLink {
  std::string name;
  bool has_inertial = false;
  double mass = 0.0;
  Eigen::Isometry3d inertial_origin = Eigen::Isometry3d::Identity();  // inertial frame in link
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the CoM, inertial-frame axes
  int parent_joint = -1;                              // index into UrdfTree::joints
  std::vector<int> child_joints;                      // in file order
};

enum class UrdfJointType { kRevolute, kContinuous, kPrismatic, kFixed };

struct UrdfJoint {
  std::string name;
  UrdfJointType type = UrdfJointType::kFixed;
  int parent = -1;  // link indices
  int child = -1;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // child frame in parent at q = 0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();           // unit, child frame
  double lower = 0.0;
  double upper = 0.0;
  [[nodiscard]] bool movable() const { return type != UrdfJointType::kFixed; }
};

struct UrdfTree {
  std::string robot_name;
  std::vector<UrdfLink> links;
  std::vector<UrdfJoint> joints;    // file order
  std::vector<int> movable_joints;  // file order of the movable joints (= our joint index)
  int root = -1;
  std::map<std::string, int> link_index;
  std::map<std::string, int> joint_index;
};

// Throws std::runtime_error with a message on malformed input (test code).
UrdfTree parse_urdf_file(const std::string& path);
UrdfTree parse_urdf_string(const std::string& xml);
// The whole file, or throws.
std::string read_text_file(const std::string& path);

// URDF rpy: R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d rpy_to_matrix(double roll, double pitch, double yaw);

// World placement of every link for the base placement and joint positions indexed like
// tree.joints (fixed joints' entries ignored).
std::vector<Eigen::Isometry3d> link_placements(const UrdfTree& tree, const Eigen::Isometry3d& base,
                                               const std::vector<double>& joint_q);

// Mass properties of a group of links merged through fixed joints, in the frame of the group's
// root link (the link whose parent joint is movable, or the tree root).
struct MergedBody {
  int root_link = -1;
  std::vector<int> links;  // root_link first
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      // in the root link frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about com, root link axes
};
// One entry per moving body: the tree root and the child of every movable joint.
std::vector<MergedBody> merge_fixed_links(const UrdfTree& tree);

// Deterministic uniform doubles from a 64-bit LCG-free generator (SplitMix64), identical on
// every platform (std:: distributions are implementation-defined).
class Rng {
 public:
  explicit Rng(uint64_t seed) : state_(seed) {}
  uint64_t next_u64();
  double uniform(double lo, double hi);  // [lo, hi)
  double normal();                       // Box-Muller
  Eigen::Quaterniond unit_quaternion();  // uniform on SO(3)
  Eigen::Vector3d unit_vector();

 private:
  uint64_t state_;
};

// A random joint position within limits (continuous: [-pi, pi)).
double random_joint_position(const UrdfJoint& joint, Rng& rng);

// Returns `xml` with every physically invalid <inertia> (not positive definite, or violating
// the triangle inequality; HRP-4C ships such) replaced by an isotropic one of the same trace
// (or 1e-6 kg m^2 when the trace is not positive), so that MuJoCo, ODE and our loader all
// accept the very same mass data. `repaired` receives the names of the links changed.
std::string repair_invalid_inertias(const std::string& xml, std::vector<std::string>* repaired);

// A random synthetic URDF exercising conventions the real models do not: rotated joint
// origins, inertial rpy, oblique axes, fixed joints with mass and rotation, a prismatic and a
// continuous joint, movable joints listed in an order that is not the tree order.
std::string random_urdf(uint64_t seed, int n_links);

}  // namespace oracle
