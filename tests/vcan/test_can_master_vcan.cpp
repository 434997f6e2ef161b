// The CAN master (hal::can::CanRobotHal) on real SocketCAN vcan buses (run through
// toolchain/vcan-uml.sh), against a scripted node set: a thread of this test that plays every
// node of the HRP-4 layout with the protocol library (boot-up, SDO answers, the CiA 402 state
// machine driven by the controlwords, one TPDO1 per SYNC, heartbeats every 20 cycles) and
// misbehaves on request. Oracles: what the scripted nodes sent and received (targets in counts
// recomputed here with llround(rad * 2^18 / 2 pi)), the spec's fault table, and the lifecycle.
#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "alloc_counter.hpp"
#include "hal/can/batch_io.hpp"
#include "hal/can/bus_layout.hpp"
#include "hal/can/can_robot_hal.hpp"
#include "hal/can/canopen.hpp"
#include "hal/can/cia402.hpp"
#include "hal/can/pdo.hpp"
#include "hal/can/socketcan_bus.hpp"
#include "test_can_master_util.hpp"
#include "vcan_interfaces.hpp"

namespace hal::can {
namespace {

constexpr double kRadPerCount = 6.283185307179586476925 / 262144.0;
constexpr int64_t kPeriod = 5'000'000;

const std::array<std::string, 4>& ifaces() {
  static const auto names = vcan_test::interface_names();
  return names;
}

enum class Misbehave : uint8_t {
  kNone,
  kDrop,             // no TPDO1 this cycle
  kLate,             // the TPDO1 carries the previous counter
  kDuplicate,        // the TPDO1 twice
  kCorrupt,          // 12 bytes instead of 16
  kOutOfRange,       // position far beyond the joint's limits
  kStop,             // from now on: nothing (no PDO, no heartbeat)
  kStopHeartbeat,    // from now on: PDOs, but no heartbeat
  kEmcy,             // EMCY 0x2310 and the drive goes to Fault
  kStatuswordFault,  // the drive goes to Fault, no EMCY
};

struct RpdoRecord {
  uint64_t count = 0;
  DriveRpdo1 pdo{};
};

// Initial position of a node's joint (counts): distinct per node, inside +-1 rad.
int32_t initial_counts(int bus, int node) { return (bus * 16 + node) * 300 - 9000; }
int32_t velocity_counts(int node, int k) { return 100 * node + k; }
int16_t torque_per_mille(int node, int k) { return static_cast<int16_t>(10 * node + k % 7); }
std::array<double, 3> ft_force(int bus, int k) { return {1.0 + bus, -2.0, 300.0 + 0.001 * k}; }
std::array<double, 3> ft_torque(int bus, int k) { return {0.5, -0.25 * bus, 0.0001 * k}; }
double imu_angle(int k) { return 0.001 * k; }

class ScriptedNodes {
 public:
  struct Node {
    NodeKind kind = NodeKind::kDrive;
    uint8_t bus = 0;
    uint8_t id = 0;
    NmtState nmt = NmtState::kPreOperational;
    Cia402Drive drive{};
    int32_t position = 0;
    DriveRpdo1 latched{};
    bool has_latched = false;
    bool stopped = false;
    bool no_heartbeat = false;
    uint64_t missed_commands = 0;
  };

  ScriptedNodes() {
    for (const NodeEntry& e : bus_layout()) {
      Node n;
      n.kind = e.kind;
      n.bus = e.bus;
      n.id = e.node_id;
      n.position = initial_counts(e.bus, e.node_id);
      (void)on_initialisation_complete(n.drive);
      nodes_.push_back(n);
    }
  }
  ~ScriptedNodes() { stop(); }

  bool start() {
    for (int b = 0; b < 4; ++b) {
      BusConfig c;
      c.error_mask = 0;
      if (bus_[b].open(ifaces()[b].c_str(), c) != CanStatus::kOk) return false;
    }
    running_ = true;
    thread_ = std::thread([this] { run(); });
    return true;
  }
  void stop() {
    running_ = false;
    if (thread_.joinable()) thread_.join();
  }

  // Knobs (set between master cycles).
  void set_missing(int bus, int node) {
    std::lock_guard<std::mutex> l(m_);
    missing_bus_ = bus;
    missing_node_ = node;
  }
  void set_sdo_abort(int bus, int node, uint16_t index, uint32_t code) {
    std::lock_guard<std::mutex> l(m_);
    abort_bus_ = bus;
    abort_node_ = node;
    abort_index_ = index;
    abort_code_ = code;
  }
  void misbehave(Misbehave what, int bus, int node) {
    std::lock_guard<std::mutex> l(m_);
    what_ = what;
    what_bus_ = bus;
    what_node_ = node;
  }
  // The drive ignores every controlword (it never leaves Switch on disabled).
  void set_deaf(int bus, int node) {
    std::lock_guard<std::mutex> l(m_);
    deaf_bus_ = bus;
    deaf_node_ = node;
  }
  uint64_t master_heartbeats(int bus) {
    std::lock_guard<std::mutex> l(m_);
    return master_heartbeats_[bus];
  }
  RpdoRecord last_rpdo(int bus, int node) {
    std::lock_guard<std::mutex> l(m_);
    return rpdo_[bus][node];
  }
  uint64_t sdo_writes(int bus, int node) {
    std::lock_guard<std::mutex> l(m_);
    return sdo_count_[bus][node];
  }
  uint32_t sdo_value(int bus, int node, uint16_t index, uint8_t sub) {
    std::lock_guard<std::mutex> l(m_);
    for (const auto& w : sdo_log_) {
      if (w.bus == bus && w.node == node && w.index == index && w.sub == sub) return w.value;
    }
    return 0xDEADBEEF;
  }
  int cycles() const { return cycles_.load(); }
  Cia402State drive_state(int bus, int node) {
    std::lock_guard<std::mutex> l(m_);
    for (Node& n : nodes_) {
      if (n.bus == bus && n.id == node) return n.drive.state;
    }
    return Cia402State::kNotReadyToSwitchOn;
  }

