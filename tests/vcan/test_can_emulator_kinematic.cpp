// The emulator's bus-timing bench plant (sim::canemu::KinematicPlantConfig, hrp4-joint-emulator
// --plant kinematic), frames straight into on_frame() (no sockets). Oracles: the exact sampled
// solution of a first-order lag, q_n = q_t + (q_0 - q_t) exp(-n T / tau), at the encoder's
// 2^18 counts per revolution; velocity = (q_n - q_{n-1}) / T; a standing robot's statics (each
// ankle FT reads half the weight, +z), an IMU at rest (identity, +g specific force).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hal/can/bus_layout.hpp"
#include "hal/can/canopen.hpp"
#include "hal/can/cia402.hpp"
#include "hal/can/pdo.hpp"
#include "sim/can_emulator/emulator.hpp"

namespace {

namespace hc = hal::can;
using sim::canemu::EmulatorStatus;

constexpr double kRes = 2.0 * M_PI / 262144.0;  // rad per count
constexpr double kQ0 = 0.1;                     // every joint's initial angle (rad)
constexpr double kMass = 40.0;
constexpr double kG = 9.81;

int32_t counts_of(double q_rad) { return static_cast<int32_t>(std::nearbyint(q_rad / kRes)); }

sim::canemu::KinematicPlantConfig plant() {
  sim::canemu::KinematicPlantConfig p;
  for (const hc::NodeEntry& e : hc::bus_layout()) {
    if (e.kind != hc::NodeKind::kDrive) continue;
    sim::canemu::KinematicJoint j;
    j.name = std::string(e.name);
    j.lower_rad = -2.0;
    j.upper_rad = 2.0;
    j.effort_Nm = 100.0;
    j.initial_rad = kQ0;
    p.joints.push_back(j);
  }
  p.time_constant_s = 0.020;
  p.period_s = 0.005;
  p.robot_mass_kg = kMass;
  p.gravity_m_s2 = kG;
  return p;
}

class KinematicPlant : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(emu->configure(plant(), sim::canemu::EmulatorConfig{}, queues), EmulatorStatus::kOk);
    hc::CanFrame f;
    ASSERT_EQ(hc::encode_nmt(hc::NmtMessage{hc::NmtCommand::kStartRemoteNode, 0}, f),
              hc::ProtocolStatus::kOk);
    for (int b = 0; b < hc::kBusCount; ++b) emu->on_frame(b, f, queues);
  }
  // One cycle: every drive's RPDO1 (controlword cw, target counts), SYNC on every bus, run.
  void cycle(uint16_t cw, int32_t target) {
    k = hc::next_sync_counter(k);
    for (auto& o : out) o.clear();
    for (const hc::NodeEntry& e : hc::bus_layout()) {
      if (e.kind != hc::NodeKind::kDrive) continue;
      hc::DriveRpdo1 pdo;
      pdo.sync_counter = k;
      pdo.controlword = cw;
      pdo.target_position_counts = target;
      hc::CanFrame f;
      ASSERT_EQ(hc::encode_drive_rpdo1(e.node_id, pdo, f), hc::ProtocolStatus::kOk);
      emu->on_frame(e.bus, f, queues);
    }
    hc::CanFrame s;
    ASSERT_EQ(hc::encode_sync(k, s), hc::ProtocolStatus::kOk);
    for (int b = 0; b < hc::kBusCount; ++b) emu->on_frame(b, s, queues);
    ASSERT_TRUE(emu->cycle_due());
    ASSERT_EQ(emu->run_cycle(queues), EmulatorStatus::kOk);
  }
  const hc::CanFrame* find(int bus, uint32_t id) const {
    const hc::FrameQueue& q = out[static_cast<std::size_t>(bus)];
    for (int i = 0; i < q.size(); ++i)
      if (q.at(i)->id == id) return q.at(i);
    return nullptr;
  }
  hc::DriveTpdo1 drive(int bus, uint8_t node) const {
    hc::DriveTpdo1 pdo;
    const hc::CanFrame* f = find(bus, hc::cob_id_tpdo1(node));
    EXPECT_NE(f, nullptr);
    if (f != nullptr) {
      EXPECT_EQ(hc::decode_drive_tpdo1(*f, node, hc::DriveLimits{}, pdo), hc::ProtocolStatus::kOk);
    }
    return pdo;
  }

  std::unique_ptr<sim::canemu::Emulator> emu = std::make_unique<sim::canemu::Emulator>();
  std::array<hc::StaticFrameQueue<512>, hc::kBusCount> out;
  sim::canemu::BusQueues queues{&out[0], &out[1], &out[2], &out[3]};
  uint8_t k = 0;
};

