#pragma once
// The CAN backend of the HAL: hal::RobotHal over the four SocketCAN buses of the HRP-4 layout
// (hal/can/bus_layout.hpp), CANopen (CiA 301) and CiA 402 cyclic synchronous position.
//
//  * configure(): checks the controller's joint names against the layout (and the joint specs
//    of CanMasterConfig), opens the buses, NMT reset communication, waits for every expected
//    node's boot-up, writes each node's configuration by expedited SDO (one answered before the
//    next), NMT start, the master's first heartbeat. A missing node / SDO abort / no answer:
//    kFault, the state stays Unconfigured, fault() and configure_error() name bus, node, object.
//    Unknown joint name, bad limits, an interface that does not open: kBadConfig.
//  * One cycle k (inside wait_for_tick, and activate()): the RPDO1s of cycle k, then SYNC(k),
//    on every bus (one sendmmsg per bus); then lock-step: wait (bounded) for every expected
//    TPDO1 of k; real time: sleep to the absolute deadline and drain (a deadline already past:
//    wait at most realtime_overrun_wait_ns for the feedback, kDeadlineMiss). Then the cycle is
//    closed: exactly one TPDO1 per node with counter k is fresh; lost / late / duplicate / corrupt
//    / out of range, EMCY, a drive statusword not following (Active) or faulted, error frames, a
//    heartbeat older than the consumer time raise the HAL fault (first one kept; see
//    fault_location() for the node). From then on every cycle sends quick stop (0x02) with the
//    last good targets and SYNC keeps running; wait_for_tick returns kFault.
//  * read(): the last closed cycle's sample, stamped with the cycle's time (the same sample
//    until the next cycle); kFault in kFault (readings untouched). Before any cycle after
//    configure(): kOk with joints.count = 0 and every sensor invalid.
//  * write(): hal::check_commands with the joints' limits; the targets (counts), velocity
//    (counts/s) and torque (per mille) offsets take effect at the next cycle. Conversion
//    failure (e.g. a torque offset beyond the wire's range): kBadCommand, nothing applied.
//  * Clock: lock-step: cycles x period since configure() (like the simulation); real time:
//    CLOCK_MONOTONIC (a cycle's sample is stamped when its SYNC was sent).
//  * Joints not named by the controller: their drives (expected unless
//    CanMasterConfig::expect_unnamed_drives is false) are enabled with the others and hold
//    their position from activation.
//  * In kFault, lock-step no longer waits for nodes that were missing the cycle before (a dead
//    node would cost the whole timeout every cycle); clear_fault() needs one cycle with every
//    node fresh and no bus / EMCY / heartbeat problem; activate() then fault-resets drives.
//  * System calls per cycle (UML: ~80 us each): lock-step ~16 (4 sendmmsg, then per wake-up
//    one ppoll, one recvmmsg per ready bus, a short settle sleep and a clock read).
//  * No allocation and no exceptions after configure(); single-threaded.
#include <array>
#include <cstdint>

#include "hal/can/batch_io.hpp"
#include "hal/can/bus_layout.hpp"
#include "hal/can/can_master_codec.hpp"
#include "hal/can/can_master_config.hpp"
#include "hal/can/feedback_tracker.hpp"
#include "hal/can/heartbeat_monitor.hpp"
#include "hal/can/pdo.hpp"
#include "hal/can/sdo_client.hpp"
#include "hal/can/socketcan_bus.hpp"
#include "hal/lifecycle.hpp"
#include "hal/robot_hal.hpp"

