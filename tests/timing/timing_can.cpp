// Instruction counts of the CAN master's per-cycle protocol work (hal/can, no socket): the
// write half (per drive: SI command -> RPDO1 fields -> frame, and the SYNC of each bus) and
// the read half (per node: decode its TPDO1, freshness bookkeeping, wire -> SI) of one cycle
// with every node of the bus layout (hal/can/bus_layout.hpp: the most frames a cycle carries),
// and each frame decoder alone; the read's worst case: a full receive batch on every bus. The
// syscalls (sendmmsg / recvmmsg) are kernel time: callgrind does not see them, and this kernel has
// no SocketCAN (tests/vcan runs the master on vcan).
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "callgrind_count.hpp"
#include "hal/can/batch_io.hpp"
#include "hal/can/bus_layout.hpp"
#include "hal/can/can_master_codec.hpp"
#include "hal/can/canopen.hpp"
#include "hal/can/cia402.hpp"
#include "hal/can/feedback_tracker.hpp"
#include "hal/can/pdo.hpp"

namespace {

using namespace hal::can;

struct Node {
  NodeEntry entry;
  DriveChannel channel;
  CanFrame feedback;  // what the node sends this cycle
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s can_cycle|can_decoders\n", argv[0]);
    return 2;
  }
  CanMasterConfig config;
  std::vector<Node> nodes;
  const uint8_t counter = 17;
  StatuswordFlags flags;
  const uint16_t enabled = statusword_for(Cia402State::kOperationEnabled, flags);
  int drives = 0, buses = 0;
  for (const NodeEntry& e : bus_layout()) {
    Node n{e, {}, {}};
    buses = std::max(buses, e.bus + 1);
    if (e.kind == NodeKind::kDrive) {
      const CanJointSpec spec{e.name, -1.0, 1.3, 5.0, 50.0};
      if (make_drive_channel(e.node_id, spec, config, n.channel) != ProtocolStatus::kOk) return 1;
      DriveTpdo1 fb;
      fb.sync_counter = counter;
      fb.statusword = enabled;
      fb.position_actual_counts = 1000 * drives + 12345;
      fb.velocity_actual_counts_per_s = -321 * drives;
      fb.torque_actual_per_mille = static_cast<int16_t>(10 * drives - 100);
      if (encode_drive_tpdo1(e.node_id, fb, n.feedback) != ProtocolStatus::kOk) return 1;
      ++drives;
    } else if (e.kind == NodeKind::kForceTorqueSensor) {
      FtTpdo1 fb;
      fb.sync_counter = counter;
      fb.valid = true;
      fb.force_mN = {1200, -3400, 190000};
      fb.torque_100uNm = {-5000, 7000, 300};
      if (encode_ft_tpdo1(fb, n.feedback) != ProtocolStatus::kOk) return 1;
    } else {
      ImuTpdo1 fb;
      fb.sync_counter = counter;
      fb.valid = true;
      fb.orientation_q30 = {1 << 30, 0, 0, 0};
      fb.angular_velocity_uradps = {100, -200, 300};
      fb.specific_force_10umps2 = {1000, -2000, 981000};
      if (encode_imu_tpdo1(fb, n.feedback) != ProtocolStatus::kOk) return 1;
    }
    nodes.push_back(n);
  }
  const int slots = static_cast<int>(nodes.size());
  std::vector<CanFrame> out(static_cast<std::size_t>(slots + buses));
  std::vector<double> q_rad(static_cast<std::size_t>(drives));
  for (int j = 0; j < drives; ++j) q_rad[static_cast<std::size_t>(j)] = 0.01 * j - 0.2;
  std::array<double, 64> position{}, velocity{}, torque{};
  FeedbackTracker tracker;
  tracker.reset(slots);
  int failures = 0;

