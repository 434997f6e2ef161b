// Input monitor (firmware_monitor) on synthetic reading streams: a standing HRP-4-class robot
// (34 joints, body weight swaying between the ankles, the right hand regulated on a table, an
// IMU), with seeded sensor noise and ADC / encoder quantization. Oracles: the stream is healthy
// by construction (no fault may be reported: false positives), and each fault is injected at a
// known tick, so the detection tick is checked against the bound the settings define (e.g. a
// frozen sensor cannot be told from a live one before N repeats, and must be after N).
#include <gtest/gtest.h>

#include <alloc_counter.hpp>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "firmware/input_monitor.hpp"

namespace {

using firmware::ContactExpectation;
using firmware::MonitorDevice;
using firmware::MonitorEvent;
using firmware::MonitorFault;
using firmware::MonitorSettings;
using firmware::MonitorState;
using firmware::MonitorStatus;
using firmware::QpOutcome;

constexpr int64_t kPeriodNs = 5'000'000;
constexpr double kPeriodS = 0.005;
constexpr int kJoints = 34;
constexpr double kWeight_N = 39.0 * 9.81;
constexpr double kPi = std::numbers::pi;
constexpr int kRa = 0, kLa = 1, kRw = 2, kLw = 3;  // hal::ForceSensor order

double quantize(double x, double lsb) { return std::round(x / lsb) * lsb; }

// A healthy standing robot. Everything smooth plus noise; the right hand's force follows
// scenario 1's profile (ramp to 50 N at 1..2 s, cosine 50 -> 17 -> 50 N, period 4 s).
class Stream {
 public:
  explicit Stream(uint32_t seed) : rng_(seed) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int i = 0; i < kJoints; ++i) {
      q0_[i] = 0.5 * u(rng_);
      phase_[i] = kPi * u(rng_);
      // Half the joints perfectly still and noiseless: their quantized encoder value repeats
      // for the whole run (legitimate for a still joint).
      amplitude_[i] = i % 2 == 0 ? 0.0 : 0.02;
    }
  }

  int tick() const { return tick_; }

  // The right hand's regulated force target at time t (0 before the contact).
  static double hand_target_N(double t) {
    if (t < 1.0) return 0.0;
    if (t < 2.0) return 50.0 * (t - 1.0);
    return 33.5 + 16.5 * std::cos(2.0 * kPi * (t - 2.0) / 4.0);
  }

  // Normal forces the estimator would give (ankle Fz minus the foot; wrist minus the hand).
  std::array<double, 4> normal_forces() const { return normal_N_; }

  std::array<ContactExpectation, 4> expectations() const {
    const double t = static_cast<double>(tick_ - 1) * kPeriodS;  // the last generated tick
    std::array<ContactExpectation, 4> e{};
    e[0] = {true, 100.0};
    e[1] = {true, 100.0};
    const double target = hand_target_N(t);
    if (target >= 10.0) e[2] = {true, target};
    return e;
  }

  hal::Readings next() {
    const double t = static_cast<double>(tick_) * kPeriodS;
    const int64_t stamp = static_cast<int64_t>(tick_) * kPeriodNs;
    hal::Readings r;
    r.time_ns = stamp;
    // Joints: 2^18 counts per revolution, ~1 count of noise on the moving ones.
    const double lsb = 2.0 * kPi / static_cast<double>(1 << 18);
    r.joints.count = kJoints;
    r.joints.torque_available = true;
    r.joints.stamp_ns = stamp;
    for (int i = 0; i < kJoints; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const double w = 2.0 * kPi * 0.3;
      const double a = amplitude_[i];
      const double noisy = a > 0.0 ? 1.0 : 0.0;
      r.joints.position_rad[k] =
          quantize(q0_[i] + a * std::sin(w * t + phase_[i]) + noisy * 2e-5 * n_(rng_), lsb);
      r.joints.velocity_radps[k] = a * w * std::cos(w * t + phase_[i]) + noisy * 1e-3 * n_(rng_);
      r.joints.torque_Nm[k] = 10.0 * std::sin(w * t + phase_[i]) + 0.05 * n_(rng_);
    }
    // FT: 16-bit-class ADC (1/32 N, 1/1024 N m), noise 0.5 N / 0.02 N m on the ankles, 0.2 N /
    // 0.005 N m on the wrists.
    const double sway = 0.3 * std::sin(2.0 * kPi * 0.3 * t);
    const double hand = hand_target_N(t) + (t >= 1.0 ? 3.0 * std::sin(2.0 * kPi * 1.3 * t) : 0.0);
    const double foot_weight_N = 1.0 * 9.81, hand_weight_N = 0.5 * 9.81;
    const std::array<double, 4> fz{0.5 * (kWeight_N - hand) * (1.0 + sway) + foot_weight_N,
                                   0.5 * (kWeight_N - hand) * (1.0 - sway) + foot_weight_N,
                                   hand + hand_weight_N,
                                   hand_weight_N + 2.0 * std::sin(2.0 * kPi * 0.7 * t)};
    for (int s = 0; s < 4; ++s) {
      const auto k = static_cast<std::size_t>(s);
      const bool ankle = s < 2;
      const double fn = ankle ? 0.5 : 0.2, tn = ankle ? 0.02 : 0.005;
      hal::ForceTorqueReading& f = r.force_torque[k];
      f.valid = true;
      f.stamp_ns = stamp;
      const double c = std::cos(2.0 * kPi * 0.3 * t + s);
      f.force_N = {quantize(5.0 * c + fn * n_(rng_), 1.0 / 32),
                   quantize(-3.0 * c + fn * n_(rng_), 1.0 / 32),
                   quantize(fz[k] + fn * n_(rng_), 1.0 / 32)};
      f.torque_Nm = {quantize((ankle ? 8.0 : 0.5) * c + tn * n_(rng_), 1.0 / 1024),
                     quantize((ankle ? -6.0 : 0.3) * c + tn * n_(rng_), 1.0 / 1024),
                     quantize(0.1 * c + tn * n_(rng_), 1.0 / 1024)};
      normal_N_[k] = f.force_N.z() - (ankle ? foot_weight_N : hand_weight_N);
    }
    // IMU: a small sway about x; 16-bit gyro (2000 deg/s) and accelerometer (16 g).
    const double tilt = 0.01 * std::sin(2.0 * kPi * 0.3 * t);
    const double tilt_rate = 0.01 * 2.0 * kPi * 0.3 * std::cos(2.0 * kPi * 0.3 * t);
    r.imu.valid = true;
    r.imu.stamp_ns = stamp;
    r.imu.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX()));
    const double g_lsb = 34.9 / 32768.0, a_lsb = 157.0 / 32768.0;
    r.imu.angular_velocity_radps = {quantize(tilt_rate + 0.002 * n_(rng_), g_lsb),
                                    quantize(0.002 * n_(rng_), g_lsb),
                                    quantize(0.002 * n_(rng_), g_lsb)};
    r.imu.linear_acceleration_mps2 = {quantize(0.02 * n_(rng_), a_lsb),
                                      quantize(9.81 * std::sin(tilt) + 0.02 * n_(rng_), a_lsb),
                                      quantize(9.81 * std::cos(tilt) + 0.02 * n_(rng_), a_lsb)};
    ++tick_;
    return r;
  }

 private:
  std::mt19937 rng_;
  std::normal_distribution<double> n_{0.0, 1.0};
  int tick_ = 0;
  std::array<double, kJoints> q0_{}, phase_{}, amplitude_{};
  std::array<double, 4> normal_N_{};
};

