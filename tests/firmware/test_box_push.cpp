// The paper's box-pushing experiments (scenarios 2 and 3) in closed loop with the ODE
// simulation, on the product's defaults (balance region on the worker thread, CoM admittance
// on). Oracles are the simulator's ground truth, never the loop's own numbers: the box pose,
// the true sole poses (slip), the true base height (fall), the palm-table and palm-box contact
// forces summed by ODE; the CoM margin is recomputed here from the region the QP used. Also:
// no allocation in any tick of a whole scenario, bit-identical logs of two worker-mode runs.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "balance/region_queries.hpp"
#include "firmware/control_loop.hpp"
#include "firmware/scenario.hpp"
#include "firmware/scenario_file.hpp"
#include "hrp4/hrp4.hpp"
#include "test_log_csv.hpp"
#include "test_loop_setup.hpp"

namespace {

using firmware::LoopStatus;
using firmware::Phase;

// The process id in the name: the logs are read back, and another process running the same
// test at the same time (another build tree on the machine) must not write into them.
std::string temp_path(const char* name) {
  return (std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_" + name))
      .string();
}

// Bounds of the issue and ours (justified where they are ours).
constexpr double kPushDistance_m = 0.15, kPushTolerance_m = 0.015;  // the issue: 15 +- 1.5 cm
constexpr double kMaxFootSlip_m = 0.005;                            // the issue: 5 mm
// Half-sitting puts the base (BODY) at 0.65 m; a fall or a kneel drops it by tens of cm, the
// scenario's reaches lower it by about 1.5 cm.
constexpr double kMinBaseHeight_m = 0.60;
// Steady phases (hand holds, both hands on): the true contact force within this RMS of the
// target. The force sensor noise is 0.5 N and the admittance settles within 0.5 s; measured
// 0.2-0.4 N (right hand, 37.5 N) and 0.3-0.6 N (left hand, 26 N) on the estimate.
constexpr double kSteadyForceRms_N = 2.0;

struct RunStats {
  int ticks = 0;
  int qp_failures = 0;
  // Ticks held by the QP's per-tick budget, and those whose command state did not go on at the
  // last command's velocity (q_j + v_j dt, v unchanged).
  int qp_held = 0, held_not_continued = 0;
  int outside_region = 0;
  int without_region = 0;
  double worst_margin_m = 1e9;
  double box_start_x_m = 0.0, box_end_x_m = 0.0;
  double box_x_before_push_m = 0.0;
  double max_left_force_before_push_N = 0.0;
  double min_base_z_m = 1e9;
  double max_slip_m = 0.0;
  std::size_t allocations = 0;
  // Steady-phase true-force errors, right / left hand.
  double sum_sq[2] = {0, 0};
  int samples[2] = {0, 0};
  // CoM admittance on the left hand: |reference velocity| per axis, summed.
  double left_admittance_abs_v[2] = {0, 0};
  int left_admittance_ticks = 0;
  LoopStatus end = LoopStatus::kOk;
  [[nodiscard]] double rms(int h) const {
    return samples[h] > 0 ? std::sqrt(sum_sq[h] / samples[h]) : 1e9;
  }
};

bool steady(Phase p) { return p == Phase::kRightHold || p == Phase::kLeftHold; }

// Runs a box scenario to its end, collecting the ground-truth statistics; every tick is under
// an allocation guard (the control thread's allocations; the worker and the log writer
// allocate nothing either, their own tests check it).
// box_force_N > 0 replaces the file's left-hand target.
RunStats run_box(const char* scenario, const std::string& log, double box_force_N = 0.0,
                 int log_digits = 9) {
  RunStats r;
  firmware::test::LoopUnderTest loop;
  firmware::LoopConfig c;
  c.log_path = log;
  c.log_digits = log_digits;
  const bool loaded =
      firmware::load_scenario(scenario, c.scenario).status == firmware::ScenarioFileStatus::kOk;
  if (box_force_N > 0.0) c.scenario.settings.box_force_N = box_force_N;
  if (!loaded || loop.configure(c) != LoopStatus::kOk || loop->activate() != LoopStatus::kOk) {
    r.end = LoopStatus::kWrongState;
    return r;
  }
  const sim::PhysicsWorld& w = loop.world();
  const int soles[2] = {w.frame_index(hrp4::kRightSole), w.frame_index(hrp4::kLeftSole)};
  const Eigen::Vector3d sole0[2] = {w.frame_pose(soles[0]).translation(),
                                    w.frame_pose(soles[1]).translation()};
  r.box_start_x_m = r.box_x_before_push_m = w.box_pose().translation().x();
  bool pushed = false;
  const int left_surface_frame = loop->scenario().surface_frames[3];
  LoopStatus st = LoopStatus::kOk;
  while (st == LoopStatus::kOk && r.ticks < 8000) {
    const Phase phase = firmware::current_phase(loop->scenario());
    const std::array<bool, 2> regulated = loop->scenario().regulated;
    const std::array<double, 2> target = loop->scenario().target_force_N;
    const wbc::VectorJ q_before = loop->input().q.joint_positions;
    const wbc::VectorV v_before = loop->input().v;
    {
      balance::test::AllocationGuard guard;
      st = loop->tick();
      const std::size_t n = guard.count();
      if (n > 0 && r.allocations == 0)
        std::printf("first allocation at tick %d (%s): %s\n", r.ticks, firmware::to_string(phase),
                    guard.report());
      r.allocations += n;
    }
    ++r.ticks;
    if (loop->output().status == wbc::ControllerStatus::kQpContinued) {
      ++r.qp_held;
      const wbc::VectorJ expected = q_before + firmware::kPeriodS * v_before.tail(q_before.size());
      if (loop->input().v != v_before ||
          (loop->input().q.joint_positions - expected).cwiseAbs().maxCoeff() > 1e-12)
        ++r.held_not_continued;
    } else if (loop->output().status != wbc::ControllerStatus::kOk) {
      ++r.qp_failures;
    }
    const balance::Region* region = loop->region_in_use();
    if (region == nullptr) {
      ++r.without_region;
    } else {
      const double m = balance::signed_margin_m(*region, loop->output().com_m);
      r.worst_margin_m = std::min(r.worst_margin_m, m);
      if (m < -1e-6) ++r.outside_region;
    }
    // Ground truth after the tick's physics.
    r.min_base_z_m = std::min(r.min_base_z_m, w.base_pose().translation().z());
    for (int f = 0; f < 2; ++f)
      r.max_slip_m = std::max(r.max_slip_m,
                              (w.frame_pose(soles[f]).translation() - sole0[f]).head<2>().norm());
    const double table_N = w.contact_force(sim::ContactPair::kRobotTable).z();
    const double box_N = -w.contact_force(sim::ContactPair::kRobotBox).x();  // normal: -x
    if (phase == Phase::kPush) pushed = true;
    if (!pushed) {
      r.box_x_before_push_m = w.box_pose().translation().x();
      r.max_left_force_before_push_N = std::max(r.max_left_force_before_push_N, box_N);
    }
    if (steady(phase)) {
      const double truth[2] = {table_N, box_N};
      for (int h = 0; h < 2; ++h) {
        if (!regulated[static_cast<std::size_t>(h)]) continue;
        const double e = target[static_cast<std::size_t>(h)] - truth[h];
        r.sum_sq[h] += e * e;
        ++r.samples[h];
      }
    }
    const wbc::ComAdmittanceTask& ca = loop->input().com_admittance;
    if (ca.enabled && loop->input().contacts[ca.contact].frame == left_surface_frame) {
      ++r.left_admittance_ticks;
      for (int k = 0; k < 2; ++k)
        r.left_admittance_abs_v[k] += std::abs(loop->output().com_admittance_velocity_mps(k));
    }
  }
  r.end = st;
  r.box_end_x_m = w.box_pose().translation().x();
  const firmware::LoopSummary& s = loop->finish();
  std::printf(
      "[%s] %d ticks: box %.1f mm (%.1f mm before the push, left force before it max %.1f N); "
      "true steady force RMS right %.2f N left %.2f N; worst margin %.1f mm; base min %.3f m; "
      "slip %.2f mm; QP failures %d, held ticks %d; allocations %zu; tick p50 %.0f p99 %.0f max "
      "%.0f us; "
      "left CoM admittance |vx| %.4f |vy| %.4f m/s summed over %d ticks; realtime %.2fx\n",
      scenario, r.ticks, 1e3 * (r.box_end_x_m - r.box_start_x_m),
      1e3 * (r.box_x_before_push_m - r.box_start_x_m), r.max_left_force_before_push_N, r.rms(0),
      r.rms(1), 1e3 * r.worst_margin_m, r.min_base_z_m, 1e3 * r.max_slip_m, r.qp_failures,
      r.qp_held, r.allocations, s.tick_p50_us, s.tick_p99_us, s.tick_max_us,
      r.left_admittance_abs_v[0], r.left_admittance_abs_v[1], r.left_admittance_ticks,
      s.wall_time_s > 0 ? s.time_s / s.wall_time_s : 0.0);
  return r;
}

void expect_completed_upright(const RunStats& r) {
  EXPECT_EQ(r.end, LoopStatus::kDone);
  EXPECT_EQ(r.qp_failures, 0);
  // The per-tick QP budget holds 1 tick of push-box, 2 of push-light-box (docs/qp-tick-budget.md).
  EXPECT_LE(r.qp_held, 2);
  EXPECT_EQ(r.held_not_continued, 0);
  EXPECT_EQ(r.without_region, 0);
  EXPECT_EQ(r.outside_region, 0) << "worst margin " << r.worst_margin_m;
  EXPECT_GT(r.min_base_z_m, kMinBaseHeight_m);
  EXPECT_LT(r.max_slip_m, kMaxFootSlip_m);
  EXPECT_EQ(r.allocations, 0u);
}

using firmware::test::log_without_timing;

// Scenario 2 (12.5 kg box), the main job's defaults: the box moves 15 cm, the robot stays up,
// the CoM stays in the region, steady forces track, and the left hand's CoM admittance (normal
// along x) moves the CoM along x and barely along y (the paper's figure 4).
// The run's log (17 digits) is also the first of the two runs of the worker mode's determinism
// check: worker mode (the region computed on its own thread) is reproducible to the last bit, a
// region is adopted a fixed number of ticks after its submission, whatever the thread's timing.
// The second run is 8 s long (the right hand's approach, guarded descent, touch at 5.8 s and
// force ramp, a region every 20 ticks, and the start of the left hand's approach) and logs the
// same numbers as the whole run's first 1600 ticks (one closed-loop run instead of two 8 s ones).
TEST(BoxPush, HeavyBoxIsPushed15cmAndWorkerRunsAreDeterministic) {
  const std::string log = temp_path("test_box_push_heavy.csv");
  const RunStats r = run_box("push-box", log, 0.0, 17);
  expect_completed_upright(r);
  // The per-tick QP budget holds the tick where the push starts, continued (checked above).
  EXPECT_EQ(r.qp_held, 1);
  EXPECT_NEAR(r.box_end_x_m - r.box_start_x_m, kPushDistance_m, kPushTolerance_m);
  // Before the push the box holds: 26 N is below the static friction (0.24 x 12.5 x 9.81 N).
  EXPECT_LT(std::abs(r.box_x_before_push_m - r.box_start_x_m), 0.002);
  EXPECT_GT(r.samples[0], 300);
  EXPECT_GT(r.samples[1], 200);
  EXPECT_LT(r.rms(0), kSteadyForceRms_N);
  EXPECT_LT(r.rms(1), kSteadyForceRms_N);
  ASSERT_GT(r.left_admittance_ticks, 200);
  EXPECT_GT(r.left_admittance_abs_v[0], 0.0);
  EXPECT_LT(r.left_admittance_abs_v[1], 0.1 * r.left_admittance_abs_v[0]);

  const std::string short_log = temp_path("test_box_push_det.csv");
  firmware::LoopConfig c;
  ASSERT_EQ(firmware::load_scenario("push-box", c.scenario).status,
            firmware::ScenarioFileStatus::kOk);
  c.duration_cap_s = 8.0;
  c.log_digits = 17;
  c.log_path = short_log;
  firmware::test::LoopUnderTest loop;
  ASSERT_EQ(loop.run(c), LoopStatus::kDone);
  // A worker region comes into use exactly region_latency_ticks after its contact set (twice
  // that when a request waited for the one in flight): the age is 0 on most ticks.
  const firmware::LoopSummary& s = loop->summary();
  const int regions = s.region_computations;
  EXPECT_GT(regions, 5);
  EXPECT_EQ(s.region_age_p50_ticks, 0u);
  EXPECT_GE(s.region_age_max_ticks, static_cast<uint64_t>(c.region_latency_ticks));
  EXPECT_LE(s.region_age_max_ticks, static_cast<uint64_t>(2 * c.region_latency_ticks));
  EXPECT_GE(s.region_stale_ticks, regions - 1);
  const std::vector<std::string> whole = log_without_timing(log);
  const std::vector<std::string> first = log_without_timing(short_log);
  ASSERT_EQ(first.size(), 1u + 1600u);
  ASSERT_EQ(whole.size(), 1u + static_cast<std::size_t>(r.ticks));
  int differing = 0;
  for (std::size_t i = 0; i < first.size(); ++i) differing += whole[i] == first[i] ? 0 : 1;
  EXPECT_EQ(differing, 0);
  for (const std::string& p : {log, short_log}) {
    std::filesystem::remove(p);
    std::filesystem::remove(firmware::snapshot_path_for(p));
  }
}

// Scenario 3 (7.5 kg box) as scripted: the left target scaled to the box weight (15.6 N) is
// below the box's sliding friction (0.24 x 7.5 x 9.81 = 17.7 N), so the box holds before the
// push, moves 15 cm, and the steady forces track as in scenario 2.
TEST(BoxPush, LightBoxHoldsItsScaledTarget) {
  const std::string log = temp_path("test_box_push_light_scaled.csv");
  const RunStats r = run_box("push-light-box", log);
  expect_completed_upright(r);
  EXPECT_NEAR(r.box_end_x_m - r.box_start_x_m, kPushDistance_m, kPushTolerance_m);
  EXPECT_LT(std::abs(r.box_x_before_push_m - r.box_start_x_m), 0.002);
  EXPECT_LT(r.rms(0), kSteadyForceRms_N);
  EXPECT_LT(r.rms(1), kSteadyForceRms_N);
  std::filesystem::remove(log);
  std::filesystem::remove(firmware::snapshot_path_for(log));
}

// The paper's scenario 3 (its 26 N left target on the 7.5 kg box): the box slides before the
// target is reached (kinetic friction 17.7 N), as in the paper's figure 5; the robot still
// completes upright.
TEST(BoxPush, LightBoxSlidesBeforeThePapersTarget) {
  const std::string log = temp_path("test_box_push_light.csv");
  const RunStats r = run_box("push-light-box", log, 26.0);
  expect_completed_upright(r);
  EXPECT_GT(r.box_x_before_push_m - r.box_start_x_m, 0.005);
  EXPECT_LT(r.max_left_force_before_push_N, 24.0);
  std::filesystem::remove(log);
  std::filesystem::remove(firmware::snapshot_path_for(log));
}

// Auto mode: every region of the push-box run has a declared worst case within the inline
// budget, so each is computed in the tick that needs it (age 0 on every tick) and the run is the
// inline mode's, bit for bit; with a budget no declaration fits, every region goes to the
// worker (age up to its latency). 6.8 s: the right hand's approach, guarded descent, touch
// (5.8 s) and the start of its force ramp.
TEST(BoxPush, AutoModeComputesFittingRegionsInTheTick) {
  const std::string paths[2] = {temp_path("test_box_push_auto.csv"),
                                temp_path("test_box_push_inline.csv")};
  const firmware::RegionMode modes[2] = {firmware::RegionMode::kAuto,
                                         firmware::RegionMode::kInline};
  for (int k = 0; k < 2; ++k) {
    firmware::LoopConfig c;
    ASSERT_EQ(firmware::load_scenario("push-box", c.scenario).status,
              firmware::ScenarioFileStatus::kOk);
    c.duration_cap_s = 6.8;
    c.log_digits = 17;
    c.log_path = paths[k];
    c.region_mode = modes[k];
    firmware::test::LoopUnderTest loop;
    ASSERT_EQ(loop.run(c), LoopStatus::kDone);
    const firmware::LoopSummary& s = loop->summary();
    EXPECT_GT(s.region_computations, 3);
    EXPECT_EQ(s.region_inline_computations, s.region_computations);
    EXPECT_EQ(s.region_age_max_ticks, 0u);
    EXPECT_EQ(s.region_stale_ticks, 0);
  }
  const std::vector<std::string> a = log_without_timing(paths[0]);
  const std::vector<std::string> b = log_without_timing(paths[1]);
  ASSERT_EQ(a.size(), 1u + 1360u);
  ASSERT_EQ(a.size(), b.size());
  int differing = 0;
  for (std::size_t i = 0; i < a.size(); ++i) differing += a[i] == b[i] ? 0 : 1;
  EXPECT_EQ(differing, 0);
  for (const std::string& p : paths) {
    std::filesystem::remove(p);
    std::filesystem::remove(firmware::snapshot_path_for(p));
  }
  // No declaration fits a budget of 1 instruction: the worker's, with its latency.
  firmware::LoopConfig c;
  ASSERT_EQ(firmware::load_scenario("push-box", c.scenario).status,
            firmware::ScenarioFileStatus::kOk);
  c.duration_cap_s = 6.8;
  c.region_mode = firmware::RegionMode::kAuto;
  c.region_inline_budget_instructions = 1;
  firmware::test::LoopUnderTest loop;
  ASSERT_EQ(loop.run(c), LoopStatus::kDone);
  const firmware::LoopSummary& s = loop->summary();
  EXPECT_GT(s.region_computations, 1);
  EXPECT_EQ(s.region_inline_computations, 0);
  EXPECT_GE(s.region_age_max_ticks, static_cast<uint64_t>(c.region_latency_ticks));
}

// The limit on held ticks in a row, in the loop: at a budget of 1 change the push-box run holds
// one tick (tick 1160, the right palm's touch at 5.8 s, 2 changes) and converges the next. A
// limit of 1 held tick makes it a QP fault (the event's value: the status kQpContinued); a limit
// of 2 lets it converge with no fault. 6 s each.
TEST(BoxPush, HeldTicksInARowUpToTheLimitAreAQpFault) {
  for (const int limit : {1, 2}) {
    firmware::LoopConfig c;
    ASSERT_EQ(firmware::load_scenario("push-box", c.scenario).status,
              firmware::ScenarioFileStatus::kOk);
    c.duration_cap_s = 6.0;
    c.qp_changes_per_tick = 1;
    c.qp_continued_ticks_limit = limit;
    firmware::test::LoopUnderTest loop;
    (void)loop.run(c);
    const firmware::LoopSummary& s = loop->summary();
    EXPECT_GE(s.qp_held_ticks, 1) << "limit " << limit;
    if (limit == 1) {
      EXPECT_EQ(s.detected.fault, firmware::MonitorFault::kQpFailure);
      EXPECT_EQ(s.detected.device, firmware::MonitorDevice::kController);
      EXPECT_EQ(s.detected.value, static_cast<double>(wbc::ControllerStatus::kQpContinued));
    } else {
      EXPECT_EQ(s.detected.fault, firmware::MonitorFault::kNone);
      EXPECT_EQ(s.qp_held_ticks, 1);
      EXPECT_EQ(s.qp_failures, 0);
    }
  }
}

// The start: the first tick's QP would start from the equality-only working set, 2 active-set
// changes in the standing stance (more in a multi-contact one). ControlStep::start() solves
// the start input once without the per-tick budget, so even a budget of 1 holds no tick at the
// start (without that solve the first tick is held). 0.1 s: 20 ticks.
TEST(BoxPush, StartHoldsNoTickAtThePerTickBudget) {
  firmware::LoopConfig c;
  ASSERT_EQ(firmware::load_scenario("push-box", c.scenario).status,
            firmware::ScenarioFileStatus::kOk);
  c.duration_cap_s = 0.1;
  c.qp_changes_per_tick = 1;
  firmware::test::LoopUnderTest loop;
  ASSERT_EQ(loop.run(c), LoopStatus::kDone);
  const firmware::LoopSummary& s = loop->summary();
  EXPECT_EQ(s.ticks, 20u);
  EXPECT_EQ(s.qp_held_ticks, 0);
  EXPECT_EQ(s.qp_failures, 0);
  EXPECT_LE(s.qp_iterations_max, 1);
  EXPECT_EQ(s.detected.fault, firmware::MonitorFault::kNone);
}

}  // namespace