 private:
  struct SdoWrite {
    int bus;
    int node;
    uint16_t index;
    uint8_t sub;
    uint32_t value;
  };

  Node* find(int bus, int id) {
    for (Node& n : nodes_) {
      if (n.bus == bus && n.id == id) return &n;
    }
    return nullptr;
  }

  void out(int bus, const CanFrame& f) { tx_[bus].push_back(f); }

  void flush() {
    for (int b = 0; b < 4; ++b) {
      if (tx_[b].empty()) continue;
      (void)io_.send(bus_[b].fd(), tx_[b].data(), static_cast<int>(tx_[b].size()));
      tx_[b].clear();
    }
  }

  void run() {
    SocketCanBus* buses[4] = {&bus_[0], &bus_[1], &bus_[2], &bus_[3]};
    std::array<CanFrame, BatchIo::kMaxBatch> rx{};
    while (running_) {
      bool ready[4] = {};
      if (wait_any_readable(buses, 4, 20'000'000, ready) != CanStatus::kOk) continue;
      for (int b = 0; b < 4; ++b) {
        if (!ready[b]) continue;
        bool drained = false;
        while (!drained) {
          const int n = io_.receive(bus_[b].fd(), rx.data(), BatchIo::kMaxBatch, 0, drained);
          if (n <= 0) break;
          std::lock_guard<std::mutex> l(m_);
          for (int i = 0; i < n; ++i) handle(b, rx[i]);
        }
      }
      flush();
    }
  }

  void handle(int bus, const CanFrame& f) {
    if (f.is_error()) return;
    const CobIdClass c = classify_cob_id(f.id);
    if (c.kind == CobIdKind::kHeartbeat && c.node_id == kMasterNodeId) {
      Heartbeat h;
      if (decode_heartbeat(f, h) == ProtocolStatus::kOk && h.state == NmtState::kOperational)
        ++master_heartbeats_[bus];
      return;
    }
    if (c.kind == CobIdKind::kNmt) {
      NmtMessage m;
      if (decode_nmt(f, m) != ProtocolStatus::kOk) return;
      for (Node& n : nodes_) {
        if (n.bus != bus || !nmt_addresses(m, n.id)) continue;
        if (bus == missing_bus_ && n.id == missing_node_) continue;
        n.nmt = nmt_state_after(n.nmt, m.command);
        if (m.command == NmtCommand::kResetCommunication || m.command == NmtCommand::kResetNode) {
          CanFrame h;
          (void)encode_heartbeat(Heartbeat{n.id, NmtState::kBootUp}, h);
          out(bus, h);
          n.nmt = NmtState::kPreOperational;
        }
      }
    } else if (c.kind == CobIdKind::kSdoRx) {
      Node* n = find(bus, c.node_id);
      if (n == nullptr || (bus == missing_bus_ && c.node_id == missing_node_)) return;
      SdoRequest q;
      if (decode_sdo_request(f, q) != ProtocolStatus::kOk) return;
      SdoResponse r;
      r.node_id = n->id;
      r.index = q.index;
      r.subindex = q.subindex;
      if (bus == abort_bus_ && n->id == abort_node_ && q.index == abort_index_) {
        r.kind = SdoResponseKind::kAbort;
        r.abort_code = abort_code_;
      } else {
        r.kind = SdoResponseKind::kDownloadConfirmed;
        sdo_log_.push_back({bus, n->id, q.index, q.subindex, q.value});
        ++sdo_count_[bus][n->id];
      }
      CanFrame a;
      (void)encode_sdo_response(r, a);
      out(bus, a);
    } else if (c.kind == CobIdKind::kRpdo1) {
      Node* n = find(bus, c.node_id);
      DriveRpdo1 p;
      if (n == nullptr || decode_drive_rpdo1(f, n->id, DriveLimits{}, p) != ProtocolStatus::kOk)
        return;
      n->latched = p;
      n->has_latched = true;
      RpdoRecord& rec = rpdo_[bus][n->id];
      ++rec.count;
      rec.pdo = p;
    } else if (c.kind == CobIdKind::kSync) {
      uint8_t k = 0;
      if (decode_sync(f, k) != ProtocolStatus::kOk) return;
      sync_[bus] = k;
      if (sync_[0] == k && sync_[1] == k && sync_[2] == k && sync_[3] == k) respond(k);
    }
  }