struct Detection {
  int tick = -1;  // first tick with a fault (-1: none)
  MonitorEvent event;
};

using Injector =
    std::function<void(int tick, hal::Readings& r, std::array<double, 4>& normal_N,
                       std::array<ContactExpectation, 4>& expected, QpOutcome& outcome)>;

// Runs `ticks` ticks of readings + contacts + controller through the monitor, the injector
// editing each tick's inputs; returns the first fault.
Detection run(const MonitorSettings& settings, uint32_t seed, int ticks, const Injector& inject,
              MonitorState* out_state = nullptr) {
  MonitorState st;
  EXPECT_EQ(firmware::configure_monitor(settings, st), MonitorStatus::kOk);
  Stream stream(seed);
  Detection d;
  for (int k = 0; k < ticks && d.tick < 0; ++k) {
    hal::Readings r = stream.next();
    std::array<double, 4> normal = stream.normal_forces();
    std::array<ContactExpectation, 4> expected = stream.expectations();
    QpOutcome outcome = QpOutcome::kSolved;
    if (inject) inject(k, r, normal, expected, outcome);
    MonitorEvent e;
    if (firmware::monitor_readings(settings, st, r, &e) != MonitorFault::kNone) {
      d = {k, e};
      break;
    }
    if (firmware::monitor_contacts(settings, st, expected, normal, r.time_ns, &e) !=
        MonitorFault::kNone) {
      d = {k, e};
      break;
    }
    if (firmware::monitor_controller(settings, st, outcome, 3, r.time_ns, &e) !=
        MonitorFault::kNone) {
      d = {k, e};
      break;
    }
  }
  if (out_state != nullptr) *out_state = st;
  return d;
}

constexpr int kT0 = 1500;  // injection tick: inside the regulated hand phase

// --- False positives ----------------------------------------------------------------------

