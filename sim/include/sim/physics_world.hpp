#pragma once
// ODE physics of the simulation (no HAL here): the robot from its description (a plain struct,
// sim/robot_description.hpp, which the programs fill from the URDF), a floor, a table and a box,
// HRP-4-like stiff position servos and the robot's sensors (encoders, joint torques, force-torque
// sensors, IMU), stepped at a fixed 1 ms.
//
// Life cycle: create() (configure time: builds the ODE world from the description, allocates
// everything, warms ODE's stepping arena up), reset() (posture, soles flat on the floor), then
// set_joint_commands() / step() / read_sensors() in the loop: those never allocate, never throw.
// An ODE error (ODE's dError / dDebug, e.g. a failed internal assertion) or a non-finite state
// puts the world in a fault state: step() returns Status::kFault until the next reset().
//
// Body model (see sim/README.md): one ODE body per moving link, links on fixed joints merged
// into their parent's body (mass at the CoM, inertia about it, body position = CoM, body axes =
// the axes of the link that carries the body). A link that carries a force-torque sensor frame
// (fixed child named in SceneConfig::ft_sensor_frames) stays one rigid body (a real FT sensor
// is far stiffer than anything else here), but is cut in two at the sensor's xy plane for the
// reading: the link's inertia is taken as that of its equivalent uniform box (principal axes,
// one of them along the sensor z), and the part on the far side of the plane from the link's
// own origin (the parent joint), with everything attached there (collision box, sole / palm
// frames, finger joints), is the part beyond the sensor. The reading is the wrench across the
// plane from that part's Newton-Euler equations: its weight, the contact forces on its geoms,
// the reactions of the joints hanging from it, external forces on its frames, minus its rate
// of change of momentum over the substep.
//
// Conventions: SI units; world z up, floor at z = 0; quaternions sensor-to-world.
// FT sign: the wrench that the side beyond the sensor (the foot / hand side, hence the
// environment) applies on the robot side, about the sensor origin, in sensor axes. A robot
// standing still reads +z force = the weight above the sensors; the contact force on the robot
// is the reading plus the weight of the part beyond the sensor (ft_child_mass()).
// Joint torque: torque the joint drive (motor + limit stop) applies on the child link about the
// joint axis (the URDF sign of the joint angle): the motor row's multiplier, or the bound of a
// saturated drive (SceneConfig::predict_servo_states).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <csetjmp>
#include <cstdint>
#include <memory>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "sim/robot_description.hpp"
#include "sim/status.hpp"

