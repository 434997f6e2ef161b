// Benchmarks of the balance-region methods on the paper's stances. Counters report the work
// (LP solves, pivots, iterations) and the accuracy (measure, max support gap); cycles and
// instructions per iteration where the machine has hardware counters (bench_hw_counters.hpp).
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <vector>

#include "balance/balance_region.hpp"
#include "balance/lp_solver.hpp"
#include "balance/section_thread.hpp"
#include "bench_hw_counters.hpp"
#include "equilibrium_lp.hpp"
#include "hrp4_stances.hpp"

namespace {

using balance::RegionMethod;
using balance::stances::Stance;

Stance stance_of(int64_t points) {
  return points == 8    ? Stance::kTwoFeet
         : points == 13 ? Stance::kFeetAndTable
                        : Stance::kFeetTableAndBox;
}

// two_threads: the exact method's cross-sections shared with a section thread
// (section_thread.hpp); its benchmarks report real time, the CPU column counting this thread only.
void run(benchmark::State& state, RegionMethod method, bool robust, double tolerance,
         bool two_threads = false) {
  const balance::BalanceProblem problem =
      balance::stances::hrp4_stance(stance_of(state.range(0)), robust);
  auto data = balance::make_balance_data();
  balance::SectionThread helper;
  if (two_threads) {
    if (!helper.start()) {
      state.SkipWithError("section thread");
      return;
    }
    balance::attach_section_thread(*data, &helper);
  }
  static balance::Region region;
  balance::RegionSettings settings;
  settings.tolerance_m = tolerance;
  bench::HwCounterAccumulator hw;
  hw.begin();
  for (auto _ : state) {
    const balance::RegionStatus st =
        balance::compute_region(problem, method, settings, *data, region);
    if (st != balance::RegionStatus::kOk) {
      state.SkipWithError(balance::to_string(st));
      break;
    }
    benchmark::DoNotOptimize(region.vertices.data());
  }
  hw.end();
  hw.report(state);
  state.counters["lp_solves"] = region.stats.lp_solves;
  state.counters["pivots"] = static_cast<double>(region.stats.pivots);
  state.counters["iterations"] = region.stats.iterations;
  state.counters["measure_m3"] = region.stats.measure;
  state.counters["max_gap_m"] = region.stats.max_support_gap_m;
  state.counters["vertices"] = region.vertices.size();
  state.counters["faces"] = region.halfspaces.size();
  if (two_threads) {
    // The share of the cross-sections the section thread computed.
    state.counters["thread_share"] =
        static_cast<double>(helper.sections_computed()) /
        (static_cast<double>(state.iterations()) * region.stats.lp_solves);
  }
}

void BM_StaticPolygon(benchmark::State& s) { run(s, RegionMethod::kStaticPolygon, false, 1e-5); }
void BM_ExactRobust(benchmark::State& s) { run(s, RegionMethod::kExact, true, 1e-5); }
void BM_ExactRobust1mm(benchmark::State& s) { run(s, RegionMethod::kExact, true, 1e-3); }
void BM_ExactRobustTwoThreads(benchmark::State& s) {
  run(s, RegionMethod::kExact, true, 1e-5, true);
}
void BM_ProjectionRobust(benchmark::State& s) { run(s, RegionMethod::kProjection, true, 1e-3); }

// Warm re-solve of the support LP max d.c for a new direction d (17 points, one acceleration):
// the projection method's inner step.
void BM_SupportLpWarmResolve(benchmark::State& state) {
  const balance::BalanceProblem problem =
      balance::stances::hrp4_stance(Stance::kFeetTableAndBox, false);
  balance::detail::ScaledProblem sp;
  balance::detail::scale_problem(problem, false, &sp);
  const balance::LpCapacity cap = balance::detail::joint_lp_capacity();
  std::vector<std::byte> memory(balance::lp_memsize(cap));
  balance::LpWorkspace ws;
  if (balance::lp_create(cap, memory.data(), memory.size(), &ws) != balance::LpStatus::kOk) return;
  int com = 0;
  if (balance::detail::build_joint_lp(sp, ws, &com) != balance::LpStatus::kOk) return;
  (void)balance::lp_solve(ws);
  // Directions on a golden-angle spiral: deterministic and evenly spread.
  constexpr int kDirections = 256;
  std::vector<Eigen::Vector3d> dirs;
  for (int i = 0; i < kDirections; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / kDirections;
    const double r = std::sqrt(1.0 - z * z), phi = 2.399963229728653 * i;
    dirs.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
  }
  int i = 0;
  long pivots = 0, solves = 0;
  bench::HwCounterAccumulator hw;
  hw.begin();
  for (auto _ : state) {
    const Eigen::Vector3d& d = dirs[static_cast<std::size_t>(i++ % kDirections)];
    for (int a = 0; a < 3; ++a) (void)balance::lp_set_cost(ws, com + a, -d[a]);
    const balance::LpInfo info = balance::lp_solve(ws);
    pivots += info.iterations;
    ++solves;
    benchmark::DoNotOptimize(info.objective);
  }
  hw.end();
  hw.report(state);
  state.counters["pivots_per_solve"] = static_cast<double>(pivots) / static_cast<double>(solves);
}
BENCHMARK(BM_SupportLpWarmResolve)->Unit(benchmark::kMicrosecond);

BENCHMARK(BM_StaticPolygon)->Arg(8)->Arg(13)->Arg(17)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ExactRobust)->Arg(8)->Arg(13)->Arg(17)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExactRobust1mm)->Arg(17)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExactRobustTwoThreads)->Arg(13)->Arg(17)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ProjectionRobust)->Arg(8)->Arg(13)->Arg(17)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