namespace hal::can {

enum class ConfigureStep : uint8_t {
  kNone,
  kNames,    // a controller joint name unknown / repeated / without a CanJointSpec
  kLimits,   // a joint spec that cannot be put on the wire
  kOpenBus,  // an interface did not open
  kBootUp,   // a node sent no boot-up in time
  kSdo,      // an SDO download was aborted / not answered / answered wrongly
  kSend,     // a configuration frame could not be sent
};
[[nodiscard]] const char* to_string(ConfigureStep step);

struct ConfigureError {
  ConfigureStep step = ConfigureStep::kNone;
  int joint_index = -1;  // kNames: the controller's joint index
  int bus = -1;
  uint8_t node_id = 0;
  uint16_t sdo_index = 0;
  uint8_t sdo_subindex = 0;
  SdoOutcome sdo_outcome = SdoOutcome::kIdle;
  uint32_t abort_code = 0;
  CanStatus bus_status = CanStatus::kOk;
};

// The bus and node of the current fault (-1 / 0 when not a node's).
struct FaultLocation {
  int bus = -1;
  uint8_t node_id = 0;
};

struct CanMasterStats {
  uint64_t cycles = 0;
  uint64_t syscalls_total = 0;  // of cycles only (sendmmsg, recvmmsg, ppoll, clock calls)
  int syscalls_last_cycle = 0;
  int syscalls_max_cycle = 0;
  int64_t cycle_wall_ns_last = 0;  // lock-step: send to last feedback
  int64_t cycle_wall_ns_max = 0;
  uint64_t emcy = 0;
  uint64_t error_frames = 0;
  uint64_t ignored_frames = 0;  // frames of no expected node / kind
  uint64_t tx_dropped = 0;
  uint64_t heartbeats_sent = 0;
};

class CanRobotHal final : public hal::RobotHal {
 public:
  explicit CanRobotHal(const CanMasterConfig& config = CanMasterConfig{});
  ~CanRobotHal() override;
  CanRobotHal(const CanRobotHal&) = delete;
  CanRobotHal& operator=(const CanRobotHal&) = delete;

  [[nodiscard]] hal::HalStatus configure(const hal::HalConfig& config) override;
  // Replaces the master configuration, then configures.
  [[nodiscard]] hal::HalStatus configure(const hal::HalConfig& config,
                                         const CanMasterConfig& master);
  [[nodiscard]] hal::HalStatus activate() override;
  [[nodiscard]] hal::HalStatus read(hal::Readings& readings) override;
  [[nodiscard]] hal::HalStatus write(const hal::Commands& commands) override;
  [[nodiscard]] hal::HalStatus wait_for_tick(int64_t deadline_ns) override;
  [[nodiscard]] hal::HalStatus deactivate() override;
  [[nodiscard]] hal::HalStatus clear_fault() override;
  void finalize() override;

  [[nodiscard]] hal::LifecycleState state() const override { return lifecycle_.state(); }
  // The lifecycle's first fault; while Unconfigured, the last configure() failure.
  [[nodiscard]] hal::Fault fault() const override;
  [[nodiscard]] int64_t now_ns() const override;

  [[nodiscard]] const CanMasterConfig& master_config() const { return config_; }
  [[nodiscard]] const ConfigureError& configure_error() const { return configure_error_; }
  [[nodiscard]] FaultLocation fault_location() const { return fault_location_; }
  [[nodiscard]] const CanMasterStats& stats() const { return stats_; }
  [[nodiscard]] const FeedbackCounters& feedback_counters() const { return tracker_.counters(); }
  [[nodiscard]] uint8_t sync_counter() const { return counter_; }  // of the last cycle
  [[nodiscard]] int node_count() const { return slot_count_; }
  // -1 when (bus, node) is not expected.
  [[nodiscard]] int node_slot(int bus, uint8_t node_id) const;
  // The last closed cycle's result for a node (kMissing when unknown).
  [[nodiscard]] SlotResult last_result(int bus, uint8_t node_id) const;
  // The heartbeat consumer's view at now_ns().
  [[nodiscard]] bool heartbeat_lost(int bus, uint8_t node_id) const;

 private:
  enum class Phase : uint8_t { kUnconfigured, kConfiguring, kIdle, kActivating, kActive, kHolding };

  struct NodeSlot {
    NodeKind kind = NodeKind::kDrive;
    uint8_t bus = 0;
    uint8_t node_id = 0;
    int controller_index = -1;  // drives named by the controller
    int ft_index = -1;
    DriveChannel drive{};
    bool booted = false;
    bool has_target = false;
    DriveRpdo1 target{};
    uint16_t controlword = 0;  // the last one sent
    // This cycle's fresh sample (valid only when the tracker says fresh) and the last closed
    // cycle's.
    DriveTpdo1 pend_drive{};
    FtTpdo1 pend_ft{};
    ImuTpdo1 pend_imu{};
    DriveTpdo1 drive_fb{};
    FtTpdo1 ft{};
    ImuTpdo1 imu{};
    bool sample_valid = false;
    // In kFault: missing last cycle, so lock-step does not wait for it again (a dead node
    // would cost the whole timeout every cycle while the master keeps SYNC running).
    bool presumed_dead = false;
  };