TEST(InputMonitor, HealthyNoisyStreamsRaiseNoFault) {
  const MonitorSettings s;
  for (uint32_t seed : {1u, 2u, 3u, 4u, 5u}) {
    MonitorState st;
    const Detection d = run(s, seed, 4000, nullptr, &st);
    EXPECT_EQ(d.tick, -1) << "seed " << seed << ": " << firmware::to_string(d.event.fault) << " "
                          << firmware::to_string(d.event.device) << " " << d.event.index
                          << " value " << d.event.value;
    EXPECT_EQ(st.stats.reading_ticks, 4000u);
    for (int f = 0; f < firmware::kMonitorFaultCount; ++f)
      EXPECT_EQ(st.stats.detections[static_cast<std::size_t>(f)], 0u)
          << firmware::to_string(static_cast<MonitorFault>(f));
    // The stream is what it claims to be: still joints repeat, forces move, the hand contact
    // was monitored.
    EXPECT_GT(st.stats.max_force_step_N[kRa], 0.5);
    EXPECT_LT(st.stats.min_contact_ratio[2], 1.0);
    EXPECT_GT(st.stats.min_contact_ratio[2], 0.5);
  }
}

// --- NaN: the same tick --------------------------------------------------------------------

struct NanCase {
  const char* name;
  MonitorDevice device;
  int index;
  std::function<void(hal::Readings&)> inject;
};

TEST(InputMonitor, NonFiniteValueDetectedTheSameTick) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<NanCase> cases = {
      {"joint position", MonitorDevice::kJoint, 7,
       [&](hal::Readings& r) { r.joints.position_rad[7] = nan; }},
      {"joint velocity", MonitorDevice::kJoint, 33,
       [&](hal::Readings& r) { r.joints.velocity_radps[33] = inf; }},
      {"joint torque", MonitorDevice::kJoint, 0,
       [&](hal::Readings& r) { r.joints.torque_Nm[0] = -inf; }},
      {"ankle force", MonitorDevice::kForceSensor, kLa,
       [&](hal::Readings& r) { r.force_torque[kLa].force_N.y() = nan; }},
      {"wrist torque", MonitorDevice::kForceSensor, kRw,
       [&](hal::Readings& r) { r.force_torque[kRw].torque_Nm.z() = nan; }},
      {"imu quaternion", MonitorDevice::kImu, -1,
       [&](hal::Readings& r) { r.imu.orientation.w() = nan; }},
      {"imu accel", MonitorDevice::kImu, -1,
       [&](hal::Readings& r) { r.imu.linear_acceleration_mps2.x() = inf; }},
  };
  for (const NanCase& c : cases) {
    const Detection d =
        run(MonitorSettings{}, 11, 3000, [&](int k, hal::Readings& r, auto&, auto&, QpOutcome&) {
          if (k == kT0) c.inject(r);
        });
    EXPECT_EQ(d.tick, kT0) << c.name;
    EXPECT_EQ(d.event.fault, MonitorFault::kNanReading) << c.name;
    EXPECT_EQ(d.event.device, c.device) << c.name;
    EXPECT_EQ(d.event.index, c.index) << c.name;
    EXPECT_EQ(d.event.time_ns, kT0 * kPeriodNs) << c.name;
    EXPECT_FALSE(std::isfinite(d.event.value)) << c.name;
  }
}

TEST(InputMonitor, UnavailableTorqueAndInvalidSensorValuesAreNotChecked) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Detection d =
      run(MonitorSettings{}, 12, 3000, [&](int k, hal::Readings& r, auto&, auto&, QpOutcome&) {
        r.joints.torque_available = false;
        r.joints.torque_Nm[3] = nan;  // not available: meaningless
        if (k == kT0) {               // one invalid tick (as the simulation's first one)
          r.force_torque[kLw].valid = false;
          r.force_torque[kLw].force_N.x() = nan;
        }
      });
  EXPECT_EQ(d.tick, -1) << firmware::to_string(d.event.fault);
}

// --- Frozen: after frozen_ticks repeats, not before ------------------------------------------

TEST(InputMonitor, FrozenForceSensorDetectedAfterNRepeats) {
  const MonitorSettings s;
  const int n = s.frozen_ticks;
  for (int sensor = 0; sensor < 4; ++sensor) {
    hal::ForceTorqueReading held;
    const Detection d = run(s, 21, 3000, [&](int k, hal::Readings& r, auto&, auto&, QpOutcome&) {
      auto& f = r.force_torque[static_cast<std::size_t>(sensor)];
      if (k == kT0) held = f;
      // Values stuck from kT0 on, the stamp still advancing (a dead ADC behind a live bus).
      if (k >= kT0) {
        f.force_N = held.force_N;
        f.torque_Nm = held.torque_Nm;
      }
    });
    EXPECT_EQ(d.event.fault, MonitorFault::kFrozenSensor) << sensor;
    EXPECT_EQ(d.event.device, MonitorDevice::kForceSensor);
    EXPECT_EQ(d.event.index, sensor);
    // Ticks kT0+1 .. kT0+n repeat kT0's sample: n repeats.
    EXPECT_GE(d.tick, kT0 + n) << sensor;
    EXPECT_LE(d.tick, kT0 + n + 1) << sensor;
  }
}

