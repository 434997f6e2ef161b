#pragma once
// The task-space whole-body QP controller (the paper's WBQP, section IV).
//
// Decision variables x = [qdd (nv); lambda], lambda >= 0 the weights of the linearised
// friction-cone edges of every contact point (4 edges per point, n.g = 1 so the normal force
// of a contact is the sum of its weights). Per cycle:
//   constraints  floating-base dynamics (6 rows)    M_b qdd + h_b = sum J_b^T G lambda
//                contact motion (constrained axes)  J qdd + Jd qd = a_ref
//                normal-force bounds (caller ramps) fmin <= sum lambda <= fmax
//                torque limits                      |M_j qdd + h_j - J_j^T G lambda| <= tau_max
//                joint position / velocity dampers  bounds on qdd
//                balance region planes, damped      a . cdd <= (xi (d - ds)/(di - ds) - a . cd)/dt
//                  (nearest within the activation distance first)
//   tasks        posture, CoM (optional), frame poses, contact-force admittance (the surface
//                moves along its normal in proportion to the force error), the paper's CoM
//                admittance task (damping-only CoM velocity task, eq. comAdmittance1), force
//                distribution, regularisation.
// The output accelerations are integrated twice into the next position command (HRP-4 is a
// position-controlled robot). If the QP fails, the output is the safe hold (status says why).
//
// Model/Data split: `const Model&` and `const ControllerSettings&` are built at configure time;
// ControllerData is the workspace (about 1.6 MB), laid over caller memory by
// controller_data_create() or owned by make_controller_data() (balance/workspace_memory.hpp).
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>

#include "balance/fixed_vector.hpp"
#include "balance/problem.hpp"  // balance::kInfinity
#include "balance/region.hpp"
#include "wbc/dynamics.hpp"
#include "wbc/model.hpp"
#include "wbc/qp_solver.hpp"