  struct PendingFault {
    bool set = false;
    hal::Fault fault{};
    FaultLocation where{};
  };

  // configure() in steps (can_robot_hal_configure.cpp); each sets configure_error_ on failure.
  hal::HalStatus configure_impl(const hal::HalConfig& config);
  hal::HalStatus map_joint_names(const hal::HalConfig& config,
                                 std::array<int, kLayoutNodeCount>& controller_of_layout);
  hal::HalStatus build_node_slots(const hal::HalConfig& config,
                                  const std::array<int, kLayoutNodeCount>& controller_of_layout);
  hal::HalStatus open_buses();
  hal::HalStatus boot_nodes();
  hal::HalStatus configure_nodes();
  hal::HalStatus start_nodes();
  hal::HalStatus fail_configure(hal::HalStatus status);
  void close_buses();
  [[nodiscard]] bool send_on(int bus, const CanFrame* frames, int count);
  // Drains every bus (or the ready ones) and processes each frame.
  void drain(const bool* only);
  void process_frame(int bus, const CanFrame& frame);
  // Waits (bounded, wall clock) until `done()` or the timeout; processes frames meanwhile.
  template <typename Done>
  bool wait_until(int64_t timeout_ns, int bus_only, Done done, int64_t settle_ns = 0);
  // One cycle: kFault when in (or now in) kFault, kDeadlineMiss on a real-time overrun.
  hal::HalStatus run_cycle(int64_t deadline_ns);
  void close_cycle(int64_t stamp_ns);
  [[nodiscard]] bool cycle_feedback_complete() const;
  void raise(const hal::Fault& fault, FaultLocation where);
  [[nodiscard]] hal::Fault slot_fault(int slot, hal::FaultReason reason, uint32_t detail) const;
  [[nodiscard]] uint16_t cycle_controlword(const NodeSlot& s) const;
  [[nodiscard]] int64_t clock_ns();

  CanMasterConfig config_;
  hal::Lifecycle lifecycle_;
  Phase phase_ = Phase::kUnconfigured;
  ConfigureError configure_error_{};
  hal::Fault configure_fault_{};
  FaultLocation fault_location_{};
  CanMasterStats stats_{};

  std::array<SocketCanBus, kBusCount> buses_{};
  std::array<SocketCanBus*, kBusCount> bus_ptrs_{};
  BatchIo io_;
  std::array<CanFrame, BatchIo::kMaxBatch> rx_{};
  std::array<CanFrame, 16> tx_{};
  uint64_t own_syscalls_ = 0;

  std::array<NodeSlot, kMaxTrackedNodes> slots_{};
  int slot_count_ = 0;
  std::array<std::array<int8_t, 128>, kBusCount> slot_of_{};
  std::array<int, hal::kMaxJoints> controller_slot_{};
  std::array<double, hal::kMaxJoints> position_min_rad_{};
  std::array<double, hal::kMaxJoints> position_max_rad_{};
  int joint_count_ = 0;
  std::array<int, hal::kForceSensorCount> ft_slot_{};
  int imu_slot_ = -1;
  int64_t period_ns_ = 5'000'000;

  FeedbackTracker tracker_;
  HeartbeatMonitor heartbeats_;
  SdoClient sdo_;
  bool in_cycle_ = false;
  uint8_t counter_ = 0;
  int64_t lockstep_clock_ns_ = 0;
  int64_t last_master_heartbeat_ns_ = 0;
  int64_t sample_stamp_ns_ = 0;
  int64_t last_clock_ns_ = 0;  // real time: the clock at the last cycle
  bool have_sample_ = false;
  PendingFault bus_fault_{};
  PendingFault emcy_fault_{};
  PendingFault nmt_fault_{};
};

}  // namespace hal::can
