#pragma once
// Input of every balance-region computation: unilateral point contacts, the robot's mass,
// gravity, the CoM acceleration set and linear CoM bounds. All SI units.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>

#include "balance/capacity.hpp"
#include "balance/fixed_vector.hpp"

namespace balance {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

struct ContactPoint {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();    // unit, pointing into the robot
  Eigen::Vector3d tangent1 = Eigen::Vector3d::UnitX();  // unit, orthogonal to normal; t2 = n x t1
  double friction = 0.7;                                // Coulomb coefficient mu
  double fmin_N = 0.0;                                  // lower bound on n . f
  double fmax_N = kInfinity;                            // upper bound on n . f (infinity: none)
};

// Half-space a . c <= b on the CoM position.
struct Halfspace3 {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0.0;
};

struct BalanceProblem {
  double mass_kg = 0.0;
  Eigen::Vector3d gravity_mps2{0.0, 0.0, -9.81};
  int friction_sides = kDefaultFrictionSides;
  FixedVector<ContactPoint, kMaxContactPoints> contacts;
  // Vertices of the CoM acceleration set; robust equilibrium must hold for each of them.
  FixedVector<Eigen::Vector3d, kMaxAccelerations> com_accelerations_mps2;
  FixedVector<Halfspace3, kMaxComBoundRows> com_bounds;
};

enum class ProblemError : std::uint8_t {
  kNone,
  kNonFiniteValue,  // NaN or infinity where a finite number is needed
  kNonPositiveMass,
  kZeroGravity,
  kNoContacts,
  kTooManyContacts,
  kZeroNormal,
  kBadTangent,  // tangent not unit or not orthogonal to the normal
  kNegativeFriction,
  kNegativeFmin,
  kFminAboveFmax,
  kBadFrictionSides,  // outside [kMinFrictionSides, kMaxFrictionSides]
  kNoAccelerations,
  kTooManyAccelerations,
  kNoComBounds,
  kZeroBoundNormal,
  kGravityNotVertical,  // the static polygon needs gravity along -z
};

struct ProblemCheck {
  ProblemError error = ProblemError::kNone;
  int index = -1;  // offending contact / acceleration / bound, -1 if global
  [[nodiscard]] bool ok() const { return error == ProblemError::kNone; }
};

[[nodiscard]] const char* to_string(ProblemError error);

// Checks every field; contacts' normals must already be unit length (see make_contact).
[[nodiscard]] ProblemCheck check_problem(const BalanceProblem& problem);

// The tangent convention of the command-line contract: t1 = normalize(u x e) with
// e = x if |u_x| < 0.9, else e = y.
[[nodiscard]] Eigen::Vector3d default_tangent(const Eigen::Vector3d& unit_normal);

// Builds a contact from a possibly non-unit normal; returns false for a zero or non-finite normal.
[[nodiscard]] bool make_contact(const Eigen::Vector3d& position_m, const Eigen::Vector3d& normal,
                                double friction, double fmin_N, double fmax_N, ContactPoint* out);

// Appends the vertices of a planar contact surface as point contacts, each with the given
// per-point normal-force bounds. Returns false if the capacity would be exceeded.
[[nodiscard]] bool add_surface_contact(BalanceProblem& problem, const Eigen::Vector3d* vertices_m,
                                       int vertex_count, const Eigen::Vector3d& normal,
                                       double friction, double fmin_N, double fmax_N);

// Replaces the CoM bounds by the axis-aligned box [lo, hi].
void set_com_box(BalanceProblem& problem, const Eigen::Vector3d& lo_m, const Eigen::Vector3d& hi_m);

}  // namespace balance
