// Tests of the controller executable's loop (firmware::ControlLoop) running the paper's
// scenario 1 (right-hand force regulation on the table) on the ODE simulation through the HAL.
// Oracles are the simulator's ground truth, never the loop's own numbers: the palm-table
// contact force summed by ODE (ContactPair::kRobotTable), the palm's true pose, the joints'
// true angles. Also: determinism of the log, and a HAL fault mid-run.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "balance/region_queries.hpp"
#include "firmware/control_loop.hpp"
#include "firmware/scenario.hpp"
#include "firmware/scenario_file.hpp"
#include "hrp4/hrp4.hpp"
#include "sim_robot_fixture.hpp"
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

firmware::LoopConfig hand_force_config(const std::string& log) {
  firmware::LoopConfig c;
  EXPECT_EQ(firmware::load_scenario("force-regulation", c.scenario).status,
            firmware::ScenarioFileStatus::kOk);
  c.region_mode = firmware::RegionMode::kInline;
  c.log_path = log;
  return c;
}

// Measured on scenario 1 with the default servo (Kp_j = 100 effort_j), admittance and CoM
// admittance (k_ad = 1): 1.4-1.8 N RMS on the true contact force; the bound leaves room for
// other machines' floating-point and the worker's region timing.
constexpr double kForceRmsTolerance_N = 3.0;

bool regulated_phase(Phase p) { return p == Phase::kRightHold || p == Phase::kRightCosine; }

TEST(Scenario, DurationsAndPhases) {
  firmware::ScenarioScript hand, box;
  ASSERT_EQ(firmware::load_scenario("force-regulation", hand).status,
            firmware::ScenarioFileStatus::kOk);
  ASSERT_EQ(firmware::load_scenario("push-box", box).status, firmware::ScenarioFileStatus::kOk);
  EXPECT_NEAR(firmware::scenario_duration_s(hand), 19.0, 1e-12);
  EXPECT_NEAR(firmware::scenario_duration_s(box), 34.5, 1e-12);
  EXPECT_EQ(firmware::smooth_step(-1.0), 0.0);
  EXPECT_EQ(firmware::smooth_step(2.0), 1.0);
  EXPECT_NEAR(firmware::smooth_step(0.5), 0.5, 1e-15);
}

// A drive fault mid-run (palm on the table): the loop stops with the fault reported, and the
// robot holds its last command (true joint angles stay near it, the base does not fall). The
// run's log (17 digits) goes to `log`.
void expect_hal_fault_stops_the_loop_and_the_robot_holds(const std::string& log) {
  firmware::test::LoopUnderTest loop;
  firmware::LoopConfig c = hand_force_config(log);
  c.log_digits = 17;
  ASSERT_EQ(loop.configure(c), LoopStatus::kOk);
  ASSERT_EQ(loop->activate(), LoopStatus::kOk);
  // 7.8 s: the right hold runs from 7.3 to 8.3 s (after the guarded descent touches at 5.8 s).
  for (int k = 0; k < 1560; ++k) ASSERT_EQ(loop->tick(), LoopStatus::kOk) << k;
  ASSERT_EQ(firmware::current_phase(loop->scenario()), Phase::kRightHold);
  const hal::Commands last = loop->commands();
  hal::Fault f;
  f.device = hal::Device::kJoint;
  f.index = 3;
  f.reason = hal::FaultReason::kDriveFault;
  f.detail = 0x2310;
  loop.sim_hal().inject_fault(f);
  EXPECT_EQ(loop->tick(), LoopStatus::kHalFault);
  EXPECT_EQ(loop->tick(), LoopStatus::kWrongState);  // stopped
  const firmware::LoopSummary& s = loop->finish();
  EXPECT_EQ(s.outcome, LoopStatus::kHalFault);
  EXPECT_EQ(s.fault.device, hal::Device::kJoint);
  EXPECT_EQ(s.fault.index, 3);
  EXPECT_EQ(s.fault.reason, hal::FaultReason::kDriveFault);
  EXPECT_EQ(s.fault.detail, 0x2310u);
  EXPECT_EQ(loop.sim_hal().state(), hal::LifecycleState::kFault);
  // The physics goes on (the HAL steps it in kFault) with the drives on the last command.
  const sim::PhysicsWorld& w = loop.world();
  const double base_z0 = w.base_pose().translation().z();
  sim::SimRobotHal& h = loop.sim_hal();
  for (int k = 0; k < 100; ++k)
    EXPECT_EQ(h.wait_for_tick(h.now_ns() + 5'000'000), hal::HalStatus::kFault);
  double worst = 0.0;
  for (int j = 0; j < last.count; ++j)
    worst = std::max(worst, std::abs(w.joint_position(h.world_joint(j)) -
                                     last.position_rad[static_cast<std::size_t>(j)]));
  std::printf("[fault] after 0.5 s of hold: max |q - q_cmd| %.4f rad, base z %.4f -> %.4f m\n",
              worst, base_z0, w.base_pose().translation().z());
  EXPECT_LT(worst, 0.05);  // the finite servo stiffness lets loaded joints sag a little
  EXPECT_NEAR(w.base_pose().translation().z(), base_z0, 0.01);
}

