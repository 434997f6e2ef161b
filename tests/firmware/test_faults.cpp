// Bad inputs and faults in closed loop (scenario 1, right palm regulated on the table): a NaN
// IMU, a frozen wrist force sensor, a force spike on an ankle sensor, a missing contact (the
// table lower than the script expects) and an infeasible QP. Each must be detected within its
// bound, logged with its reason, and followed by the safe behaviour: the hand's force released
// smoothly, the robot standing (true base height, true foot slip), no crash, the loop going on.
// Oracles: the simulator's ground truth (palm-table force, base, soles) and the injection tick.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>

#include "firmware/control_loop.hpp"
#include "firmware/scenario.hpp"
#include "firmware/scenario_file.hpp"
#include "hrp4/hrp4.hpp"
#include "test_loop_setup.hpp"

namespace {

using firmware::LoopStatus;
using firmware::MonitorFault;
using firmware::Phase;

constexpr int kHoldTick = 1560;  // 7.8 s: the palm regulated at 50 N (kRightHold)
// After the injection: detection (<= 0.2 s), recentre 2.5 s, release 3 s, hold 1 s, stop.
constexpr int kAfterTicks = 1600;
constexpr double kFallZ_m = 0.60;  // half-sitting base height 0.65 m
constexpr double kMaxSlip_m = 0.005;

struct FaultRun {
  MonitorFault detected = MonitorFault::kNone;
  int detected_tick = -1;
  int injected_tick = -1;
  double max_force_step_N = 0.0;  // largest true palm-force change per tick after detection
  int max_step_tick = -1;
  Phase max_step_phase = Phase::kStand;
  double force_at_end_N = 1e9;
  double min_base_z_m = 1e9;
  double max_slip_m = 0.0;
  int not_ok_ticks = 0;
  int stop_tick = -1;  // the tick that returned kSafeStop
  Phase last_phase = Phase::kStand;
  LoopStatus outcome = LoopStatus::kOk;
};

// Runs scenario 1 to `inject_tick`, calls `inject`, runs kAfterTicks more.
FaultRun run_with_fault(const firmware::LoopConfig& config, int inject_tick,
                        const std::function<void(firmware::test::LoopUnderTest&)>& inject) {
  FaultRun r;
  firmware::test::LoopUnderTest loop;
  EXPECT_EQ(loop.configure(config), LoopStatus::kOk);
  EXPECT_EQ(loop->activate(), LoopStatus::kOk);
  const sim::PhysicsWorld& w = loop.world();
  const int soles[2] = {w.frame_index(hrp4::kRightSole), w.frame_index(hrp4::kLeftSole)};
  const Eigen::Vector3d sole0[2] = {w.frame_pose(soles[0]).translation(),
                                    w.frame_pose(soles[1]).translation()};
  double previous_force = w.contact_force(sim::ContactPair::kRobotTable).z();
  for (int k = 0; k < inject_tick + kAfterTicks; ++k) {
    if (k == inject_tick) {
      inject(loop);
      r.injected_tick = k;
    }
    const LoopStatus st = loop->tick();
    if (st == LoopStatus::kSafeStop) {
      r.stop_tick = k;
      break;
    }
    if (st != LoopStatus::kOk) ++r.not_ok_ticks;
    const MonitorFault f = loop->summary().detected.fault;
    if (f != MonitorFault::kNone && r.detected_tick < 0) {
      r.detected = f;
      r.detected_tick = k;
    }
    const double force = w.contact_force(sim::ContactPair::kRobotTable).z();
    if (r.detected_tick >= 0 && k > r.detected_tick &&
        std::abs(force - previous_force) > r.max_force_step_N) {
      r.max_force_step_N = std::abs(force - previous_force);
      r.max_step_tick = k;
      r.max_step_phase = firmware::current_phase(loop->scenario());
    }
    previous_force = force;
    r.min_base_z_m = std::min(r.min_base_z_m, w.base_pose().translation().z());
    for (int s = 0; s < 2; ++s)
      r.max_slip_m = std::max(r.max_slip_m,
                              (w.frame_pose(soles[s]).translation() - sole0[s]).head<2>().norm());
  }
  r.force_at_end_N = w.contact_force(sim::ContactPair::kRobotTable).z();
  r.outcome = loop->finish().outcome;
  r.last_phase = firmware::current_phase(loop->scenario());
  const firmware::LoopSummary& s = loop->summary();
  std::printf(
      "[fault] injected at tick %d, detected %s (%s %d, value %.4g) at tick %d; then: max "
      "palm-force step %.2f N/tick (tick %d, %s), palm force at the end %.2f N, base min %.3f m, "
      "slip %.2f "
      "mm, safe ticks %d, phase %s\n",
      r.injected_tick, firmware::to_string(r.detected), firmware::to_string(s.detected.device),
      s.detected.index, s.detected.value, r.detected_tick, r.max_force_step_N, r.max_step_tick,
      firmware::to_string(r.max_step_phase), r.force_at_end_N, r.min_base_z_m, 1e3 * r.max_slip_m,
      s.safe_mode_ticks, firmware::to_string(r.last_phase));
  return r;
}

firmware::LoopConfig base_config() {
  firmware::LoopConfig c;
  EXPECT_EQ(firmware::load_scenario("force-regulation", c.scenario).status,
            firmware::ScenarioFileStatus::kOk);
  return c;
}

// The safe behaviour happened and ended well: the loop kept ticking, the palm's force went
// to zero without a jump (the palm backs off slowly first; a 50 N force let go in one tick
// would be a 50 N step; measured 2.4-2.9 N per 5 ms tick, we allow 4 N), the robot stands, the feet
// did not slide.
void expect_safe_end(const FaultRun& r) {
  EXPECT_EQ(r.not_ok_ticks, 0);
  // The safe behaviour ends the run 6.5 s after the detection, reported as a safe stop.
  EXPECT_NEAR(r.stop_tick - r.detected_tick, 1300, 1);
  EXPECT_EQ(r.outcome, LoopStatus::kSafeStop);
  EXPECT_EQ(r.last_phase, Phase::kSafeHold);
  EXPECT_LT(std::abs(r.force_at_end_N), 0.5);
  EXPECT_LT(r.max_force_step_N, 4.0);
  EXPECT_GT(r.min_base_z_m, kFallZ_m);
  EXPECT_LT(r.max_slip_m, kMaxSlip_m);
}

TEST(Faults, NanImuIsDetectedTheSameTick) {
  const FaultRun r = run_with_fault(base_config(), kHoldTick, [](firmware::test::LoopUnderTest& l) {
    l.sim_hal().inject_sensor_fault(sim::SensorTarget::kImu, 0, sim::SensorFault::kNan);
  });
  EXPECT_EQ(r.detected, MonitorFault::kNanReading);
  EXPECT_EQ(r.detected_tick, r.injected_tick);
  expect_safe_end(r);
}

TEST(Faults, FrozenWristSensorIsDetectedWithinItsWindow) {
  int frozen_ticks = 0;
  const FaultRun r =
      run_with_fault(base_config(), kHoldTick, [&](firmware::test::LoopUnderTest& l) {
        frozen_ticks = l->monitor_settings().frozen_ticks;
        l.sim_hal().inject_sensor_fault(sim::SensorTarget::kForceSensor,
                                        static_cast<int>(hal::ForceSensor::kRightWrist),
                                        sim::SensorFault::kFrozen);
      });
  EXPECT_EQ(r.detected, MonitorFault::kFrozenSensor);
  EXPECT_GE(r.detected_tick - r.injected_tick, frozen_ticks - 1);
  EXPECT_LE(r.detected_tick - r.injected_tick, frozen_ticks + 1);
  expect_safe_end(r);
}

TEST(Faults, AnkleForceSpikeIsDetectedTheSameTick) {
  const FaultRun r = run_with_fault(base_config(), kHoldTick, [](firmware::test::LoopUnderTest& l) {
    l.sim_hal().inject_sensor_fault(sim::SensorTarget::kForceSensor,
                                    static_cast<int>(hal::ForceSensor::kLeftAnkle),
                                    sim::SensorFault::kSpike, 600.0);
  });
  EXPECT_EQ(r.detected, MonitorFault::kForceSpike);
  EXPECT_EQ(r.detected_tick, r.injected_tick);
  expect_safe_end(r);
}

// The table is 10 cm lower than scripted, beyond the guarded descent's search (6 cm past the
// nominal contact): the palm stops in the air at the search's end, the scenario reports that it
// found no contact and the safe behaviour runs.
TEST(Faults, MissingTableIsReportedAfterTheDescentsSearch) {
  firmware::LoopConfig c = base_config();
  c.table_top_offset_m = -0.10;
  const FaultRun r = run_with_fault(c, 1800, [](firmware::test::LoopUnderTest&) {});
  EXPECT_EQ(r.detected, MonitorFault::kContactNotFound);
  // The descent starts at 3.5 s (tick 700): 6.5 cm at 5 cm/s (plus 0.1 s of its speed ramp),
  // 7.5 cm at 2 cm/s, then 0.25 s of settling: 5.4 s, tick 1780.
  EXPECT_GE(r.detected_tick, 1780 - 2);
  EXPECT_LE(r.detected_tick, 1780 + 2);
  EXPECT_EQ(r.not_ok_ticks, 0);
  EXPECT_GT(r.min_base_z_m, kFallZ_m);
  EXPECT_LT(r.max_slip_m, kMaxSlip_m);
}

// The table 3 cm lower than scripted: the guarded descent goes on until the wrist sensor feels
// it, and the palm regulates its force there (the simulator's true table force).
TEST(Faults, LowerTableIsFoundByTheGuardedDescent) {
  firmware::LoopConfig c = base_config();
  c.table_top_offset_m = -0.03;
  c.duration_cap_s = 9.8;  // touch 1.5 s later than on the plan's table, into the first hold
  firmware::test::LoopUnderTest loop;
  ASSERT_EQ(loop.configure(c), LoopStatus::kOk);
  ASSERT_EQ(loop->activate(), LoopStatus::kOk);
  const sim::PhysicsWorld& w = loop.world();
  LoopStatus st = LoopStatus::kOk;
  double table_force_N = 0.0;
  int regulated = 0, off_target = 0;
  while (st == LoopStatus::kOk) {
    st = loop->tick();
    table_force_N = w.contact_force(sim::ContactPair::kRobotTable).z();
    if (firmware::current_phase(loop->scenario()) == Phase::kRightHold) {
      ++regulated;
      off_target += std::abs(table_force_N - 50.0) > 5.0 ? 1 : 0;
    }
  }
  const firmware::LoopSummary& s = loop->summary();
  EXPECT_EQ(s.detected.fault, MonitorFault::kNone);
  EXPECT_EQ(s.qp_failures, 0);
  EXPECT_FALSE(s.fell);
  EXPECT_GT(regulated, 100);
  EXPECT_LT(off_target, regulated / 10);
  EXPECT_NEAR(table_force_N, 50.0, 5.0);
  // The palm is on the true table, 3 cm below the plan's.
  const int palm = w.frame_index(hrp4::kRightPalm);
  EXPECT_NEAR(w.frame_pose(palm).translation().z(), 0.70 - 0.03, 0.005);
}

// An infeasible QP (a foot asked for more than the robot's weight): the controller holds the
// command (its safe hold), the monitor latches the failure, the loop goes on; the robot holds.
TEST(Faults, InfeasibleQpHoldsAndIsReported) {
  const FaultRun r = run_with_fault(base_config(), kHoldTick, [](firmware::test::LoopUnderTest& l) {
    l->input_for_test().contacts[0].min_normal_force_N = 5000.0;
  });
  EXPECT_EQ(r.detected, MonitorFault::kQpFailure);
  // Within the per-tick QP budget (4 changes) the solve does not reach its certificate of
  // infeasibility: its ticks are held and continued, and the limit of held ticks in a row makes
  // the fault (value kQpContinued), 3 ticks after the injection (at the injected tick, as
  // kQpInfeasible, without the budget).
  EXPECT_GE(r.detected_tick, r.injected_tick);
  EXPECT_LE(r.detected_tick, r.injected_tick + firmware::LoopConfig{}.qp_continued_ticks_limit - 1);
  EXPECT_EQ(r.not_ok_ticks, 0);
  EXPECT_GT(r.min_base_z_m, kFallZ_m);
  EXPECT_LT(r.max_slip_m, kMaxSlip_m);
}

}  // namespace