namespace sim {

inline constexpr int kMaxJoints = 64;
inline constexpr int kMaxFtSensors = 8;
inline constexpr int kMaxFtAverageSubsteps = 16;  // SensorConfig::ft_average_substeps at most
inline constexpr int kMaxContacts = 128;          // contact joints per substep (all pairs)
inline constexpr int kMaxContactsPerPair = 8;     // dCollide result size for one geom pair
inline constexpr int kMaxExternalForces = 8;
inline constexpr int kMaxBodies = kMaxJoints + 1;  // robot bodies: the root, one per joint

// Contact model: every contact is a soft constraint (ERP / CFM from a spring-damper of the
// given stiffness and damping per contact point at the step size) with a Coulomb friction
// pyramid (dContactApprox1: the bound is mu times the normal force of the same step).
struct ContactConfig {
  double mu_robot_floor = 1.0;  // soles (and any other robot box) on the floor
  double mu_robot_table = 0.5;  // palm on the table
  double mu_robot_box = 0.5;    // palm on the box
  double mu_box_table =
      0.24;  // box on the table (paper: 12.5 kg holds at 26 N, 7.5 kg slides ~18 N)
  double mu_box_floor = 0.24;
  double stiffness_N_per_m = 1.0e6;  // per contact point
  double damping_N_s_per_m = 2.0e3;  // per contact point
};

// The table: a static box from the floor to top_z over [x_min, x_max] x [y_min, y_max].
// Default: the right palm target (0.40, -0.30) and the box (below) are on it, with 0.3 m of
// room for pushing the box forward.
struct TableConfig {
  bool enabled = true;
  double x_min = 0.25, x_max = 1.05;
  double y_min = -0.60, y_max = 0.60;
  double top_z = 0.70;
};

// The box: on the table by default, its -x face at x = 0.40 and its centre at the height of the
// left palm target (0.40, 0.30, 0.85).
struct BoxConfig {
  bool enabled = true;
  double mass_kg = 12.5;
  Vector3 size_m = Vector3(0.30, 0.30, 0.30);
  Vector3 center_m = Vector3(0.55, 0.30, 0.85);
};

// Position servo: ODE's hinge motor as an implicit velocity servo,
//   target rate = clamp(gain * (q_cmd - q) + qd_ff, +-velocity limit), |torque| <= effort limit,
// solved inside the constraint step (unconditionally stable, zero steady-state error under load
// while the torque is below the URDF effort limit): the joint error decays by (1 - gain * dt)
// per step.
//
// Finite stiffness (stiffness_per_effort_per_rad > 0): the motor's force bound each substep is
// min(effort, Kp_j |q_cmd - q| + stiffness_margin_Nm) with Kp_j = stiffness_per_effort_per_rad x
// effort_j, i.e. a saturated P servo: under a static load tau the joint settles at an error
// of about (|tau| - margin) / Kp_j. Without it (0, the default) the servo is rigid up to the
// effort limit, and a palm pressed into the rigid table makes a force set by the torque limits.
struct ServoConfig {
  double gain_per_s = 100.0;
  bool clamp_to_velocity_limit = true;        // URDF <limit velocity>
  double effort_scale = 1.0;                  // x URDF <limit effort>
  double stiffness_per_effort_per_rad = 0.0;  // Kp_j / effort_j (1/rad); 0: rigid servo
  double stiffness_margin_Nm = 0.5;           // torque available at zero error (finite Kp only)
};

// Sensor models. Noise is zero-mean Gaussian (std below, 0 = off) from std::mt19937_64 seeded
// with `seed` at reset(): the same seed and commands give the same readings.
struct SensorConfig {
  int64_t encoder_counts_per_rev = int64_t{1} << 18;  // at the joint; <= 0: no quantization
  double encoder_noise_rad = 0.0;                     // added before quantization
  double velocity_noise_rad_s = 0.0;
  double torque_noise_Nm = 0.0;
  double ft_force_noise_N = 0.0;
  double ft_torque_noise_Nm = 0.0;
  double gyro_noise_rad_s = 0.0;
  double accel_noise_m_s2 = 0.0;
  uint64_t seed = 0x5eed'0001ULL;
  // Calibration errors: a constant offset of whole encoder counts per joint (world joint
  // order; needs encoder_counts_per_rev > 0) and a constant bias on each FT force axis
  // (sensor axes, SceneConfig::ft_sensor_frames order).
  std::array<int, kMaxJoints> encoder_offset_counts{};
  std::array<std::array<double, 3>, kMaxFtSensors> ft_force_bias_N{};
  // The FT readings (and ft_true()) are the mean wrench over the last this many substeps
  // (1 to kMaxFtAverageSubsteps; fewer right after reset()), as a real sensor's anti-alias
  // filter averages the strain between two samples. 1: the last substep's wrench alone, which
  // samples the contact forces' substep-to-substep swing (the servo targets step every control
  // period) at one phase of it. HRP-4's scene uses its control period (5 ms: 5).
  int ft_average_substeps = 1;
};

struct SceneConfig {
  RobotDescription robot;  // empty: no robot (environment only)
  double time_step_s = 1.0e-3;
  double gravity_m_s2 = 9.81;
  std::vector<std::string> ft_sensor_frames = {"R_ANKLE_FT", "L_ANKLE_FT", "R_WRIST_FT",
                                               "L_WRIST_FT"};
  std::string imu_frame = "IMU";
  std::vector<std::string> sole_frames = {"R_SOLE", "L_SOLE"};  // placed flat on z = 0
  TableConfig table;
  BoxConfig box;
  ContactConfig contact;
  ServoConfig servo;
  SensorConfig sensors;
  // Solver: dWorldStep (direct LCP, exact for the stiff servo chains) by default, or
  // dWorldQuickStep (projected Gauss-Seidel, much cheaper, but not accurate enough here: a
  // standing HRP-4 drifts by mrad and its FT readings are off by several N even at 200
  // iterations; see sim/README.md).
  bool use_quick_step = false;
  int quick_step_iterations = 50;
  // dWorldStep only, a shortcut to the same LCP solution: each servo's motor row is posed from
  // the state the servo has been in for the last substeps (within its torque bound: an
  // unbounded row, which ODE factors with the joint rows instead of pivoting on it; saturated:
  // no row, its bound as an explicit torque; near a change: the plain bounded row). The
  // servos' LCP conditions are checked after the step (torque bounds; saturated ones short of
  // their rate target) and the substep is redone with the plain rows when one fails.
  bool predict_servo_states = true;
  // ODE's stepping arena is reserved once at create() (no reallocation while stepping).
  uint32_t step_memory_reserve_bytes = 8u << 20;
};

struct FtReading {
  Vector3 force_N = Vector3::Zero();    // sensor axes
  Vector3 torque_Nm = Vector3::Zero();  // about the sensor origin, sensor axes
};

struct ImuReading {
  Quaternion orientation = Quaternion::Identity();   // sensor -> world
  Vector3 angular_velocity_rad_s = Vector3::Zero();  // sensor axes
  Vector3 linear_acceleration_m_s2 =
      Vector3::Zero();  // specific force, sensor axes (+g up at rest)
};

// One sample of every sensor, all at the same simulated time.
struct SensorReadings {
  double time_s = 0.0;
  int num_joints = 0;
  std::array<double, kMaxJoints> position_rad{};  // quantized encoder
  std::array<double, kMaxJoints> velocity_rad_s{};
  std::array<double, kMaxJoints> torque_Nm{};
  int num_ft = 0;
  std::array<FtReading, kMaxFtSensors> ft{};  // order of SceneConfig::ft_sensor_frames
  ImuReading imu;
};

// Totals over the contact points of a step: force on the first-named object, world axes.
enum class ContactPair : uint8_t { kRobotFloor, kRobotTable, kRobotBox, kBoxTable, kBoxFloor };
inline constexpr int kNumContactPairs = 5;

class PhysicsWorld {
 public:
  PhysicsWorld();
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  // Configure time (allocates). Any previous world is destroyed first.
  [[nodiscard]] Status create(const SceneConfig& config);
  // Robot at joint angles `q_rad` (num_joints(), URDF order of the movable joints), zero
  // velocity, first sole frame parallel to the world, the midpoint of the sole frames at the
  // world origin; servo targets = q_rad; the box at its configured pose; time 0; fault cleared.
  [[nodiscard]] Status reset(std::span<const double> q_rad);

