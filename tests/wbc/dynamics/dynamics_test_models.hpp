#pragma once
// Test models for the rigid-body algorithms: random trees built programmatically (no loader)
// and the URDF models (loaded when available), plus random states. Fixed seeds.
#include <sys/stat.h>

#include <cmath>
#include <memory>
#include <random>
#include <string>

#include "wbc/dynamics.hpp"
#include "wbc/model.hpp"
#if defined(WBC_HAVE_LOADERS)
#include "wbc/urdf_loader.hpp"
#endif

namespace wbc::test {

inline double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

inline Vector3 random_unit(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vector3 x(n(rng), n(rng), n(rng));
  return x.normalized();
}

inline Quaternion random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Quaternion q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized();
}

// Random rigid-body inertia: positive second moments s of the mass distribution give the
// principal inertia (sy+sz, sx+sz, sx+sy), which satisfies the triangle inequality.
inline Inertia random_inertia(std::mt19937& rng) {
  Inertia in;
  in.mass_kg = uniform(rng, 0.3, 5.0);
  in.com_m = Vector3(uniform(rng, -0.1, 0.1), uniform(rng, -0.1, 0.1), uniform(rng, -0.1, 0.1));
  const Vector3 s(uniform(rng, 1e-4, 2e-2), uniform(rng, 1e-4, 2e-2), uniform(rng, 1e-4, 2e-2));
  const Vector3 principal = in.mass_kg * Vector3(s.y() + s.z(), s.x() + s.z(), s.x() + s.y());
  const Matrix3 r = random_rotation(rng).toRotationMatrix();
  in.rotational_inertia_kgm2 = r * principal.asDiagonal() * r.transpose();
  return in;
}

// A random tree: `n_joints` bodies hung from random earlier bodies (chains preferred), random
// joint frames and axes (some along coordinate axes), 20% prismatic, one frame per body at its
// origin plus random extra frames.
inline void make_random_model(uint32_t seed, int n_joints, Model& model) {
  std::mt19937 rng(seed);
  model = Model{};
  model.n_joints = n_joints;
  Body base;
  base.inertia = random_inertia(rng);
  (void)model.bodies.push_back(base);
  double total = base.inertia.mass_kg;
  for (int j = 0; j < n_joints; ++j) {
    Body b;
    const int i = j + 1;
    b.parent =
        (uniform(rng, 0.0, 1.0) < 0.6) ? i - 1 : std::uniform_int_distribution<int>(0, i - 1)(rng);
    b.joint = j;
    b.type = uniform(rng, 0.0, 1.0) < 0.2 ? JointType::kPrismatic : JointType::kRevolute;
    if (uniform(rng, 0.0, 1.0) < 0.3) {
      b.axis = Vector3::Unit(std::uniform_int_distribution<int>(0, 2)(rng));
    } else {
      b.axis = random_unit(rng);
    }
    b.parent_to_joint.setIdentity();
    b.parent_to_joint.linear() = random_rotation(rng).toRotationMatrix();
    b.parent_to_joint.translation() =
        Vector3(uniform(rng, -0.3, 0.3), uniform(rng, -0.3, 0.3), uniform(rng, -0.3, 0.3));
    b.inertia = random_inertia(rng);
    total += b.inertia.mass_kg;
    (void)model.bodies.push_back(b);
    model.joint_body[static_cast<std::size_t>(j)] = i;
    model.limits[static_cast<std::size_t>(j)] = JointLimits{-3.0, 3.0, 10.0, 100.0};
  }
  for (int i = 0; i <= n_joints; ++i) {
    Frame f;
    f.body = i;
    (void)model.frames.push_back(f);
  }
  const int extra = std::min(10, kMaxFrames - model.frames.size());
  for (int k = 0; k < extra; ++k) {
    Frame f;
    f.body = std::uniform_int_distribution<int>(0, n_joints)(rng);
    f.body_to_frame.linear() = random_rotation(rng).toRotationMatrix();
    f.body_to_frame.translation() =
        Vector3(uniform(rng, -0.2, 0.2), uniform(rng, -0.2, 0.2), uniform(rng, -0.2, 0.2));
    (void)model.frames.push_back(f);
  }
  model.total_mass_kg = total;
}

inline bool path_exists(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0;
}

// Fills `model` for a named test case. Returns "" on success, else a skip / failure message
// (prefix "SKIP:" when the data is absent).
inline std::string load_case(const std::string& name, Model& model) {
  if (name.rfind("random", 0) == 0) {
    const int k = std::stoi(name.substr(6));
    static constexpr int kSizes[] = {1, 2, 5, 9, 14, 20, 26, 30};
    make_random_model(static_cast<uint32_t>(1000 + k), kSizes[k % 8], model);
    return "";
  }
#if defined(WBC_HAVE_LOADERS)
  std::string path;
  if (name == "jvrc1" || name == "hrp4c") {
    if (!path_exists(BALANCE_SHARED_DIR)) {
      return "SKIP: " BALANCE_SHARED_DIR " (shared reference models) is absent";
    }
    path = std::string(BALANCE_SHARED_DIR) +
           (name == "jvrc1" ? "/models/jvrc1/jvrc1.urdf" : "/models/hrp4c/HRP4Cmain.urdf");
  } else if (name == "hrp4") {
    path = std::string(WBC_MODELS_DIR) + "/hrp4/hrp4.urdf";
  }
  if (!path_exists(path)) return "SKIP: model file " + path + " is absent";
  UrdfError error;
  const UrdfStatus status = load_urdf_file(path.c_str(), model, &error);
  if (status != UrdfStatus::kOk) {
    return std::string("loading ") + path + " failed: " + to_string(status) + " " + error.message;
  }
  return "";
#else
  return "SKIP: no URDF loader";
#endif
}

inline Configuration random_configuration(const Model& model, std::mt19937& rng) {
  Configuration q;
  q.base_position_m = Vector3(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, 0, 1));
  q.base_orientation = random_rotation(rng);
  q.joint_positions.resize(model.n_joints);
  for (int i = 1; i < model.bodies.size(); ++i) {
    const Body& b = model.bodies[i];
    q.joint_positions[b.joint] =
        b.type == JointType::kRevolute ? uniform(rng, -2.0, 2.0) : uniform(rng, -0.2, 0.2);
  }
  return q;
}

inline VectorV random_vector(int n, std::mt19937& rng, double scale) {
  VectorV v(n);
  for (int i = 0; i < n; ++i) v[i] = uniform(rng, -scale, scale);
  return v;
}

// Rotation vector of a rotation matrix (log map).
inline Vector3 rotation_log(const Matrix3& r) {
  const Eigen::AngleAxisd aa{Quaternion(r).normalized()};
  return aa.angle() * aa.axis();
}

inline Configuration moved(const Model& model, const Configuration& q, const VectorV& direction,
                           double t) {
  Configuration out = q;
  integrate(model, q, direction, t, out);
  return out;
}

}  // namespace wbc::test
