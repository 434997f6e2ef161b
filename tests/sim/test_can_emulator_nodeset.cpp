// Tests of the emulated node set (sim::canemu::Emulator) with the real PhysicsWorld behind it,
// driven by a scripted master in the test (frames straight into on_frame(), no sockets): boot,
// SDO configuration, enable, standing on half-sitting through SYNC cycles (oracles: the
// physics' own encoder and FT ground truth at the wire resolution, statics, and an in-process
// SimRobotHal run that must end bit-identical), and the exact frame pattern of every fault
// injection.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "alloc_counter.hpp"
#include "hal/can/bus_layout.hpp"
#include "hal/can/canopen.hpp"
#include "hal/can/pdo.hpp"
#include "hrp4/half_sitting.hpp"
#include "hrp4/hrp4.hpp"
#include "sim/can_emulator/emulator.hpp"
#include "sim/sim_robot_hal.hpp"
#include "sim_robot_fixture.hpp"

namespace {

namespace hc = hal::can;
using sim::canemu::Emulator;
using sim::canemu::EmulatorStatus;
using sim::canemu::FaultPlan;

constexpr double kG = 9.81;

sim::SceneConfig scene() {
  sim::SceneConfig c;
  c.robot = test_support::sim_robot(SIM_HRP4_URDF);
  c.servo.stiffness_per_effort_per_rad = 100.0;  // as the firmware and the emulator program
  return c;
}

std::vector<double> half_sitting(const sim::PhysicsWorld& w) {
  std::vector<double> q(static_cast<std::size_t>(w.num_joints()), 0.0);
  for (const auto& e : hrp4::posture::kHalfSitting) {
    const int j = w.joint_index(e.joint);
    EXPECT_GE(j, 0) << e.joint;
    if (j >= 0) q[static_cast<std::size_t>(j)] = e.degrees * M_PI / 180.0;
  }
  return q;
}

// The encoder count of an angle: round(q / (2 pi / 2^18)).
bool bytes_equal(const hc::CanFrame& a, const hc::CanFrame& b) {
  return a.len == b.len && a.flags == b.flags &&
         std::equal(a.data.begin(), a.data.begin() + a.len, b.data.begin());
}

int32_t counts_of(double q_rad) {
  return static_cast<int32_t>(std::nearbyint(q_rad * 262144.0 / (2.0 * M_PI)));
}

FaultPlan plan_of(const char* frame_rule) {
  FaultPlan p;
  EXPECT_TRUE(sim::canemu::parse_frame_rule(frame_rule, p)) << frame_rule;
  return p;
}

// A master in the test: sends frames into the emulator and collects what it answers, per bus.
class NodeSet : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    world_ = new sim::PhysicsWorld;
    ASSERT_EQ(world_->create(scene()), sim::Status::kOk);
  }
  static void TearDownTestSuite() {
    delete world_;
    world_ = nullptr;
  }

  void boot(const FaultPlan& plan = FaultPlan{}) {
    ASSERT_EQ(world_->reset(half_sitting(*world_)), sim::Status::kOk);
    for (auto& o : out) o.clear();
    sim::canemu::EmulatorConfig config;
    config.faults = plan;
    ASSERT_EQ(emu->configure(*world_, config, queues), EmulatorStatus::kOk);
    for (const hc::NodeEntry& e : hc::bus_layout()) {
      if (e.kind != hc::NodeKind::kDrive) continue;
      const int j = world_->joint_index(std::string(e.name).c_str());
      target[e.bus][e.node_id] = counts_of(world_->joint_position(j));
    }
  }
  void send(int bus, const hc::CanFrame& f) { emu->on_frame(bus, f, queues); }
  void nmt_all(hc::NmtCommand c) {
    hc::CanFrame f;
    ASSERT_EQ(hc::encode_nmt(hc::NmtMessage{c, 0}, f), hc::ProtocolStatus::kOk);
    for (int b = 0; b < hc::kBusCount; ++b) send(b, f);
  }
  void start() {
    for (auto& o : out) o.clear();
    nmt_all(hc::NmtCommand::kStartRemoteNode);
  }
  // One cycle: RPDO1s (controlword cw, the held targets), SYNC on every bus, run. The answers
  // stay in `out` for inspection (cleared first).
  void cycle(uint16_t cw) {
    k = hc::next_sync_counter(k);
    for (auto& o : out) o.clear();
    for (const hc::NodeEntry& e : hc::bus_layout()) {
      if (e.kind != hc::NodeKind::kDrive) continue;
      hc::DriveRpdo1 pdo;
      pdo.sync_counter = k;
      pdo.controlword = cw;
      pdo.target_position_counts = target[e.bus][e.node_id];
      hc::CanFrame f;
      ASSERT_EQ(hc::encode_drive_rpdo1(e.node_id, pdo, f), hc::ProtocolStatus::kOk);
      send(e.bus, f);
    }
    hc::CanFrame s;
    ASSERT_EQ(hc::encode_sync(k, s), hc::ProtocolStatus::kOk);
    for (int b = 0; b < hc::kBusCount; ++b) {
      EXPECT_FALSE(emu->cycle_due());
      send(b, s);
    }
    ASSERT_TRUE(emu->cycle_due());
    ASSERT_EQ(emu->run_cycle(queues), EmulatorStatus::kOk);
  }
  // The frames of `bus` with COB-ID `id` in this cycle's output.
  std::vector<hc::CanFrame> frames(int bus, uint32_t id) const {
    std::vector<hc::CanFrame> v;
    const hc::FrameQueue& q = out[static_cast<std::size_t>(bus)];
    for (int i = 0; i < q.size(); ++i)
      if (q.at(i)->id == id) v.push_back(*q.at(i));
    return v;
  }
  // Holds every drive at its fed-back position (what a controller standing still sends).
  void follow_feedback() {
    for (const hc::NodeEntry& e : hc::bus_layout()) {
      if (e.kind != hc::NodeKind::kDrive) continue;
      const auto f = frames(e.bus, hc::cob_id_tpdo1(e.node_id));
      if (f.size() != 1) continue;
      hc::DriveTpdo1 pdo;
      if (hc::decode_drive_tpdo1(f[0], e.node_id, hc::DriveLimits{}, pdo) ==
          hc::ProtocolStatus::kOk)
        target[e.bus][e.node_id] = pdo.position_actual_counts;
    }
  }
  // Targets: the positions at boot (hold targets), as the master's activation sends them.
  void enable() {
    start();
    cycle(hc::kControlwordShutdown);
    cycle(hc::kControlwordSwitchOn);
    cycle(hc::kControlwordEnableOperation);
  }

  static sim::PhysicsWorld* world_;
  std::unique_ptr<Emulator> emu = std::make_unique<Emulator>();
  std::array<hc::StaticFrameQueue<512>, hc::kBusCount> out;
  sim::canemu::BusQueues queues{&out[0], &out[1], &out[2], &out[3]};
  std::array<std::array<int32_t, 128>, hc::kBusCount> target{};
  uint8_t k = 0;
};
sim::PhysicsWorld* NodeSet::world_ = nullptr;