  void respond(uint8_t k) {
    for (Node& n : nodes_) {
      if (n.nmt != NmtState::kOperational || n.stopped) continue;
      const bool me = n.bus == what_bus_ && n.id == what_node_;
      const Misbehave what = me ? what_ : Misbehave::kNone;
      if (what == Misbehave::kStop) {
        n.stopped = true;
        continue;
      }
      if (what == Misbehave::kStopHeartbeat) n.no_heartbeat = true;
      CanFrame f;
      if (n.kind == NodeKind::kDrive) {
        const bool fresh_cmd = n.has_latched && n.latched.sync_counter == k;
        if (!fresh_cmd) ++n.missed_commands;
        const bool deaf = n.bus == deaf_bus_ && n.id == deaf_node_;
        if (fresh_cmd && !deaf) (void)apply_controlword(n.drive, n.latched.controlword);
        if (what == Misbehave::kEmcy || what == Misbehave::kStatuswordFault) {
          (void)on_fault(n.drive);
          (void)on_fault_reaction_complete(n.drive);
          if (what == Misbehave::kEmcy) {
            Emcy e;
            e.node_id = n.id;
            e.error_code = kEmcyContinuousOverCurrent;
            e.error_register = kErrorRegisterGeneric | kErrorRegisterCurrent;
            (void)encode_emcy(e, f);
            out(n.bus, f);
          }
        }
        if (fresh_cmd && n.drive.state == Cia402State::kOperationEnabled)
          n.position = n.latched.target_position_counts;  // an ideal servo: exact echo
        DriveTpdo1 t;
        t.sync_counter = what == Misbehave::kLate ? (k == 1 ? uint8_t{240} : uint8_t(k - 1)) : k;
        StatuswordFlags fl;
        fl.follows_command = n.drive.state == Cia402State::kOperationEnabled;
        t.statusword = statusword_for(n.drive.state, fl);
        t.mode_display = kModeCyclicSynchronousPosition;
        t.position_actual_counts = what == Misbehave::kOutOfRange ? 200000 : n.position;
        t.velocity_actual_counts_per_s = velocity_counts(n.id, k);
        t.torque_actual_per_mille = torque_per_mille(n.id, k);
        (void)encode_drive_tpdo1(n.id, t, f);
      } else if (n.kind == NodeKind::kForceTorqueSensor) {
        FtTpdo1 t;
        t.sync_counter = what == Misbehave::kLate ? uint8_t(k - 1) : k;
        t.valid = true;
        (void)set_ft_si(ft_force(n.bus, k), ft_torque(n.bus, k), t);
        (void)encode_ft_tpdo1(t, f);
      } else {
        ImuTpdo1 t;
        t.sync_counter = what == Misbehave::kLate ? uint8_t(k - 1) : k;
        t.valid = true;
        const double a = imu_angle(k);
        (void)set_imu_si({std::cos(a), 0.0, 0.0, std::sin(a)}, {0.1, -0.2, 0.3}, {0.0, 0.0, 9.81},
                         t);
        (void)encode_imu_tpdo1(t, f);
      }
      if (what == Misbehave::kCorrupt) f.len = 12;
      if (what != Misbehave::kDrop) out(n.bus, f);
      if (what == Misbehave::kDuplicate) out(n.bus, f);
    }
    // One-shot misbehaviours end with their cycle; kStop / kStopHeartbeat are sticky per node.
    if (what_ != Misbehave::kNone) what_ = Misbehave::kNone;
    for (Node& n : nodes_) {
      if (n.nmt != NmtState::kOperational || n.stopped || n.no_heartbeat) continue;
      if ((cycle_index_ + n.id) % 20 != 0) continue;
      CanFrame h;
      (void)encode_heartbeat(Heartbeat{n.id, NmtState::kOperational}, h);
      out(n.bus, h);
    }
    ++cycle_index_;
    cycles_.store(cycle_index_);
  }