  // Servo targets (held until changed). qd_ff empty: zero feed-forward. Rejected (state
  // unchanged) on a wrong size or a non-finite value.
  [[nodiscard]] Status set_joint_commands(std::span<const double> q_cmd_rad,
                                          std::span<const double> qd_ff_rad_s = {});
  // A force (world axes) applied at a point fixed in a frame, every substep until cleared.
  [[nodiscard]] Status set_external_force(int slot, int frame, const Vector3& point_in_frame_m,
                                          const Vector3& force_world_N);
  void clear_external_forces();
  // A force (world axes) at the box centre, every substep until changed.
  [[nodiscard]] Status set_box_force(const Vector3& force_world_N);

  // Advances n substeps of time_step_s. kFault once ODE failed (state no longer meaningful).
  [[nodiscard]] Status step(int n_substeps = 1);
  // Sensor sample at the current time (draws noise: advances the RNG).
  void read_sensors(SensorReadings& out);

  [[nodiscard]] Status status() const { return status_; }
  [[nodiscard]] const char* fault_message() const { return fault_message_; }

  // Model queries.
  [[nodiscard]] bool has_robot() const { return !links_.empty(); }
  [[nodiscard]] int num_joints() const { return static_cast<int>(joints_.size()); }
  [[nodiscard]] const char* joint_name(int i) const { return joints_[i].name.c_str(); }
  [[nodiscard]] int joint_index(const char* name) const;  // -1 if absent
  [[nodiscard]] double joint_effort_limit(int i) const { return joints_[i].effort; }
  [[nodiscard]] double joint_velocity_limit(int i) const { return joints_[i].velocity_limit; }
  // URDF position range of joint i (the servo target is clamped to it); -inf / +inf when the
  // joint has none (continuous, or no valid <limit>).
  [[nodiscard]] double joint_lower_limit(int i) const;
  [[nodiscard]] double joint_upper_limit(int i) const;
  [[nodiscard]] int frame_index(
      const char* name) const;  // any link of the description; -1 if absent
  [[nodiscard]] int num_ft_sensors() const { return static_cast<int>(fts_.size()); }
  [[nodiscard]] int ft_index(const char* frame_name) const;
  [[nodiscard]] double ft_child_mass(int i) const;  // mass beyond sensor i (kg)
  [[nodiscard]] double robot_mass() const { return robot_mass_; }
  [[nodiscard]] int num_bodies() const { return static_cast<int>(bodies_.size()); }
  [[nodiscard]] double time() const { return time_s_; }
  // Substeps since the last reset(): the exact simulated time is step_count() x time_step().
  [[nodiscard]] int64_t step_count() const { return step_count_; }
  [[nodiscard]] double time_step() const { return config_.time_step_s; }
  [[nodiscard]] const SceneConfig& config() const { return config_; }