TEST_F(NodeSet, EveryNodeBootsAndAnswersResetCommunication) {
  boot();
  for (int pass = 0; pass < 2; ++pass) {
    for (int b = 0; b < hc::kBusCount; ++b) {
      const auto nodes = hc::bus_nodes(b);
      ASSERT_EQ(out[static_cast<std::size_t>(b)].size(), static_cast<int>(nodes.size()));
      for (const hc::NodeEntry& e : nodes) {
        const auto f = frames(b, 0x700u + e.node_id);
        ASSERT_EQ(f.size(), 1u) << e.name;
        EXPECT_EQ(f[0].len, 1);
        EXPECT_EQ(f[0].data[0], 0x00);
      }
    }
    for (auto& o : out) o.clear();
    nmt_all(hc::NmtCommand::kResetCommunication);
  }
  // Bus sizes of the layout: 7, 7, 12, 13 nodes.
  EXPECT_EQ(hc::bus_nodes(3).size(), 13u);
}

TEST_F(NodeSet, SdoConfigurationReachesEachDriveByItsBusAndNode) {
  boot();
  for (auto& o : out) o.clear();
  hc::SdoRequest req;
  req.node_id = 4;  // bus 1 node 4 = L_KNEE_P
  req.kind = hc::SdoRequestKind::kDownload;
  req.index = 0x6065;
  req.size_bytes = 4;
  req.value = 1234;
  hc::CanFrame f;
  ASSERT_EQ(hc::encode_sdo_request(req, f), hc::ProtocolStatus::kOk);
  send(1, f);
  ASSERT_EQ(frames(1, 0x584).size(), 1u);
  EXPECT_EQ(frames(1, 0x584)[0].data[0], 0x60);
  EXPECT_TRUE(out[0].empty() && out[2].empty() && out[3].empty());
  EXPECT_EQ(emu->drive_world_joint(1, 4), world_->joint_index("L_KNEE_P"));
  // The rated torque defaults to the URDF effort limit.
  EXPECT_DOUBLE_EQ(
      emu->drive(1, 4)->rated_torque_Nm(),
      std::round(world_->joint_effort_limit(world_->joint_index("L_KNEE_P")) * 1e3) * 1e-3);
}

