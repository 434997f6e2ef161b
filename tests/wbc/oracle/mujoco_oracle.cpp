#include "mujoco_oracle.hpp"

#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace oracle {
namespace {

std::string num(double x) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", x);
  return buf;
}

std::string vec3(const Eigen::Vector3d& v) {
  return num(v.x()) + " " + num(v.y()) + " " + num(v.z());
}

std::string quat(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q(r);
  return num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " + num(q.z());
}

void write_body(const UrdfTree& tree, int link_index, std::ostringstream& out, int depth) {
  const UrdfLink& link = tree.links[static_cast<size_t>(link_index)];
  const std::string pad(static_cast<size_t>(2 * depth + 4), ' ');
  if (link.parent_joint < 0) {
    out << pad << "<body name=\"" << link.name << "\">\n"
        << pad << "  <freejoint name=\"oracle_root\"/>\n";
  } else {
    const UrdfJoint& j = tree.joints[static_cast<size_t>(link.parent_joint)];
    out << pad << "<body name=\"" << link.name << "\" pos=\"" << vec3(j.origin.translation())
        << "\" quat=\"" << quat(j.origin.linear()) << "\">\n";
    if (j.movable()) {
      const char* type = j.type == UrdfJointType::kPrismatic ? "slide" : "hinge";
      out << pad << "  <joint name=\"" << j.name << "\" type=\"" << type
          << "\" pos=\"0 0 0\" axis=\"" << vec3(j.axis)
          << "\" armature=\"0\" damping=\"0\" frictionloss=\"0\" stiffness=\"0\"/>\n";
    }
  }
  if (link.has_inertial && link.mass > 0.0) {
    // Principal axes computed here (Eigen's solver is exact to rounding; MuJoCo's own
    // fullinertia diagonalisation is iterative and costs ~1e-8 relative): inertial frame
    // quat = R_inertial * V, diaginertia = eigenvalues.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(link.inertia);
    Eigen::Matrix3d v = eig.eigenvectors();
    if (v.determinant() < 0.0) v.col(2) = -v.col(2);
    const Eigen::Vector3d e = eig.eigenvalues();
    out << pad << "  <inertial pos=\"" << vec3(link.inertial_origin.translation()) << "\" quat=\""
        << quat(link.inertial_origin.linear() * v) << "\" mass=\"" << num(link.mass)
        << "\" diaginertia=\"" << vec3(e) << "\"/>\n";
  }
  for (int ji : link.child_joints) {
    write_body(tree, tree.joints[static_cast<size_t>(ji)].child, out, depth + 1);
  }
  out << pad << "</body>\n";
}

void throwing_error(const char* msg) {
  throw std::runtime_error(std::string("MuJoCo error: ") + msg);
}
void printing_warning(const char* msg) { std::fprintf(stderr, "MuJoCo warning: %s\n", msg); }

}  // namespace

std::string urdf_to_mjcf(const UrdfTree& tree) {
  std::ostringstream out;
  out << "<mujoco model=\"oracle\">\n"
      << "  <compiler angle=\"radian\" inertiafromgeom=\"false\" boundmass=\"0\" boundinertia=\"0\""
      << " balanceinertia=\"false\" settotalmass=\"-1\" fusestatic=\"false\"/>\n"
      << "  <option gravity=\"0 0 -9.81\" integrator=\"Euler\" timestep=\"0.001\"/>\n"
      << "  <worldbody>\n";
  write_body(tree, tree.root, out, 0);
  out << "  </worldbody>\n</mujoco>\n";
  return out.str();
}

void install_mujoco_handlers() {
  mju_user_error = throwing_error;
  mju_user_warning = printing_warning;
}

MujocoModel::MujocoModel(const std::string& mjcf) {
  install_mujoco_handlers();
  static std::atomic<int> counter{0};
  const auto path =
      std::filesystem::temp_directory_path() / ("wbc_oracle_" + std::to_string(::getpid()) + "_" +
                                                std::to_string(counter.fetch_add(1)) + ".xml");
  {
    std::ofstream f(path);
    f << mjcf;
  }
  char error[1000] = {};
  m = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  std::filesystem::remove(path);
  if (m == nullptr) throw std::runtime_error(std::string("mj_loadXML: ") + error);
  d = mj_makeData(m);
}

MujocoModel::~MujocoModel() {
  if (d != nullptr) mj_deleteData(d);
  if (m != nullptr) mj_deleteModel(m);
}

}  // namespace oracle