  // Ground truth (world axes).
  [[nodiscard]] Isometry3 base_pose() const;           // root link frame
  [[nodiscard]] Vector3 base_linear_velocity() const;  // of the root link origin
  [[nodiscard]] Vector3 base_angular_velocity() const;
  [[nodiscard]] Isometry3 frame_pose(int frame) const;
  [[nodiscard]] Vector3 robot_com() const;
  [[nodiscard]] double joint_position(int i) const;
  [[nodiscard]] double joint_velocity(int i) const;
  [[nodiscard]] double joint_torque(int i) const { return joint_torque_[i]; }
  // Noiseless FT reading i: the mean over SensorConfig::ft_average_substeps substeps.
  [[nodiscard]] FtReading ft_true(int i) const { return ft_true_[i]; }
  [[nodiscard]] Isometry3 box_pose() const;
  [[nodiscard]] Vector3 box_linear_velocity() const;
  [[nodiscard]] Vector3 contact_force(ContactPair pair) const {
    return contact_force_[static_cast<int>(pair)];
  }
  [[nodiscard]] int num_contacts() const { return num_contacts_; }
  // Solver statistics: substeps since reset() redone with the plain LCP because a guessed servo
  // state was wrong (SceneConfig::predict_servo_states); rows of the last substep's
  // constraint system (all islands) and how many of them were bounded (ODE pivots on those).
  [[nodiscard]] int64_t solver_redo_count() const;
  [[nodiscard]] int constraint_rows() const;
  [[nodiscard]] int bounded_constraint_rows() const;
  // The full dynamic state (positions, quaternions, velocities of every body), for
  // bit-for-bit comparisons. Writes 13 values per body into `out` (resized: not for the loop).
  void state_vector(std::vector<double>& out) const;

  // Test hooks: raise an ODE error through ODE's own dError inside the guarded region, or
  // corrupt a body's velocity to NaN (ODE is then stepped on it).
  void debug_raise_ode_error();
  void debug_set_nan_velocity();

  // Internal (ODE callbacks).
  struct Impl;

 private:
  struct LinkInfo {
    std::string name;
    int body = -1;
    int ft_part = -1;  // sensor whose far side (foot, hand) it is on; -1: none
    Isometry3 in_body =
        Isometry3::Identity();  // link frame in the ODE body frame (origin at the CoM)
  };
  struct JointInfo {
    std::string name;
    void* ode_joint = nullptr;  // dJointID
    int parent_body = -1, child_body = -1;
    int parent_ft_part = -1;  // the parent side is beyond this sensor (fingers)
    Isometry3 in_parent_ref =
        Isometry3::Identity();        // joint frame in the parent body's reference frame
    Vector3 axis = Vector3::UnitZ();  // joint frame axes
    double lower = 0.0, upper = 0.0, effort = 0.0, velocity_limit = 0.0;
    bool limited = false;
  };
  struct BodyInfo {
    void* ode_body = nullptr;  // dBodyID
    int parent_joint = -1;     // movable joint that creates it (-1: root)
    Vector3 com_in_ref = Vector3::Zero();
    double mass = 0.0;
  };
  // A sensor inside a rigid body: the reading is the wrench across its plane, from the
  // Newton-Euler equations of the part beyond it (far_*: mass, CoM offset from the body's CoM
  // and inertia about its own CoM, body axes).
  struct FtInfo {
    std::string name;
    int body = -1;                             // the body carrying it
    Isometry3 in_ref = Isometry3::Identity();  // sensor frame in the body's reference frame
    double child_mass = 0.0;  // mass beyond the sensor (bodies downstream included)
    double far_mass = 0.0;
    Vector3 far_com_in_body = Vector3::Zero();
    Matrix3 far_inertia = Matrix3::Zero();
    Vector3 far_velocity = Vector3::Zero();          // of its CoM, end of the last substep (world)
    Vector3 far_angular_momentum = Vector3::Zero();  // about its CoM, end of the last substep
  };