TEST(InputMonitor, FrozenImuDetectedAfterNRepeats) {
  const MonitorSettings s;
  hal::ImuReading held;
  const Detection d = run(s, 22, 3000, [&](int k, hal::Readings& r, auto&, auto&, QpOutcome&) {
    if (k == kT0) held = r.imu;
    if (k >= kT0) {
      const int64_t stamp = r.imu.stamp_ns;
      r.imu = held;
      r.imu.stamp_ns = stamp;
    }
  });
  EXPECT_EQ(d.event.fault, MonitorFault::kFrozenSensor);
  EXPECT_EQ(d.event.device, MonitorDevice::kImu);
  EXPECT_GE(d.tick, kT0 + s.frozen_ticks);
  EXPECT_LE(d.tick, kT0 + s.frozen_ticks + 1);
}

// A sensor that repeats itself for less than frozen_ticks (a bus delivering the same frame
// twice, a quiet channel) is not frozen.
TEST(InputMonitor, ShortRepeatsAreNotFrozen) {
  const MonitorSettings s;
  hal::ForceTorqueReading held;
  const Detection d = run(s, 23, 4000, [&](int k, hal::Readings& r, auto&, auto&, QpOutcome&) {
    auto& f = r.force_torque[kRw];
    const int phase = k % 100;
    if (phase == 0) held = f;
    if (phase > 0 && phase < s.frozen_ticks) {  // frozen_ticks - 1 repeats, then live again
      f.force_N = held.force_N;
      f.torque_Nm = held.torque_Nm;
    }
  });
  EXPECT_EQ(d.tick, -1) << firmware::to_string(d.event.fault);
}

// --- Stale stamps ------------------------------------------------------------------------------

TEST(InputMonitor, StuckStampDetectedAfterStaleTicks) {
  const MonitorSettings s;
  const int k_stale = s.stale_ticks;
  struct Case {
    MonitorDevice device;
    int index;
  };
  for (const Case c : {Case{MonitorDevice::kJoint, -1}, Case{MonitorDevice::kForceSensor, kRa},
                       Case{MonitorDevice::kForceSensor, kLw}, Case{MonitorDevice::kImu, -1}}) {
    hal::Readings held;
    const Detection d = run(s, 31, 3000, [&](int k, hal::Readings& r, auto&, auto&, QpOutcome&) {
      if (k == kT0 - 1) held = r;
      if (k < kT0) return;
      // The device's whole reading stops at kT0 - 1 (a dead node: same frame, same stamp).
      if (c.device == MonitorDevice::kJoint) r.joints = held.joints;
      if (c.device == MonitorDevice::kForceSensor)
        r.force_torque[static_cast<std::size_t>(c.index)] =
            held.force_torque[static_cast<std::size_t>(c.index)];
      if (c.device == MonitorDevice::kImu) r.imu = held.imu;
    });
    EXPECT_EQ(d.event.fault, MonitorFault::kStaleStamp);
    EXPECT_EQ(d.event.device, c.device);
    EXPECT_EQ(d.event.index, c.index);
    // kT0 .. kT0 + K - 1: K ticks without a new stamp.
    EXPECT_EQ(d.tick, kT0 + k_stale - 1) << to_string(c.device);
    EXPECT_DOUBLE_EQ(d.event.value, k_stale);
  }
}

TEST(InputMonitor, LateButAdvancingStampDetectedByAge) {
  const MonitorSettings s;
  const Detection d = run(s, 32, 3000, [&](int k, hal::Readings& r, auto&, auto&, QpOutcome&) {
    // From kT0 the wrist's frames arrive 25 ms late (still one new frame per tick).
    if (k >= kT0) r.force_torque[kLw].stamp_ns -= 25'000'000;
  });
  EXPECT_EQ(d.tick, kT0);
  EXPECT_EQ(d.event.fault, MonitorFault::kStaleStamp);
  EXPECT_EQ(d.event.index, kLw);
  EXPECT_NEAR(d.event.value, 0.025, 1e-12);  // the age (s)
}

