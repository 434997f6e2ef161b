// False-positive calibration of the input monitor on the healthy closed loop: scenario 1 (the
// right palm regulated on the table) in the ODE simulation through the HAL, 8 s of controller
// time (stand, approach, descent, ramp-in, hold, the start of the cosine). The monitor with its
// default settings must report nothing; the test prints the measured extremes against the
// thresholds so the margins can be judged.
//
// The readings: sim::SimRobotHal::read() samples the world once per simulated instant and
// returns the same sample for every later read at that instant (sim_robot_hal.hpp), so reading
// just before tick() gives exactly the sample tick() then reads, and changes nothing.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <memory>

#include "firmware/control_loop.hpp"
#include "firmware/input_monitor.hpp"
#include "firmware/scenario.hpp"
#include "firmware/scenario_file.hpp"
#include "test_loop_setup.hpp"

namespace {

using firmware::ContactExpectation;
using firmware::LoopStatus;
using firmware::MonitorEvent;
using firmware::MonitorFault;

constexpr const char* kSensorNames[4] = {"right ankle", "left ankle", "right wrist", "left wrist"};
constexpr const char* kSlotNames[4] = {"rf", "lf", "rh", "lh"};

TEST(InputMonitorSim, HealthyHandForceRunRaisesNoFault) {
  firmware::test::LoopUnderTest loop;
  firmware::LoopConfig config;
  ASSERT_EQ(firmware::load_scenario("force-regulation", config.scenario).status,
            firmware::ScenarioFileStatus::kOk);
  config.duration_cap_s = 8.0;
  config.region_mode = firmware::RegionMode::kInline;
  ASSERT_EQ(loop.configure(config), LoopStatus::kOk);
  ASSERT_EQ(loop->activate(), LoopStatus::kOk);

  firmware::MonitorSettings settings;
  settings.joint_count = loop->model().n_joints;
  firmware::MonitorState state;
  ASSERT_EQ(firmware::configure_monitor(settings, state), firmware::MonitorStatus::kOk);

  // Independent bookkeeping of the largest per-tick force step (where and when), from the
  // readings themselves.
  std::array<double, 4> max_step{};
  std::array<double, 4> max_step_settled{};  // after the first 0.1 s (the robot settling)
  constexpr int kSettleTicks = 20;
  std::array<int, 4> max_step_tick{-1, -1, -1, -1};
  std::array<firmware::Phase, 4> max_step_phase{};
  std::array<Eigen::Vector3d, 4> previous;
  previous.fill(Eigen::Vector3d::Zero());
  std::array<bool, 4> have_previous{};
  double min_foot_N = 1e9, min_hand_ratio = 1e9;

  hal::Readings r;
  int ticks = 0, faults = 0;
  MonitorEvent first{};
  int first_tick = -1;
  LoopStatus st = LoopStatus::kOk;
  while (st == LoopStatus::kOk) {
    ASSERT_EQ(loop.sim_hal().read(r), hal::HalStatus::kOk);
    st = loop->tick();
    ASSERT_TRUE(st == LoopStatus::kOk || st == LoopStatus::kDone) << firmware::to_string(st);
    const firmware::Phase phase = firmware::current_phase(loop->scenario());

    MonitorEvent e;
    auto note = [&](MonitorFault f) {
      if (f == MonitorFault::kNone) return;
      ++faults;
      if (first_tick < 0) {
        first_tick = ticks;
        first = e;
      }
    };
    note(firmware::monitor_readings(settings, state, r, &e));

    // Contacts: both feet in support (each carries well over 100 N standing); a hand in the
    // controller's contact set is expected, with its force target as the minimum once that is
    // >= 10 N (below, during the ramps, no force requirement); its normal force is the loop's
    // measured one.
    const firmware::Estimate& est = loop->estimate_now();
    const firmware::ScenarioState& sc = loop->scenario();
    std::array<ContactExpectation, 4> expected{};
    std::array<double, 4> normal{};
    for (int f = 0; f < 2; ++f) {
      const auto k = static_cast<std::size_t>(f);
      expected[k] = {true, 100.0};
      normal[k] = est.foot_normal_force_N[k];
      min_foot_N = std::min(min_foot_N, normal[k]);
    }
    for (int h = 0; h < 2; ++h) {
      const auto k = static_cast<std::size_t>(2 + h);
      const firmware::ContactLog& cl = loop->last_record().contacts[k];
      const double target = sc.target_force_N[static_cast<std::size_t>(h)];
      const bool regulated = cl.active != 0 && target >= 10.0;
      if (cl.active != 0) expected[k] = {true, regulated ? target : 0.0};
      // A hand in the contact set: its normal force; a free hand: any force counts.
      normal[k] = cl.active != 0 ? cl.measured_normal_force_N
                                 : est.hand_contact_force_N[static_cast<std::size_t>(h)].norm();
      if (regulated)
        min_hand_ratio = std::min(min_hand_ratio, normal[k] / expected[k].min_normal_force_N);
    }
    note(firmware::monitor_contacts(settings, state, expected, normal, r.time_ns, &e));
    const wbc::ControllerStatus cs = loop->output().status;
    const firmware::QpOutcome outcome =
        cs == wbc::ControllerStatus::kOk            ? firmware::QpOutcome::kSolved
        : cs == wbc::ControllerStatus::kQpContinued ? firmware::QpOutcome::kContinued
                                                    : firmware::QpOutcome::kFailed;
    note(firmware::monitor_controller(settings, state, outcome, static_cast<uint8_t>(cs), r.time_ns,
                                      &e));

    for (int s = 0; s < 4; ++s) {
      const auto k = static_cast<std::size_t>(s);
      const hal::ForceTorqueReading& f = r.force_torque[k];
      if (!f.valid) {
        have_previous[k] = false;
        continue;
      }
      if (have_previous[k]) {
        const double d = (f.force_N - previous[k]).norm();
        if (ticks >= kSettleTicks) max_step_settled[k] = std::max(max_step_settled[k], d);
        if (d > max_step[k]) {
          max_step[k] = d;
          max_step_tick[k] = ticks;
          max_step_phase[k] = phase;
        }
      }
      previous[k] = f.force_N;
      have_previous[k] = true;
    }
    ++ticks;
  }
  const firmware::LoopSummary& summary = loop->finish();
  EXPECT_EQ(st, LoopStatus::kDone);
  EXPECT_GE(ticks, 1600);

  const firmware::MonitorStats& m = state.stats;
  std::printf("ticks %d, qp failures %d, fell %d\n", ticks, summary.qp_failures,
              static_cast<int>(summary.fell));
  for (int s = 0; s < 4; ++s) {
    const auto k = static_cast<std::size_t>(s);
    std::printf(
        "%-11s  max|dF| %7.2f N (limit %5.0f, at tick %4d %s; after 0.1 s %6.2f N)  max|F_k| "
        "%7.2f N (range %4.0f)  max|T_k| %6.2f N m (range %3.0f)  longest repeat %d (frozen at "
        "%d)  stale %d\n",
        kSensorNames[s], m.max_force_step_N[k], settings.spike_N[k], max_step_tick[k],
        firmware::to_string(max_step_phase[k]), max_step_settled[k], m.max_force_abs_N[k],
        settings.force_range_N[k], m.max_torque_abs_Nm[k], settings.torque_range_Nm[k],
        m.max_ft_repeat_ticks[k], settings.frozen_ticks, m.max_ft_stale_ticks[k]);
  }
  std::printf(
      "imu: longest repeat %d, |q|-1 %.2e, max gyro %.3f rad/s, max accel %.2f m/s^2; joints "
      "stale %d; max stamp age %lld ns\n",
      m.max_imu_repeat_ticks, m.max_quaternion_norm_error, m.max_gyro_radps, m.max_accel_mps2,
      m.max_joint_stale_ticks, static_cast<long long>(m.max_stamp_age_ns));
  for (int c = 0; c < 4; ++c) {
    const auto k = static_cast<std::size_t>(c);
    std::printf(
        "contact %s: min measured/expected %.3f (-1: never expected; lost below %.2f), longest low "
        "run %d (limit "
        "%d), max force when not expected %.2f N (limit %.0f), longest run above %d\n",
        kSlotNames[c], m.min_contact_ratio[k] < 1e8 ? m.min_contact_ratio[k] : -1.0,
        settings.contact_lost_fraction, m.max_contact_low_ticks[k], settings.contact_lost_ticks,
        m.max_unexpected_force_N[k], settings.unexpected_contact_N[k], m.max_unexpected_ticks[k]);
  }
  std::printf("min foot normal force %.1f N, min regulated hand ratio %.3f\n", min_foot_N,
              min_hand_ratio);

  EXPECT_EQ(faults, 0) << "first at tick " << first_tick << ": " << firmware::to_string(first.fault)
                       << " " << firmware::to_string(first.device) << " " << first.index
                       << " value " << first.value;
  for (int s = 0; s < 4; ++s)  // the independent count agrees with the monitor's
    EXPECT_NEAR(max_step[static_cast<std::size_t>(s)],
                m.max_force_step_N[static_cast<std::size_t>(s)], 1e-9);
  // The run did exercise the hand contact (regulated long enough to be monitored).
  EXPECT_LT(m.min_contact_ratio[2], 1e8);
}

}  // namespace
