// The PDO codecs and unit conversions (hal/can/pdo.hpp) against byte layouts written by hand
// from hal/can/PROTOCOL.md, exact round trips over random values, range and corruption checks,
// and no heap allocation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "alloc_counter.hpp"
#include "hal/can/cia402.hpp"
#include "hal/can/pdo.hpp"
#include "test_can_util.hpp"

namespace {

using namespace hal::can;
using can_test::expect_payload;
using can_test::for_each_single_corruption;

constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr uint8_t kFdBrs = CanFrame::kFd | CanFrame::kBrs;

bool same(const DriveRpdo1& a, const DriveRpdo1& b) {
  return a.sync_counter == b.sync_counter && a.controlword == b.controlword && a.mode == b.mode &&
         a.target_position_counts == b.target_position_counts &&
         a.velocity_offset_counts_per_s == b.velocity_offset_counts_per_s &&
         a.torque_offset_per_mille == b.torque_offset_per_mille;
}
bool same(const DriveTpdo1& a, const DriveTpdo1& b) {
  return a.sync_counter == b.sync_counter && a.statusword == b.statusword &&
         a.mode_display == b.mode_display && a.position_actual_counts == b.position_actual_counts &&
         a.velocity_actual_counts_per_s == b.velocity_actual_counts_per_s &&
         a.torque_actual_per_mille == b.torque_actual_per_mille && a.error_code == b.error_code;
}
bool same(const FtTpdo1& a, const FtTpdo1& b) {
  return a.sync_counter == b.sync_counter && a.valid == b.valid && a.force_mN == b.force_mN &&
         a.torque_100uNm == b.torque_100uNm;
}
bool same(const ImuTpdo1& a, const ImuTpdo1& b) {
  return a.sync_counter == b.sync_counter && a.valid == b.valid &&
         a.orientation_q30 == b.orientation_q30 &&
         a.angular_velocity_uradps == b.angular_velocity_uradps &&
         a.specific_force_10umps2 == b.specific_force_10umps2;
}

// ---- Units ----

TEST(CanUnits, PositionCountsAtTwoToTheEighteenPerRevolution) {
  int32_t c = 0;
  ASSERT_EQ(radians_to_counts(kPi, c), ProtocolStatus::kOk);
  EXPECT_EQ(c, 131072);
  ASSERT_EQ(radians_to_counts(-kPi / 2, c), ProtocolStatus::kOk);
  EXPECT_EQ(c, -65536);
  ASSERT_EQ(radians_to_counts(1.0, c), ProtocolStatus::kOk);
  EXPECT_EQ(c, 41722);  // 262144 / (2 pi) = 41721.51...
  const double count_rad = 2 * kPi / 262144;
  ASSERT_EQ(radians_to_counts(0.49 * count_rad, c), ProtocolStatus::kOk);
  EXPECT_EQ(c, 0);
  ASSERT_EQ(radians_to_counts(0.51 * count_rad, c), ProtocolStatus::kOk);
  EXPECT_EQ(c, 1);
  ASSERT_EQ(radians_to_counts(-2.51 * count_rad, c), ProtocolStatus::kOk);
  EXPECT_EQ(c, -3);
  EXPECT_DOUBLE_EQ(counts_to_radians(131072), kPi);
  // int32 holds +-8192 revolutions.
  c = 5;
  EXPECT_EQ(radians_to_counts(8192 * 2 * kPi, c), ProtocolStatus::kOutOfRange);
  EXPECT_EQ(radians_to_counts(kNaN, c), ProtocolStatus::kNonFinite);
  EXPECT_EQ(radians_to_counts(-kInf, c), ProtocolStatus::kNonFinite);
  EXPECT_EQ(c, 5);
  ASSERT_EQ(radians_to_counts(-8192 * 2 * kPi, c), ProtocolStatus::kOk);  // exactly INT32_MIN
  EXPECT_EQ(c, std::numeric_limits<int32_t>::min());
  ASSERT_EQ(radps_to_counts_per_s(2 * kPi, c), ProtocolStatus::kOk);
  EXPECT_EQ(c, 262144);
}

TEST(CanUnits, TorquePerMilleSaturates) {
  int16_t t = 0;
  ASSERT_EQ(torque_Nm_to_per_mille(50.0, 100.0, t), ProtocolStatus::kOk);
  EXPECT_EQ(t, 500);
  ASSERT_EQ(torque_Nm_to_per_mille(-0.0505, 100.0, t), ProtocolStatus::kOk);  // -0.505 per mille
  EXPECT_EQ(t, -1);
  EXPECT_EQ(torque_Nm_to_per_mille(4000.0, 100.0, t), ProtocolStatus::kSaturated);
  EXPECT_EQ(t, 32767);
  EXPECT_EQ(torque_Nm_to_per_mille(-4000.0, 100.0, t), ProtocolStatus::kSaturated);
  EXPECT_EQ(t, -32767);
  t = 9;
  EXPECT_EQ(torque_Nm_to_per_mille(kNaN, 100.0, t), ProtocolStatus::kNonFinite);
  EXPECT_EQ(torque_Nm_to_per_mille(1.0, 0.0, t), ProtocolStatus::kOutOfRange);
  EXPECT_EQ(torque_Nm_to_per_mille(1.0, kNaN, t), ProtocolStatus::kOutOfRange);
  EXPECT_EQ(t, 9);
  EXPECT_DOUBLE_EQ(per_mille_to_torque_Nm(-250, 40.0), -10.0);
}

TEST(CanUnits, RoundTripsAreExactAfterQuantization) {
  std::mt19937_64 rng(20261217);
  std::uniform_int_distribution<int32_t> any_i32(std::numeric_limits<int32_t>::min(),
                                                 std::numeric_limits<int32_t>::max());
  std::uniform_int_distribution<int> any_i16(-32767, 32767);
  std::uniform_real_distribution<double> angle(-20.0 * kPi, 20.0 * kPi);
  std::uniform_real_distribution<double> rated(0.5, 300.0);
  for (int i = 0; i < 200000; ++i) {
    const int32_t counts = any_i32(rng);
    int32_t back = 0;
    ASSERT_EQ(radians_to_counts(counts_to_radians(counts), back), ProtocolStatus::kOk);
    ASSERT_EQ(back, counts);
    ASSERT_EQ(radps_to_counts_per_s(counts_per_s_to_radps(counts), back), ProtocolStatus::kOk);
    ASSERT_EQ(back, counts);
    // SI -> counts -> SI -> counts is idempotent; the first quantization errs by <= 1/2 count.
    const double a = angle(rng);
    int32_t q = 0;
    ASSERT_EQ(radians_to_counts(a, q), ProtocolStatus::kOk);
    ASSERT_LE(std::fabs(counts_to_radians(q) - a), 0.5 * 2 * kPi / 262144 * (1 + 1e-9));
    ASSERT_EQ(radians_to_counts(counts_to_radians(q), back), ProtocolStatus::kOk);
    ASSERT_EQ(back, q);
    const int16_t pm = static_cast<int16_t>(any_i16(rng));
    const double r = rated(rng);
    int16_t pm_back = 0;
    ASSERT_EQ(torque_Nm_to_per_mille(per_mille_to_torque_Nm(pm, r), r, pm_back),
              ProtocolStatus::kOk);
    ASSERT_EQ(pm_back, pm);
    int32_t w = 0;
    ASSERT_EQ(quantize_to_i32(counts * kNewtonsPerWireUnit, kNewtonsPerWireUnit, w),
              ProtocolStatus::kOk);
    ASSERT_EQ(w, counts);
    const int32_t qc = counts / 2;  // |q| <= 2: a component's range
    ASSERT_EQ(quantize_to_i32(qc * kQuaternionPerWireUnit, kQuaternionPerWireUnit, w),
              ProtocolStatus::kOk);
    ASSERT_EQ(w, qc);
  }
}

// ---- Drive RPDO1 / TPDO1 ----

TEST(CanDrivePdo, Rpdo1ByteLayout) {
  DriveRpdo1 p;
  p.sync_counter = 7;
  p.controlword = 0x000F;
  p.mode = 8;
  p.target_position_counts = 0x12345678;
  p.velocity_offset_counts_per_s = -2;
  p.torque_offset_per_mille = -1000;
  CanFrame f;
  ASSERT_EQ(encode_drive_rpdo1(4, p, f), ProtocolStatus::kOk);
  EXPECT_EQ(f.id, 0x204u);
  EXPECT_EQ(f.flags, kFdBrs);
  expect_payload(f, {0x07, 0x0F, 0x00, 0x08, 0x78, 0x56, 0x34, 0x12, 0xFE, 0xFF, 0xFF, 0xFF, 0x18,
                     0xFC, 0x00, 0x00});
  DriveRpdo1 d;
  ASSERT_EQ(decode_drive_rpdo1(f, 4, DriveLimits{}, d), ProtocolStatus::kOk);
  EXPECT_TRUE(same(d, p));
}

TEST(CanDrivePdo, Tpdo1ByteLayout) {
  DriveTpdo1 p;
  p.sync_counter = 240;
  p.statusword = 0x1637;  // operation enabled, voltage, remote, target reached, follows
  p.mode_display = 8;
  p.position_actual_counts = -131072;  // -pi
  p.velocity_actual_counts_per_s = 262144;
  p.torque_actual_per_mille = 1500;
  p.error_code = 0x8611;
  CanFrame f;
  ASSERT_EQ(encode_drive_tpdo1(11, p, f), ProtocolStatus::kOk);
  EXPECT_EQ(f.id, 0x18Bu);
  EXPECT_EQ(f.flags, kFdBrs);
  expect_payload(f, {0xF0, 0x37, 0x16, 0x08, 0x00, 0x00, 0xFE, 0xFF, 0x00, 0x00, 0x04, 0x00, 0xDC,
                     0x05, 0x11, 0x86});
  DriveTpdo1 d;
  ASSERT_EQ(decode_drive_tpdo1(f, 11, DriveLimits{}, d), ProtocolStatus::kOk);
  EXPECT_TRUE(same(d, p));
}

TEST(CanDrivePdo, EncodersRefuseInvalidFields) {
  CanFrame f;
  f.id = 0x123;
  DriveRpdo1 p;
  EXPECT_EQ(encode_drive_rpdo1(0, p, f), ProtocolStatus::kBadNodeId);
  EXPECT_EQ(encode_drive_rpdo1(128, p, f), ProtocolStatus::kBadNodeId);
  p.sync_counter = 0;
  EXPECT_EQ(encode_drive_rpdo1(1, p, f), ProtocolStatus::kOutOfRange);
  p.sync_counter = 1;
  p.mode = 9;
  EXPECT_EQ(encode_drive_rpdo1(1, p, f), ProtocolStatus::kBadEnum);
  DriveTpdo1 t;
  t.statusword = 0x0001;  // no CiA 402 state
  EXPECT_EQ(encode_drive_tpdo1(1, t, f), ProtocolStatus::kBadEnum);
  t.statusword = 0x0237;
  t.mode_display = 1;
  EXPECT_EQ(encode_drive_tpdo1(1, t, f), ProtocolStatus::kBadEnum);
  EXPECT_EQ(f.id, 0x123u);  // no frame written
  // SI conversion refuses NaN / infinity / overflow and leaves the PDO alone.
  DriveRpdo1 before = p;
  EXPECT_EQ(set_drive_command_si(kNaN, 0, 0, 100, p), ProtocolStatus::kNonFinite);
  EXPECT_EQ(set_drive_command_si(0, kInf, 0, 100, p), ProtocolStatus::kNonFinite);
  EXPECT_EQ(set_drive_command_si(0, 0, kNaN, 100, p), ProtocolStatus::kNonFinite);
  EXPECT_EQ(set_drive_command_si(1e6, 0, 0, 100, p), ProtocolStatus::kOutOfRange);
  EXPECT_EQ(set_drive_command_si(0, 0, 5000, 100, p), ProtocolStatus::kSaturated);  // never clipped
  EXPECT_TRUE(same(p, before));
  ASSERT_EQ(set_drive_command_si(kPi / 4, -2 * kPi, 25, 100, p), ProtocolStatus::kOk);
  EXPECT_EQ(p.target_position_counts, 32768);
  EXPECT_EQ(p.velocity_offset_counts_per_s, -262144);
  EXPECT_EQ(p.torque_offset_per_mille, 250);
  DriveTpdo1 fb;
  EXPECT_EQ(set_drive_feedback_si(0, 0, 5000, 100, fb), ProtocolStatus::kSaturated);  // reported
  EXPECT_EQ(fb.torque_actual_per_mille, 32767);
}

TEST(CanDrivePdo, DecodersCheckEverythingAndLeaveOutputAlone) {
  DriveTpdo1 valid;
  valid.sync_counter = 5;
  valid.statusword = 0x0237;
  valid.position_actual_counts = 1000;
  CanFrame good;
  ASSERT_EQ(encode_drive_tpdo1(3, valid, good), ProtocolStatus::kOk);
  DriveLimits limits;
  ASSERT_EQ(make_drive_limits(-0.5, 0.5, 0.01, 10.0, 3000, limits), ProtocolStatus::kOk);
  EXPECT_EQ(limits.position_min_counts, -21278);  // round(-0.51 * 262144 / 2 pi)
  EXPECT_EQ(limits.position_max_counts, 21278);
  EXPECT_EQ(limits.velocity_max_counts_per_s, 417215);

  DriveTpdo1 sentinel;
  sentinel.error_code = 0xBEEF;
  const auto expect_refused = [&](const CanFrame& f, uint8_t node, ProtocolStatus expected) {
    DriveTpdo1 out = sentinel;
    EXPECT_EQ(decode_drive_tpdo1(f, node, limits, out), expected);
    EXPECT_TRUE(same(out, sentinel));
  };
  CanFrame f = good;
  expect_refused(f, 4, ProtocolStatus::kWrongId);
  expect_refused(f, 0, ProtocolStatus::kBadNodeId);
  f.flags = 0;
  expect_refused(f, 3, ProtocolStatus::kNotFd);
  f = good;
  f.flags |= CanFrame::kExtended;
  expect_refused(f, 3, ProtocolStatus::kBadFrameFormat);
  for (const int len : {8, 12, 20, 64}) {
    f = good;
    f.len = static_cast<uint8_t>(len);
    expect_refused(f, 3, ProtocolStatus::kWrongLength);
  }
  f = good;
  f.data[0] = 0;  // SYNC counter 0
  expect_refused(f, 3, ProtocolStatus::kOutOfRange);
  f.data[0] = 241;
  expect_refused(f, 3, ProtocolStatus::kOutOfRange);
  f = good;
  f.data[1] = 0x01;  // statusword 0x0201: no state
  expect_refused(f, 3, ProtocolStatus::kBadEnum);
  f = good;
  f.data[3] = 3;  // profile velocity mode display
  expect_refused(f, 3, ProtocolStatus::kBadEnum);
  f = good;
  f.data[4] = 0x1F;  // position 0x531F = 21279 counts > max
  f.data[5] = 0x53;
  expect_refused(f, 3, ProtocolStatus::kOutOfRange);
  f.data[4] = 0x1E;  // 21278: on the limit, accepted
  DriveTpdo1 out;
  EXPECT_EQ(decode_drive_tpdo1(f, 3, limits, out), ProtocolStatus::kOk);
  EXPECT_EQ(out.position_actual_counts, 21278);
  f = good;
  f.data[12] = 0xB9;  // torque 0x0BB9 = 3001 per mille > 3000
  f.data[13] = 0x0B;
  expect_refused(f, 3, ProtocolStatus::kOutOfRange);

  // RPDO: reserved bytes.
  DriveRpdo1 cmd;
  ASSERT_EQ(encode_drive_rpdo1(3, cmd, f), ProtocolStatus::kOk);
  f.data[15] = 1;
  DriveRpdo1 cmd_out;
  EXPECT_EQ(decode_drive_rpdo1(f, 3, limits, cmd_out), ProtocolStatus::kReservedNonZero);
  EXPECT_EQ(make_drive_limits(0.5, -0.5, 0, 1, 1, limits), ProtocolStatus::kOutOfRange);
  EXPECT_EQ(make_drive_limits(kNaN, 0.5, 0, 1, 1, limits), ProtocolStatus::kNonFinite);
  EXPECT_EQ(limits.position_max_counts, 21278);  // untouched
}

TEST(CanDrivePdo, RandomRoundTrips) {
  std::mt19937 rng(5);
  const uint16_t statuswords[] = {0x0000, 0x0250, 0x0231, 0x0233, 0x0237, 0x1637,
                                  0x2637, 0x0217, 0x021F, 0x0218, 0x0A37};
  for (int i = 0; i < 20000; ++i) {
    const uint8_t node = static_cast<uint8_t>(1 + rng() % 127);
    DriveRpdo1 p;
    p.sync_counter = static_cast<uint8_t>(1 + rng() % 240);
    p.controlword = static_cast<uint16_t>(rng());
    p.target_position_counts = static_cast<int32_t>(rng());
    p.velocity_offset_counts_per_s = static_cast<int32_t>(rng() | 1);  // never INT32_MIN
    p.torque_offset_per_mille = static_cast<int16_t>(static_cast<int>(rng() % 65535) - 32767);
    CanFrame f;
    ASSERT_EQ(encode_drive_rpdo1(node, p, f), ProtocolStatus::kOk);
    DriveRpdo1 d;
    ASSERT_EQ(decode_drive_rpdo1(f, node, DriveLimits{}, d), ProtocolStatus::kOk);
    ASSERT_TRUE(same(d, p));
    DriveTpdo1 t;
    t.sync_counter = p.sync_counter;
    t.statusword = statuswords[rng() % 11];
    t.mode_display = (rng() & 1) != 0 ? 8 : 0;
    t.position_actual_counts = p.target_position_counts;
    t.velocity_actual_counts_per_s = p.velocity_offset_counts_per_s;
    t.torque_actual_per_mille = p.torque_offset_per_mille;
    t.error_code = static_cast<uint16_t>(rng());
    ASSERT_EQ(encode_drive_tpdo1(node, t, f), ProtocolStatus::kOk);
    DriveTpdo1 dt;
    ASSERT_EQ(decode_drive_tpdo1(f, node, DriveLimits{}, dt), ProtocolStatus::kOk);
    ASSERT_TRUE(same(dt, t));
  }
}

// ---- FT and IMU ----

TEST(CanSensorPdo, FtByteLayout) {
  FtTpdo1 p;
  p.sync_counter = 2;
  p.valid = true;
  ASSERT_EQ(set_ft_si({1.5, -2.0, 600.0}, {0.0001, -0.5, 12.3456}, p), ProtocolStatus::kOk);
  EXPECT_EQ(p.force_mN[2], 600000);
  EXPECT_EQ(p.torque_100uNm[2], 123456);
  CanFrame f;
  ASSERT_EQ(encode_ft_tpdo1(p, f), ProtocolStatus::kOk);
  EXPECT_EQ(f.id, 0x1B0u);
  EXPECT_EQ(f.flags, kFdBrs);
  expect_payload(f, {0x02, 0x01, 0x00, 0x00,                          // counter, status, res
                     0xDC, 0x05, 0x00, 0x00, 0x30, 0xF8, 0xFF, 0xFF,  // 1500, -2000 mN
                     0xC0, 0x27, 0x09, 0x00,                          // 600000 mN
                     0x01, 0x00, 0x00, 0x00, 0x78, 0xEC, 0xFF, 0xFF,  // 1, -5000 x 0.1 mN m
                     0x40, 0xE2, 0x01, 0x00,                          // 123456
                     0x00, 0x00, 0x00, 0x00});
  FtTpdo1 d;
  ASSERT_EQ(decode_ft_tpdo1(f, FtSensorRange{}, d), ProtocolStatus::kOk);
  EXPECT_TRUE(same(d, p));
  std::array<double, 3> force{}, torque{};
  get_ft_si(d, force, torque);
  EXPECT_DOUBLE_EQ(force[0], 1.5);
  EXPECT_DOUBLE_EQ(torque[1], -0.5);
  // Range: 600 N against a 500 N sensor, only when the sample is valid.
  FtTpdo1 out;
  EXPECT_EQ(decode_ft_tpdo1(f, FtSensorRange{500'000, 5'000'000}, out),
            ProtocolStatus::kOutOfRange);
  f.data[1] = 0x00;
  EXPECT_EQ(decode_ft_tpdo1(f, FtSensorRange{500'000, 5'000'000}, out), ProtocolStatus::kOk);
  EXPECT_FALSE(out.valid);
  f.data[1] = 0x03;
  EXPECT_EQ(decode_ft_tpdo1(f, FtSensorRange{}, out), ProtocolStatus::kReservedNonZero);
  f.data[1] = 0x01;
  f.data[30] = 0x01;
  EXPECT_EQ(decode_ft_tpdo1(f, FtSensorRange{}, out), ProtocolStatus::kReservedNonZero);
  EXPECT_EQ(set_ft_si({kNaN, 0, 0}, {0, 0, 0}, out), ProtocolStatus::kNonFinite);
  EXPECT_EQ(set_ft_si({0, 0, 0}, {0, 3e6, 0}, out), ProtocolStatus::kOutOfRange);
}

TEST(CanSensorPdo, ImuByteLayout) {
  ImuTpdo1 p;
  p.sync_counter = 100;
  p.valid = true;
  const double h = std::sqrt(0.5);
  ASSERT_EQ(set_imu_si({h, 0.0, 0.0, -h}, {0.25, -1.0, 0.000001}, {0.0, 0.1, 9.81}, p),
            ProtocolStatus::kOk);
  EXPECT_EQ(p.orientation_q30[0], 759250125);  // round(2^30 / sqrt 2)
  EXPECT_EQ(p.orientation_q30[3], -759250125);
  CanFrame f;
  ASSERT_EQ(encode_imu_tpdo1(p, f), ProtocolStatus::kOk);
  EXPECT_EQ(f.id, 0x1B8u);
  EXPECT_EQ(f.flags, kFdBrs);
  expect_payload(f, {0x64, 0x01, 0x00, 0x00,                          // counter, status, res
                     0xCD, 0x3C, 0x41, 0x2D, 0x00, 0x00, 0x00, 0x00,  // w = 0x2D413CCD, x
                     0x00, 0x00, 0x00, 0x00, 0x33, 0xC3, 0xBE, 0xD2,  // y, z = -w
                     0x90, 0xD0, 0x03, 0x00, 0xC0, 0xBD, 0xF0, 0xFF,  // 250000, -1000000 urad/s
                     0x01, 0x00, 0x00, 0x00,                          // 1 urad/s
                     0x00, 0x00, 0x00, 0x00, 0x10, 0x27, 0x00, 0x00,  // 0, 10000 x 10 um/s^2
                     0x08, 0xF8, 0x0E, 0x00,                          // 981000
                     0x00, 0x00, 0x00, 0x00});
  ImuTpdo1 d;
  ASSERT_EQ(decode_imu_tpdo1(f, ImuRange{}, d), ProtocolStatus::kOk);
  EXPECT_TRUE(same(d, p));
  // |q| = 1.002 is refused, 1.0009 accepted.
  std::array<double, 4> q{};
  std::array<double, 3> w{}, a{};
  get_imu_si(d, q, w, a);
  EXPECT_NEAR(q[0], h, 1e-9);
  EXPECT_DOUBLE_EQ(a[2], 9.81);
  ImuTpdo1 scaled = p;
  EXPECT_EQ(set_imu_si({1.002, 0, 0, 0}, {0, 0, 0}, {0, 0, 0}, scaled),
            ProtocolStatus::kOutOfRange);
  ASSERT_EQ(set_imu_si({1.0009, 0, 0, 0}, {0, 0, 0}, {0, 0, 0}, scaled), ProtocolStatus::kOk);
  scaled.orientation_q30 = {static_cast<int32_t>(1.002 * (1 << 30)), 0, 0, 0};
  EXPECT_EQ(encode_imu_tpdo1(scaled, f), ProtocolStatus::kOutOfRange);
  ASSERT_EQ(encode_imu_tpdo1(p, f), ProtocolStatus::kOk);
  f.data[7] = 0x20;  // w grows by 2^29: |q| = 1.22
  ImuTpdo1 out = p;
  out.sync_counter = 9;
  EXPECT_EQ(decode_imu_tpdo1(f, ImuRange{}, out), ProtocolStatus::kOutOfRange);
  EXPECT_EQ(out.sync_counter, 9);
  ASSERT_EQ(encode_imu_tpdo1(p, f), ProtocolStatus::kOk);
  EXPECT_EQ(decode_imu_tpdo1(f, ImuRange{200'000, 15'690'640}, out), ProtocolStatus::kOutOfRange);
  f.flags = 0;
  EXPECT_EQ(decode_imu_tpdo1(f, ImuRange{}, out), ProtocolStatus::kNotFd);
}

// ---- Corruption ----

template <typename Pdo, typename Decode>
void expect_corruptions_detected(const CanFrame& valid, Decode decode) {
  Pdo original{};
  ASSERT_EQ(decode(valid, original), ProtocolStatus::kOk);
  for_each_single_corruption(valid, [&](const CanFrame& corrupted) {
    Pdo m{};
    if (decode(corrupted, m) == ProtocolStatus::kOk) {
      EXPECT_FALSE(same(m, original)) << "a corruption decoded to the same PDO";
    }
  });
}

TEST(CanPdoCorruption, SingleBitFlipsNeverGoUnnoticed) {
  DriveLimits limits;
  ASSERT_EQ(make_drive_limits(-1.0, 1.0, 0.05, 8.0, 3000, limits), ProtocolStatus::kOk);
  CanFrame f;
  DriveRpdo1 r;
  r.sync_counter = 33;
  r.controlword = 0x000F;
  ASSERT_EQ(set_drive_command_si(0.3, -0.7, 12.0, 100.0, r), ProtocolStatus::kOk);
  ASSERT_EQ(encode_drive_rpdo1(6, r, f), ProtocolStatus::kOk);
  expect_corruptions_detected<DriveRpdo1>(
      f, [&](const CanFrame& c, DriveRpdo1& o) { return decode_drive_rpdo1(c, 6, limits, o); });
  DriveTpdo1 t;
  t.sync_counter = 33;
  t.statusword = 0x1637;
  ASSERT_EQ(set_drive_feedback_si(-0.4, 1.1, -30.0, 100.0, t), ProtocolStatus::kOk);
  ASSERT_EQ(encode_drive_tpdo1(6, t, f), ProtocolStatus::kOk);
  expect_corruptions_detected<DriveTpdo1>(
      f, [&](const CanFrame& c, DriveTpdo1& o) { return decode_drive_tpdo1(c, 6, limits, o); });
  FtTpdo1 ft;
  ft.sync_counter = 200;
  ft.valid = true;
  ASSERT_EQ(set_ft_si({10.0, -20.0, 300.0}, {1.0, -2.0, 0.5}, ft), ProtocolStatus::kOk);
  ASSERT_EQ(encode_ft_tpdo1(ft, f), ProtocolStatus::kOk);
  expect_corruptions_detected<FtTpdo1>(
      f, [](const CanFrame& c, FtTpdo1& o) { return decode_ft_tpdo1(c, FtSensorRange{}, o); });
  ImuTpdo1 imu;
  imu.sync_counter = 1;
  imu.valid = true;
  ASSERT_EQ(set_imu_si({0.5, 0.5, -0.5, 0.5}, {0.1, 0.2, -0.3}, {0.1, -0.2, 9.8}, imu),
            ProtocolStatus::kOk);
  ASSERT_EQ(encode_imu_tpdo1(imu, f), ProtocolStatus::kOk);
  expect_corruptions_detected<ImuTpdo1>(
      f, [](const CanFrame& c, ImuTpdo1& o) { return decode_imu_tpdo1(c, ImuRange{}, o); });
}

TEST(CanPdo, EncodeAndDecodeDoNotAllocate) {
  balance::test::AllocationGuard guard;
  CanFrame f;
  int ok = 0;
  for (int i = 0; i < 1000; ++i) {
    DriveRpdo1 r;
    r.sync_counter = static_cast<uint8_t>(1 + i % 240);
    ok += set_drive_command_si(0.001 * i, 0.1, 1.0, 100.0, r) == ProtocolStatus::kOk;
    ok += encode_drive_rpdo1(1, r, f) == ProtocolStatus::kOk;
    DriveRpdo1 d;
    ok += decode_drive_rpdo1(f, 1, DriveLimits{}, d) == ProtocolStatus::kOk;
    ImuTpdo1 imu;
    imu.valid = true;
    ok += encode_imu_tpdo1(imu, f) == ProtocolStatus::kOk;
    ok += decode_imu_tpdo1(f, ImuRange{}, imu) == ProtocolStatus::kOk;
  }
  const std::size_t n = guard.count();
  guard.release();
  EXPECT_EQ(ok, 5000);
  EXPECT_EQ(n, 0u) << guard.report();
}

}  // namespace
