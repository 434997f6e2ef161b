// step() of the ODE world, HRP-4 in half-sitting (feet on the floor, table and box present):
//   BM_StepStanding/<predict>: standing still, rigid servos (the default ServoConfig);
//   BM_StepArmWave/<predict>: the firmware's compliant servos (K = 100, loaded joints stand at
//     their torque bound) with the left arm swinging and a 35 N push on the box.
// <predict> = SceneConfig::predict_servo_states (1: the default shortcut, 0: the plain LCP).
// Counters: contact points, constraint rows of the last substep and how many of them were
// bounded, substeps redone (per substep). Run with --benchmark_repetitions=5 for medians.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "sim/physics_world.hpp"
#include "sim_robot_fixture.hpp"

namespace {

std::vector<double> half_sitting(const sim::PhysicsWorld& w) {
  std::vector<double> q(w.num_joints(), 0.0);
  const struct {
    const char* name;
    double deg;
  } table[] = {{"R_HIP_P", -22},     {"R_KNEE_P", 41},   {"R_ANKLE_P", -19}, {"L_HIP_P", -22},
               {"L_KNEE_P", 41},     {"L_ANKLE_P", -19}, {"CHEST_P", 8},     {"R_SHOULDER_R", -10},
               {"L_SHOULDER_R", 10}, {"R_ELBOW_P", -30}, {"L_ELBOW_P", -30}};
  for (const auto& e : table) q[w.joint_index(e.name)] = e.deg * M_PI / 180.0;
  return q;
}

void run(benchmark::State& state, double stiffness, bool wave) {
  sim::SceneConfig c;
  c.robot = test_support::sim_robot(SIM_HRP4_URDF);
  c.servo.stiffness_per_effort_per_rad = stiffness;
  c.predict_servo_states = state.range(0) != 0;
  sim::PhysicsWorld w;
  if (w.create(c) != sim::Status::kOk) {
    state.SkipWithError("create failed");
    return;
  }
  const std::vector<double> q = half_sitting(w);
  if (w.reset(q) != sim::Status::kOk) state.SkipWithError("reset failed");
  std::vector<double> cmd = q;
  const int sp = w.joint_index("L_SHOULDER_P");
  sim::SensorReadings r;
  int64_t steps = 0, redone = 0;
  for (auto _ : state) {
    if (wave) {
      const double t = w.time();
      cmd[sp] = q[sp] - 0.4 * std::sin(2.0 * M_PI * 0.5 * t);
      (void)w.set_joint_commands(cmd);
      (void)w.set_box_force(Eigen::Vector3d(t > 1.0 && t < 1.5 ? 35.0 : 0.0, 0.0, 0.0));
    }
    if (w.step(1) != sim::Status::kOk) {
      state.SkipWithError("fault");
      break;
    }
    w.read_sensors(r);
    benchmark::DoNotOptimize(r);
    ++steps;
    if (w.time() > 10.0) {
      state.PauseTiming();
      redone += w.solver_redo_count();
      (void)w.reset(q);
      state.ResumeTiming();
    }
  }
  redone += w.solver_redo_count();
  state.counters["contacts"] = w.num_contacts();
  state.counters["rows"] = w.constraint_rows();
  state.counters["bounded"] = w.bounded_constraint_rows();
  state.counters["redone"] =
      steps > 0 ? static_cast<double>(redone) / static_cast<double>(steps) : 0.0;
}

void BM_StepStanding(benchmark::State& state) { run(state, 0.0, false); }
BENCHMARK(BM_StepStanding)->Arg(1)->Arg(0)->Unit(benchmark::kMicrosecond);

void BM_StepArmWave(benchmark::State& state) { run(state, 100.0, true); }
BENCHMARK(BM_StepArmWave)->Arg(1)->Arg(0)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
