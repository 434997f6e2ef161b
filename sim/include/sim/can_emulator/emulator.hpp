#pragma once
// The emulated HRP-4 node set: the 34 CiA 402 joint drives, the four force-torque
// sensor nodes and the IMU node on the four buses of hal/can/bus_layout.hpp, with a
// sim::PhysicsWorld behind them, lock-step on SYNC (hal/can/PROTOCOL.md, "One control cycle"):
//   on_frame() for every received frame (NMT, SDO, RPDO1, heartbeat, SYNC; answers go out at
//   once), and when SYNC has arrived on all four buses (cycle_due()), run_cycle(): every drive
//   latches its RPDO1 for the bus's counter k and applies it, the physics advances one period
//   with the servo set-points, the sensors are sampled, every node sends its TPDO1 carrying k
//   (through the fault injector), then the heartbeats that are due.
// Or, instead of the physics, a bus-timing bench plant (KinematicPlantConfig: drives on a test
// stand, no robot), for real-time runs of the bus alone.
// No socket here: frames go to caller-owned queues, one per bus. No allocation after
// configure(), no exceptions.
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "hal/can/bus_layout.hpp"
#include "sim/can_emulator/emulated_drive.hpp"
#include "sim/can_emulator/emulated_sensor_nodes.hpp"
#include "sim/can_emulator/fault_injection.hpp"
#include "sim/physics_world.hpp"

namespace sim::canemu {

using BusQueues = std::array<FrameQueue*, hal::can::kBusCount>;

enum class EmulatorStatus : uint8_t {
  kOk,
  kBadConfig,  // the world lacks a joint / sensor frame of the layout, or is not reset
  kNotConfigured,
  kPhysicsFault,  // the world faulted: every drive is in Fault (EMCY 0x1000), sensors invalid
};
[[nodiscard]] const char* to_string(EmulatorStatus status);

struct EmulatorConfig {
  int substeps_per_cycle = 5;  // 5 ms at the world's 1 ms step
  FaultPlan faults;
};

// The bus-timing bench plant (hrp4-joint-emulator --plant kinematic): no physics world. Each
// drive is on a test stand: its position follows its servo target with a first-order lag
// (time constant), velocity = the derivative of that position, torque 0; the ankle FT sensors
// report half the robot's weight each (+z, the HAL's sign for a robot standing still), the
// wrist ones zero; the IMU is upright and still (specific force +g along z). Positions are
// quantised to the encoder like the physics' (2^18 counts per revolution). Configure time only.
struct KinematicJoint {
  std::string name;
  double lower_rad = -std::numeric_limits<double>::infinity();
  double upper_rad = std::numeric_limits<double>::infinity();
  double effort_Nm = 0.0;
  double initial_rad = 0.0;
};
struct KinematicPlantConfig {
  std::vector<KinematicJoint> joints;  // every drive of the layout must be here (by name)
  double time_constant_s = 0.020;
  double period_s = 0.005;  // one SYNC cycle
  double robot_mass_kg = 0.0;
  double gravity_m_s2 = 9.81;
};

// Ground truth the controller cannot see, and the emulator's own counters.
struct EmulatorSummary {
  int64_t cycles = 0;
  int64_t missed_commands = 0;  // summed over drives (SYNCs while operational without RPDO1)
  int64_t corrupt_commands = 0;
  int64_t faults_raised = 0;  // drive entries into Fault
  int64_t sync_overruns = 0;  // a second SYNC on a bus before the cycle ran
  bool box_present = false;
  double box_start_x_m = 0.0;
  double box_end_x_m = 0.0;
  double base_min_height_m = std::numeric_limits<double>::infinity();
  double foot_slip_max_m = 0.0;
  bool physics_fault = false;
  FaultStats injected;
};

class Emulator {
 public:
  // `world` must be created and reset (the posture the drives hold until enabled); the boot-up
  // messages of every node go to `out`.
  [[nodiscard]] EmulatorStatus configure(PhysicsWorld& world, const EmulatorConfig& config,
                                         const BusQueues& out);
  // The bus-timing bench: no world (see KinematicPlantConfig).
  [[nodiscard]] EmulatorStatus configure(const KinematicPlantConfig& plant,
                                         const EmulatorConfig& config, const BusQueues& out);
  void on_frame(int bus, const CanFrame& frame, const BusQueues& out);
  [[nodiscard]] bool cycle_due() const;
  [[nodiscard]] EmulatorStatus run_cycle(const BusQueues& out);
  // Every node NMT-stopped (the master's end of the run).
  [[nodiscard]] bool all_stopped() const;
  [[nodiscard]] const EmulatorSummary& summary();

  // Inspection (tests, summary). nullptr when no such node.
  [[nodiscard]] EmulatedDrive* drive(int bus, uint8_t node_id);
  [[nodiscard]] EmulatedSensorNode* sensor(int bus, uint8_t node_id);
  [[nodiscard]] int drive_world_joint(int bus, uint8_t node_id) const;
  [[nodiscard]] const SensorReadings& last_sample() const { return sample_; }
  [[nodiscard]] int64_t cycle() const { return cycle_; }
  [[nodiscard]] const FaultInjector& injector() const { return injector_; }

 private:
  struct DriveSlot {
    EmulatedDrive node;
    int bus = 0;
    int joint = -1;  // world joint
  };
  struct SensorSlot {
    EmulatedSensorNode node;
    int bus = 0;
    int ft = -1;  // world FT index; -1: the IMU
  };
  static constexpr int kNoNode = -1;
  static constexpr int kSensorBase = 100;  // route_ values >= this are sensors

  // The node set on the layout; `plant` answers joint_index / joint limits / ft_index / is_imu.
  template <typename Plant>
  EmulatorStatus configure_nodes(const Plant& plant, const EmulatorConfig& config,
                                 const BusQueues& out);
  void update_ground_truth();
  void step_kinematic();

  PhysicsWorld* world_ = nullptr;
  bool configured_ = false;
  bool kinematic_ = false;
  // Kinematic plant: the continuous positions (the sample is their encoder reading), the lag's
  // per-cycle factor 1 - exp(-period / tau), the period and the constant sensor values.
  int kin_joint_count_ = 0;
  std::array<double, kMaxJoints> kin_q_rad_{};
  double kin_alpha_ = 0.0;
  double kin_period_s_ = 0.005;
  EmulatorConfig config_;
  std::array<DriveSlot, hal::can::kLayoutJointCount> drives_{};
  std::array<SensorSlot, hal::can::kLayoutForceSensorCount + 1> sensors_{};
  int drive_count_ = 0;
  int sensor_count_ = 0;
  std::array<std::array<int16_t, 128>, hal::can::kBusCount> route_{};
  std::array<uint8_t, hal::can::kBusCount> pending_sync_{};  // 0: none yet
  std::array<double, kMaxJoints> q_cmd_{};
  std::array<double, kMaxJoints> qd_ff_{};
  SensorReadings sample_;
  FaultInjector injector_;
  hal::can::StaticFrameQueue<8> scratch_;
  int64_t cycle_ = 0;
  std::array<int, 2> sole_frames_{-1, -1};
  std::array<Vector3, 2> sole_start_{};
  EmulatorSummary summary_;
};

}  // namespace sim::canemu