TEST_F(NodeSet, StandsOnHalfSittingWithFeedbackMatchingThePhysics) {
  boot();
  const double z0 = world_->base_pose().translation().z();
  enable();
  for (const hc::NodeEntry& e : hc::bus_layout()) {
    if (e.kind != hc::NodeKind::kDrive) continue;
    EXPECT_EQ(emu->drive(e.bus, e.node_id)->state(), hc::Cia402State::kOperationEnabled) << e.name;
  }
  const int n = 100;
  for (int c = 0; c < n; ++c) {
    cycle(hc::kControlwordEnableOperation);
    for (const hc::NodeEntry& e : hc::bus_layout()) {
      const auto tp = frames(e.bus, hc::cob_id_tpdo1(e.node_id));
      ASSERT_EQ(tp.size(), 1u) << e.name << " cycle " << c;
      EXPECT_EQ(tp[0].data[0], k);
      if (e.kind == hc::NodeKind::kDrive) {
        hc::DriveTpdo1 pdo;
        ASSERT_EQ(hc::decode_drive_tpdo1(tp[0], e.node_id, hc::DriveLimits{}, pdo),
                  hc::ProtocolStatus::kOk);
        const int j = world_->joint_index(std::string(e.name).c_str());
        EXPECT_EQ(pdo.position_actual_counts, counts_of(world_->joint_position(j))) << e.name;
        EXPECT_EQ(pdo.statusword, 0x1237) << e.name;
      } else if (e.kind == hc::NodeKind::kForceTorqueSensor) {
        hc::FtTpdo1 pdo;
        ASSERT_EQ(hc::decode_ft_tpdo1(tp[0], hc::FtSensorRange{}, pdo), hc::ProtocolStatus::kOk);
        EXPECT_TRUE(pdo.valid);
        const int s = world_->ft_index(std::string(e.name).c_str());
        const sim::FtReading truth = world_->ft_true(s);
        for (int a = 0; a < 3; ++a) {
          EXPECT_NEAR(pdo.force_mN[static_cast<std::size_t>(a)] * 1e-3, truth.force_N[a],
                      0.5e-3 + 1e-9);
          EXPECT_NEAR(pdo.torque_100uNm[static_cast<std::size_t>(a)] * 1e-4, truth.torque_Nm[a],
                      0.5e-4 + 1e-9);
        }
      } else {
        hc::ImuTpdo1 pdo;
        ASSERT_EQ(hc::decode_imu_tpdo1(tp[0], hc::ImuRange{}, pdo), hc::ProtocolStatus::kOk);
        EXPECT_TRUE(pdo.valid);
      }
    }
    // Heartbeats: node id n every 20 cycles at cycle % 20 == n % 20 (cycles count from 1).
    const int64_t cyc = emu->cycle();
    for (const hc::NodeEntry& e : hc::bus_layout()) {
      const bool due = cyc % 20 == e.node_id % 20;
      ASSERT_EQ(frames(e.bus, 0x700u + e.node_id).size(), due ? 1u : 0u) << e.name;
    }
  }
  // Standing: the base stays up, the soles do not slip, and the ankle sensors carry the weight
  // above them (statics, sensor z = world z for flat soles).
  const sim::canemu::EmulatorSummary& s = emu->summary();
  EXPECT_EQ(s.cycles, n + 3);
  EXPECT_EQ(s.missed_commands, 0);
  EXPECT_EQ(s.faults_raised, 0);
  EXPECT_GT(s.base_min_height_m, z0 - 0.01);
  EXPECT_LT(s.foot_slip_max_m, 1e-3);
  const double weight_above =
      (world_->robot_mass() - world_->ft_child_mass(0) - world_->ft_child_mass(1)) * kG;
  const double fz = world_->ft_true(0).force_N.z() + world_->ft_true(1).force_N.z();
  EXPECT_NEAR(fz, weight_above, 0.02 * weight_above);
}

