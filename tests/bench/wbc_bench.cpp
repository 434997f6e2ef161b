// wbc_bench: the whole-body controller's step and its QP on the scripted HRP-4 scenes
// (tests/wbc/controller/hrp4_scenes.hpp): standing, right palm on the table, and both palms
// (box push). Each benchmark iteration is one 5 ms control tick continuing the scene's hold:
//   BM_WbcStep/<stance>  model update + QP build + solve (wbc::update)
//   BM_QpSolve/<stance>  the solve alone (wbc::solve_built_qp; the build is paused)
// Counters: median / p99 / max per tick (us) over the run, QP iterations and active-set size,
// cycles and instructions of the timed part per tick where the machine has hardware counters
// (bench_hw_counters.hpp; hw_counters = 0 when it has none).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <vector>

#include "bench_hw_counters.hpp"
#include "hrp4_scenes.hpp"

namespace {

using wbc::test::Hrp4Scene;
using wbc::test::SceneStage;

Hrp4Scene& scene_at(SceneStage stage) {
  static std::unique_ptr<Hrp4Scene> scenes[3];
  auto& s = scenes[static_cast<int>(stage)];
  if (!s) {
    s = std::make_unique<Hrp4Scene>();
    if (!s->ok || s->run_to(stage) != 0) std::fprintf(stderr, "scene setup failed\n");
  }
  return *s;
}

void add_stats(benchmark::State& state, std::vector<double>& us, double iterations, double active) {
  if (us.empty()) return;
  std::sort(us.begin(), us.end());
  state.counters["median_us"] = us[us.size() / 2];
  state.counters["p99_us"] = us[std::min(us.size() - 1, us.size() * 99 / 100)];
  state.counters["max_us"] = us.back();
  state.counters["qp_iterations"] = iterations / static_cast<double>(us.size());
  state.counters["active_set"] = active / static_cast<double>(us.size());
}

void apply(Hrp4Scene& s, wbc::ControllerStatus st) {
  if (st == wbc::ControllerStatus::kOk) {
    s.input.q = s.output.q_next;
    s.input.v = s.output.v_next;
  }
  s.measure();
}

void BM_WbcStep(benchmark::State& state, SceneStage stage) {
  Hrp4Scene& s = scene_at(stage);
  std::vector<double> us;
  us.reserve(100000);
  double iterations = 0, active = 0;
  int failures = 0;
  bench::HwCounterAccumulator hw;
  for (auto _ : state) {
    hw.begin();
    const auto t0 = std::chrono::steady_clock::now();
    const wbc::ControllerStatus st = wbc::update(*s.model, s.settings, *s.data, s.input, s.output);
    const auto t1 = std::chrono::steady_clock::now();
    hw.end();
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    iterations += s.output.qp_iterations;
    active += s.output.qp_active_set;
    if (st != wbc::ControllerStatus::kOk) ++failures;
    state.PauseTiming();
    apply(s, st);
    state.ResumeTiming();
  }
  add_stats(state, us, iterations, active);
  hw.report(state);
  state.counters["failures"] = failures;
  state.counters["qp_variables"] = s.output.qp_variables;
  state.counters["qp_rows"] = s.output.qp_equalities + s.output.qp_inequalities;
}

void BM_QpSolve(benchmark::State& state, SceneStage stage) {
  Hrp4Scene& s = scene_at(stage);
  std::vector<double> us;
  us.reserve(100000);
  double iterations = 0, active = 0;
  int failures = 0;
  bench::HwCounterAccumulator hw;
  for (auto _ : state) {
    state.PauseTiming();
    wbc::ControllerStatus st = wbc::build_qp(*s.model, s.settings, *s.data, s.input, s.output);
    state.ResumeTiming();
    hw.begin();
    const auto t0 = std::chrono::steady_clock::now();
    if (st == wbc::ControllerStatus::kOk)
      st = wbc::solve_built_qp(*s.model, s.settings, *s.data, s.input, s.output);
    const auto t1 = std::chrono::steady_clock::now();
    hw.end();
    const double t = std::chrono::duration<double, std::micro>(t1 - t0).count();
    us.push_back(t);
    iterations += s.output.qp_iterations;
    active += s.output.qp_active_set;
    if (st != wbc::ControllerStatus::kOk) ++failures;
    state.PauseTiming();
    apply(s, st);
    state.ResumeTiming();
  }
  add_stats(state, us, iterations, active);
  hw.report(state);
  state.counters["failures"] = failures;
}

BENCHMARK_CAPTURE(BM_QpSolve, standing, SceneStage::kStanding);
BENCHMARK_CAPTURE(BM_QpSolve, table, SceneStage::kTable);
BENCHMARK_CAPTURE(BM_QpSolve, push_box, SceneStage::kPushBox);
BENCHMARK_CAPTURE(BM_WbcStep, standing, SceneStage::kStanding);
BENCHMARK_CAPTURE(BM_WbcStep, table, SceneStage::kTable);
BENCHMARK_CAPTURE(BM_WbcStep, push_box, SceneStage::kPushBox);

}  // namespace

BENCHMARK_MAIN();
