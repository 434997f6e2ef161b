#pragma once
// The simulation backend of the HAL: hal::RobotHal over a sim::PhysicsWorld (as ArduPilot's
// SITL HAL over its SITL models: the physics knows nothing of the HAL, this class adapts it).
//
// The world is the caller's (firmware builds the scene: create() + reset()); the HAL maps the
// controller's joint order and sensor names onto it, checks and forwards commands, samples the
// sensors and advances the physics in lock-step with the controller's ticks.
//
//  * Clock: simulated time, now_ns() = world.step_count() x step (exact integer ns; 0 at the
//    world's last reset()). Time advances only inside wait_for_tick() (or when the caller steps
//    the world itself, which a HAL user should not do).
//  * read(): one sensor sample per simulated instant. The first read() at a given instant
//    samples the world (drawing its sensor noise) and stamps every reading with that instant;
//    later reads at the same instant return the same sample with the same stamps (nothing is
//    presented as newer than it is). FT readings and joint torques are invalid (valid = false,
//    torque_available = false) until the world has taken one step since its reset(): ODE has
//    computed no constraint force before that.
//  * write(): hal::check_commands (size, finite, URDF position range) in the controller's
//    order; a rejected command is not applied (the previous one stays). Velocity feed-forward
//    goes to the servos; torque feed-forward is rejected (kBadCommand): the simulated drives,
//    like HRP-4's, are position servos.
//  * wait_for_tick(deadline): steps the physics until the first substep boundary at or after
//    the deadline; a deadline before now_ns() is kDeadlineMiss (no step), deadline == now_ns()
//    is kOk (no step). It also runs in kInactive (the drives hold) and in kFault (the physics
//    goes on, the drives hold their last command, the call returns kFault); if the world itself
//    has failed nothing steps.
//  * A world fault (ODE error, non-finite state) seen by any call raises
//    Fault{Device::kBackend, -1, FaultReason::kPhysicsError, now, detail = sim::Status}; it is
//    cleared by clear_fault() only once the world is healthy again (the caller's reset()).
//  * Joints the configuration does not name keep their servo target (set to their measured
//    position at activate()).
//  * No allocation after configure(); no exceptions; single-threaded (the control thread).
#include <array>
#include <cstdint>

#include "hal/lifecycle.hpp"
#include "hal/robot_hal.hpp"
#include "sim/physics_world.hpp"

namespace sim {

// Sensor faults a test can inject into what read() returns (the physics is untouched).
enum class SensorFault : uint8_t {
  kNone,
  kNan,     // every value of the sensor NaN
  kFrozen,  // the values of the sample taken when the fault started (stamps still advance)
  kSpike,   // `magnitude` N added to the force's z for one read at a new instant
  kOffset,  // `magnitude` N added to the force's z on every read
};
enum class SensorTarget : uint8_t { kForceSensor, kImu };

class SimRobotHal final : public hal::RobotHal {
 public:
  explicit SimRobotHal(PhysicsWorld& world) : world_(world) {}
  SimRobotHal(const SimRobotHal&) = delete;
  SimRobotHal& operator=(const SimRobotHal&) = delete;

  // kBadConfig when: the world has no robot or is not reset (status != kOk); joint_count is
  // not in [1, min(hal::kMaxJoints, world joints)]; a joint name is null, unknown or repeated;
  // a force-sensor frame is not one of the world's FT frames (or repeated); the IMU frame is
  // not the world's IMU frame; period_ns is not a positive multiple of the physics step. A null
  // sensor name means "not fitted" (that reading is always invalid). Allocates nothing itself.
  [[nodiscard]] hal::HalStatus configure(const hal::HalConfig& config) override;
  [[nodiscard]] hal::HalStatus activate() override;
  [[nodiscard]] hal::HalStatus read(hal::Readings& readings) override;
  [[nodiscard]] hal::HalStatus write(const hal::Commands& commands) override;
  [[nodiscard]] hal::HalStatus wait_for_tick(int64_t deadline_ns) override;
  [[nodiscard]] hal::HalStatus deactivate() override;
  [[nodiscard]] hal::HalStatus clear_fault() override;
  void finalize() override;

