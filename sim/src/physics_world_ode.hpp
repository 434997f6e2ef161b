#pragma once
// Internal to sim_physics: what the construction (physics_world_build.cpp) and the stepping
// (physics_world.cpp) of a PhysicsWorld share - ODE handle casts, the servo and substep solver
// state, the ODE error routing.
#include <ode/ode.h>

#include <array>
#include <cstdarg>
#include <cstdint>
#include <vector>

#include "sim/physics_world.hpp"

#ifndef dDOUBLE
#error "sim_physics needs ODE built in double precision (dDOUBLE)"
#endif
static_assert(sizeof(dReal) == sizeof(double), "ODE dReal must be double");

namespace sim {
namespace detail {

// How a servo's motor row is posed this substep.
enum class MotorMode : uint8_t {
  kBounded,  // the plain row, |torque| <= bound (ODE's LCP pivots on it)
  kFree,     // unbounded row: the rate target is met
  kAtUpper,  // no row: +bound as an explicit torque
  kAtLower,  // no row: -bound
};

struct BodyState {
  double p[3], q[4], v[3], w[3];
};

inline dBodyID B(void* p) { return static_cast<dBodyID>(p); }
inline dJointID J(void* p) { return static_cast<dJointID>(p); }
inline dGeomID G(void* p) { return static_cast<dGeomID>(p); }

inline Vector3 to_vec(const dReal* v) { return Vector3(v[0], v[1], v[2]); }

inline Matrix3 to_mat(const dReal* r) {  // ODE dMatrix3: 3 x 4 row-major
  Matrix3 m;
  m << r[0], r[1], r[2], r[4], r[5], r[6], r[8], r[9], r[10];
  return m;
}

inline void from_mat(const Matrix3& m, dMatrix3 r) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r[4 * i + j] = m(i, j);
    r[4 * i + 3] = 0.0;
  }
}

inline Isometry3 make_pose(const Matrix3& r, const Vector3& p) {
  Isometry3 t = Isometry3::Identity();
  t.linear() = r;
  t.translation() = p;
  return t;
}

// dInitODE2 once per process (with our error handlers), ODE's per-thread data once per thread;
// false when ODE is not the double-precision build.
[[nodiscard]] bool ode_ready();

}  // namespace detail

struct PhysicsWorld::OdeStorage {
  // Servos this substep: target rate, torque bound, motor row formulation; the state each one
  // ended the last substep in and for how many substeps; the motor rows' CFM; hinge axis and
  // anchor - child CoM at the start of the substep (the geometry of its Jacobian).
  std::array<double, kMaxJoints> servo_rate{};
  std::array<double, kMaxJoints> servo_bound{};
  std::array<detail::MotorMode, kMaxJoints> motor_mode{};
  std::array<detail::MotorMode, kMaxJoints> motor_state{};
  std::array<uint16_t, kMaxJoints> motor_settled{};
  std::array<double, kMaxJoints> motor_cfm{};
  std::array<Vector3, kMaxJoints> axis_pre{};
  std::array<Vector3, kMaxJoints> lever_pre{};
  std::array<detail::BodyState, kMaxBodies + 1>
      saved{};  // at the start of the substep; then the box
  bool predict = false;
  int64_t redo_count = 0;
  int rows = 0, bounded_rows = 0;  // of the last substep's constraint system (all islands)
  std::vector<dJointFeedback> joint_feedback;
  std::array<dJointFeedback, kMaxContacts> contact_feedback{};
  std::array<dContactGeom, kMaxContactsPerPair> contact_geoms{};
};

// ODE's error, debug and message handlers, and the guarded calls they can jump out of
// (physics_world.cpp).
struct PhysicsWorld::Impl {
  static void on_error(int num, const char* msg, va_list ap);
  static void on_debug(int num, const char* msg, va_list ap);
  static void on_message(int num, const char* msg, va_list ap);
  // Runs dWorldStep with the handlers able to jump back here.
  static bool guarded_step(PhysicsWorld& w, dReal dt);
  static bool guarded_error(PhysicsWorld& w);

 private:
  static void handle(const char* kind, int num, const char* msg, va_list ap);
};

}  // namespace sim
