#include "firmware/perturbation.hpp"

#include <cmath>

namespace firmware {
namespace {

// xoshiro256** (Blackman and Vigna), its state filled by splitmix64 from the seed.
class Rng {
 public:
  explicit Rng(uint64_t seed) {
    for (uint64_t& s : s_) s = splitmix64(seed);
  }
  uint64_t next() {
    const uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  // Uniform in [lo, hi): the top 53 bits as a fraction.
  double uniform(double lo, double hi) {
    const double u = static_cast<double>(next() >> 11) * 0x1.0p-53;
    return lo + (hi - lo) * u;
  }
  // Uniform integer in [lo, hi].
  int integer(int lo, int hi) {
    const auto span = static_cast<uint64_t>(hi - lo + 1);
    return lo + static_cast<int>(next() % span);
  }

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static uint64_t splitmix64(uint64_t& x) {
    uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  uint64_t s_[4]{};
};

}  // namespace

Perturbation draw_perturbation(uint64_t seed, double scenario_duration_s) {
  Rng rng(seed);
  Perturbation p;
  p.enabled = true;
  p.seed = seed;
  // The order of the draws is part of the format: a new quantity goes at the end.
  p.box_mass_kg = rng.uniform(5.0, 12.5);
  p.box_friction_scale = rng.uniform(0.7, 1.3);
  p.table_dz_m = rng.uniform(-0.05, 0.05);
  p.table_dx_m = rng.uniform(-0.03, 0.03);
  p.table_dy_m = rng.uniform(-0.03, 0.03);
  p.noise_scale = rng.uniform(1.0, 3.0);
  for (auto& sensor : p.ft_bias_N)
    for (double& axis : sensor) axis = rng.uniform(-2.0, 2.0);
  for (int& counts : p.encoder_offset_counts) counts = rng.integer(-3, 3);
  p.extra_latency_ticks = rng.integer(0, 1);
  const double last_start_s = std::fmax(1.0, scenario_duration_s - 1.0);
  for (BasePush& push : p.pushes) {
    push.start_s = rng.uniform(1.0, last_start_s);
    push.duration_s = 0.2;
    const double magnitude_N = rng.uniform(0.0, 20.0);
    const double angle_rad = rng.uniform(0.0, 2.0 * M_PI);
    push.force_N = {magnitude_N * std::cos(angle_rad), magnitude_N * std::sin(angle_rad)};
  }
  p.right_target_dx_m = rng.uniform(-0.02, 0.02);
  p.right_target_dy_m = rng.uniform(-0.02, 0.02);
  p.left_target_dy_m = rng.uniform(-0.02, 0.02);
  p.left_target_dz_m = rng.uniform(-0.02, 0.02);
  return p;
}

void apply_perturbation_targets(const Perturbation& p, ScenarioSettings& settings) {
  if (!p.enabled) return;
  settings.right_x_m += p.right_target_dx_m;
  settings.right_y_m += p.right_target_dy_m;
  settings.box_y_m += p.left_target_dy_m;
  settings.box_z_m += p.left_target_dz_m;
}

}  // namespace firmware