TEST(InputMonitor, OneLateFrameIsNotStale) {
  const MonitorSettings s;
  const Detection d = run(s, 33, 4000, [&](int k, hal::Readings& r, auto&, auto&, QpOutcome&) {
    // Every 50 ticks the joints repeat the previous stamp for stale_ticks - 1 ticks.
    const int phase = k % 50;
    if (k > 0 && phase > 0 && phase < s.stale_ticks)
      r.joints.stamp_ns = static_cast<int64_t>(k - phase) * kPeriodNs;
  });
  EXPECT_EQ(d.tick, -1) << firmware::to_string(d.event.fault);
}

// --- Invalid sensors
// ------------------------------------------------------------------------------

TEST(InputMonitor, InvalidSensorDetectedAfterInvalidTicks) {
  const MonitorSettings s;
  const Detection d = run(s, 41, 3000, [&](int k, hal::Readings& r, auto&, auto&, QpOutcome&) {
    if (k >= kT0) r.force_torque[kRa].valid = false;
  });
  EXPECT_EQ(d.event.fault, MonitorFault::kSensorInvalid);
  EXPECT_EQ(d.event.index, kRa);
  EXPECT_EQ(d.tick, kT0 + s.invalid_ticks - 1);
}

// --- Spikes and range
// -----------------------------------------------------------------------------

TEST(InputMonitor, ForceSpikeDetectedTheSameTick) {
  const MonitorSettings s;
  struct Case {
    int sensor;
    double jump_N;
  };
  // 1.2 x the threshold on one axis (the noise is < 3 N: it cannot bring it below).
  for (const Case c : {Case{kRa, 360.0}, Case{kLa, -360.0}, Case{kRw, 180.0}, Case{kLw, -180.0}}) {
    const Detection d = run(s, 51, 3000, [&](int k, hal::Readings& r, auto&, auto&, QpOutcome&) {
      if (k == kT0) r.force_torque[static_cast<std::size_t>(c.sensor)].force_N.x() += c.jump_N;
    });
    EXPECT_EQ(d.tick, kT0) << c.sensor;
    EXPECT_EQ(d.event.fault, MonitorFault::kForceSpike) << c.sensor;
    EXPECT_EQ(d.event.index, c.sensor);
    EXPECT_NEAR(d.event.value, std::abs(c.jump_N), 5.0);
  }
}

TEST(InputMonitor, StepsBelowTheSpikeThresholdAreNotSpikes) {
  const MonitorSettings s;
  // 0.8 x the threshold, up then down 10 ticks later, every 200 ticks.
  const Detection d = run(s, 52, 4000, [&](int k, hal::Readings& r, auto&, auto&, QpOutcome&) {
    if (k % 200 < 10) {
      r.force_torque[kRa].force_N.z() += 0.8 * s.spike_N[kRa];
      r.force_torque[kRw].force_N.y() -= 0.8 * s.spike_N[kRw];
    }
  });
  EXPECT_EQ(d.tick, -1) << firmware::to_string(d.event.fault) << " at " << d.tick;
}

TEST(InputMonitor, ForceBeyondRangeDetectedTheTickItExceeds) {
  const MonitorSettings s;
  // A slow ramp (50 N per tick, no spike) of the left ankle's Fz; the oracle is the injected
  // value itself.
  int expected_tick = -1;
  const Detection d = run(s, 61, 3000, [&](int k, hal::Readings& r, auto&, auto&, QpOutcome&) {
    if (k < kT0) return;
    double& fz = r.force_torque[kLa].force_N.z();
    fz += 50.0 * (k - kT0);
    if (expected_tick < 0 && std::abs(fz) > s.force_range_N[kLa]) expected_tick = k;
  });
  ASSERT_GT(expected_tick, kT0);
  EXPECT_EQ(d.tick, expected_tick);
  EXPECT_EQ(d.event.fault, MonitorFault::kForceOutOfRange);
  EXPECT_EQ(d.event.index, kLa);
  EXPECT_GT(d.event.value, s.force_range_N[kLa]);
}

TEST(InputMonitor, TorqueBeyondRangeAndBadImuDetected) {
  const MonitorSettings s;
  Detection d = run(s, 62, 3000, [&](int k, hal::Readings& r, auto&, auto&, QpOutcome&) {
    if (k >= kT0) r.force_torque[kRw].torque_Nm.x() = -1.1 * s.torque_range_Nm[kRw];
  });
  EXPECT_EQ(d.tick, kT0);
  EXPECT_EQ(d.event.fault, MonitorFault::kForceOutOfRange);
  EXPECT_DOUBLE_EQ(d.event.value, -1.1 * s.torque_range_Nm[kRw]);

  d = run(s, 63, 3000, [&](int k, hal::Readings& r, auto&, auto&, QpOutcome&) {
    if (k >= kT0) r.imu.orientation.coeffs() *= 1.01;  // not a rotation any more
  });
  EXPECT_EQ(d.tick, kT0);
  EXPECT_EQ(d.event.fault, MonitorFault::kImuOutOfRange);
  EXPECT_NEAR(d.event.value, 1.01, 1e-9);

  d = run(s, 64, 3000, [&](int k, hal::Readings& r, auto&, auto&, QpOutcome&) {
    if (k >= kT0) r.imu.angular_velocity_radps.z() = 40.0;  // beyond 2000 deg/s
  });
  EXPECT_EQ(d.tick, kT0);
  EXPECT_EQ(d.event.fault, MonitorFault::kImuOutOfRange);
}

