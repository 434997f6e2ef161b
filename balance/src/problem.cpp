// Validation and construction helpers of BalanceProblem. Real-time code: no allocation, no
// exceptions; every failure is a returned value.
#include "balance/problem.hpp"

#include <cmath>

namespace balance {
namespace {

// Tolerance on unit lengths and orthogonality of contact frames (see check_problem).
constexpr double kUnitTolerance = 1e-9;

bool finite3(const Eigen::Vector3d& v) { return v.allFinite(); }

bool is_unit(const Eigen::Vector3d& v) { return std::abs(v.norm() - 1.0) < kUnitTolerance; }

// Normalises v without under/overflow for tiny or huge finite vectors. Returns false for a
// zero or non-finite v (out untouched).
bool safe_normalize(const Eigen::Vector3d& v, Eigen::Vector3d* out) {
  if (!finite3(v)) return false;
  const double largest = v.cwiseAbs().maxCoeff();
  if (!(largest > 0.0)) return false;
  const Eigen::Vector3d scaled = v / largest;
  *out = scaled / scaled.norm();
  return true;
}

ProblemCheck fail(ProblemError error, int index = -1) { return ProblemCheck{error, index}; }

ProblemCheck check_contact(const ContactPoint& c, int i) {
  if (!finite3(c.position_m) || !finite3(c.normal) || !finite3(c.tangent1) ||
      !std::isfinite(c.friction) || !std::isfinite(c.fmin_N) || std::isnan(c.fmax_N)) {
    return fail(ProblemError::kNonFiniteValue, i);
  }
  if (!is_unit(c.normal)) return fail(ProblemError::kZeroNormal, i);
  if (!is_unit(c.tangent1) || std::abs(c.tangent1.dot(c.normal)) >= kUnitTolerance) {
    return fail(ProblemError::kBadTangent, i);
  }
  if (c.friction < 0.0) return fail(ProblemError::kNegativeFriction, i);
  if (c.fmin_N < 0.0) return fail(ProblemError::kNegativeFmin, i);
  if (c.fmin_N > c.fmax_N) return fail(ProblemError::kFminAboveFmax, i);
  return ProblemCheck{};
}

}  // namespace

const char* to_string(ProblemError error) {
  switch (error) {
    case ProblemError::kNone:
      return "no error";
    case ProblemError::kNonFiniteValue:
      return "non-finite value (NaN or infinity) where a finite number is needed";
    case ProblemError::kNonPositiveMass:
      return "mass must be > 0";
    case ProblemError::kZeroGravity:
      return "gravity is zero";
    case ProblemError::kNoContacts:
      return "no contacts";
    case ProblemError::kTooManyContacts:
      return "more contacts than the compiled capacity";
    case ProblemError::kZeroNormal:
      return "contact normal is zero or not of unit length";
    case ProblemError::kBadTangent:
      return "contact tangent is not unit or not orthogonal to the normal";
    case ProblemError::kNegativeFriction:
      return "friction coefficient is negative";
    case ProblemError::kNegativeFmin:
      return "minimum normal force is negative";
    case ProblemError::kFminAboveFmax:
      return "minimum normal force is above the maximum";
    case ProblemError::kBadFrictionSides:
      return "friction_sides outside the compiled range";
    case ProblemError::kNoAccelerations:
      return "no CoM accelerations";
    case ProblemError::kTooManyAccelerations:
      return "more CoM accelerations than the compiled capacity";
    case ProblemError::kNoComBounds:
      return "no CoM bounds";
    case ProblemError::kZeroBoundNormal:
      return "CoM bound normal is zero";
    case ProblemError::kGravityNotVertical:
      return "the static polygon needs gravity along -z";
  }
  return "unknown problem error";
}

ProblemCheck check_problem(const BalanceProblem& problem) {
  if (!std::isfinite(problem.mass_kg)) return fail(ProblemError::kNonFiniteValue);
  if (!(problem.mass_kg > 0.0)) return fail(ProblemError::kNonPositiveMass);
  if (!finite3(problem.gravity_mps2)) return fail(ProblemError::kNonFiniteValue);
  if (!(problem.gravity_mps2.cwiseAbs().maxCoeff() > 0.0)) return fail(ProblemError::kZeroGravity);
  if (problem.friction_sides < kMinFrictionSides || problem.friction_sides > kMaxFrictionSides) {
    return fail(ProblemError::kBadFrictionSides);
  }

  const int n_contacts = problem.contacts.size();
  if (n_contacts < 1) return fail(ProblemError::kNoContacts);
  if (n_contacts > kMaxContactPoints) return fail(ProblemError::kTooManyContacts);
  for (int i = 0; i < n_contacts; ++i) {
    const ProblemCheck c = check_contact(problem.contacts[i], i);
    if (!c.ok()) return c;
  }

  const int n_acc = problem.com_accelerations_mps2.size();
  if (n_acc < 1) return fail(ProblemError::kNoAccelerations);
  if (n_acc > kMaxAccelerations) return fail(ProblemError::kTooManyAccelerations);
  for (int i = 0; i < n_acc; ++i) {
    if (!finite3(problem.com_accelerations_mps2[i])) return fail(ProblemError::kNonFiniteValue, i);
  }

  const int n_bounds = problem.com_bounds.size();
  if (n_bounds < 1) return fail(ProblemError::kNoComBounds);
  for (int i = 0; i < n_bounds; ++i) {
    const Halfspace3& h = problem.com_bounds[i];
    if (!finite3(h.normal) || !std::isfinite(h.offset)) {
      return fail(ProblemError::kNonFiniteValue, i);
    }
    if (!(h.normal.cwiseAbs().maxCoeff() > 0.0)) return fail(ProblemError::kZeroBoundNormal, i);
  }
  // kGravityNotVertical is not checked here: only the static method needs it.
  return ProblemCheck{};
}

Eigen::Vector3d default_tangent(const Eigen::Vector3d& unit_normal) {
  const Eigen::Vector3d e =
      std::abs(unit_normal.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  Eigen::Vector3d t = unit_normal.cross(e);
  const double n = t.norm();
  // A zero normal gives a zero tangent (check_problem reports it); never divide by zero.
  if (n > 0.0) t /= n;
  return t;
}

bool make_contact(const Eigen::Vector3d& position_m, const Eigen::Vector3d& normal, double friction,
                  double fmin_N, double fmax_N, ContactPoint* out) {
  if (out == nullptr) return false;
  Eigen::Vector3d n;
  if (!safe_normalize(normal, &n)) return false;
  out->position_m = position_m;
  out->normal = n;
  out->tangent1 = default_tangent(n);
  out->friction = friction;
  out->fmin_N = fmin_N;
  out->fmax_N = fmax_N;
  return true;
}

// All or nothing: on any failure (capacity, zero/non-finite normal, no vertices) the problem
// is left unchanged.
bool add_surface_contact(BalanceProblem& problem, const Eigen::Vector3d* vertices_m,
                         int vertex_count, const Eigen::Vector3d& normal, double friction,
                         double fmin_N, double fmax_N) {
  if (vertices_m == nullptr || vertex_count < 1) return false;
  if (vertex_count > kMaxContactPoints - problem.contacts.size()) return false;
  ContactPoint contact;
  if (!make_contact(vertices_m[0], normal, friction, fmin_N, fmax_N, &contact)) return false;
  for (int i = 0; i < vertex_count; ++i) {
    contact.position_m = vertices_m[i];
    if (!problem.contacts.push_back(contact)) return false;  // cannot happen: checked above
  }
  return true;
}

// The box is not validated (lo > hi gives an empty set, which the methods report).
void set_com_box(BalanceProblem& problem, const Eigen::Vector3d& lo_m,
                 const Eigen::Vector3d& hi_m) {
  problem.com_bounds.clear();
  for (int axis = 0; axis < 3; ++axis) {
    Halfspace3 upper;
    upper.normal = Eigen::Vector3d::Unit(axis);
    upper.offset = hi_m[axis];
    Halfspace3 lower;
    lower.normal = -Eigen::Vector3d::Unit(axis);
    lower.offset = -lo_m[axis];
    // kMaxComBoundRows >= 6, so these never fail.
    static_assert(kMaxComBoundRows >= 6);
    if (!problem.com_bounds.push_back(upper) || !problem.com_bounds.push_back(lower)) return;
  }
}

}  // namespace balance
