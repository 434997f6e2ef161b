// The --perturb draw (firmware/perturbation.hpp): deterministic per seed, every quantity in
// its documented range, and spread over it (the sample statistics of 2000 seeds against the
// uniform distribution's mean and extremes).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "firmware/perturbation.hpp"

namespace {

using firmware::Perturbation;

TEST(Perturbation, SameSeedSameDrawOtherSeedOtherDraw) {
  const Perturbation a = firmware::draw_perturbation(42, 25.5);
  const Perturbation b = firmware::draw_perturbation(42, 25.5);
  const Perturbation c = firmware::draw_perturbation(43, 25.5);
  EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0);
  EXPECT_TRUE(a.enabled);
  EXPECT_EQ(a.seed, 42u);
  EXPECT_NE(a.box_mass_kg, c.box_mass_kg);
  EXPECT_NE(a.pushes[0].start_s, c.pushes[0].start_s);
}

TEST(Perturbation, RangesAndSpread) {
  constexpr int kSeeds = 2000;
  double mass_min = 1e9, mass_max = -1e9, mass_sum = 0.0, dz_min = 1e9, dz_max = -1e9;
  int latency_ones = 0, offset_min = 99, offset_max = -99;
  for (int seed = 0; seed < kSeeds; ++seed) {
    const double duration_s = 14.5;
    const Perturbation p = firmware::draw_perturbation(static_cast<uint64_t>(seed), duration_s);
    ASSERT_GE(p.box_mass_kg, 5.0);
    ASSERT_LT(p.box_mass_kg, 12.5);
    ASSERT_GE(p.box_friction_scale, 0.7);
    ASSERT_LT(p.box_friction_scale, 1.3);
    ASSERT_LE(std::fabs(p.table_dz_m), 0.05);
    ASSERT_LE(std::fabs(p.table_dx_m), 0.03);
    ASSERT_LE(std::fabs(p.table_dy_m), 0.03);
    ASSERT_GE(p.noise_scale, 1.0);
    ASSERT_LT(p.noise_scale, 3.0);
    for (const auto& sensor : p.ft_bias_N)
      for (const double b : sensor) ASSERT_LE(std::fabs(b), 2.0);
    for (const int counts : p.encoder_offset_counts) {
      ASSERT_LE(std::abs(counts), 3);
      offset_min = std::min(offset_min, counts);
      offset_max = std::max(offset_max, counts);
    }
    ASSERT_TRUE(p.extra_latency_ticks == 0 || p.extra_latency_ticks == 1);
    latency_ones += p.extra_latency_ticks;
    for (const firmware::BasePush& push : p.pushes) {
      ASSERT_GE(push.start_s, 1.0);
      ASSERT_LT(push.start_s, duration_s - 1.0);
      ASSERT_EQ(push.duration_s, 0.2);
      ASSERT_LE(std::hypot(push.force_N[0], push.force_N[1]), 20.0 + 1e-12);
    }
    for (const double d :
         {p.right_target_dx_m, p.right_target_dy_m, p.left_target_dy_m, p.left_target_dz_m})
      ASSERT_LE(std::fabs(d), 0.02);
    mass_min = std::min(mass_min, p.box_mass_kg);
    mass_max = std::max(mass_max, p.box_mass_kg);
    mass_sum += p.box_mass_kg;
    dz_min = std::min(dz_min, p.table_dz_m);
    dz_max = std::max(dz_max, p.table_dz_m);
  }
  // Uniform on [5, 12.5): mean 8.75, standard error 2.17 / sqrt(2000) = 0.05 kg.
  EXPECT_NEAR(mass_sum / kSeeds, 8.75, 0.2);
  EXPECT_LT(mass_min, 5.05);
  EXPECT_GT(mass_max, 12.45);
  EXPECT_LT(dz_min, -0.049);
  EXPECT_GT(dz_max, 0.049);
  EXPECT_NEAR(static_cast<double>(latency_ones) / kSeeds, 0.5, 0.05);
  EXPECT_EQ(offset_min, -3);
  EXPECT_EQ(offset_max, 3);
}

}  // namespace