// The same hold over the bus and in process (SimRobotHal, a controller commanding the boot
// positions at the encoder resolution) ends in the bit-identical physical state.
TEST_F(NodeSet, SameStateAsTheInProcessHal) {
  boot();
  enable();
  for (int c = 0; c < 40; ++c) cycle(hc::kControlwordEnableOperation);
  std::vector<double> over_bus;
  world_->state_vector(over_bus);

  sim::PhysicsWorld world;
  ASSERT_EQ(world.create(scene()), sim::Status::kOk);
  ASSERT_EQ(world.reset(half_sitting(world)), sim::Status::kOk);
  sim::SimRobotHal hal(world);
  hal::HalConfig config;
  config.joint_count = world.num_joints();
  for (int j = 0; j < world.num_joints(); ++j)
    config.joint_names[static_cast<std::size_t>(j)] = world.joint_name(j);
  config.period_ns = 5'000'000;
  ASSERT_EQ(hal.configure(config), hal::HalStatus::kOk);
  ASSERT_EQ(hal.activate(), hal::HalStatus::kOk);
  hal::Readings r;
  hal::Commands cmd;
  cmd.count = world.num_joints();
  int64_t t = 0;
  // Cycles 1, 2 (shutdown, switch on): the drives hold; from cycle 3 (enable) they track the
  // boot positions in counts.
  const std::vector<double> q0 = half_sitting(world);
  for (int j = 0; j < world.num_joints(); ++j)
    cmd.position_rad[static_cast<std::size_t>(j)] =
        counts_of(q0[static_cast<std::size_t>(j)]) * (2.0 * M_PI / 262144.0);
  for (int c = 1; c <= 43; ++c) {
    if (c >= 3) {
      ASSERT_EQ(hal.write(cmd), hal::HalStatus::kOk);
    }
    ASSERT_EQ(hal.wait_for_tick(t += 5'000'000), hal::HalStatus::kOk);
    ASSERT_EQ(hal.read(r), hal::HalStatus::kOk);
  }
  std::vector<double> in_process;
  world.state_vector(in_process);
  ASSERT_EQ(over_bus.size(), in_process.size());
  for (std::size_t i = 0; i < over_bus.size(); ++i) ASSERT_EQ(over_bus[i], in_process[i]) << i;
}

TEST_F(NodeSet, CyclesDoNotAllocate) {
  FaultPlan p = plan_of("duplicate:*:*%0.2");
  ASSERT_TRUE(sim::canemu::parse_frame_rule("delay:1:*%0.2", p));
  boot(p);
  enable();
  balance::test::AllocationGuard guard;
  for (int c = 0; c < 25; ++c) cycle(hc::kControlwordEnableOperation);
  const std::size_t n = guard.count();
  guard.release();
  EXPECT_EQ(n, 0u) << guard.report();
}

// ---- Fault injection: the exact frame pattern -------------------------------------------

