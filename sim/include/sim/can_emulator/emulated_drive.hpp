#pragma once
// One emulated CiA 402 joint drive in cyclic synchronous position mode (hal/can/PROTOCOL.md):
// NMT + SDO server + RPDO1 latch at SYNC + the CiA 402 state machine
// (hal/can/cia402.hpp) + software position limits + following error + TPDO1 feedback + EMCY.
// Pure logic: the caller feeds frames and the physics sample, and gets frames in its queue and a
// servo set-point for the next physics step. No allocation, no exceptions.
// The velocity offset (0x60B1) is the servo's feed-forward, as in process; the torque offset
// (0x60B2) is accepted and ignored (position servos: SimRobotHal refuses torque feed-forward).
#include <array>
#include <cstdint>

#include "hal/can/cia402.hpp"
#include "hal/can/pdo.hpp"
#include "sim/can_emulator/node_comm.hpp"

namespace sim::canemu {

// CiA 402 device type (0x1000): profile 402, servo drive.
inline constexpr uint32_t kDriveDeviceType = 0x00020192;
// 0x6065 value that switches the following error check off (CiA 402).
inline constexpr uint32_t kFollowingErrorOff = 0xFFFFFFFFu;

struct DriveConfig {
  uint8_t node_id = 1;
  double lower_rad = -1.0;  // URDF range: the default software limits (0x607D); +-inf: none
  double upper_rad = 1.0;
  double effort_Nm = 1.0;             // the default rated torque (0x6076)
  double initial_position_rad = 0.0;  // held from power-on until Operation enabled
};

enum class DriveFaultCause : uint8_t {
  kNone,
  kPositionLimit,   // EMCY 0x8612
  kFollowingError,  // EMCY 0x8611, statusword bit 13
  kHeartbeatLost,   // EMCY 0x8130: the master's heartbeat timed out
  kInjected,        // fault injection / physics error (the given code)
};

struct DriveStats {
  int64_t missed_commands = 0;  // SYNCs while operational with no RPDO1 for that counter
  int64_t corrupt_rpdos = 0;    // RPDO1 frames that failed to decode (ignored)
  int64_t duplicate_rpdos = 0;  // a second RPDO1 for the same counter (the last one wins)
  int64_t faults = 0;           // entries into Fault reaction active
};

class EmulatedDrive {
 public:
  // Configure time: the parameters, then power-on (reset node, boot-up into `out`).
  void configure(const DriveConfig& config, FrameQueue& out);

  // Frames addressed to this node (the caller routes by COB-ID).
  void on_nmt(hal::can::NmtCommand command, FrameQueue& out);
  void on_sdo_request(const CanFrame& frame, FrameQueue& out);
  void on_rpdo(const CanFrame& frame);
  void on_master_heartbeat() { comm_.cycles_since_master_heartbeat = 0; }

  // SYNC(counter): latches the RPDO1 received for `counter` (operational only), applies its
  // controlword, checks limits and following error against `actual_counts` (the drive's
  // present encoder position) and the master's heartbeat. EMCY frames go to `out`.
  void on_sync(uint8_t counter, int32_t actual_counts, FrameQueue& out);
  // The servo set-point for the physics step that follows on_sync.
  [[nodiscard]] double servo_target_rad() const;
  [[nodiscard]] double servo_velocity_ff_radps() const;
  // After the step: TPDO1 answering `counter` with the sample (operational only).
  void send_tpdo(uint8_t counter, double position_rad, double velocity_radps, double torque_Nm,
                 FrameQueue& out);
  void send_heartbeat_if_due(int64_t cycle, FrameQueue& out);
  // A fault raised by the drive itself (fault injection, physics error): EMCY `code`.
  void raise_fault(DriveFaultCause cause, uint16_t code, int32_t value, FrameQueue& out);
  void kill() { comm_.killed = true; }

  // SDO object dictionary (serve_sdo's interface).
  [[nodiscard]] uint32_t sdo_upload(uint16_t index, uint8_t subindex, uint32_t& value,
                                    ObjectType& type);
  [[nodiscard]] uint32_t sdo_download(uint16_t index, uint8_t subindex, uint32_t raw, uint8_t size);

  [[nodiscard]] uint8_t node_id() const { return comm_.node_id; }
  [[nodiscard]] const NodeComm& comm() const { return comm_; }
  [[nodiscard]] hal::can::Cia402State state() const { return drive_.state; }
  [[nodiscard]] uint16_t statusword() const;
  [[nodiscard]] uint16_t error_code() const { return error_code_; }
  [[nodiscard]] DriveFaultCause fault_cause() const { return fault_cause_; }
  [[nodiscard]] const DriveStats& stats() const { return stats_; }
  [[nodiscard]] int32_t software_min_counts() const { return limit_min_counts_; }
  [[nodiscard]] int32_t software_max_counts() const { return limit_max_counts_; }
  [[nodiscard]] double rated_torque_Nm() const { return 1e-3 * static_cast<double>(rated_mNm_); }

 private:
  void reset_application();
  void enter_fault(DriveFaultCause cause, uint16_t code, int32_t value, int32_t actual_counts,
                   FrameQueue& out);
  void send_emcy(uint16_t code, int32_t value, FrameQueue& out);

  DriveConfig config_;
  NodeComm comm_;
  hal::can::Cia402Drive drive_;
  // Application objects.
  uint32_t rated_mNm_ = 1000;                              // 0x6076
  int32_t limit_min_counts_ = 0, limit_max_counts_ = 0;    // 0x607D:01 / :02
  uint32_t following_window_counts_ = kFollowingErrorOff;  // 0x6065
  int16_t quick_stop_option_ = 6;                          // 0x605A
  int8_t mode_ = 0;                                        // 0x6060 (0x6061 shows it)
  uint16_t error_code_ = 0;                                // 0x603F
  DriveFaultCause fault_cause_ = DriveFaultCause::kNone;
  // RPDO1 buffer (two counters: a master running ahead may send k + 1 before SYNC(k) is
  // processed) and the latched command.
  std::array<hal::can::DriveRpdo1, 2> received_{};
  std::array<bool, 2> have_received_{};
  uint16_t controlword_ = 0;
  int32_t target_counts_ = 0;
  int32_t velocity_offset_counts_per_s_ = 0;
  bool tracking_ = false;  // Operation enabled with a target: the servo follows it
  double hold_rad_ = 0.0;  // the brake position otherwise
  int32_t last_actual_counts_ = 0;
  int32_t last_velocity_counts_per_s_ = 0;
  int16_t last_torque_per_mille_ = 0;
  DriveStats stats_;
};

}  // namespace sim::canemu
