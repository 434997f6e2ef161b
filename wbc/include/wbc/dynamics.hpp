#pragma once
// Rigid-body algorithms over a const Model and a Data workspace (Pinocchio's split): forward
// kinematics, frame Jacobians and their drift terms, CoM, CRBA, RNEA, centroidal momentum.
// Fixed-size storage, no allocation, no exceptions. See model.hpp for the conventions.
//
// Call order per control cycle:
//   forward_kinematics(model, data, q, v)   // placements, velocities, drift accelerations
//   then any of: compute_mass_matrix, compute_nonlinear_effects, compute_com,
//                compute_centroidal_momentum, frame_* queries.
#include <cstdint>

#include "wbc/model.hpp"

namespace wbc {

enum class DynamicsStatus : uint8_t {
  kOk,
  kNanInput,       // a non-finite entry in q, v or a
  kBadSize,        // q / v / a do not have the model's sizes
  kBadQuaternion,  // base orientation norm far from 1 (always renormalised; |n - 1| > 1e-3
                   // rejected)
  kBadIndex,       // frame or joint index out of range
};

[[nodiscard]] const char* to_string(DynamicsStatus status);

struct Data {
  // Filled by forward_kinematics (per body, world placement and body-frame spatial vectors).
  std::array<Isometry3, kMaxBodies> body_placement{};  // body frame to world
  std::array<Vector6, kMaxBodies> body_velocity{};     // spatial velocity, body frame
  std::array<Vector6, kMaxBodies>
      body_drift{};  // spatial acceleration at qdd = 0, no gravity, body frame
  std::array<Vector6, kMaxBodies> joint_motion_subspace{};  // S_i, body frame
  // Filled by compute_mass_matrix / compute_nonlinear_effects / compute_com /
  // compute_centroidal_momentum.
  MatrixVV mass_matrix;       // M(q), nv x nv, symmetric (both triangles filled)
  VectorV nonlinear_effects;  // h(q, v) = C(q, v) v + g(q)
  VectorV gravity_torques;    // g(q) (compute_nonlinear_effects fills it too)
  Vector3 com_m = Vector3::Zero();
  Vector3 com_velocity_mps = Vector3::Zero();
  Matrix3V com_jacobian;                     // world axes, 3 x nv
  Vector3 com_drift_mps2 = Vector3::Zero();  // Jcom_dot * v
  Matrix6V centroidal_matrix;  // A_G: [linear; angular about the CoM] momentum, world axes
  Vector6 centroidal_momentum = Vector6::Zero();  // A_G v
  Vector6 centroidal_drift = Vector6::Zero();     // A_G_dot v
  // Scratch of the algorithms (sized for the capacity, never reallocated).
  std::array<Matrix6, kMaxBodies> composite_inertia{};
  std::array<Vector6, kMaxBodies> body_force{};
  std::array<Vector6, kMaxBodies> body_acceleration{};
  Matrix6V scratch_6v;
  int nv = 0;
  // Scratch of the implementation (dynamics.cpp).
  std::array<Isometry3, kMaxBodies> parent_to_body{};    // body frame in its parent's frame at q
  std::array<Vector6, kMaxBodies> joint_velocity{};      // S_i qd_i, body frame
  std::array<Vector6, kMaxBodies> joint_motion_world{};  // S_i, world axes at the world origin
  // Subtree mass properties in world axes about the world origin (CRBA, CoM, A_G).
  std::array<double, kMaxBodies> subtree_mass_kg{};
  std::array<Vector3, kMaxBodies> subtree_first_moment{};  // sum m c (kg m)
  std::array<Matrix3, kMaxBodies> subtree_rotational{};    // about the world origin (kg m^2)
  double mass_kg = 0.0;                                    // sum of the body masses (compute_com)
  // The arguments of the last forward_kinematics that succeeded (only it writes its outputs):
  // called again with the same model, q and v, bit for bit, it returns at once (a control tick
  // asks twice for the command state's kinematics on the same Data). The model is compared by
  // address: a Model is not changed after start-up (one changed in place needs init_data again).
  bool fk_valid = false;
  const Model* fk_model = nullptr;
  Configuration fk_q;
  VectorV fk_v;
};

// Sizes every dynamic matrix of `data` for `model` (configure time; may be called once).
void init_data(const Model& model, Data& data);

// Placements, body velocities and drift accelerations (the bias of J qdd, qdd = 0).
[[nodiscard]] DynamicsStatus forward_kinematics(const Model& model, Data& data,
                                                const Configuration& q, const VectorV& v);

// Whether `data` holds forward_kinematics(model, data, q, v): its last successful call had these
// arguments, bit for bit.
[[nodiscard]] bool holds_kinematics(const Model& model, const Data& data, const Configuration& q,
                                    const VectorV& v);

// --- Frame queries (after forward_kinematics) -------------------------------------------
[[nodiscard]] Isometry3 frame_placement(const Model& model, const Data& data, int frame);
// Velocity [linear of the frame origin; angular], world axes ("local world aligned").
[[nodiscard]] Vector6 frame_velocity(const Model& model, const Data& data, int frame);
// J with frame_velocity = J v, world axes, 6 x nv (J is resized to 6 x nv).
void frame_jacobian(const Model& model, const Data& data, int frame, Matrix6V& jacobian);
// Classical acceleration of the frame at qdd = 0, world axes: d/dt(J v) = J qdd + drift, so
// that a contact point at rest has J qdd + drift = 0. The linear part includes the
// centripetal term omega x v_origin.
[[nodiscard]] Vector6 frame_drift(const Model& model, const Data& data, int frame);

// --- Dynamics --------------------------------------------------------------------------
// M(q) by the composite rigid-body algorithm.
void compute_mass_matrix(const Model& model, Data& data);
// h(q, v) (and g(q)) by the recursive Newton-Euler algorithm with qdd = 0.
void compute_nonlinear_effects(const Model& model, Data& data);
// Inverse dynamics tau = M(q) a + h(q, v) (RNEA; uses the velocities of the last
// forward_kinematics call). `tau` is resized to nv.
[[nodiscard]] DynamicsStatus inverse_dynamics(const Model& model, Data& data, const VectorV& a,
                                              VectorV& tau);
// CoM position, velocity, Jacobian and drift (world axes).
void compute_com(const Model& model, Data& data);
// Centroidal momentum matrix, momentum and its drift (linear first; angular about the CoM).
// Requires compute_com.
void compute_centroidal_momentum(const Model& model, Data& data);

// Kinetic energy 1/2 v^T M v computed body by body (an oracle for M; after forward_kinematics).
[[nodiscard]] double kinetic_energy(const Model& model, const Data& data);
// Potential energy -m g . c (after compute_com).
[[nodiscard]] double potential_energy(const Model& model, const Data& data);

// q_out = q (+) v dt on the configuration manifold (base: body-frame twist exponential).
void integrate(const Model& model, const Configuration& q, const VectorV& v, double dt_s,
               Configuration& q_out);

}  // namespace wbc
