#include "sim/can_emulator/emulated_sensor_nodes.hpp"

#include "hal/can/pdo.hpp"

namespace sim::canemu {

namespace hc = hal::can;

void EmulatedSensorNode::configure(SensorKind kind, uint8_t node_id, FrameQueue& out) {
  kind_ = kind;
  comm_ = NodeComm{};
  comm_.node_id = node_id;
  conversion_failures_ = 0;
  comm_reset(comm_, out);
}

void EmulatedSensorNode::on_nmt(hc::NmtCommand command, FrameQueue& out) {
  if (command == hc::NmtCommand::kResetNode || command == hc::NmtCommand::kResetCommunication) {
    comm_reset(comm_, out);
    return;
  }
  comm_.state = hc::nmt_state_after(comm_.state, command);
}

void EmulatedSensorNode::send_ft(uint8_t counter, bool valid, const std::array<double, 3>& force_N,
                                 const std::array<double, 3>& torque_Nm, FrameQueue& out) {
  if (comm_.state != hc::NmtState::kOperational) return;
  hc::FtTpdo1 pdo;
  pdo.sync_counter = counter;
  pdo.valid = valid && hc::set_ft_si(force_N, torque_Nm, pdo) == hc::ProtocolStatus::kOk;
  if (valid && !pdo.valid) ++conversion_failures_;
  if (!pdo.valid) {
    pdo.force_mN = {};
    pdo.torque_100uNm = {};
  }
  CanFrame f;
  if (hc::encode_ft_tpdo1(pdo, f) == hc::ProtocolStatus::kOk) push(comm_, f, out);
}

void EmulatedSensorNode::send_imu(uint8_t counter, bool valid,
                                  const std::array<double, 4>& orientation_wxyz,
                                  const std::array<double, 3>& angular_velocity_radps,
                                  const std::array<double, 3>& specific_force_mps2,
                                  FrameQueue& out) {
  if (comm_.state != hc::NmtState::kOperational) return;
  hc::ImuTpdo1 pdo;
  pdo.sync_counter = counter;
  pdo.valid = valid && hc::set_imu_si(orientation_wxyz, angular_velocity_radps, specific_force_mps2,
                                      pdo) == hc::ProtocolStatus::kOk;
  if (valid && !pdo.valid) ++conversion_failures_;
  if (!pdo.valid) pdo = hc::ImuTpdo1{counter, false, {1 << 30, 0, 0, 0}, {}, {}};
  CanFrame f;
  if (hc::encode_imu_tpdo1(pdo, f) == hc::ProtocolStatus::kOk) push(comm_, f, out);
}

uint32_t EmulatedSensorNode::sdo_upload(uint16_t index, uint8_t subindex, uint32_t& value,
                                        ObjectType& type) {
  if (index == 0x1000) {
    if (subindex != 0) return hc::kSdoAbortNoSubindex;
    type = ObjectType::kU32;
    value = 0;  // no standard device profile
    return 0;
  }
  return comm_upload(comm_, index, subindex, value, type);
}

uint32_t EmulatedSensorNode::sdo_download(uint16_t index, uint8_t subindex, uint32_t raw,
                                          uint8_t size) {
  if (index == 0x1000) return subindex != 0 ? hc::kSdoAbortNoSubindex : hc::kSdoAbortReadOnly;
  return comm_download(comm_, index, subindex, raw, size);
}

}  // namespace sim::canemu