TEST_F(NodeSet, DropRemovesExactlyThatTpduAtThatCycle) {
  boot(plan_of("drop:0:3@5"));
  enable();     // cycles 1..3
  cycle(0x0F);  // 4
  EXPECT_EQ(frames(0, 0x183).size(), 1u);
  cycle(0x0F);  // 5
  EXPECT_EQ(frames(0, 0x183).size(), 0u);
  for (unsigned n : {1u, 2u, 4u, 5u, 6u, 0x30u}) EXPECT_EQ(frames(0, 0x180u + n).size(), 1u);
  for (int b = 1; b < 4; ++b) EXPECT_EQ(frames(b, 0x183).size(), 1u);
  cycle(0x0F);  // 6
  EXPECT_EQ(frames(0, 0x183).size(), 1u);
  EXPECT_EQ(emu->summary().injected.dropped, 1);
}

TEST_F(NodeSet, DuplicateSendsTheSameFrameTwice) {
  boot(plan_of("duplicate:1:2@4"));
  enable();
  cycle(0x0F);
  const auto f = frames(1, 0x182);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0].len, f[1].len);
  EXPECT_EQ(bytes_equal(f[0], f[1]), true);
  EXPECT_EQ(f[0].data[0], k);
}

TEST_F(NodeSet, CorruptMakesTheDecoderRefuseTheFrame) {
  boot(plan_of("corrupt:2:*@4"));
  enable();
  cycle(0x0F);
  for (const hc::NodeEntry& e : hc::bus_nodes(2)) {
    const auto f = frames(2, hc::cob_id_tpdo1(e.node_id));
    ASSERT_EQ(f.size(), 1u);
    if (e.kind == hc::NodeKind::kDrive) {
      hc::DriveTpdo1 pdo;
      EXPECT_NE(hc::decode_drive_tpdo1(f[0], e.node_id, hc::DriveLimits{}, pdo),
                hc::ProtocolStatus::kOk);
    } else {
      hc::FtTpdo1 pdo;
      EXPECT_NE(hc::decode_ft_tpdo1(f[0], hc::FtSensorRange{}, pdo), hc::ProtocolStatus::kOk);
    }
  }
  // Other buses untouched.
  hc::DriveTpdo1 pdo;
  EXPECT_EQ(hc::decode_drive_tpdo1(frames(3, 0x181)[0], 1, hc::DriveLimits{}, pdo),
            hc::ProtocolStatus::kOk);
}

TEST_F(NodeSet, DelayMovesTheFrameToTheStartOfTheNextCycle) {
  boot(plan_of("delay:3:0x38@4"));
  enable();
  cycle(0x0F);  // 4
  const uint8_t k4 = k;
  EXPECT_EQ(frames(3, 0x1B8).size(), 0u);
  cycle(0x0F);  // 5
  const auto f = frames(3, 0x1B8);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0].data[0], k4);  // the late one first, with its old counter
  EXPECT_EQ(f[1].data[0], k);
  EXPECT_EQ(out[3].front()->id, 0x1B8u);
}

TEST_F(NodeSet, KilledNodeSendsNothingFromItsCycleOn) {
  FaultPlan p;
  ASSERT_TRUE(sim::canemu::parse_kill("0:1@4", p));
  boot(p);
  enable();
  for (int c = 0; c < 25; ++c) {
    cycle(0x0F);
    EXPECT_EQ(frames(0, 0x181).size(), 0u);
    EXPECT_EQ(frames(0, 0x701).size(), 0u);
    EXPECT_EQ(frames(0, 0x182).size(), 1u);
  }
  hc::SdoRequest req;
  req.node_id = 1;
  req.index = 0x6041;
  hc::CanFrame f;
  ASSERT_EQ(hc::encode_sdo_request(req, f), hc::ProtocolStatus::kOk);
  for (auto& o : out) o.clear();
  send(0, f);
  EXPECT_TRUE(out[0].empty());
}