TEST(InputMonitor, WrongJointCount) {
  MonitorSettings s;
  s.joint_count = kJoints;
  Detection d = run(s, 65, 3000, [&](int k, hal::Readings& r, auto&, auto&, QpOutcome&) {
    if (k == kT0) r.joints.count = kJoints - 1;
  });
  EXPECT_EQ(d.tick, kT0);
  EXPECT_EQ(d.event.fault, MonitorFault::kBadJointCount);
  s.joint_count = 0;  // any count, but never beyond the arrays
  d = run(s, 66, 3000, [&](int k, hal::Readings& r, auto&, auto&, QpOutcome&) {
    if (k == kT0) r.joints.count = hal::kMaxJoints + 1;
  });
  EXPECT_EQ(d.tick, kT0);
  EXPECT_EQ(d.event.fault, MonitorFault::kBadJointCount);
}

// --- Contacts
// ---------------------------------------------------------------------------------------

TEST(InputMonitor, LostContactDetectedAfterTheDebounceNotBefore) {
  const MonitorSettings s;
  for (int slot : {0, 2}) {  // a foot, the regulated hand
    const Detection d =
        run(s, 71, 3000, [&](int k, hal::Readings&, auto& normal, auto& exp, QpOutcome&) {
          if (k >= kT0) {
            ASSERT_TRUE(exp[static_cast<std::size_t>(slot)].expected);
          }
          // From kT0 the contact carries 1 N (< 20% of its >= 17 N expectation).
          if (k >= kT0) normal[static_cast<std::size_t>(slot)] = 1.0;
        });
    EXPECT_EQ(d.event.fault, MonitorFault::kContactLost) << slot;
    EXPECT_EQ(d.event.device, MonitorDevice::kContact);
    EXPECT_EQ(d.event.index, slot);
    EXPECT_DOUBLE_EQ(d.event.value, 1.0);
    EXPECT_EQ(d.tick, kT0 + s.contact_lost_ticks - 1) << slot;
  }
}

TEST(InputMonitor, BriefDipsDoNotTrigger) {
  const MonitorSettings s;
  const Detection d = run(s, 72, 4000, [&](int k, hal::Readings&, auto& normal, auto&, QpOutcome&) {
    // A 2-tick dip to 0 N every 30 ticks on both the hand and a foot (bounces, slips), and a
    // dip of contact_lost_ticks - 1 ticks at kT0.
    if (k % 30 < 2) normal[2] = normal[1] = 0.0;
    if (k >= kT0 && k < kT0 + s.contact_lost_ticks - 1) normal[2] = 0.0;
  });
  EXPECT_EQ(d.tick, -1) << firmware::to_string(d.event.fault) << " at " << d.tick;
}

TEST(InputMonitor, UnexpectedContactAfterTheDebounce) {
  const MonitorSettings s;
  Detection d = run(s, 73, 3000, [&](int k, hal::Readings&, auto& normal, auto& exp, QpOutcome&) {
    ASSERT_FALSE(exp[3].expected);
    if (k >= kT0)
      normal[3] = 1.2 * s.unexpected_contact_N[3];  // the free left hand pushes on something
  });
  EXPECT_EQ(d.event.fault, MonitorFault::kUnexpectedContact);
  EXPECT_EQ(d.event.index, 3);
  EXPECT_EQ(d.tick, kT0 + s.unexpected_contact_ticks - 1);
  // A brush shorter than the debounce is not.
  d = run(s, 74, 3000, [&](int k, hal::Readings&, auto& normal, auto&, QpOutcome&) {
    if (k >= kT0 && k < kT0 + 10) normal[3] = 1.2 * s.unexpected_contact_N[3];
  });
  EXPECT_EQ(d.tick, -1);
}

TEST(InputMonitor, NonFiniteContactForce) {
  const Detection d =
      run(MonitorSettings{}, 75, 3000, [&](int k, hal::Readings&, auto& normal, auto&, QpOutcome&) {
        if (k == kT0) normal[1] = std::numeric_limits<double>::quiet_NaN();
      });
  EXPECT_EQ(d.tick, kT0);
  EXPECT_EQ(d.event.fault, MonitorFault::kNanReading);
  EXPECT_EQ(d.event.device, MonitorDevice::kContact);
  EXPECT_EQ(d.event.index, 1);
}

