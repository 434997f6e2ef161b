// Timing of solve_qp at the whole-body controller's QP shape (n = 90, me = 24, mi = 200 rows
// plus 90 bounds, ~40-60 active): per-problem statistics (median / max, iterations), then
// Google Benchmark loops for cold and warm solves.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "qp_test_util.hpp"
#include "wbc/qp_solver.hpp"

namespace {

using wbc::QpProblem;
using wbc::QpSettings;
using wbc::QpWorkspace;

struct Shape {
  int n = 90, me = 24, mi = 200;
};

void make_controller_like(std::mt19937_64& rng, QpProblem* p) {
  wbc::test::RandomQpSpec spec;
  spec.n = 90;
  spec.me = 24;
  spec.mi = 200;
  spec.condition = 1e4;
  spec.two_sided = 0.3;
  spec.one_sided = 0.7;
  spec.bound_fraction = 1.0;
  spec.margin = 4.0;
  spec.pull = 4.0;
  wbc::test::make_random_qp(rng, spec, p);
}

double seconds_of(const QpProblem& p, const QpSettings& s, QpWorkspace& ws, wbc::QpStatus* st) {
  const auto t0 = std::chrono::steady_clock::now();
  *st = wbc::solve_qp(p, s, ws);
  const auto t1 = std::chrono::steady_clock::now();
  return std::chrono::duration<double>(t1 - t0).count();
}

void report(const char* name, std::vector<double> t, const std::vector<int>& it,
            const std::vector<int>& act) {
  std::sort(t.begin(), t.end());
  std::vector<int> its = it, acts = act;
  std::sort(its.begin(), its.end());
  std::sort(acts.begin(), acts.end());
  std::printf(
      "%-28s median %7.1f us  p90 %7.1f us  max %7.1f us | iterations median %d max %d"
      " | active median %d\n",
      name, 1e6 * t[t.size() / 2], 1e6 * t[t.size() * 9 / 10], 1e6 * t.back(), its[its.size() / 2],
      its.back(), acts[acts.size() / 2]);
}

void statistics() {
  auto p = std::make_unique<QpProblem>();
  auto ws = std::make_unique<QpWorkspace>();
  QpSettings cold, warm;
  cold.warm_start = false;
  warm.warm_start = true;
  std::mt19937_64 rng(2024);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> tc, tw, tp;
  std::vector<int> ic, iw, ip, ac, aw, ap;
  int failures = 0;
  for (int k = 0; k < 300; ++k) {
    make_controller_like(rng, p.get());
    wbc::QpStatus st{};
    double best = 1e9;
    for (int rep = 0; rep < 3; ++rep) best = std::min(best, seconds_of(*p, cold, *ws, &st));
    failures += st != wbc::QpStatus::kOptimal;
    tc.push_back(best);
    ic.push_back(ws->iterations);
    ac.push_back(ws->active_count);
    // Warm re-solve of the same problem (previous active set in the workspace).
    tw.push_back(seconds_of(*p, warm, *ws, &st));
    failures += st != wbc::QpStatus::kOptimal;
    iw.push_back(ws->iterations);
    aw.push_back(ws->active_count);
    // Warm solve of a slightly perturbed problem (like the next control cycle).
    for (int j = 0; j < p->n; ++j) p->g[j] += 1e-2 * normal(rng);
    for (int i = 0; i < p->me; ++i) p->b_eq[i] += 1e-3 * normal(rng);
    tp.push_back(seconds_of(*p, warm, *ws, &st));
    failures += st != wbc::QpStatus::kOptimal;
    ip.push_back(ws->iterations);
    ap.push_back(ws->active_count);
  }
  std::printf("n=90 me=24 mi=200 (+90 bounds), 300 random problems, %d failures\n", failures);
  report("cold (best of 3)", tc, ic, ac);
  report("warm, same problem", tw, iw, aw);
  report("warm, perturbed problem", tp, ip, ap);
}

void BM_ColdSolve(benchmark::State& state) {
  auto p = std::make_unique<QpProblem>();
  auto ws = std::make_unique<QpWorkspace>();
  std::mt19937_64 rng(7);
  make_controller_like(rng, p.get());
  QpSettings s;
  s.warm_start = false;
  for (auto _ : state) benchmark::DoNotOptimize(wbc::solve_qp(*p, s, *ws));
  state.counters["iterations"] = ws->iterations;
  state.counters["active"] = ws->active_count;
}
BENCHMARK(BM_ColdSolve)->Unit(benchmark::kMicrosecond);

void BM_WarmSolve(benchmark::State& state) {
  auto p = std::make_unique<QpProblem>();
  auto ws = std::make_unique<QpWorkspace>();
  std::mt19937_64 rng(7);
  make_controller_like(rng, p.get());
  QpSettings s;
  s.warm_start = true;
  benchmark::DoNotOptimize(wbc::solve_qp(*p, s, *ws));
  for (auto _ : state) benchmark::DoNotOptimize(wbc::solve_qp(*p, s, *ws));
  state.counters["iterations"] = ws->iterations;
  state.counters["active"] = ws->active_count;
}
BENCHMARK(BM_WarmSolve)->Unit(benchmark::kMicrosecond);

// Factorisation only (H = L L^T, J = L^-T, x = -H^-1 g): the fixed cost of every solve.
void BM_Unconstrained(benchmark::State& state) {
  auto p = std::make_unique<QpProblem>();
  auto ws = std::make_unique<QpWorkspace>();
  std::mt19937_64 rng(7);
  make_controller_like(rng, p.get());
  auto q = std::make_unique<QpProblem>();
  if (!q->resize(p->n, 0, 0)) return;
  q->H = p->H;
  q->g = p->g;
  QpSettings s;
  for (auto _ : state) benchmark::DoNotOptimize(wbc::solve_qp(*q, s, *ws));
}
BENCHMARK(BM_Unconstrained)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  bool stats = true;
  for (int i = 1; i < argc; ++i) stats = stats && std::string(argv[i]) != "--no-stats";
  if (stats) statistics();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