TEST_F(KinematicPlant, DrivesFollowTheirTargetWithAFirstOrderLag) {
  const int32_t hold = counts_of(kQ0);
  cycle(hc::kControlwordShutdown, hold);
  cycle(hc::kControlwordSwitchOn, hold);
  cycle(hc::kControlwordEnableOperation, hold);
  // Enabled in the third cycle: from then on the lag tracks the (quantised) hold target, so the
  // state after it is q3 = qh + (q0 - qh) e^(-T/tau) (within a count of the initial angle).
  const double a = 0.005 / 0.020;
  const double qh = hold * kRes;
  const double q3 = qh + (kQ0 - qh) * std::exp(-a);
  EXPECT_EQ(drive(0, 4).position_actual_counts, counts_of(q3));
  EXPECT_NEAR(drive(0, 4).velocity_actual_counts_per_s, (q3 - kQ0) / 0.005 / kRes, 0.5 + 1e-9);
  EXPECT_EQ(drive(0, 4).statusword & 0x6F, 0x27);  // operation enabled
  // A step of 0.01 rad on every drive: q_n = qt + (q3 - qt) e^(-n T / tau).
  const int32_t step = hold + counts_of(0.01);
  const double qt = step * kRes;
  double prev = q3;
  for (int n = 1; n <= 10; ++n) {
    cycle(hc::kControlwordEnableOperation, step);
    const double q = qt + (q3 - qt) * std::exp(-n * a);
    const double v = (q - prev) / 0.005;
    prev = q;
    for (const auto& [bus, node] :
         {std::pair{0, uint8_t{1}}, {1, uint8_t{6}}, {2, uint8_t{11}}, {3, uint8_t{2}}}) {
      const hc::DriveTpdo1 t = drive(bus, node);
      EXPECT_EQ(t.sync_counter, k);
      EXPECT_EQ(t.position_actual_counts, counts_of(q)) << "cycle " << n;
      EXPECT_NEAR(t.velocity_actual_counts_per_s, v / kRes, 0.5 + 1e-9) << "cycle " << n;
      EXPECT_EQ(t.torque_actual_per_mille, 0);
    }
  }
  // After 10 cycles (2.5 tau) 8.2 % of the step remains: 0.01 exp(-2.5) = 0.82 mrad.
  EXPECT_NEAR((qt - drive(0, 1).position_actual_counts * kRes), 0.01 * std::exp(-2.5), kRes);
}

