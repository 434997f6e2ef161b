// The paper's Table I (timings of the projection method by number of contact points: solve /
// measure / update / total) for our methods, on the contact sets our own scenario 2 run
// submitted to the region computation (record_contact_sets):
//   projection, support     the paper's method (support functions, measure sum s_i A_i / 3)
//   projection, volume      the same with Audren et al.'s measure (outer volume cut off by each
//                           inner face; measure V(outer) - V(inner)), the paper's baseline
//   exact                   our method 4 (total only: it has no such phases)
// Each set is computed --repeat times per method; a set's time is its median run (the thread's
// CPU time by default, or the wall clock: a benchmark, not a test; the phases are timed inside
// the library with the same clock, RegionSettings::phase_clock_us), and a table cell is the
// median over the sets with that number of points. Writes <out>/table1.md, <out>/table1.csv and
// <out>/table1_sets.csv (one row per set and method: times, iterations, LP solves, volume).
//   paper_table1 SETS.bin --out DIR [--repeat R] [--per-count N] [--accelerations paper|logged]
//                [--tolerance M] [--measure-tolerance M3] [--exact-tolerance M]
//                [--clock cpu|wall] [--direction-rule newest|paper]
// Defaults: gap tolerance 1 mm for both projections (each stops when every inner face is within
// 1 mm of the outer polytope; --measure-tolerance stops each on its own measure instead),
// 10 um for the exact method, the paper's 8 CoM accelerations, thread CPU time, and the
// library's default direction rule for the support variant (newest faces first; "paper": the
// global largest support function). The volume variant always takes the largest cut-off volume.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "balance/balance_region.hpp"
#include "contact_set_file.hpp"
#include "paper_evaluation_common.hpp"

namespace {

struct MethodSpec {
  const char* name;
  balance::RegionMethod method;
  balance::ProjectionMeasure measure;
};

constexpr MethodSpec kMethods[] = {
    {"projection-support", balance::RegionMethod::kProjection,
     balance::ProjectionMeasure::kSupportFunction},
    {"projection-volume", balance::RegionMethod::kProjection, balance::ProjectionMeasure::kVolume},
    {"exact", balance::RegionMethod::kExact, balance::ProjectionMeasure::kSupportFunction},
};

struct SetResult {
  int set = 0, points = 0, method = 0;
  double solve_ms = 0, measure_ms = 0, update_ms = 0, total_ms = 0, wall_ms = 0;
  int iterations = 0, lp_solves = 0;
  double volume_m3 = 0, gap_m = 0, measure = 0;
  const char* status = "ok";
};

struct Options {
  std::string sets_path, out_dir;
  int repeat = 3, per_count = 0;
  bool paper_accelerations = true;
  double tolerance_m = 1e-3, measure_tolerance_m3 = 0.0, exact_tolerance_m = 1e-5;
  bool wall_clock = false;  // default: the thread's CPU time
  balance::DirectionRule direction_rule = balance::DirectionRule::kNewestFacesFirst;
};

int usage(const char* argv0) {
  std::fprintf(stderr,
               "usage: %s SETS.bin --out DIR [--repeat R] [--per-count N] "
               "[--accelerations paper|logged] [--tolerance M] [--measure-tolerance M3] "
               "[--exact-tolerance M] [--clock cpu|wall] [--direction-rule newest|paper]\n",
               argv0);
  return 2;
}

bool parse(int argc, char** argv, Options* o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--out" && has_value) {
      o->out_dir = argv[++i];
    } else if (a == "--repeat" && has_value) {
      o->repeat = std::atoi(argv[++i]);
    } else if (a == "--per-count" && has_value) {
      o->per_count = std::atoi(argv[++i]);
    } else if (a == "--accelerations" && has_value) {
      const std::string v = argv[++i];
      if (v != "paper" && v != "logged") return false;
      o->paper_accelerations = v == "paper";
    } else if (a == "--clock" && has_value) {
      const std::string v = argv[++i];
      if (v != "cpu" && v != "wall") return false;
      o->wall_clock = v == "wall";
    } else if (a == "--direction-rule" && has_value) {
      const std::string v = argv[++i];
      if (v != "paper" && v != "newest") return false;
      o->direction_rule = v == "paper" ? balance::DirectionRule::kLargestGap
                                       : balance::DirectionRule::kNewestFacesFirst;
    } else if (a == "--tolerance" && has_value) {
      o->tolerance_m = std::atof(argv[++i]);
    } else if (a == "--measure-tolerance" && has_value) {
      o->measure_tolerance_m3 = std::atof(argv[++i]);
    } else if (a == "--exact-tolerance" && has_value) {
      o->exact_tolerance_m = std::atof(argv[++i]);
    } else if (!a.empty() && a[0] != '-' && o->sets_path.empty()) {
      o->sets_path = a;
    } else {
      return false;
    }
  }
  return !o->sets_path.empty() && !o->out_dir.empty() && o->repeat >= 1 && o->per_count >= 0;
}