  [[nodiscard]] hal::LifecycleState state() const override { return lifecycle_.state(); }
  [[nodiscard]] hal::Fault fault() const override { return lifecycle_.fault(); }
  [[nodiscard]] int64_t now_ns() const override;

  // Test hook: raises `fault` as a driver would (time_ns set to now_ns()). With
  // cause_persists, clear_fault() fails (kFault) until remove_injected_cause().
  void inject_fault(const hal::Fault& fault, bool cause_persists = false);
  void remove_injected_cause() { injected_cause_ = false; }
  // Test hook: corrupts one sensor's readings from the next read() on (kNone clears it).
  // `index`: hal::ForceSensor order (ignored for the IMU).
  void inject_sensor_fault(SensorTarget target, int index, SensorFault fault,
                           double magnitude = 0.0);

  // World perturbations (firmware's --perturb): read() presents the sample of the previous
  // control period's instant (with its own, older stamps) instead of the current one; and
  // horizontal pushes on a frame of the world (the base), each a constant world force over
  // [start_ns, start_ns + duration_ns), applied from the wait_for_tick() that starts inside
  // it (period granularity). Configure time; external force slot kPushSlot is used.
  struct Push {
    int64_t start_ns = 0;
    int64_t duration_ns = 0;
    Vector3 force_N = Vector3::Zero();
  };
  static constexpr int kMaxPushes = 4;
  static constexpr int kPushSlot = kMaxExternalForces - 1;
  void set_sensor_latency(bool one_period_late) { latent_ = one_period_late; }
  // False (nothing changed) when more than kMaxPushes or a negative frame (a frame the world
  // does not have makes the pushes no-ops: set_external_force refuses it).
  [[nodiscard]] bool set_pushes(int frame, const Push* pushes, int count);

  [[nodiscard]] int64_t step_ns() const { return step_ns_; }
  [[nodiscard]] int64_t period_ns() const { return period_ns_; }
  [[nodiscard]] int joint_count() const { return joint_count_; }
  // World joint index of controller joint i (valid after configure()).
  [[nodiscard]] int world_joint(int i) const { return joint_map_[static_cast<std::size_t>(i)]; }
  [[nodiscard]] const PhysicsWorld& world() const { return world_; }

 private:
  // False (and the fault raised) when the world has failed.
  [[nodiscard]] bool world_healthy();
  void sample_if_new();
  // Zeroes the velocity feed-forward, keeping the position targets (deactivate, fault).
  void hold_position();

  PhysicsWorld& world_;
  hal::Lifecycle lifecycle_;
  int joint_count_ = 0;
  int64_t step_ns_ = 0;
  int64_t period_ns_ = 0;
  std::array<int, hal::kMaxJoints> joint_map_{};  // controller index -> world joint
  std::array<double, hal::kMaxJoints> position_min_rad_{};
  std::array<double, hal::kMaxJoints> position_max_rad_{};
  std::array<int, hal::kForceSensorCount> ft_map_{};  // -> world FT index, -1: not fitted
  bool has_imu_ = false;
  // Servo targets in the world's joint order (all world joints).
  std::array<double, kMaxJoints> world_q_cmd_rad_{};
  std::array<double, kMaxJoints> world_qd_ff_rad_s_{};
  // The current sample and the world step count it was taken at (-1: none).
  SensorReadings sample_;
  int64_t sample_step_ = -1;
  // Sensor latency: the newest sample, held back one period, and the step it was taken at.
  bool latent_ = false;
  SensorReadings newest_;
  int64_t newest_step_ = -1;
  // Pushes.
  int push_frame_ = -1;
  int push_count_ = 0;
  std::array<Push, kMaxPushes> pushes_{};
  int active_push_ = -1;
  void apply_pushes();
  bool injected_cause_ = false;
  // Injected sensor fault.
  SensorTarget fault_target_ = SensorTarget::kImu;
  int fault_index_ = 0;
  SensorFault sensor_fault_ = SensorFault::kNone;
  double fault_magnitude_ = 0.0;
  bool fault_armed_ = false;  // kFrozen: snapshot not taken yet; kSpike: not applied yet
  hal::ForceTorqueReading frozen_ft_{};
  hal::ImuReading frozen_imu_{};
  int64_t fault_sample_step_ = -1;
  void apply_sensor_fault(hal::Readings& readings);
};

}  // namespace sim