  // create() in steps (physics_world_build.cpp).
  struct RobotBuilder;
  [[nodiscard]] Status create_world();
  [[nodiscard]] Status build_robot();
  [[nodiscard]] Status build_environment();
  [[nodiscard]] Status warm_up();
  void destroy();
  [[nodiscard]] Isometry3 body_ref_pose(int body) const;
  void place_bodies(const Isometry3& base, std::span<const double> q);
  void compute_servo_targets();
  void set_motor_rows();
  void apply_external_forces();
  void save_pre_step();
  void restore_pre_step();
  [[nodiscard]] double motor_row_torque(int j) const;
  [[nodiscard]] bool motor_modes_consistent() const;
  void update_motor_modes();
  void collide();
  void after_step();
  void count_rows();
  void compute_ft();
  void compute_joint_torques();
  [[nodiscard]] bool state_finite() const;
  [[nodiscard]] Vector3 imu_point_velocity() const;
  void set_fault(const char* message);

  SceneConfig config_;
  Status status_ = Status::kNotReady;
  char fault_message_[256] = {};
  double time_s_ = 0.0;
  int64_t step_count_ = 0;
  double robot_mass_ = 0.0;

  void* world_ = nullptr;     // dWorldID
  void* space_ = nullptr;     // dSpaceID
  void* contacts_ = nullptr;  // dJointGroupID
  void* floor_geom_ = nullptr;
  void* table_geom_ = nullptr;
  void* box_body_ = nullptr;
  void* box_geom_ = nullptr;
  std::vector<void*> robot_geoms_;       // dGeomID, each with its link's body
  std::vector<int> robot_geom_ft_part_;  // LinkInfo::ft_part of each
  struct OdeStorage;                     // feedback blocks, servo and substep solver state
  std::unique_ptr<OdeStorage> ode_;

  std::vector<LinkInfo> links_;
  std::vector<JointInfo> joints_;
  std::vector<BodyInfo> bodies_;
  std::vector<FtInfo> fts_;
  int imu_frame_ = -1;
  std::vector<int> sole_frames_;

  std::array<double, kMaxJoints> q_cmd_{};
  std::array<double, kMaxJoints> qd_ff_{};
  std::array<double, kMaxJoints> joint_torque_{};
  std::array<FtReading, kMaxFtSensors> ft_true_{};  // the mean over the window below
  // Each sensor's wrench of the last substeps (a ring, newest at ft_window_next_ - 1).
  std::array<std::array<FtReading, kMaxFtAverageSubsteps>, kMaxFtSensors> ft_window_{};
  int ft_window_next_ = 0, ft_window_count_ = 0;
  struct ExternalForce {
    bool active = false;
    int frame = -1;
    Vector3 point = Vector3::Zero();
    Vector3 force = Vector3::Zero();
    Vector3 applied_point = Vector3::Zero();  // world, this substep
  };
  std::array<ExternalForce, kMaxExternalForces> external_{};
  Vector3 box_force_ = Vector3::Zero();

  // Contacts of the current substep.
  int num_contacts_ = 0;
  std::array<uint8_t, kMaxContacts> contact_pair_{};
  std::array<bool, kMaxContacts> contact_first_is_body1_{};
  std::array<int8_t, kMaxContacts> contact_ft_part_{};  // of the robot geom (-1: none)
  struct CollisionPair {
    void* a = nullptr;  // dGeomID of the first-named object (robot or box)
    void* b = nullptr;
    uint8_t pair = 0;  // ContactPair
    int8_t ft_part = -1;
    double mu = 0.0;
  };
  std::vector<CollisionPair> collision_pairs_;  // fixed order: deterministic contacts
  std::array<Vector3, kNumContactPairs> contact_force_{};
  double soft_erp_ = 0.2, soft_cfm_ = 1e-5;

  Vector3 imu_velocity_prev_ = Vector3::Zero();
  Vector3 imu_acceleration_ = Vector3::Zero();  // world, from the last substep

  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};

  std::jmp_buf* jump_ = nullptr;  // set while ODE runs inside a guarded region
  friend struct Impl;
};

}  // namespace sim