// --- Controller
// -----------------------------------------------------------------------------------

TEST(InputMonitor, QpFailures) {
  MonitorSettings s;
  Detection d = run(s, 81, 3000, [&](int k, hal::Readings&, auto&, auto&, QpOutcome& outcome) {
    if (k == kT0) outcome = QpOutcome::kFailed;
  });
  EXPECT_EQ(d.tick, kT0);
  EXPECT_EQ(d.event.fault, MonitorFault::kQpFailure);
  EXPECT_EQ(d.event.device, MonitorDevice::kController);
  EXPECT_DOUBLE_EQ(d.event.value, 3.0);
  s.qp_failure_ticks = 3;  // isolated failures tolerated, three in a row are not
  d = run(s, 82, 3000, [&](int k, hal::Readings&, auto&, auto&, QpOutcome& outcome) {
    if (k % 10 < 2 || k >= kT0) outcome = QpOutcome::kFailed;
  });
  EXPECT_EQ(d.tick, kT0 + 2);
}

// Ticks held by the QP's per-tick change budget: a QP that converges within fewer than
// qp_continued_ticks held ticks is no fault, however often it happens; one that is still held
// after qp_continued_ticks in a row is (the value: the controller's status code).
TEST(InputMonitor, QpContinuedTicksInARowAreAFault) {
  MonitorSettings s;
  ASSERT_EQ(s.qp_continued_ticks, 4);
  MonitorState st;
  Detection d = run(
      s, 83, 3000,
      [&](int k, hal::Readings&, auto&, auto&, QpOutcome& outcome) {
        if (k % 10 < 3) outcome = QpOutcome::kContinued;  // 3 held, then converged
      },
      &st);
  EXPECT_EQ(d.tick, -1);
  EXPECT_EQ(st.stats.max_qp_continued_ticks, 3);
  EXPECT_EQ(st.stats.max_qp_failure_ticks, 0);
  d = run(s, 84, 3000, [&](int k, hal::Readings&, auto&, auto&, QpOutcome& outcome) {
    if (k % 10 < 3 || k >= kT0) outcome = QpOutcome::kContinued;  // never converges from kT0
  });
  EXPECT_EQ(d.tick, kT0 + 3);
  EXPECT_EQ(d.event.fault, MonitorFault::kQpFailure);
  EXPECT_EQ(d.event.device, MonitorDevice::kController);
  EXPECT_DOUBLE_EQ(d.event.value, 3.0);
  // A failed tick drops the working set: the held run starts again after it.
  s.qp_failure_ticks = 2;
  d = run(s, 85, 3000, [&](int k, hal::Readings&, auto&, auto&, QpOutcome& outcome) {
    if (k >= kT0) outcome = k == kT0 + 3 ? QpOutcome::kFailed : QpOutcome::kContinued;
  });
  EXPECT_EQ(d.tick, kT0 + 3 + 4);
  s.qp_continued_ticks = 0;
  EXPECT_EQ(firmware::configure_monitor(s, st), MonitorStatus::kBadSettings);
}

// --- Order, settings, state
// --------------------------------------------------------------------------

TEST(InputMonitor, FirstFaultInCheckOrderAndEveryDetectionCounted) {
  const MonitorSettings s;
  MonitorState st;
  const Detection d = run(
      s, 91, 3000,
      [&](int k, hal::Readings& r, auto&, auto&, QpOutcome&) {
        if (k != kT0) return;
        r.force_torque[kRa].force_N.z() += 500.0;                               // spike
        r.joints.velocity_radps[5] = std::numeric_limits<double>::quiet_NaN();  // NaN
      },
      &st);
  EXPECT_EQ(d.tick, kT0);
  EXPECT_EQ(d.event.fault, MonitorFault::kNanReading);
  EXPECT_EQ(st.stats.detections[static_cast<std::size_t>(MonitorFault::kNanReading)], 1u);
  EXPECT_EQ(st.stats.detections[static_cast<std::size_t>(MonitorFault::kForceSpike)], 1u);
}