namespace wbc {

inline constexpr int kMaxContacts = 6;
inline constexpr int kMaxPointsPerContact = 4;
inline constexpr int kEdgesPerPoint = 4;
inline constexpr int kMaxFrameTasks = 6;
inline constexpr int kMaxForceTasks = kMaxContacts;
inline constexpr int kMaxBalancePlanes = 24;

enum class ControllerStatus : uint8_t {
  kOk,
  kNanInput,          // non-finite state, target or measured force
  kBadInput,          // unknown frame / contact index, empty polygon, inconsistent task set
  kCapacityExceeded,  // more contacts, points, tasks or QP rows than compiled
  kDynamicsError,     // forward_kinematics rejected the state (see dynamics_status)
  kQpInfeasible,      // constraints contradict each other: safe hold
  kQpIterationLimit,  // the solver ran out of iterations: safe hold
  kQpFailure,         // other solver statuses (see qp_status): safe hold
  kNanOutput,         // the solution had a non-finite entry: safe hold
  // ControllerSettings::max_active_set_changes_per_tick reached: safe hold for this tick, the
  // working set is kept and the next tick's solve continues from it (no cold start).
  kQpContinued,
};
[[nodiscard]] const char* to_string(ControllerStatus status);

// One contact between a robot surface and the environment. The surface frame's z axis is the
// direction of the force the environment applies on the robot (mc_rtc's convention).
struct ContactConstraint {
  int frame = -1;  // model frame of the robot's surface
  balance::FixedVector<Eigen::Vector2d, kMaxPointsPerContact> points_m;  // polygon, surface xy
  double friction = 0.7;
  double min_normal_force_N = 0.0;
  // ramp 0 -> max when adding, max -> 0 when removing
  double max_normal_force_N = balance::kInfinity;
  // Surface-frame axes [x y z rx ry rz] whose acceleration is constrained to the reference;
  // a free axis (e.g. z of a force-regulated hand) is left to the tasks.
  std::array<bool, 6> constrained_axes{true, true, true, true, true, true};
  // Reference motion of the surface ([linear; angular], world axes): zero for a fixed contact,
  // the commanded sliding / pushing motion for a moving one.
  Vector6 reference_velocity = Vector6::Zero();
  Vector6 reference_acceleration = Vector6::Zero();
  double velocity_gain_per_s = 50.0;  // drives the surface velocity error to zero
};

struct PostureTask {
  VectorJ target_rad;  // size n_joints
  double stiffness = 10.0, damping = 2.0 * 3.1622776601683795, weight = 1.0;
};

struct ComTask {
  bool enabled = false;  // off by default: the CoM moves freely inside the balance region
  Vector3 target_m = Vector3::Zero();
  Vector3 target_velocity_mps = Vector3::Zero();
  double stiffness = 10.0, damping = 6.32, weight = 100.0;
  Vector3 axis_weights = Vector3::Ones();
};

// Pose task of a frame (hands, feet): a = Kp e + Kd (v_ref - v) + a_ref, world axes.
struct FrameTask {
  int frame = -1;
  Isometry3 target = Isometry3::Identity();
  Vector6 target_velocity = Vector6::Zero();
  double stiffness = 50.0, damping = 14.1, weight = 1000.0;
  Vector6 axis_weights = Vector6::Ones();  // [x y z rx ry rz], world axes
};

// Contact-force admittance of a position-controlled robot: the contact surface's reference
// moves along its normal with velocity -admittance * (f_target - f_measured) (clamped, low-pass
// filtered), so a too-small measured force pushes the surface further into the environment; the
// surface tracks that reference (stiffness + damping), and the integrated reference removes the
// steady force error other tasks would otherwise leave (anti-windup: max_lead_m).
struct ForceAdmittanceTask {
  int contact = -1;                    // index into ControllerInput::contacts
  double target_normal_force_N = 0.0;  // along the surface z (force on the robot)
  double admittance_mps_per_N = 5e-4;
  double max_velocity_mps = 0.05;
  double filter_time_constant_s = 0.02;
  double stiffness = 400.0;  // 1/s^2, tracks the integrated reference
  double damping = 40.0;     // 1/s, tracks the admittance velocity
  double max_lead_m = 0.02;  // reference ahead of the surface at most this much
  double weight = 1000.0;
  double force_weight = 1e-3;  // QP force distribution towards the target
};

// The paper's CoM admittance task (eqs. comAdmittance1, comAdmittanceMatrix): a damping-only CoM
// velocity task with reference cd_ref = K (f_target - f_measured). K = k_ad/(m g) [[-z 0 x]
// [0 -z y] [0 0 0]], (x, y, z) the contact position relative to the support reference point
// (the centroid of the other contacts): see the README for the row order.
struct ComAdmittanceTask {
  bool enabled = false;
  int contact = -1;
  Vector3 target_force_N = Vector3::Zero();  // force on the robot, world axes
  double gain = 1.0;                         // k_ad (dimensionless with the 1/(m g) inside K)
  double max_velocity_mps = 0.05;
  // First-order low-pass of cd_ref (0: none). The hand force reacts within a tick to the
  // CoM's acceleration (inertial load on the hand): unfiltered, with servos that track the
  // command closely (velocity feedforward), this loop oscillated at 12 Hz in scenario 1.
  double filter_time_constant_s = 0.05;
  double damping = 10.0;  // 1/s
  double weight = 100.0;
};

struct ControllerInput {
  Configuration q;  // the state the QP linearises about (the integrated command on HRP-4)
  VectorV v;
  balance::FixedVector<ContactConstraint, kMaxContacts> contacts;
  // Measured contact force on the robot per contact (world axes, N), from the FT sensors.
  std::array<Vector3, kMaxContacts> measured_forces_N{};
  PostureTask posture;
  ComTask com;
  balance::FixedVector<FrameTask, kMaxFrameTasks> frame_tasks;
  balance::FixedVector<ForceAdmittanceTask, kMaxForceTasks> force_tasks;
  ComAdmittanceTask com_admittance;
  // Newest region from the balance worker (nullptr or status != kOk: no balance constraint).
  const balance::Region* region = nullptr;
};

struct BalanceConstraintSettings {
  bool enabled = true;
  double activation_distance_m = 0.05;
  double safety_distance_m = 0.01;
  double damping_mps = 0.1;  // xi: the approach speed allowed at the activation distance
  int max_planes = 16;
};

struct JointDamperSettings {
  double activation_distance_rad = 0.1;
  double safety_distance_rad = 0.02;
  double damping_radps = 0.5;
  double velocity_limit_scale = 0.9;  // fraction of the model's velocity limit used
};

struct ControllerSettings {
  double dt_s = 0.005;
  double qdd_regularization = 1e-4;
  double force_regularization = 1e-6;
  bool torque_limits = true;
  BalanceConstraintSettings balance;
  JointDamperSettings joint_dampers;
  QpSettings qp;
  // Per-tick budget of QP active-set changes (0: off, the QP runs to qp.max_iterations). When
  // reached, update() returns kQpContinued with the safe hold, and the next tick's QP warm-starts
  // from the partial working set, so a tick's QP cost stays bounded at the price of held ticks.
  int max_active_set_changes_per_tick = 0;
};

struct ControllerOutput {
  ControllerStatus status = ControllerStatus::kOk;
  QpStatus qp_status = QpStatus::kOptimal;
  DynamicsStatus dynamics_status = DynamicsStatus::kOk;
  bool hold = false;  // true when the command is the safe hold
  int qp_iterations = 0;
  int qp_active_set = 0;
  int qp_variables = 0, qp_equalities = 0, qp_inequalities = 0;
  int balance_rows = 0;                          // region planes that became rows
  double balance_margin_m = balance::kInfinity;  // signed distance of the CoM to the nearest plane
  VectorV qdd;                                   // generalized accelerations
  VectorJ torques_Nm;                            // joint torques from the dynamics rows
  std::array<Vector3, kMaxContacts> contact_forces_N{};    // total per contact, on the robot, world
  std::array<Vector3, kMaxContacts> contact_moments_Nm{};  // about the surface frame origin, world
  Vector3 com_m = Vector3::Zero(), com_velocity_mps = Vector3::Zero();
  Vector3 com_admittance_velocity_mps = Vector3::Zero();  // cd_ref of the CoM admittance task
  std::array<double, kMaxForceTasks> admittance_velocity_mps{};  // filtered, per force task
  Configuration q_next;                                          // command for the next tick
  VectorV v_next;
};

// Where the rows and columns of the QP the workspace's working set came from were: what
// build_qp() needs to carry that set over to the next QP when contacts come, go or reorder
// (torque rows shift, lambda columns move) or balance planes reorder.
struct QpWarmLayout {
  int contacts = 0;
  int torque_rows = 0;
  int nv = 0;
  std::array<int, kMaxContacts> frame{};          // contact c: its model frame
  std::array<int, kMaxContacts> lambda_offset{};  // and its edge-weight columns
  std::array<int, kMaxContacts> lambda_count{};
  std::array<bool, kMaxContacts> force_task{};  // under a force task (its weights' block dense)
  balance::FixedVector<balance::Halfspace3, kMaxBalancePlanes> planes;  // balance rows, in order
};

struct ControllerData {
  Data dynamics;
  QpProblem qp;
  QpWorkspace qp_workspace;
  Matrix6V frame_jacobian;
  std::array<Matrix6V, kMaxContacts> contact_jacobian{};
  std::array<double, kMaxForceTasks> admittance_filter_mps{};   // filter state per force task
  std::array<double, kMaxForceTasks> admittance_reference_m{};  // along the normal, world
  std::array<int, kMaxForceTasks> admittance_contact_frame{};   // resets the filter on change
  Vector3 com_admittance_filter_mps = Vector3::Zero();  // CoM admittance cd_ref filter state
  int com_admittance_contact_frame = -1;                // resets it on change (-1: task off)
  balance::FixedVector<int, kMaxBalancePlanes> selected_planes;
  int lambda_count = 0;
  int built_contacts = -1;  // contacts of the QP build_qp() built (-1: none)
  std::array<int, kMaxContacts> built_lambda_offset{};
  QpWarmLayout warm_layout;  // the layout of the QP behind qp_workspace.active
};

// The workspace over caller memory (the project's convention, balance/workspace_memory.hpp):
// controller_data_memsize() bytes, any alignment. Returns the value-initialised workspace inside
// the memory, nullptr if the memory is null or too small; init_controller() then sizes it. It
// needs no destruction: it ends with the memory.
[[nodiscard]] std::size_t controller_data_memsize();
[[nodiscard]] ControllerData* controller_data_create(void* memory, std::size_t bytes);
// The owning helper for programs: controller_data_create() over memory from the heap (once, at
// configure time), freed with the pointer. nullptr if out of memory.
struct ControllerDataDeleter {
  void operator()(ControllerData* data) const;
};
using ControllerDataPtr = std::unique_ptr<ControllerData, ControllerDataDeleter>;
[[nodiscard]] ControllerDataPtr make_controller_data();

// Configure time: sizes the workspace for the model.
[[nodiscard]] ControllerStatus init_controller(const Model& model,
                                               const ControllerSettings& settings,
                                               ControllerData& data);
// Fills `input` with a neutral task set for `model` (posture target = q), no contacts.
void init_input(const Model& model, ControllerInput& input);

// One control step. Never allocates; on any failure `output` is the safe hold
// (q_next = input.q, v_next = 0, qdd = 0) and the status says why.
[[nodiscard]] ControllerStatus update(const Model& model, const ControllerSettings& settings,
                                      ControllerData& data, const ControllerInput& input,
                                      ControllerOutput& output);

// Activation, outside the cyclic deadline: one update() of the start input without the per-tick
// budget, so that the first tick's QP warm-starts from its working set instead of the
// equality-only one (which can need more changes than one tick's budget). Its output is not a
// command to use; the admittance filters it advanced start again from rest at the next update().
void prime_working_set(const Model& model, const ControllerSettings& settings, ControllerData& data,
                       const ControllerInput& input, ControllerOutput& output);
// The command of a tick held by the per-tick budget (kQpContinued), instead of its hold
// (q, 0): the last command continued at its velocity, q_next = q + v dt, v_next = v.
void continue_command(const Model& model, double dt_s, const ControllerInput& input,
                      ControllerOutput& output);

// update() in two halves (for benchmarks and QP dumps): build_qp() fills data.qp from the
// state and tasks; solve_built_qp() solves it and writes the output. Same statuses.
[[nodiscard]] ControllerStatus build_qp(const Model& model, const ControllerSettings& settings,
                                        ControllerData& data, const ControllerInput& input,
                                        ControllerOutput& output);
[[nodiscard]] ControllerStatus solve_built_qp(const Model& model,
                                              const ControllerSettings& settings,
                                              ControllerData& data, const ControllerInput& input,
                                              ControllerOutput& output);

// CoM admittance matrix of eq. comAdmittanceMatrix for a contact at r (relative to the support
// reference point), with rows in the order of the paper's derivation (see wbc/README.md).
[[nodiscard]] Eigen::Matrix3d com_admittance_matrix(const Vector3& contact_position_m,
                                                    double mass_kg, double gravity_mps2,
                                                    double gain);

}  // namespace wbc