using firmware::test::log_without_timing;

// The whole scenario 1, inline region: no QP failure, the command CoM inside the region the
// QP used on every tick, the true table force tracks the target, the hand leaves. Then the HAL
// fault run above. The two runs are also the determinism check: two runs of the same scenario
// (inline region: no thread timing involved) log the same numbers to the last bit (17
// significant digits) up to the fault's injection, through the approach, the guarded descent,
// the touch (5.8 s) and into the hold (7.8 s, 1560 ticks). (Two closed-loop runs instead of
// four: the determinism check had two 6.5 s runs of its own.)
TEST(Scenario, HandForceRegulationCompletesHalFaultHoldsAndRunsAreDeterministic) {
  firmware::test::LoopUnderTest loop;
  const std::string log = temp_path("test_scenario_hand.csv");
  firmware::LoopConfig config = hand_force_config(log);
  config.log_digits = 17;
  ASSERT_EQ(loop.configure(config), LoopStatus::kOk);
  ASSERT_EQ(loop->activate(), LoopStatus::kOk);
  const sim::PhysicsWorld& w = loop.world();
  const int palm = w.frame_index(hrp4::kRightPalm);
  ASSERT_GE(palm, 0);
  int ticks = 0, without_region = 0, outside = 0, failures = 0;
  double worst_margin = 1e9, sum_sq = 0.0, max_err = 0.0;
  int regulated = 0;
  double peak_force = 0.0;
  const int soles[2] = {w.frame_index(hrp4::kRightSole), w.frame_index(hrp4::kLeftSole)};
  const Eigen::Vector3d sole0[2] = {w.frame_pose(soles[0]).translation(),
                                    w.frame_pose(soles[1]).translation()};
  double min_base_z = 1e9, max_slip = 0.0;
  // The paper's CoM admittance (its K from the moment balance): a force below the target moves
  // the CoM towards the hand (forward and right), above it away. Checked on the reference
  // velocity the loop gives the QP against the true force error and the hand's direction.
  int admittance_ticks = 0, admittance_agree = 0;
  LoopStatus st = LoopStatus::kOk;
  while (st == LoopStatus::kOk && ticks < 4000) {
    const double target = loop->scenario().target_force_N[0];
    const Phase phase = firmware::current_phase(loop->scenario());
    st = loop->tick();
    ++ticks;
    if (loop->output().status != wbc::ControllerStatus::kOk) ++failures;
    // Independent check of the margin: the region in use against the QP's CoM.
    const balance::Region* r = loop->region_in_use();
    if (r == nullptr) {
      ++without_region;
    } else {
      const double m = balance::signed_margin_m(*r, loop->output().com_m);
      worst_margin = std::min(worst_margin, m);
      if (m < -1e-6) ++outside;
    }
    // Ground truth: the table's force on the robot (vertical), after the tick's physics.
    const double truth_N = w.contact_force(sim::ContactPair::kRobotTable).z();
    peak_force = std::max(peak_force, truth_N);
    min_base_z = std::min(min_base_z, w.base_pose().translation().z());
    for (int f = 0; f < 2; ++f)
      max_slip =
          std::max(max_slip, (w.frame_pose(soles[f]).translation() - sole0[f]).head<2>().norm());
    if (regulated_phase(phase) && loop->input().com_admittance.enabled &&
        std::abs(target - truth_N) > 1.0) {
      const Eigen::Vector3d hand = w.frame_pose(palm).translation();
      const Eigen::Vector3d feet =
          0.5 * (w.frame_pose(soles[0]).translation() + w.frame_pose(soles[1]).translation());
      const Eigen::Vector2d towards = (hand - feet).head<2>().normalized();
      const double v = towards.dot(loop->output().com_admittance_velocity_mps.head<2>());
      ++admittance_ticks;
      admittance_agree += (v > 0.0) == (target - truth_N > 0.0) ? 1 : 0;
    }
    if (regulated_phase(phase)) {
      const double e = target - truth_N;
      sum_sq += e * e;
      max_err = std::max(max_err, std::abs(e));
      ++regulated;
    }
  }
  const firmware::LoopSummary& s = loop->finish();
  const double rms = regulated > 0 ? std::sqrt(sum_sq / regulated) : 1e9;
  std::printf(
      "[hand force] %d ticks, %d regulated: true-force error RMS %.2f N max %.2f N, "
      "peak %.1f N; logged (estimated) RMS %.2f max %.2f; worst margin %.1f mm; tick "
      "p50 %.0f p99 %.0f max %.0f us; QP iterations max %d\n",
      ticks, regulated, rms, max_err, peak_force, s.force_error[0].rms(), s.force_error[0].max_abs,
      1e3 * worst_margin, s.tick_p50_us, s.tick_p99_us, s.tick_max_us, s.qp_iterations_max);
  EXPECT_EQ(st, LoopStatus::kDone);
  EXPECT_EQ(s.outcome, LoopStatus::kDone);
  EXPECT_EQ(failures, 0);
  EXPECT_EQ(s.qp_failures, 0);
  EXPECT_EQ(without_region, 0);
  EXPECT_EQ(outside, 0) << "worst margin " << worst_margin;
  // Inline: the QP at tick k uses the region of tick k's contact set.
  EXPECT_EQ(s.region_age_max_ticks, 0u);
  EXPECT_EQ(s.region_stale_ticks, 0);
  EXPECT_GT(regulated, 900);  // 1 + 4 + 1 s of regulation
  EXPECT_LT(rms, kForceRmsTolerance_N);
  // The hand left: no table force, the true palm well above the table.
  EXPECT_LT(std::abs(w.contact_force(sim::ContactPair::kRobotTable).z()), 1e-6);
  EXPECT_GT(w.frame_pose(palm).translation().z(), 0.70 + 0.05);
  EXPECT_EQ(s.log_records_dropped, 0u);
  EXPECT_FALSE(s.fell);
  EXPECT_GT(min_base_z, 0.60);
  EXPECT_LT(max_slip, 0.005);
  EXPECT_EQ(s.detected.fault, firmware::MonitorFault::kNone);
  std::printf("[hand force] CoM admittance towards the hand with the force error: %d / %d ticks\n",
              admittance_agree, admittance_ticks);
  EXPECT_GT(admittance_ticks, 100);
  EXPECT_GT(admittance_agree, 0.95 * admittance_ticks);

  const std::string fault_log = temp_path("test_scenario_fault.csv");
  expect_hal_fault_stops_the_loop_and_the_robot_holds(fault_log);
  const std::vector<std::string> a = log_without_timing(log);
  const std::vector<std::string> b = log_without_timing(fault_log);
  ASSERT_EQ(a.size(), 1u + static_cast<std::size_t>(ticks));
  constexpr std::size_t kCompared = 1u + 1560u;  // header + 7.8 s of 5 ms ticks
  ASSERT_GE(b.size(), kCompared);
  int differing = 0;
  for (std::size_t i = 0; i < kCompared; ++i) differing += a[i] == b[i] ? 0 : 1;
  EXPECT_EQ(differing, 0);
  // The timing columns were removed, nothing else (43 + 4 x 11 columns remain).
  EXPECT_NE(a[0].find("rh_meas_fn_N"), std::string::npos);
  EXPECT_EQ(a[0].find("_us,"), std::string::npos);
  for (const std::string& p : {log, fault_log}) {
    std::filesystem::remove(p);
    std::filesystem::remove(firmware::snapshot_path_for(p));
  }
}