TEST(InputMonitor, BadSettingsRejectedAndUnconfiguredCallsFail) {
  const auto bad = [](const std::function<void(MonitorSettings&)>& edit) {
    MonitorSettings s;
    edit(s);
    MonitorState st;
    return firmware::configure_monitor(s, st) == MonitorStatus::kBadSettings && !st.configured;
  };
  EXPECT_TRUE(bad([](MonitorSettings& s) { s.frozen_ticks = 0; }));
  EXPECT_TRUE(bad([](MonitorSettings& s) { s.stale_ticks = -1; }));
  EXPECT_TRUE(bad([](MonitorSettings& s) { s.contact_lost_fraction = 1.0; }));
  EXPECT_TRUE(bad([](MonitorSettings& s) { s.spike_N[2] = std::nan(""); }));
  EXPECT_TRUE(bad([](MonitorSettings& s) { s.force_range_N[0] = 0.0; }));
  EXPECT_TRUE(bad([](MonitorSettings& s) { s.joint_count = hal::kMaxJoints + 1; }));
  EXPECT_FALSE(bad([](MonitorSettings&) {}));

  MonitorState st;
  hal::Readings r;
  r.time_ns = 42;
  MonitorEvent e;
  EXPECT_EQ(firmware::monitor_readings(MonitorSettings{}, st, r, &e), MonitorFault::kNotConfigured);
  EXPECT_EQ(e.fault, MonitorFault::kNotConfigured);
  EXPECT_EQ(e.time_ns, 42);
  EXPECT_EQ(firmware::monitor_controller(MonitorSettings{}, st, QpOutcome::kSolved, 0, 0, nullptr),
            MonitorFault::kNotConfigured);
  EXPECT_STREQ(firmware::to_string(MonitorFault::kFrozenSensor), "frozen_sensor");
  EXPECT_STREQ(firmware::to_string(MonitorDevice::kContact), "contact");
  for (int f = 0; f < firmware::kMonitorFaultCount; ++f)
    EXPECT_STRNE(firmware::to_string(static_cast<MonitorFault>(f)), "unknown");
}

TEST(InputMonitor, ResetForgetsTheHistory) {
  const MonitorSettings s;
  MonitorState st;
  ASSERT_EQ(firmware::configure_monitor(s, st), MonitorStatus::kOk);
  Stream stream(101);
  hal::Readings r = stream.next();
  for (int k = 0; k < 10; ++k) (void)firmware::monitor_readings(s, st, r, nullptr);  // stuck
  EXPECT_EQ(firmware::monitor_readings(s, st, r, nullptr), MonitorFault::kStaleStamp);
  firmware::reset_monitor(st);
  EXPECT_TRUE(st.configured);
  EXPECT_EQ(firmware::monitor_readings(s, st, r, nullptr), MonitorFault::kNone);
  EXPECT_EQ(st.stats.reading_ticks, 1u);
}

// --- No allocation
// ------------------------------------------------------------------------------------

TEST(InputMonitor, PerTickCallsDoNotAllocate) {
  const MonitorSettings s;
  MonitorState st;
  ASSERT_EQ(firmware::configure_monitor(s, st), MonitorStatus::kOk);
  // Inputs made before counting (faults injected so every path runs: NaN, spike, frozen,
  // invalid, stale, contact lost, QP failure).
  constexpr int kTicks = 2000;
  std::vector<hal::Readings> readings(kTicks);
  std::vector<std::array<double, 4>> normal(kTicks);
  std::vector<std::array<ContactExpectation, 4>> expected(kTicks);
  Stream stream(111);
  for (int k = 0; k < kTicks; ++k) {
    const auto i = static_cast<std::size_t>(k);
    readings[i] = stream.next();
    normal[i] = stream.normal_forces();
    expected[i] = stream.expectations();
    if (k % 97 == 0) readings[i].joints.position_rad[3] = std::nan("");
    if (k % 89 == 0) readings[i].force_torque[kRa].force_N.z() += 1000.0;
    if (k >= 500 && k < 600) readings[i].force_torque[kLw] = readings[499].force_torque[kLw];
    if (k >= 700 && k < 720) readings[i].imu.valid = false;
    if (k >= 800 && k < 900) normal[i][0] = 0.0;
  }
  int faults = 0;
  balance::test::AllocationGuard guard;
  for (int k = 0; k < kTicks; ++k) {
    const auto i = static_cast<std::size_t>(k);
    MonitorEvent e;
    faults += firmware::monitor_readings(s, st, readings[i], &e) != MonitorFault::kNone;
    faults += firmware::monitor_contacts(s, st, expected[i], normal[i], readings[i].time_ns, &e) !=
              MonitorFault::kNone;
    faults +=
        firmware::monitor_controller(s, st, k % 50 != 0 ? QpOutcome::kSolved : QpOutcome::kFailed,
                                     1, readings[i].time_ns, &e) != MonitorFault::kNone;
  }
  const std::size_t n = guard.count();
  guard.release();
  EXPECT_EQ(n, 0u) << guard.report();
  EXPECT_GT(faults, 100);  // the fault paths did run
}

}  // namespace
