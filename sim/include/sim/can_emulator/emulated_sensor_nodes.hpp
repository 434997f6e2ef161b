#pragma once
// The emulated force-torque sensor nodes (0x30) and the IMU node (0x38): NMT, SDO (0x1016,
// 0x1017 writable; 0x1000, 0x1001 readable) and one TPDO1 per SYNC with the physics' sample
// (hal/can/pdo.hpp wire format). Pure: frames out through the caller's queue.
#include <array>
#include <cstdint>

#include "sim/can_emulator/node_comm.hpp"

namespace sim::canemu {

enum class SensorKind : uint8_t { kForceTorque, kImu };

class EmulatedSensorNode {
 public:
  void configure(SensorKind kind, uint8_t node_id, FrameQueue& out);
  void on_nmt(hal::can::NmtCommand command, FrameQueue& out);
  void on_sdo_request(const CanFrame& frame, FrameQueue& out) {
    serve_sdo(*this, comm_, frame, out);
  }
  void on_master_heartbeat() { comm_.cycles_since_master_heartbeat = 0; }
  // TPDO1 (operational only). `valid` false: the status bit is clear (e.g. a physics fault).
  void send_ft(uint8_t counter, bool valid, const std::array<double, 3>& force_N,
               const std::array<double, 3>& torque_Nm, FrameQueue& out);
  void send_imu(uint8_t counter, bool valid, const std::array<double, 4>& orientation_wxyz,
                const std::array<double, 3>& angular_velocity_radps,
                const std::array<double, 3>& specific_force_mps2, FrameQueue& out);
  void send_heartbeat_if_due(int64_t cycle, FrameQueue& out) {
    if (heartbeat_due(comm_, cycle)) push_heartbeat(comm_, out);
  }
  void kill() { comm_.killed = true; }

  [[nodiscard]] uint32_t sdo_upload(uint16_t index, uint8_t subindex, uint32_t& value,
                                    ObjectType& type);
  [[nodiscard]] uint32_t sdo_download(uint16_t index, uint8_t subindex, uint32_t raw, uint8_t size);

  [[nodiscard]] SensorKind kind() const { return kind_; }
  [[nodiscard]] uint8_t node_id() const { return comm_.node_id; }
  [[nodiscard]] const NodeComm& comm() const { return comm_; }
  // Samples whose values did not fit the wire (clipped / sent invalid).
  [[nodiscard]] int64_t conversion_failures() const { return conversion_failures_; }

 private:
  SensorKind kind_ = SensorKind::kForceTorque;
  NodeComm comm_;
  int64_t conversion_failures_ = 0;
};

}  // namespace sim::canemu
