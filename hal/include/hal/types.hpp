#pragma once
// What the controller and a robot backend exchange each tick: sensor readings (encoders, joint
// velocities and torques, four force-torque sensors, an IMU), joint commands, lifecycle states,
// and faults that say which device failed and why. SI units; every reading carries the time it
// was sampled in the backend's clock (ns). Fixed capacity, no allocation.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>

namespace hal {

// The same names as wbc:: and sim:: (one spelling of the Eigen types across the project).
using Vector3 = Eigen::Vector3d;
using Quaternion = Eigen::Quaterniond;

inline constexpr int kMaxJoints = 48;
inline constexpr int kForceSensorCount = 4;

// The four force-torque sensors of an HRP-4-class robot, in this order everywhere.
enum class ForceSensor : uint8_t { kRightAnkle, kLeftAnkle, kRightWrist, kLeftWrist };

// ros2_control-like lifecycle: configure (may allocate, parse) -> activate (commands accepted)
// -> cyclic read / write -> deactivate (hold) or fault; finalize releases the backend.
enum class LifecycleState : uint8_t { kUnconfigured, kInactive, kActive, kFault, kFinalized };

enum class HalStatus : uint8_t {
  kOk,
  kWrongState,    // the call is not allowed in the current lifecycle state
  kBadConfig,     // configure(): unknown joint or sensor name, sizes, period
  kBadCommand,    // write(): wrong size, non-finite or out-of-range command (not applied)
  kFault,         // the backend is in kFault: see fault()
  kDeadlineMiss,  // wait_for_tick(): the deadline had already passed (the tick overran)
};

enum class Device : uint8_t { kNone, kJoint, kForceSensor, kImu, kBus, kClock, kBackend };

enum class FaultReason : uint8_t {
  kNone,
  kFeedbackLost,   // a cycle's feedback did not arrive
  kFeedbackLate,   // it arrived after the cycle it belongs to
  kHeartbeatLost,  // a node stopped answering
  kDriveFault,     // a drive reported a fault (EMCY)
  kBusError,       // error frames on the bus
  kBusOff,
  kOutOfRange,      // a reading or command outside its physical range
  kStale,           // a reading that did not change when it must (or an old timestamp)
  kDuplicate,       // the same frame twice in one cycle
  kCorruptFrame,    // a frame that does not decode
  kNonFinite,       // NaN / infinity in a reading
  kFollowingError,  // position error of a drive beyond its limit
  kPhysicsError,    // the simulator reported an error
};

struct Fault {
  Device device = Device::kNone;
  int index = -1;  // joint / sensor / node index, -1 when not applicable
  FaultReason reason = FaultReason::kNone;
  int64_t time_ns = 0;
  uint32_t detail = 0;  // backend-specific code (e.g. an EMCY error code)
};

struct JointFeedback {
  int count = 0;
  std::array<double, kMaxJoints> position_rad{};
  std::array<double, kMaxJoints> velocity_radps{};
  std::array<double, kMaxJoints> torque_Nm{};
  bool torque_available = false;
  int64_t stamp_ns = 0;
};

// The wrench the environment side of the sensor applies on the robot side, about the sensor
// origin, in sensor axes (a standing robot's ankle sensors read +z, the weight above them).
struct ForceTorqueReading {
  Vector3 force_N = Vector3::Zero();
  Vector3 torque_Nm = Vector3::Zero();
  int64_t stamp_ns = 0;
  bool valid = false;
};

struct ImuReading {
  Quaternion orientation = Quaternion::Identity();     // sensor -> world
  Vector3 angular_velocity_radps = Vector3::Zero();    // sensor axes
  Vector3 linear_acceleration_mps2 = Vector3::Zero();  // specific force, sensor axes
  int64_t stamp_ns = 0;
  bool valid = false;
};

struct Readings {
  int64_t time_ns = 0;  // when read() sampled them
  JointFeedback joints;
  std::array<ForceTorqueReading, kForceSensorCount> force_torque{};
  ImuReading imu;
};

// Joint commands in the configured joint order. HRP-4's drives are position servos; velocity
// and torque feed-forward are used only when their flags are set.
struct Commands {
  int count = 0;
  std::array<double, kMaxJoints> position_rad{};
  std::array<double, kMaxJoints> velocity_radps{};
  std::array<double, kMaxJoints> torque_Nm{};
  bool use_velocity_feedforward = false;
  bool use_torque_feedforward = false;
};

// configure() input: the controller's joint order and sensor names, and the control period.
struct HalConfig {
  int joint_count = 0;
  std::array<const char*, kMaxJoints> joint_names{};
  std::array<const char*, kForceSensorCount> force_sensor_frames{};
  const char* imu_frame = nullptr;
  int64_t period_ns = 5'000'000;
};

[[nodiscard]] const char* to_string(LifecycleState state);
[[nodiscard]] const char* to_string(HalStatus status);
[[nodiscard]] const char* to_string(Device device);
[[nodiscard]] const char* to_string(FaultReason reason);

// Checks a command set before it reaches a backend: size, finite values, position limits.
[[nodiscard]] HalStatus check_commands(const Commands& commands, int joint_count,
                                       const double* position_min_rad,
                                       const double* position_max_rad);

}  // namespace hal