  // The master's handling of one received frame of slot s: decode, freshness, wire -> SI.
  const FtSensorRange ft_range;
  const ImuRange imu_range;
  auto read_frame = [&](int s) {
    const Node& n = nodes[static_cast<std::size_t>(s)];
    if (n.entry.kind == NodeKind::kDrive) {
      DriveTpdo1 pdo;
      if (decode_drive_tpdo1(n.feedback, n.entry.node_id, n.channel.feedback_limits, pdo) !=
          ProtocolStatus::kOk) {
        ++failures;
        return;
      }
      if (tracker.on_decoded(s, pdo.sync_counter) && statusword_follows(pdo.statusword)) {
        const DriveFeedbackSi si = drive_feedback_si(pdo, n.channel.rated_torque_Nm);
        position[static_cast<std::size_t>(s)] = si.position_rad;
        velocity[static_cast<std::size_t>(s)] = si.velocity_radps;
        torque[static_cast<std::size_t>(s)] = si.torque_Nm;
      }
    } else if (n.entry.kind == NodeKind::kForceTorqueSensor) {
      FtTpdo1 pdo;
      if (decode_ft_tpdo1(n.feedback, ft_range, pdo) != ProtocolStatus::kOk) ++failures;
      (void)tracker.on_decoded(s, pdo.sync_counter);
    } else {
      ImuTpdo1 pdo;
      if (decode_imu_tpdo1(n.feedback, imu_range, pdo) != ProtocolStatus::kOk) ++failures;
      (void)tracker.on_decoded(s, pdo.sync_counter);
    }
  };

  if (std::strcmp(argv[1], "can_read_worst") == 0) {
    // Every bus delivers a full receive batch (BatchIo::kMaxBatch frames): its nodes' frames,
    // then repeats of them (duplicates, decoded and rejected by the freshness bookkeeping).
    std::vector<int> order;
    for (int b = 0; b < buses; ++b) {
      std::vector<int> on_bus;
      for (int s = 0; s < slots; ++s)
        if (nodes[static_cast<std::size_t>(s)].entry.bus == b) on_bus.push_back(s);
      for (int k = 0; k < BatchIo::kMaxBatch && !on_bus.empty(); ++k)
        order.push_back(on_bus[static_cast<std::size_t>(k) % on_bus.size()]);
    }
    timing::count("can_read_worst", [&] {
      tracker.begin_cycle(counter);
      for (const int s : order) read_frame(s);
    });
    timing::info("can_read_worst", "frames", static_cast<double>(order.size()));
    return failures == 0 && tracker.complete() ? 0 : 1;
  }
  if (std::strcmp(argv[1], "can_cycle") == 0) {
    timing::count("can_write_cycle", [&] {
      int f = 0, j = 0;
      for (int b = 0; b < buses; ++b)
        if (encode_sync(counter, out[static_cast<std::size_t>(f++)]) != ProtocolStatus::kOk)
          ++failures;
      for (const Node& n : nodes) {
        if (n.entry.kind != NodeKind::kDrive) continue;
        DriveRpdo1 pdo;
        if (command_to_wire(q_rad[static_cast<std::size_t>(j++)], 0.0, 0.0, false, false,
                            n.channel.rated_torque_Nm, pdo) != ProtocolStatus::kOk ||
            encode_drive_command(n.entry.node_id, counter, kControlwordEnableOperation, pdo,
                                 out[static_cast<std::size_t>(f++)]) != ProtocolStatus::kOk)
          ++failures;
      }
    });
    timing::count("can_read_cycle", [&] {
      tracker.begin_cycle(counter);
      for (int s = 0; s < slots; ++s) read_frame(s);
    });
    timing::info("can_write_cycle", "frames", drives + buses);
    timing::info("can_read_cycle", "frames", slots);
    timing::info("can_read_cycle", "complete", tracker.complete() ? 1 : 0);
    return failures == 0 && tracker.complete() ? 0 : 1;
  }
  if (std::strcmp(argv[1], "can_decoders") == 0) {
    bool drive_done = false;
    for (const Node& n : nodes) {
      if (n.entry.kind == NodeKind::kDrive && !drive_done) {
        drive_done = true;
        DriveTpdo1 pdo;
        timing::count("can_decode_drive_tpdo1", [&] {
          if (decode_drive_tpdo1(n.feedback, n.entry.node_id, n.channel.feedback_limits, pdo) !=
              ProtocolStatus::kOk)
            ++failures;
        });
      } else if (n.entry.kind == NodeKind::kForceTorqueSensor && n.entry.force_sensor_index == 0) {
        FtTpdo1 pdo;
        timing::count("can_decode_ft_tpdo1", [&] {
          if (decode_ft_tpdo1(n.feedback, FtSensorRange{}, pdo) != ProtocolStatus::kOk) ++failures;
        });
      } else if (n.entry.kind == NodeKind::kImu) {
        ImuTpdo1 pdo;
        timing::count("can_decode_imu_tpdo1", [&] {
          if (decode_imu_tpdo1(n.feedback, ImuRange{}, pdo) != ProtocolStatus::kOk) ++failures;
        });
      }
    }
    return failures == 0 ? 0 : 1;
  }
  std::fprintf(stderr, "unknown case %s\n", argv[1]);
  return 2;
}