TEST_F(KinematicPlant, SensorsReportARobotStandingStill) {
  cycle(hc::kControlwordShutdown, counts_of(kQ0));
  for (int bus = 0; bus < hc::kBusCount; ++bus) {
    hc::FtTpdo1 ft;
    const hc::CanFrame* f = find(bus, hc::cob_id_tpdo1(0x30));
    ASSERT_NE(f, nullptr) << bus;
    ASSERT_EQ(hc::decode_ft_tpdo1(*f, hc::FtSensorRange{}, ft), hc::ProtocolStatus::kOk);
    EXPECT_TRUE(ft.valid);
    // Ankles (buses 0 and 1): half of 40 kg x 9.81 = 196.2 N = 196200 mN along +z; wrists 0.
    const int32_t fz = bus < 2 ? 196200 : 0;
    EXPECT_EQ(ft.force_mN[0], 0);
    EXPECT_EQ(ft.force_mN[1], 0);
    EXPECT_EQ(ft.force_mN[2], fz) << bus;
    for (int32_t t : ft.torque_100uNm) EXPECT_EQ(t, 0);
  }
  hc::ImuTpdo1 imu;
  const hc::CanFrame* f = find(3, hc::cob_id_tpdo1(0x38));
  ASSERT_NE(f, nullptr);
  ASSERT_EQ(hc::decode_imu_tpdo1(*f, hc::ImuRange{}, imu), hc::ProtocolStatus::kOk);
  EXPECT_TRUE(imu.valid);
  EXPECT_EQ(imu.orientation_q30, (std::array<int32_t, 4>{1 << 30, 0, 0, 0}));
  EXPECT_EQ(imu.angular_velocity_uradps, (std::array<int32_t, 3>{0, 0, 0}));
  // 9.81 m/s^2 in 10 um/s^2.
  EXPECT_EQ(imu.specific_force_10umps2, (std::array<int32_t, 3>{0, 0, 981000}));
}

// An overloaded emulator may read a bus's SYNC(k) only after the other buses' cycle k ran: that
// bus then holds SYNC(k) while the others get SYNC(k + 1). The stale counter is dropped (the bus
// waits for its own SYNC(k + 1)), so every bus answers the same cycle again; an NMT reset of all
// nodes also clears a pending SYNC.
TEST_F(KinematicPlant, AStaleSyncOnOneBusIsDroppedSoTheBusesStayInStep) {
  cycle(hc::kControlwordShutdown, counts_of(kQ0));  // k = 1
  hc::CanFrame s2, s3;
  ASSERT_EQ(hc::encode_sync(2, s2), hc::ProtocolStatus::kOk);
  ASSERT_EQ(hc::encode_sync(3, s3), hc::ProtocolStatus::kOk);
  for (auto& o : out) o.clear();
  emu->on_frame(3, s2, queues);  // bus 3's SYNC(2) read late, the others' cycle 2 "ran"
  for (int b = 0; b < 3; ++b) {
    emu->on_frame(b, s3, queues);
    EXPECT_FALSE(emu->cycle_due());
  }
  emu->on_frame(3, s3, queues);
  ASSERT_TRUE(emu->cycle_due());
  ASSERT_EQ(emu->run_cycle(queues), EmulatorStatus::kOk);
  for (const auto& [bus, node] : {std::pair{0, uint8_t{1}}, {3, uint8_t{1}}})
    EXPECT_EQ(drive(bus, node).sync_counter, 3) << bus;
  EXPECT_EQ(emu->summary().sync_overruns, 1);

  hc::CanFrame reset;
  ASSERT_EQ(hc::encode_nmt(hc::NmtMessage{hc::NmtCommand::kResetCommunication, 0}, reset),
            hc::ProtocolStatus::kOk);
  emu->on_frame(2, s2, queues);
  emu->on_frame(2, reset, queues);
  for (int b : {0, 1, 3}) emu->on_frame(b, s2, queues);
  EXPECT_FALSE(emu->cycle_due());  // bus 2's SYNC went with the reset
}

TEST(KinematicPlantConfig, RefusesATableWithoutEveryLayoutJoint) {
  sim::canemu::Emulator emu;
  std::array<hc::StaticFrameQueue<512>, hc::kBusCount> out;
  sim::canemu::BusQueues q{&out[0], &out[1], &out[2], &out[3]};
  auto p = plant();
  p.joints.pop_back();
  EXPECT_EQ(emu.configure(p, sim::canemu::EmulatorConfig{}, q), EmulatorStatus::kBadConfig);
  p = plant();
  p.time_constant_s = 0.0;
  EXPECT_EQ(emu.configure(p, sim::canemu::EmulatorConfig{}, q), EmulatorStatus::kBadConfig);
  EXPECT_EQ(emu.configure(plant(), sim::canemu::EmulatorConfig{}, q), EmulatorStatus::kOk);
}

}  // namespace