TEST_F(NodeSet, InjectedDriveFaultSendsEmcyAndFaultStatus) {
  FaultPlan p;
  ASSERT_TRUE(sim::canemu::parse_drive_fault("1:4@5:2310", p));
  boot(p);
  enable();
  cycle(0x0F);  // 4
  EXPECT_TRUE(frames(1, 0x084).empty());
  cycle(0x0F);  // 5
  const auto e = frames(1, 0x084);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].data[0], 0x10);
  EXPECT_EQ(e[0].data[1], 0x23);
  hc::DriveTpdo1 pdo;
  ASSERT_EQ(hc::decode_drive_tpdo1(frames(1, 0x184)[0], 4, hc::DriveLimits{}, pdo),
            hc::ProtocolStatus::kOk);
  EXPECT_EQ(pdo.statusword, 0x0218);
  EXPECT_EQ(pdo.error_code, 0x2310);
  EXPECT_EQ(emu->summary().faults_raised, 1);
}

TEST_F(NodeSet, FloodSendsTheAskedFramesForTheAskedCycles) {
  FaultPlan p;
  ASSERT_TRUE(sim::canemu::parse_flood("2:10@4+2", p));
  boot(p);
  enable();
  for (int c = 4; c <= 6; ++c) {
    cycle(0x0F);
    EXPECT_EQ(frames(2, 0x001).size(), c <= 5 ? 10u : 0u) << c;
    EXPECT_EQ(frames(1, 0x001).size(), 0u);
  }
}

TEST_F(NodeSet, RateDropsAreSeededAndNearTheRate) {
  std::vector<int> pattern[2];
  for (int run = 0; run < 2; ++run) {
    FaultPlan p = plan_of("drop:*:*%0.1");
    p.seed = 42;
    boot(p);
    enable();
    for (int c = 0; c < 20; ++c) {
      cycle(0x0F);
      for (const hc::NodeEntry& e : hc::bus_layout())
        pattern[run].push_back(static_cast<int>(frames(e.bus, hc::cob_id_tpdo1(e.node_id)).size()));
    }
  }
  EXPECT_EQ(pattern[0], pattern[1]);
  int dropped = 0;
  for (int v : pattern[0]) dropped += v == 0;
  // 780 frames at p = 0.1: mean 78, sd 8.4; +-5 sd.
  EXPECT_GT(dropped, 36);
  EXPECT_LT(dropped, 120);
}

TEST(FaultPlanParsing, AcceptsTheDocumentedFormsAndRefusesOthers) {
  FaultPlan p;
  EXPECT_TRUE(sim::canemu::parse_frame_rule("drop:0:3@100", p));
  EXPECT_TRUE(sim::canemu::parse_frame_rule("corrupt:*:*%0.01", p));
  EXPECT_TRUE(sim::canemu::parse_frame_rule("delay:3:0x38@7", p));
  ASSERT_EQ(p.frame_rule_count, 3);
  EXPECT_EQ(p.frame_rules[1].bus, sim::canemu::kAnyBus);
  EXPECT_DOUBLE_EQ(p.frame_rules[1].rate, 0.01);
  EXPECT_EQ(p.frame_rules[2].node_id, 0x38);
  EXPECT_FALSE(sim::canemu::parse_frame_rule("explode:0:3@1", p));
  EXPECT_FALSE(sim::canemu::parse_frame_rule("drop:4:3@1", p));
  EXPECT_FALSE(sim::canemu::parse_frame_rule("drop:0:3@0", p));
  EXPECT_FALSE(sim::canemu::parse_frame_rule("drop:0:3%1.5", p));
  EXPECT_FALSE(sim::canemu::parse_frame_rule("drop:0:3", p));
  EXPECT_TRUE(sim::canemu::parse_drive_fault("1:4@5", p));
  EXPECT_EQ(p.drive_faults[0].code, 0x1000);
  EXPECT_FALSE(sim::canemu::parse_kill("*:1@5", p));
  EXPECT_TRUE(sim::canemu::parse_flood("0:100@1", p));
  EXPECT_EQ(p.floods[0].cycles, 0);
}

}  // namespace