// The simulator's saturated-P servo (sim::ServoConfig::stiffness_per_effort_per_rad, added
// for the force regulation): standing still, every loaded joint settles where its torque bound
// equals its load, |q_cmd - q| = (|tau| - margin) / Kp_j, tau the joint torque ODE reports.
TEST(Scenario, SimServoStiffnessIsASaturatedPServo) {
  sim::SceneConfig c;
  c.robot = test_support::sim_robot(hrp4::default_urdf_path());
  c.table.enabled = false;
  c.box.enabled = false;
  c.servo.stiffness_per_effort_per_rad = 100.0;
  sim::PhysicsWorld w;
  ASSERT_EQ(w.create(c), sim::Status::kOk);
  std::vector<double> q(static_cast<std::size_t>(w.num_joints()), 0.0);
  for (const hrp4::JointAngleDeg& ja : hrp4::kHalfSitting)
    q[static_cast<std::size_t>(w.joint_index(ja.joint))] = ja.degrees * M_PI / 180.0;
  ASSERT_EQ(w.reset(q), sim::Status::kOk);
  ASSERT_EQ(w.step(1500), sim::Status::kOk);
  int checked = 0;
  for (int j = 0; j < w.num_joints(); ++j) {
    const double tau = std::abs(w.joint_torque(j));
    if (tau < 2.0) continue;  // unloaded joints sit inside the margin
    const double kp = 100.0 * w.joint_effort_limit(j);
    const double expected = (tau - c.servo.stiffness_margin_Nm) / kp;
    const double err = std::abs(q[static_cast<std::size_t>(j)] - w.joint_position(j));
    EXPECT_NEAR(err, expected, 0.05 * expected + 2e-5) << w.joint_name(j) << " tau " << tau;
    ++checked;
  }
  EXPECT_GE(checked, 6);  // at least the legs' pitch joints carry the weight
}

}  // namespace