// Up to n sets per point count, evenly spread over the run (all when n = 0).
std::vector<int> pick_sets(const std::vector<bench::RecordedSet>& sets, int n) {
  std::map<int, std::vector<int>> by_points;
  for (int s = 0; s < static_cast<int>(sets.size()); ++s)
    by_points[sets[s].problem.contacts.size()].push_back(s);
  std::vector<int> picked;
  for (const auto& [points, list] : by_points) {
    const int m = static_cast<int>(list.size());
    const int take = n == 0 || n >= m ? m : n;
    for (int k = 0; k < take; ++k) picked.push_back(list[(k * m) / take]);
  }
  return picked;
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, v >= 100 ? "%.0f" : v >= 10 ? "%.1f" : "%.2f", v);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  if (!parse(argc, argv, &opt)) return usage(argv[0]);
  std::vector<bench::RecordedSet> sets;
  std::string message;
  if (!bench::read_contact_sets(opt.sets_path, &sets, &message)) {
    std::fprintf(stderr, "%s\n", message.c_str());
    return 2;
  }
  auto data = balance::make_balance_data();
  auto region = std::make_unique<balance::Region>();
  if (!data) return 1;
  double (*clock_us)() = opt.wall_clock ? &bench::now_us : &bench::thread_cpu_us;
  const std::vector<int> picked = pick_sets(sets, opt.per_count);
  std::vector<SetResult> results;
  int failures = 0;
  for (const int s : picked) {
    balance::BalanceProblem problem = sets[s].problem;
    if (opt.paper_accelerations) bench::set_paper_accelerations(problem);
    for (int m = 0; m < 3; ++m) {
      balance::RegionSettings rs;
      rs.measure = kMethods[m].measure;
      rs.phase_clock_us = clock_us;
      rs.direction_rule = opt.direction_rule;
      if (kMethods[m].method == balance::RegionMethod::kExact) {
        rs.tolerance_m = opt.exact_tolerance_m;
      } else {
        rs.tolerance_m = opt.tolerance_m;
        rs.stop_on_measure = opt.measure_tolerance_m3 > 0.0;
        rs.measure_tolerance_m3 = opt.measure_tolerance_m3;
      }
      std::vector<double> total, wall, solve, measure, update;
      balance::RegionStatus st = balance::RegionStatus::kOk;
      for (int r = 0; r < opt.repeat; ++r) {
        const double t0 = clock_us(), w0 = bench::now_us();
        st = balance::compute_region(problem, kMethods[m].method, rs, *data, *region);
        total.push_back(clock_us() - t0);
        wall.push_back(bench::now_us() - w0);
        solve.push_back(region->stats.solve_us);
        measure.push_back(region->stats.measure_us);
        update.push_back(region->stats.update_us);
      }
      SetResult res;
      res.set = s;
      res.points = problem.contacts.size();
      res.method = m;
      res.total_ms = bench::median(total) / 1e3;
      res.wall_ms = bench::median(wall) / 1e3;
      res.solve_ms = bench::median(solve) / 1e3;
      res.measure_ms = bench::median(measure) / 1e3;
      res.update_ms = bench::median(update) / 1e3;
      res.iterations = region->stats.iterations;
      res.lp_solves = region->stats.lp_solves;
      res.volume_m3 = st == balance::RegionStatus::kOk ? bench::region_volume(*region) : 0.0;
      res.gap_m = region->stats.max_support_gap_m;
      res.measure = region->stats.measure;
      res.status = balance::to_string(st);
      if (st != balance::RegionStatus::kOk) {
        ++failures;
        std::fprintf(stderr, "set %d (%d points), %s: %s\n", s, res.points, kMethods[m].name,
                     res.status);
      }
      results.push_back(res);
    }
  }

  // Per-set rows.
  const std::string dir = opt.out_dir + "/";
  std::FILE* f = std::fopen((dir + "table1_sets.csv").c_str(), "w");
  if (f == nullptr) {
    std::fprintf(stderr, "%s: cannot write\n", (dir + "table1_sets.csv").c_str());
    return 2;
  }
  std::fprintf(f,
               "set,tick,points,method,status,solve_ms,measure_ms,update_ms,total_ms,wall_ms,"
               "iterations,lp_solves,volume_m3,max_gap_m,measure\n");
  for (const SetResult& r : results)
    std::fprintf(f, "%d,%u,%d,%s,%s,%.6g,%.6g,%.6g,%.6g,%.6g,%d,%d,%.9g,%.6g,%.6g\n", r.set,
                 sets[r.set].tick, r.points, kMethods[r.method].name, r.status, r.solve_ms,
                 r.measure_ms, r.update_ms, r.total_ms, r.wall_ms, r.iterations, r.lp_solves,
                 r.volume_m3, r.gap_m, r.measure);
  std::fclose(f);

  // Medians by method and point count.
  std::map<int, int> set_count;
  for (const SetResult& r : results)
    if (r.method == 0) set_count[r.points]++;
  struct Cell {
    double solve, measure, update, total, iterations, lp_solves;
  };
  std::map<std::pair<int, int>, Cell> cells;
  for (int m = 0; m < 3; ++m)
    for (const auto& [points, n] : set_count) {
      std::vector<double> sv, mv, uv, tv, iv, lv;
      for (const SetResult& r : results) {
        if (r.method != m || r.points != points) continue;
        sv.push_back(r.solve_ms);
        mv.push_back(r.measure_ms);
        uv.push_back(r.update_ms);
        tv.push_back(r.total_ms);
        iv.push_back(r.iterations);
        lv.push_back(r.lp_solves);
      }
      cells[{m, points}] = Cell{bench::median(sv), bench::median(mv), bench::median(uv),
                                bench::median(tv), bench::median(iv), bench::median(lv)};
    }
  f = std::fopen((dir + "table1.csv").c_str(), "w");
  if (f == nullptr) return 2;
  std::fprintf(f,
               "method,points,sets,solve_ms,measure_ms,update_ms,total_ms,iterations,lp_solves\n");
  for (int m = 0; m < 3; ++m)
    for (const auto& [points, n] : set_count) {
      const Cell& c = cells[{m, points}];
      std::fprintf(f, "%s,%d,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", kMethods[m].name, points, n,
                   c.solve, c.measure, c.update, c.total, c.iterations, c.lp_solves);
    }
  std::fclose(f);

  // Header: one column group per method, one column per point count.
  std::string md = std::string("| ms (median, ") + (opt.wall_clock ? "wall" : "CPU") + ") |";
  for (int m = 0; m < 3; ++m)
    for (const auto& [points, n] : set_count)
      md += " " + std::string(kMethods[m].name) + " " + std::to_string(points) + " |";
  md += "\n|---|";
  for (int m = 0; m < 3; ++m)
    for (std::size_t k = 0; k < set_count.size(); ++k) md += "---:|";
  md += "\n";
  const char* rows[] = {"solve", "measure", "update", "total", "iterations", "LP solves"};
  for (int row = 0; row < 6; ++row) {
    md += std::string("| ") + rows[row] + " |";
    for (int m = 0; m < 3; ++m)
      for (const auto& [points, n] : set_count) {
        const Cell& c = cells[{m, points}];
        const bool exact = kMethods[m].method == balance::RegionMethod::kExact;
        const double v[] = {c.solve, c.measure, c.update, c.total, c.iterations, c.lp_solves};
        if (exact && (row < 3 || row == 5)) {
          md += " - |";
        } else if (row >= 4) {
          md += " " + std::to_string(static_cast<long>(v[row] + 0.5)) + " |";
        } else {
          md += " " + fmt(v[row]) + " |";
        }
      }
    md += "\n";
  }
  md += "| sets |";
  for (int m = 0; m < 3; ++m)
    for (const auto& [points, n] : set_count) md += " " + std::to_string(n) + " |";
  md += "\n";
  f = std::fopen((dir + "table1.md").c_str(), "w");
  if (f == nullptr) return 2;
  std::fputs(md.c_str(), f);
  std::fclose(f);
  std::fputs(md.c_str(), stdout);
  std::printf("%zu sets x 3 methods x %d runs; %d failures\n", picked.size(), opt.repeat, failures);
  return failures == 0 ? 0 : 1;
}