  std::vector<Node> nodes_;
  SocketCanBus bus_[4];
  BatchIo io_;
  std::array<std::vector<CanFrame>, 4> tx_;
  std::array<uint8_t, 4> sync_{};
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<int> cycles_{0};
  int cycle_index_ = 0;
  std::mutex m_;
  int missing_bus_ = -1, missing_node_ = -1;
  int abort_bus_ = -1, abort_node_ = -1;
  int deaf_bus_ = -1, deaf_node_ = -1;
  std::array<uint64_t, 4> master_heartbeats_{};
  uint16_t abort_index_ = 0;
  uint32_t abort_code_ = 0;
  Misbehave what_ = Misbehave::kNone;
  int what_bus_ = -1, what_node_ = -1;
  RpdoRecord rpdo_[4][128]{};
  uint64_t sdo_count_[4][128]{};
  std::vector<SdoWrite> sdo_log_;
};

CanMasterConfig test_master_config() {
  CanMasterConfig c = can_master_test::master_config();
  for (int b = 0; b < 4; ++b) c.interfaces[b] = ifaces()[b].c_str();
  c.boot_timeout_ns = 1'000'000'000;
  c.sdo_timeout_ns = 300'000'000;
  c.lockstep_timeout_ns = 500'000'000;
  return c;
}

int controller_index(const HalConfig& cfg, const char* name) {
  for (int i = 0; i < cfg.joint_count; ++i) {
    if (std::strcmp(cfg.joint_names[i], name) == 0) return i;
  }
  return -1;
}

struct Rig {
  ScriptedNodes nodes;
  CanRobotHal hal{test_master_config()};
  HalConfig cfg = can_master_test::hal_config_all_joints_reversed();
  int64_t next_deadline() const { return hal.now_ns() + kPeriod; }
};

void bring_up(Rig& rig) {
  ASSERT_TRUE(rig.nodes.start()) << "cannot open " << ifaces()[0];
  const HalStatus c = rig.hal.configure(rig.cfg);
  ASSERT_EQ(c, HalStatus::kOk) << to_string(rig.hal.configure_error().step) << " bus "
                               << rig.hal.configure_error().bus << " node "
                               << int(rig.hal.configure_error().node_id);
  ASSERT_EQ(rig.hal.state(), LifecycleState::kInactive);
  ASSERT_EQ(rig.hal.activate(), HalStatus::kOk) << to_string(rig.hal.fault().reason);
  ASSERT_EQ(rig.hal.state(), LifecycleState::kActive);
}

TEST(CanMasterVcan, ConfigureActivateAndHundredLockStepCycles) {
  Rig rig;
  bring_up(rig);
  if (HasFatalFailure()) return;
  ScriptedNodes& nodes = rig.nodes;
  CanRobotHal& hal = rig.hal;
  const HalConfig& cfg = rig.cfg;

  // Configuration reached every node: 11 downloads per drive, 1 per sensor, spec values.
  EXPECT_EQ(nodes.sdo_writes(0, 4), 11u);
  EXPECT_EQ(nodes.sdo_writes(3, kImuNodeId), 1u);
  EXPECT_EQ(nodes.sdo_writes(1, kFtSensorNodeId), 1u);
  EXPECT_EQ(nodes.sdo_value(2, 3, 0x6076, 0), 50000u);
  EXPECT_EQ(nodes.sdo_value(2, 3, 0x607D, 1), static_cast<uint32_t>(-41722));
  EXPECT_EQ(nodes.sdo_value(2, 3, 0x607D, 2), 54238u);
  EXPECT_EQ(nodes.sdo_value(2, 3, 0x1016, 1), 0x007F00FAu);
  EXPECT_EQ(nodes.sdo_value(2, 3, 0x6060, 0), 8u);
  EXPECT_EQ(nodes.sdo_value(2, 3, 0x605A, 0), 6u);
  EXPECT_EQ(nodes.sdo_value(2, 3, 0x60C2, 1), 5u);  // the HAL period, 5 ms
  EXPECT_EQ(nodes.sdo_value(2, 3, 0x60C2, 2), 0xFDu);
  EXPECT_EQ(nodes.sdo_value(2, 3, 0x1019, 0), 240u);
  // Activation took shutdown, switch on, enable (and the first cycle to learn positions).
  EXPECT_LE(hal.stats().cycles, 6u);
  EXPECT_EQ(nodes.drive_state(3, 11), Cia402State::kOperationEnabled);

  // After activation the readings are the drives' positions; the targets equal them.
  Readings r;
  ASSERT_EQ(hal.read(r), HalStatus::kOk);
  ASSERT_EQ(r.joints.count, cfg.joint_count);
  std::array<int, kMaxJoints> bus_of{}, node_of{};
  for (int i = 0; i < cfg.joint_count; ++i) {
    NodeEntry e;
    ASSERT_EQ(find_node(cfg.joint_names[i], e), ProtocolStatus::kOk);
    bus_of[i] = e.bus;
    node_of[i] = e.node_id;
    EXPECT_DOUBLE_EQ(r.joints.position_rad[i], initial_counts(e.bus, e.node_id) * kRadPerCount);
  }

  constexpr int kCycles = 100;
  std::vector<Commands> sent(kCycles);
  std::vector<Readings> got(kCycles);
  std::vector<uint8_t> counters(kCycles);
  std::vector<int64_t> nows(kCycles);
  std::vector<std::array<RpdoRecord, kMaxJoints>> rx(kCycles);
  std::array<HalStatus, 3 * kCycles> st{};
  for (int c = 0; c < kCycles; ++c) {
    Commands& cmd = sent[c];
    cmd.count = cfg.joint_count;
    for (int i = 0; i < cfg.joint_count; ++i) {
      cmd.position_rad[i] =
          initial_counts(bus_of[i], node_of[i]) * kRadPerCount + 0.3 * std::sin(0.05 * c + 0.1 * i);
    }
  }
  size_t allocations = 0;
  {
    balance::test::AllocationGuard guard;
    for (int c = 0; c < kCycles; ++c) {
      st[3 * c] = hal.write(sent[c]);
      st[3 * c + 1] = hal.wait_for_tick(hal.now_ns() + kPeriod);
      st[3 * c + 2] = hal.read(got[c]);
      counters[c] = hal.sync_counter();
      nows[c] = hal.now_ns();
      {
        balance::test::AllocationPause pause;  // the scripted nodes' side (mutex) is the test's
        for (int i = 0; i < cfg.joint_count; ++i) rx[c][i] = nodes.last_rpdo(bus_of[i], node_of[i]);
      }
    }
    allocations = guard.count();
    guard.release();
    EXPECT_EQ(allocations, 0u) << guard.report();
  }
  for (int c = 0; c < kCycles; ++c) {
    ASSERT_EQ(st[3 * c], HalStatus::kOk) << c;
    ASSERT_EQ(st[3 * c + 1], HalStatus::kOk) << c << " " << to_string(hal.fault().reason);
    ASSERT_EQ(st[3 * c + 2], HalStatus::kOk) << c;
    const Readings& g = got[c];
    const int k = counters[c];
    EXPECT_EQ(g.joints.stamp_ns, nows[c]);
    EXPECT_EQ(g.time_ns, nows[c]);
    for (int i = 0; i < cfg.joint_count; ++i) {
      const int32_t want =
          static_cast<int32_t>(std::llround(sent[c].position_rad[i] / kRadPerCount));
      EXPECT_EQ(rx[c][i].pdo.sync_counter, k);
      EXPECT_EQ(rx[c][i].pdo.controlword, 0x000F);
      EXPECT_EQ(rx[c][i].pdo.mode, 8);
      EXPECT_EQ(rx[c][i].pdo.target_position_counts, want) << c << " " << i;
      // The drive echoes its target: the reading is the command rounded to a count.
      EXPECT_DOUBLE_EQ(g.joints.position_rad[i], want * kRadPerCount) << c << " " << i;
      EXPECT_DOUBLE_EQ(g.joints.velocity_radps[i], velocity_counts(node_of[i], k) * kRadPerCount);
      EXPECT_DOUBLE_EQ(g.joints.torque_Nm[i], torque_per_mille(node_of[i], k) * 0.05);
    }
    for (int s = 0; s < 4; ++s) {
      ASSERT_TRUE(g.force_torque[s].valid);
      EXPECT_EQ(g.force_torque[s].stamp_ns, nows[c]);
      const auto f = ft_force(s, k);
      const auto t = ft_torque(s, k);
      for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(g.force_torque[s].force_N[a], f[a], 0.5e-3);  // mN quantisation
        EXPECT_NEAR(g.force_torque[s].torque_Nm[a], t[a], 0.5e-4);
      }
    }
    ASSERT_TRUE(g.imu.valid);
    EXPECT_NEAR(g.imu.orientation.w(), std::cos(imu_angle(k)), 1e-8);
    EXPECT_NEAR(g.imu.orientation.z(), std::sin(imu_angle(k)), 1e-8);
    EXPECT_NEAR(g.imu.linear_acceleration_mps2.z(), 9.81, 1e-5);
    EXPECT_NEAR(g.imu.angular_velocity_radps.y(), -0.2, 1e-6);
  }
  EXPECT_EQ(hal.feedback_counters().lost, 0u);
  EXPECT_EQ(hal.feedback_counters().late, 0u);
  EXPECT_EQ(hal.feedback_counters().duplicate, 0u);
  const CanMasterStats& s = hal.stats();
  std::printf(
      "cycles %llu, syscalls per cycle: last %d max %d mean %.1f; wall per cycle: last %.3f "
      "ms max %.3f ms\n",
      static_cast<unsigned long long>(s.cycles), s.syscalls_last_cycle, s.syscalls_max_cycle,
      static_cast<double>(s.syscalls_total) / static_cast<double>(s.cycles),
      static_cast<double>(s.cycle_wall_ns_last) * 1e-6,
      static_cast<double>(s.cycle_wall_ns_max) * 1e-6);
  // The master's heartbeat: at NMT start, then every 100 ms of its clock (20 cycles): cycle j
  // (from 1) starts at (j - 1) x 5 ms.
  for (int b = 0; b < 4; ++b) EXPECT_EQ(nodes.master_heartbeats(b), 1 + (s.cycles - 1) / 20) << b;
  // Deactivate: disable operation (0x07) with the last target held.
  ASSERT_EQ(hal.deactivate(), HalStatus::kOk);
  ASSERT_EQ(hal.wait_for_tick(hal.now_ns() + kPeriod), HalStatus::kOk);
  const RpdoRecord hold = nodes.last_rpdo(0, 1);
  EXPECT_EQ(hold.pdo.controlword, 0x0007);
  EXPECT_EQ(hold.pdo.target_position_counts,
            std::llround(sent[kCycles - 1].position_rad[controller_index(cfg, "R_HIP_Y")] /
                         kRadPerCount));
  hal.finalize();
}

// A misbehaviour of one node: the fault names the node's device / index and reason within
// `max_cycles`; the readings of that cycle are not returned; then quick stop every cycle.
struct FaultCase {
  const char* name;
  Misbehave what;
  int bus;
  int node;
  Device device;
  FaultReason reason;
  int max_cycles;
};

void PrintTo(const FaultCase& c, std::ostream* os) { *os << c.name; }

class NodeFault : public ::testing::TestWithParam<FaultCase> {};

TEST_P(NodeFault, IsDetectedNamedAndFollowedByQuickStop) {
  const FaultCase& fc = GetParam();
  Rig rig;
  bring_up(rig);
  if (HasFatalFailure()) return;
  CanRobotHal& hal = rig.hal;
  Readings r;
  for (int c = 0; c < 3; ++c) {
    ASSERT_EQ(hal.wait_for_tick(rig.next_deadline()), HalStatus::kOk);
    ASSERT_EQ(hal.read(r), HalStatus::kOk);
  }
  const Readings before = r;
  const RpdoRecord good = rig.nodes.last_rpdo(2, 5);
  rig.nodes.misbehave(fc.what, fc.bus, fc.node);
  int cycles = 0;
  HalStatus s = HalStatus::kOk;
  while (s == HalStatus::kOk && cycles < fc.max_cycles) {
    s = hal.wait_for_tick(rig.next_deadline());
    ++cycles;
  }
  ASSERT_EQ(s, HalStatus::kFault) << "after " << cycles << " cycles";
  EXPECT_EQ(hal.state(), LifecycleState::kFault);
  const Fault f = hal.fault();
  EXPECT_EQ(f.device, fc.device) << to_string(f.device);
  EXPECT_EQ(f.reason, fc.reason) << to_string(f.reason);
  if (fc.device == Device::kJoint) {
    NodeEntry e;
    ASSERT_EQ(find_node(fc.bus, static_cast<uint8_t>(fc.node), e), ProtocolStatus::kOk);
    EXPECT_EQ(f.index, controller_index(rig.cfg, std::string(e.name).c_str()));
  } else if (fc.device == Device::kForceSensor) {
    EXPECT_EQ(f.index, fc.bus);  // the FT sensor of bus b is HAL sensor b in this layout
  }
  EXPECT_EQ(hal.fault_location().bus, fc.bus);
  EXPECT_EQ(hal.fault_location().node_id, fc.node);
  EXPECT_EQ(f.time_ns, hal.now_ns());
  if (fc.what == Misbehave::kEmcy) {
    EXPECT_EQ(f.detail, kEmcyContinuousOverCurrent);
  }
  // Nothing stale as fresh: read() refuses and leaves the readings alone.
  Readings after = before;
  EXPECT_EQ(hal.read(after), HalStatus::kFault);
  EXPECT_EQ(after.joints.stamp_ns, before.joints.stamp_ns);
  // Quick stop with the last good targets, SYNC still running.
  EXPECT_EQ(hal.wait_for_tick(rig.next_deadline()), HalStatus::kFault);
  EXPECT_EQ(hal.wait_for_tick(rig.next_deadline()), HalStatus::kFault);
  const RpdoRecord qs = rig.nodes.last_rpdo(2, 5);
  EXPECT_EQ(qs.pdo.controlword, kControlwordQuickStop);
  EXPECT_EQ(qs.pdo.sync_counter, hal.sync_counter());
  EXPECT_EQ(qs.pdo.target_position_counts, good.pdo.target_position_counts);
  EXPECT_EQ(hal.fault().reason, fc.reason);  // the first fault is kept
}

INSTANTIATE_TEST_SUITE_P(
    Faults, NodeFault,
    ::testing::Values(
        FaultCase{"lost", Misbehave::kDrop, 2, 5, Device::kJoint, FaultReason::kFeedbackLost, 1},
        FaultCase{"late", Misbehave::kLate, 1, 3, Device::kJoint, FaultReason::kFeedbackLate, 1},
        FaultCase{"duplicate", Misbehave::kDuplicate, 0, 2, Device::kJoint, FaultReason::kDuplicate,
                  1},
        FaultCase{"corrupt", Misbehave::kCorrupt, 3, 7, Device::kJoint, FaultReason::kCorruptFrame,
                  1},
        FaultCase{"out_of_range", Misbehave::kOutOfRange, 2, 9, Device::kJoint,
                  FaultReason::kOutOfRange, 1},
        FaultCase{"ft_lost", Misbehave::kDrop, 1, kFtSensorNodeId, Device::kForceSensor,
                  FaultReason::kFeedbackLost, 1},
        FaultCase{"imu_late", Misbehave::kLate, 3, kImuNodeId, Device::kImu,
                  FaultReason::kFeedbackLate, 1},
        FaultCase{"node_stops", Misbehave::kStop, 0, 6, Device::kJoint, FaultReason::kFeedbackLost,
                  1},
        FaultCase{"emcy", Misbehave::kEmcy, 2, 4, Device::kJoint, FaultReason::kDriveFault, 1},
        FaultCase{"statusword_fault", Misbehave::kStatuswordFault, 3, 2, Device::kJoint,
                  FaultReason::kDriveFault, 1},
        // Heartbeats every 20 cycles, consumer time 250 ms = 50 cycles: lost by cycle 20 + 51.
        FaultCase{"heartbeat_stops", Misbehave::kStopHeartbeat, 1, 5, Device::kJoint,
                  FaultReason::kHeartbeatLost, 71}),
    [](const ::testing::TestParamInfo<FaultCase>& i) { return std::string(i.param.name); });

TEST(CanMasterVcan, StoppedNodeIsFeedbackLostAtOnceAndHeartbeatLostAfterTheConsumerTime) {
  Rig rig;
  bring_up(rig);
  if (HasFatalFailure()) return;
  CanRobotHal& hal = rig.hal;
  for (int c = 0; c < 3; ++c) ASSERT_EQ(hal.wait_for_tick(rig.next_deadline()), HalStatus::kOk);
  rig.nodes.misbehave(Misbehave::kStop, 2, 8);
  EXPECT_EQ(hal.wait_for_tick(rig.next_deadline()), HalStatus::kFault);
  EXPECT_EQ(hal.fault().reason, FaultReason::kFeedbackLost);
  // Its last heartbeat is at most 20 cycles old: not lost for 30 more cycles, lost by 71.
  int lost_after = -1;
  for (int c = 1; c <= 75 && lost_after < 0; ++c) {
    (void)hal.wait_for_tick(rig.next_deadline());
    if (hal.heartbeat_lost(2, 8)) lost_after = c;
    EXPECT_FALSE(hal.heartbeat_lost(2, 7)) << c;
  }
  EXPECT_GT(lost_after, 30);
  EXPECT_LE(lost_after, 71);
}

// Error frames (as a controller raises them; on vcan the test writes them raw).
void inject_error_frame(int bus, uint32_t can_id, uint8_t data1) {
  SocketCanBus tx;
  ASSERT_EQ(tx.open(ifaces()[bus].c_str()), CanStatus::kOk);
  can_frame e{};
  e.can_id = can_id;
  e.len = 8;
  e.data[1] = data1;
  if (::write(tx.fd(), &e, sizeof e) != static_cast<ssize_t>(sizeof e)) {
    GTEST_SKIP() << "this kernel does not loop back error frames written by a socket";
  }
}

TEST(CanMasterVcan, BusOffAndErrorPassiveFramesFaultTheBus) {
  struct Case {
    uint32_t id;
    uint8_t data1;
    FaultReason reason;
    int bus;
  };
  for (const Case& c :
       {Case{CAN_ERR_FLAG | CAN_ERR_BUSOFF, 0, FaultReason::kBusOff, 1},
        Case{CAN_ERR_FLAG | CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE, FaultReason::kBusError, 3}}) {
    Rig rig;
    bring_up(rig);
    if (HasFatalFailure()) return;
    ASSERT_EQ(rig.hal.wait_for_tick(rig.next_deadline()), HalStatus::kOk);
    inject_error_frame(c.bus, c.id, c.data1);
    if (IsSkipped()) return;
    EXPECT_EQ(rig.hal.wait_for_tick(rig.next_deadline()), HalStatus::kFault);
    EXPECT_EQ(rig.hal.fault().device, Device::kBus);
    EXPECT_EQ(rig.hal.fault().index, c.bus);
    EXPECT_EQ(rig.hal.fault().reason, c.reason);
  }
}

TEST(CanMasterVcan, MissingNodeAtBootFailsConfigureNamingBusAndNode) {
  ScriptedNodes nodes;
  nodes.set_missing(2, 6);  // R_ELBOW_P
  ASSERT_TRUE(nodes.start());
  CanRobotHal hal(test_master_config());
  const HalConfig cfg = can_master_test::hal_config_all_joints_reversed();
  EXPECT_EQ(hal.configure(cfg), HalStatus::kFault);
  EXPECT_EQ(hal.state(), LifecycleState::kUnconfigured);
  EXPECT_EQ(hal.configure_error().step, ConfigureStep::kBootUp);
  EXPECT_EQ(hal.configure_error().bus, 2);
  EXPECT_EQ(hal.configure_error().node_id, 6);
  EXPECT_EQ(hal.fault().device, Device::kJoint);
  EXPECT_EQ(hal.fault().index, controller_index(cfg, "R_ELBOW_P"));
  EXPECT_EQ(hal.fault().reason, FaultReason::kHeartbeatLost);
}

TEST(CanMasterVcan, SdoAbortFailsConfigureWithNodeObjectAndCode) {
  ScriptedNodes nodes;
  nodes.set_sdo_abort(0, 4, 0x607D, kSdoAbortValueTooHigh);  // R_KNEE_P's software limits
  ASSERT_TRUE(nodes.start());
  CanRobotHal hal(test_master_config());
  const HalConfig cfg = can_master_test::hal_config_all_joints_reversed();
  EXPECT_EQ(hal.configure(cfg), HalStatus::kFault);
  const ConfigureError& e = hal.configure_error();
  EXPECT_EQ(e.step, ConfigureStep::kSdo);
  EXPECT_EQ(e.bus, 0);
  EXPECT_EQ(e.node_id, 4);
  EXPECT_EQ(e.sdo_index, 0x607D);
  EXPECT_EQ(e.sdo_subindex, 1);
  EXPECT_EQ(e.sdo_outcome, SdoOutcome::kAborted);
  EXPECT_EQ(e.abort_code, kSdoAbortValueTooHigh);
  EXPECT_EQ(hal.fault().reason, FaultReason::kDriveFault);
  EXPECT_EQ(hal.fault().index, controller_index(cfg, "R_KNEE_P"));
  EXPECT_EQ(hal.fault().detail, kSdoAbortValueTooHigh);
  // The downloads before the abort were answered, none after it was sent.
  EXPECT_EQ(nodes.sdo_writes(0, 4), 1u);  // 0x6076 only
  EXPECT_EQ(nodes.sdo_writes(0, 5), 0u);
}

TEST(CanMasterVcan, InactiveCyclesMonitorWithoutCommandingAndActivationTimesOutOnADeafDrive) {
  Rig rig;
  rig.nodes.set_deaf(1, 4);  // L_KNEE_P
  ASSERT_TRUE(rig.nodes.start());
  CanRobotHal& hal = rig.hal;
  ASSERT_EQ(hal.configure(rig.cfg), HalStatus::kOk);
  Readings r;
  ASSERT_EQ(hal.read(r), HalStatus::kOk);
  EXPECT_EQ(r.joints.count, 0);  // no cycle yet: nothing to report
  EXPECT_FALSE(r.imu.valid);
  // Inactive cycles: SYNC only (no RPDO before activation), feedback monitored.
  ASSERT_EQ(hal.wait_for_tick(rig.next_deadline()), HalStatus::kOk);
  ASSERT_EQ(hal.read(r), HalStatus::kOk);
  ASSERT_EQ(r.joints.count, rig.cfg.joint_count);
  const int knee = controller_index(rig.cfg, "L_KNEE_P");
  EXPECT_DOUBLE_EQ(r.joints.position_rad[knee], initial_counts(1, 4) * kRadPerCount);
  EXPECT_EQ(r.joints.stamp_ns, kPeriod);
  EXPECT_EQ(rig.nodes.last_rpdo(1, 4).count, 0u);
  // Activation: every other drive enables, this one never: a fault naming it after the bound.
  const uint64_t before = hal.stats().cycles;
  EXPECT_EQ(hal.activate(), HalStatus::kFault);
  EXPECT_EQ(hal.stats().cycles - before, 20u);
  EXPECT_EQ(hal.fault().device, Device::kJoint);
  EXPECT_EQ(hal.fault().index, knee);
  EXPECT_EQ(hal.fault().reason, FaultReason::kDriveFault);
  EXPECT_EQ(statusword_state(static_cast<uint16_t>(hal.fault().detail)),
            Cia402State::kSwitchOnDisabled);
  EXPECT_EQ(rig.nodes.drive_state(1, 3), Cia402State::kOperationEnabled);
}

TEST(CanMasterVcan, ClearFaultOnceTheCauseIsGoneThenActivateAgain) {
  Rig rig;
  bring_up(rig);
  if (HasFatalFailure()) return;
  CanRobotHal& hal = rig.hal;
  ASSERT_EQ(hal.wait_for_tick(rig.next_deadline()), HalStatus::kOk);
  rig.nodes.misbehave(Misbehave::kDrop, 3, 9);
  ASSERT_EQ(hal.wait_for_tick(rig.next_deadline()), HalStatus::kFault);
  EXPECT_EQ(hal.clear_fault(), HalStatus::kFault);  // the last cycle had a lost frame
  ASSERT_EQ(hal.wait_for_tick(rig.next_deadline()), HalStatus::kFault);  // quick stop, all fresh
  EXPECT_EQ(rig.nodes.drive_state(3, 9), Cia402State::kQuickStopActive);
  ASSERT_EQ(hal.clear_fault(), HalStatus::kOk);
  EXPECT_EQ(hal.state(), LifecycleState::kInactive);
  EXPECT_EQ(hal.fault().reason, FaultReason::kNone);
  ASSERT_EQ(hal.activate(), HalStatus::kOk);
  EXPECT_EQ(rig.nodes.drive_state(3, 9), Cia402State::kOperationEnabled);
  Readings r;
  for (int c = 0; c < 5; ++c) {
    ASSERT_EQ(hal.wait_for_tick(rig.next_deadline()), HalStatus::kOk);
    ASSERT_EQ(hal.read(r), HalStatus::kOk);
  }
  EXPECT_EQ(rig.nodes.last_rpdo(3, 9).pdo.controlword, kControlwordEnableOperation);
}

TEST(CanMasterVcan, RealTimeModeSleepsToTheDeadlineThenDrains) {
  // A generous period: under User-Mode Linux a system call costs ~80 us, the scripted nodes
  // share the CPU and the host is shared; the point is the mode's sequence, not its latency.
  constexpr int64_t kRtPeriod = 100'000'000;
  CanMasterConfig master = test_master_config();
  master.mode = CycleMode::kRealTime;
  // The scripted nodes beat every 20 of their cycles (400 ms here): not what this test is about.
  master.heartbeat_consumer_ns = 10'000'000'000;
  master.realtime_overrun_wait_ns = 500'000'000;  // the scripted nodes under UML: a few ms
  ScriptedNodes nodes;
  ASSERT_TRUE(nodes.start());
  CanRobotHal hal(master);
  HalConfig cfg = can_master_test::hal_config_all_joints_reversed();
  cfg.period_ns = kRtPeriod;
  ASSERT_EQ(hal.configure(cfg), HalStatus::kOk);
  ASSERT_EQ(hal.activate(), HalStatus::kOk) << to_string(hal.fault().reason);
  Commands cmd;
  cmd.count = cfg.joint_count;
  Readings r;
  ASSERT_EQ(hal.read(r), HalStatus::kOk);
  for (int i = 0; i < cfg.joint_count; ++i) cmd.position_rad[i] = r.joints.position_rad[i];
  const int hip = controller_index(cfg, "R_HIP_P");
  int misses = 0;
  for (int c = 0; c < 10; ++c) {
    cmd.position_rad[hip] = r.joints.position_rad[hip] + 0.001;
    ASSERT_EQ(hal.write(cmd), HalStatus::kOk);
    const int64_t deadline = hal.now_ns() + kRtPeriod;
    // On a loaded shared host the sends themselves can overrun a deadline (UML: the node
    // thread runs on the same CPU): a miss is allowed, a fault is not.
    const HalStatus w = hal.wait_for_tick(deadline);
    ASSERT_TRUE(w == HalStatus::kOk || w == HalStatus::kDeadlineMiss)
        << c << " " << to_string(w) << " " << to_string(hal.fault().reason);
    misses += w == HalStatus::kDeadlineMiss ? 1 : 0;
    EXPECT_GE(hal.now_ns(), deadline);  // it slept to the deadline (or waited past it)
    ASSERT_EQ(hal.read(r), HalStatus::kOk);
    EXPECT_LE(r.joints.stamp_ns, hal.now_ns());  // sampled at SYNC
    EXPECT_DOUBLE_EQ(
        r.joints.position_rad[hip],
        static_cast<double>(std::llround(cmd.position_rad[hip] / kRadPerCount)) * kRadPerCount);
  }
  // A deadline already past: the cycle still runs (SYNC keeps going) and waits (bounded) for
  // its feedback: kDeadlineMiss, fresh readings, no fault.
  const uint8_t k = hal.sync_counter();
  EXPECT_EQ(hal.wait_for_tick(hal.now_ns() - 1), HalStatus::kDeadlineMiss);
  EXPECT_EQ(hal.state(), LifecycleState::kActive);
  EXPECT_EQ(hal.sync_counter(), next_sync_counter(k));
  EXPECT_EQ(hal.last_result(3, kImuNodeId), SlotResult::kFresh);
  std::printf("real time: %d of 10 deadlines missed\n", misses);
  std::printf(
      "real time: syscalls per cycle last %d max %d mean %.1f\n", hal.stats().syscalls_last_cycle,
      hal.stats().syscalls_max_cycle,
      static_cast<double>(hal.stats().syscalls_total) / static_cast<double>(hal.stats().cycles));
}

}  // namespace
}  // namespace hal::can
