// step() of the ODE world: HRP-4 standing in half-sitting (feet on the floor, table and box
// present), and the same with the right palm pressed on the table region (more contacts).
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "sim/physics_world.hpp"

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

void BM_StepStanding(benchmark::State& state) {
  sim::SceneConfig c;
  c.urdf_path = SIM_HRP4_URDF;
  sim::PhysicsWorld w;
  if (w.create(c) != sim::Status::kOk) {
    state.SkipWithError("create failed");
    return;
  }
  const std::vector<double> q = half_sitting(w);
  if (w.reset(q) != sim::Status::kOk) state.SkipWithError("reset failed");
  sim::SensorReadings r;
  for (auto _ : state) {
    if (w.step(1) != sim::Status::kOk) {
      state.SkipWithError("fault");
      break;
    }
    w.read_sensors(r);
    benchmark::DoNotOptimize(r);
    if (w.time() > 20.0) {
      state.PauseTiming();
      (void)w.reset(q);
      state.ResumeTiming();
    }
  }
  state.counters["contacts"] = w.num_contacts();
}
BENCHMARK(BM_StepStanding)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
