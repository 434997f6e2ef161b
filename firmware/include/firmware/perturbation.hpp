#pragma once
// Randomized worlds (hrp4-controller --perturb SEED): one draw, deterministic for a seed, of a
// perturbed simulated world and controller environment. Our own PRNG (splitmix64 seeding
// xoshiro256**, uniform doubles from the top 53 bits), so that a seed gives the same draw with
// any standard library. Ranges (uniform unless said):
//
//  world (the simulation backend builds it: backend_factory.cpp; the controller is not told)
//   box mass                 5 .. 12.5 kg
//   box friction             x0.7 .. x1.3 (box-table and box-floor mu)
//   table height             -5 .. +5 cm (the box, standing on it, moves with it)
//   table position x, y      -3 .. +3 cm each (the box moves with it)
//   sensor noise             x1 .. x3 of kNominalNoise (Gaussian; the simulator's RNG seeded
//                            with the seed)
//   force-torque bias        -2 .. +2 N per force axis of each of the 4 sensors
//   encoder offsets          -3 .. +3 counts per joint (integer)
//   sensor latency           0 or 1 extra tick (the readings one 5 ms period late)
//   pushes on the base       kPushCount pushes of 0.2 s, 0 .. 20 N horizontal, any direction,
//                            starting at 1 s .. (scenario duration - 1 s)
//  controller (the scenario's settings: where the plan puts the hands)
//   hand target points       -2 .. +2 cm on each in-surface axis: right palm x, y on the
//                            table; left palm y, z on the box side (the normal axis is left to
//                            the admittance, as in the nominal plan)
// The scenario keeps believing the nominal table height and box place: the controller learns
// the true world only through its sensors.
#include <array>
#include <cstdint>

#include "firmware/scenario.hpp"

namespace firmware {

inline constexpr int kPushCount = 3;
inline constexpr int kPerturbForceSensors = 4;
inline constexpr int kPerturbMaxJoints = 64;

// Sensor noise standard deviations at x1 (our assumption of an HRP-4-class robot's sensors).
struct SensorNoise {
  double velocity_rad_s = 0.002;
  double torque_Nm = 0.05;
  double ft_force_N = 0.3;
  double ft_torque_Nm = 0.01;
  double gyro_rad_s = 0.001;
  double accel_m_s2 = 0.01;
};
inline constexpr SensorNoise kNominalNoise{};

struct BasePush {
  double start_s = 0.0;
  double duration_s = 0.0;
  std::array<double, 2> force_N{};  // world x, y
};

struct Perturbation {
  bool enabled = false;
  uint64_t seed = 0;
  // World.
  double box_mass_kg = 0.0;
  double box_friction_scale = 1.0;
  double table_dz_m = 0.0, table_dx_m = 0.0, table_dy_m = 0.0;
  double noise_scale = 0.0;
  std::array<std::array<double, 3>, kPerturbForceSensors> ft_bias_N{};
  std::array<int, kPerturbMaxJoints> encoder_offset_counts{};
  int extra_latency_ticks = 0;
  std::array<BasePush, kPushCount> pushes{};
  // Controller.
  double right_target_dx_m = 0.0, right_target_dy_m = 0.0;
  double left_target_dy_m = 0.0, left_target_dz_m = 0.0;
};

// The draw for `seed`; pushes start within [1 s, scenario_duration_s - 1 s].
[[nodiscard]] Perturbation draw_perturbation(uint64_t seed, double scenario_duration_s);

// The controller part: the hand-target offsets added to the plan's palm targets (the CLI, on
// the file's; main again after the robot's scene replaced them, robot_model.hpp).
void apply_perturbation_targets(const Perturbation& p, ScenarioSettings& settings);

}  // namespace firmware
