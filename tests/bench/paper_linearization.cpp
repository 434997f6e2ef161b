// The data of the paper's Fig. "Impact of linearization", from the contact sets our own
// scenario 2 run submitted (record_contact_sets), with the paper's acceleration set:
//   top:    the projection method's region volume against its LP count (the run stopped after
//           k iterations, k on a grid up to convergence at --tolerance) for 3, 4, 6, 8, 12 and
//           16 cone sides on one set, and the 64-sided region's volume (exact method, 10 um) as
//           the reference;
//   bottom: the computation time (median thread CPU time over up to --per-count sets of each
//           point count) against the number of sides, 3 to 16, for the projection method and
//           the exact one.
// Linked against balance_cones64 (the library built with 64 friction sides): the only build
// that accepts 64 sides. Writes <out>/linearization_volume.csv and <out>/linearization_time.csv.
//   paper_linearization SETS.bin --out DIR [--set INDEX] [--per-count N] [--tolerance M]
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "balance/balance_region.hpp"
#include "contact_set_file.hpp"
#include "paper_evaluation_common.hpp"

namespace {

static_assert(balance::kMaxFrictionSides >= 64, "link against balance_cones64");

int usage(const char* argv0) {
  std::fprintf(stderr,
               "usage: %s SETS.bin --out DIR [--set INDEX] [--per-count N] [--tolerance M]\n",
               argv0);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string sets_path, out_dir;
  int set_index = -1, per_count = 3;
  double tolerance_m = 1e-3;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool v = i + 1 < argc;
    if (a == "--out" && v) {
      out_dir = argv[++i];
    } else if (a == "--set" && v) {
      set_index = std::atoi(argv[++i]);
    } else if (a == "--per-count" && v) {
      per_count = std::atoi(argv[++i]);
    } else if (a == "--tolerance" && v) {
      tolerance_m = std::atof(argv[++i]);
    } else if (!a.empty() && a[0] != '-' && sets_path.empty()) {
      sets_path = a;
    } else {
      return usage(argv[0]);
    }
  }
  if (sets_path.empty() || out_dir.empty() || per_count < 1) return usage(argv[0]);
  std::vector<bench::RecordedSet> sets;
  std::string message;
  if (!bench::read_contact_sets(sets_path, &sets, &message)) {
    std::fprintf(stderr, "%s\n", message.c_str());
    return 2;
  }
  std::map<int, std::vector<int>> by_points;
  for (int s = 0; s < static_cast<int>(sets.size()); ++s)
    by_points[sets[s].problem.contacts.size()].push_back(s);
  if (set_index < 0) {  // the middle one of the sets with the most points
    const std::vector<int>& most = by_points.rbegin()->second;
    set_index = most[most.size() / 2];
  }
  if (set_index >= static_cast<int>(sets.size())) return usage(argv[0]);
  auto data = balance::make_balance_data();
  auto region = std::make_unique<balance::Region>();
  if (!data) return 1;
  int failures = 0;
  auto compute = [&](const balance::BalanceProblem& p, balance::RegionMethod method,
                     const balance::RegionSettings& rs) {
    const balance::RegionStatus st = balance::compute_region(p, method, rs, *data, *region);
    if (st != balance::RegionStatus::kOk && st != balance::RegionStatus::kIterationLimit) {
      ++failures;
      std::fprintf(stderr, "%s, %d sides: %s\n", balance::to_string(method), p.friction_sides,
                   balance::to_string(st));
    }
    return st;
  };

  // Top panel.
  const std::string dir = out_dir + "/";
  std::FILE* f = std::fopen((dir + "linearization_volume.csv").c_str(), "w");
  if (f == nullptr) {
    std::fprintf(stderr, "%s: cannot write\n", (dir + "linearization_volume.csv").c_str());
    return 2;
  }
  std::fprintf(f, "set,points,sides,method,max_iterations,lp_solves,volume_m3\n");
  balance::BalanceProblem problem = sets[set_index].problem;
  bench::set_paper_accelerations(problem);
  problem.friction_sides = 64;
  balance::RegionSettings exact_settings;
  (void)compute(problem, balance::RegionMethod::kExact, exact_settings);
  const double reference = bench::region_volume(*region);
  std::fprintf(f, "%d,%d,64,exact,0,0,%.9g\n", set_index, problem.contacts.size(), reference);
  for (const int sides : {3, 4, 6, 8, 12, 16}) {
    problem.friction_sides = sides;
    balance::RegionSettings rs;
    rs.tolerance_m = tolerance_m;
    (void)compute(problem, balance::RegionMethod::kProjection, rs);
    const int converged = region->stats.iterations;
    const int step = converged > 60 ? converged / 60 : 1;
    std::vector<int> limits;
    for (int k = 0; k < converged; k += step) limits.push_back(k);
    limits.push_back(converged);
    for (const int k : limits) {
      rs.max_iterations = k;
      (void)compute(problem, balance::RegionMethod::kProjection, rs);
      std::fprintf(f, "%d,%d,%d,projection,%d,%d,%.9g\n", set_index, problem.contacts.size(), sides,
                   k, region->stats.lp_solves, bench::region_volume(*region));
    }
  }
  std::fclose(f);

  // Bottom panel.
  f = std::fopen((dir + "linearization_time.csv").c_str(), "w");
  if (f == nullptr) return 2;
  std::fprintf(f, "points,sides,method,sets,median_cpu_ms,median_lp_solves,median_volume_m3\n");
  for (const auto& [points, list] : by_points) {
    const int m = static_cast<int>(list.size());
    const int take = per_count < m ? per_count : m;
    for (int sides = 3; sides <= 16; ++sides)
      for (const balance::RegionMethod method :
           {balance::RegionMethod::kProjection, balance::RegionMethod::kExact}) {
        std::vector<double> ms, lps, vol;
        for (int k = 0; k < take; ++k) {
          balance::BalanceProblem p = sets[list[(k * m) / take]].problem;
          bench::set_paper_accelerations(p);
          p.friction_sides = sides;
          balance::RegionSettings rs;
          rs.tolerance_m = method == balance::RegionMethod::kProjection ? tolerance_m : 1e-5;
          const double t0 = bench::thread_cpu_us();
          (void)compute(p, method, rs);
          ms.push_back((bench::thread_cpu_us() - t0) / 1e3);
          lps.push_back(region->stats.lp_solves);
          vol.push_back(bench::region_volume(*region));
        }
        std::fprintf(f, "%d,%d,%s,%d,%.6g,%.6g,%.9g\n", points, sides, balance::to_string(method),
                     take, bench::median(ms), bench::median(lps), bench::median(vol));
      }
  }
  std::fclose(f);
  std::printf("set %d (%d points): 64-sided reference volume %.6f m^3; %d failures\n", set_index,
              problem.contacts.size(), reference, failures);
  return failures == 0 ? 0 : 1;
}
