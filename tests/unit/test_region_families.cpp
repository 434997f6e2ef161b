// Random-stance family property test against the GLPK oracle (issue 12): every family of
// region_family_stances.hpp, every method (static, exact, projection) at its default tolerance,
// each stance checked against the oracle of region_glpk_oracle.hpp:
//   * the status is one a user can act on: never kSolverFailure, kCapacityExceeded or
//     kInvalidProblem, never kIterationLimit for the exact methods; kEmpty iff Y is empty;
//   * the region is a well-formed polytope (check_region_structure);
//   * a sample of its vertices is in Y (inf-norm distance <= 1e-7 m);
//   * it is inside Y in a few random directions (h_Y(d) >= max_v d . v - 1e-7 m);
//   * a sample of its faces a . c <= b is within the guaranteed gap of Y: h_Y(a) - b <= the
//     tolerance (static, exact) or max_support_gap_m + 1e-6 x diameter (projection).
//
// Stance i is drawn from std::mt19937(seed_seq{kSeed, i}) alone. Environment:
// BALANCE_FAMILY_STANCES (default 1000) stances, starting at BALANCE_FAMILY_FIRST (default 0);
// the CTest test test_region_families_long (label `long`, registered with
// -DBALANCE_LONG_TESTS=ON) runs 10^4.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "balance/balance_region.hpp"
#include "region_family_stances.hpp"
#include "region_glpk_oracle.hpp"
#include "region_test_stances.hpp"

namespace balance::test {
namespace {

using Eigen::Vector3d;

constexpr unsigned kSeed = 20261224;
constexpr double kSlack = 1e-7;
constexpr double kFacetAngle = 1e-6;  // as in test_region_oracle.cpp (merged projection faces)
constexpr int kVertexSamples = 4, kDirectionSamples = 3, kFaceSamples = 3;

int env_int(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? std::atoi(v) : fallback;
}

double diameter(const Region& r) {
  Eigen::AlignedBox3d box;
  for (const Vector3d& v : r.vertices) box.extend(v);
  return r.vertices.empty() ? 0.0 : box.diagonal().norm();
}

// Picks up to `count` distinct indices in [0, n) with a fixed-seed shuffle.
std::vector<int> sample(int n, int count, std::mt19937& rng) {
  std::vector<int> idx(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) idx[static_cast<std::size_t>(k)] = k;
  std::shuffle(idx.begin(), idx.end(), rng);
  if (n > count) idx.resize(static_cast<std::size_t>(count));
  return idx;
}

// Failed assertions so far in the running test (GoogleTest records only failures as parts).
int failed_assertions() {
  return ::testing::UnitTest::GetInstance()->current_test_info()->result()->total_part_count();
}

struct Tally {
  int ok = 0, empty = 0, no_interior = 0, iteration_limit = 0, failures = 0;
  double max_vertex_distance = 0.0, min_direction_gap = 0.0, max_face_gap_over_bound = -kInfinity;
};

TEST(RegionFamilies, EveryFamilyAndMethodAgainstTheOracle) {
  const int first = env_int("BALANCE_FAMILY_FIRST", 0);
  const int count = env_int("BALANCE_FAMILY_STANCES", 1000);
  ASSERT_GT(count, 0);
  auto data = make_balance_data();
  ASSERT_TRUE(data);
  auto region = std::make_unique<Region>();
  Tally tally[kFamilyCount][3];
  int oracle_empty = 0;
  const auto t0 = std::chrono::steady_clock::now();
  double method_ms[3] = {0, 0, 0};
  for (int i = first; i < first + count; ++i) {
    if ((i - first) % 500 == 0 && i > first)  // a long run shows how far it got
      std::printf("[progress] %d stances done, %d failed assertions\n", i - first,
                  failed_assertions());
    std::fflush(stdout);
    const FamilyStance s = make_family_stance(kSeed, i);
    const BalanceProblem& p = s.problem;
    const int f = static_cast<int>(s.family);
    std::unique_ptr<Oracle> oracle[2];  // [0] the problem's accelerations, [1] static
    bool y_empty[2] = {false, false};
    std::mt19937 pick(kSeed + static_cast<unsigned>(i));
    for (int m = 0; m < 3; ++m) {
      const RegionMethod method = kMethods[m];
      const bool is_static = method == RegionMethod::kStaticPolygon;
      const int o = is_static ? 1 : 0;
      if (!oracle[o]) {
        oracle[o] = std::make_unique<Oracle>(p, is_static);
        y_empty[o] = oracle[o]->empty();
        if (o == 0 && y_empty[o]) ++oracle_empty;
      }
      Oracle& y = *oracle[o];
      RegionSettings settings;
      settings.tolerance_m = method == RegionMethod::kProjection ? 1e-3 : 1e-5;
      const auto m0 = std::chrono::steady_clock::now();
      const RegionStatus st = compute_region(p, method, settings, *data, *region);
      method_ms[m] +=
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - m0).count();
      Tally& t = tally[f][m];
      const std::string text = std::string(to_string(s.family)) + " stance " + std::to_string(i) +
                               " (seed " + std::to_string(kSeed) + "), method " +
                               to_string(method) + ", status " + to_string(st) + "\n" + describe(p);
      const int failures_before = failed_assertions();
      EXPECT_NE(st, RegionStatus::kSolverFailure) << text;
      EXPECT_NE(st, RegionStatus::kCapacityExceeded) << text;
      EXPECT_NE(st, RegionStatus::kInvalidProblem) << text;
      if (method != RegionMethod::kProjection) {
        EXPECT_NE(st, RegionStatus::kIterationLimit) << text;
      }
      EXPECT_EQ(y_empty[o], st == RegionStatus::kEmpty)
          << "oracle: Y is " << (y_empty[o] ? "" : "not ") << "empty\n"
          << text;
      if (st == RegionStatus::kEmpty) ++t.empty;
      if (st == RegionStatus::kNoInterior) ++t.no_interior;
      if (st == RegionStatus::kIterationLimit) ++t.iteration_limit;
      if (usable(st)) {
        if (st == RegionStatus::kOk) ++t.ok;
        EXPECT_EQ(check_region_structure(*region, kSlack, 1e-4), "") << text;
        for (int v : sample(region->vertices.size(), kVertexSamples, pick)) {
          double d = y.distance(region->vertices[v], is_static);
          if (!(d <= 1e-9)) d = y.distance(region->vertices[v], is_static, true);
          EXPECT_LE(d, kSlack) << "vertex " << v << " (" << region->vertices[v].transpose()
                               << ") outside Y\n"
                               << text;
          if (d <= 1.0) t.max_vertex_distance = std::max(t.max_vertex_distance, d);
        }
        for (const Vector3d& d :
             directions(kSeed + static_cast<unsigned>(i * 3 + m), kDirectionSamples, is_static)) {
          double gap = y.support(d) - vertex_support(*region, d);
          if (!(gap >= -1e-9)) gap = y.support(d, true) - vertex_support(*region, d);
          EXPECT_GE(gap, -kSlack) << "region sticks out of Y along (" << d.transpose() << ")\n"
                                  << text;
          t.min_direction_gap = std::min(t.min_direction_gap, gap);
        }
        const double bound = method == RegionMethod::kProjection
                                 ? region->stats.max_support_gap_m + kFacetAngle * diameter(*region)
                                 : settings.tolerance_m;
        for (int k : sample(region->halfspaces.size(), kFaceSamples, pick)) {
          const Halfspace3& h = region->halfspaces[k];
          double gap = y.support(h.normal) - h.offset;
          if (!(gap >= -1e-9) || !(gap <= bound + kSlack - 1e-9))
            gap = y.support(h.normal, true) - h.offset;
          EXPECT_LE(gap, bound + kSlack)
              << "face " << k << " (" << h.normal.transpose() << ") . c <= " << h.offset
              << ": h_Y(a) - b = " << gap << " above " << bound << "\n"
              << text;
          EXPECT_GE(gap, -kSlack) << "face " << k << " cuts into the region\n" << text;
          t.max_face_gap_over_bound = std::max(t.max_face_gap_over_bound, gap - bound);
        }
      }
      if (failed_assertions() != failures_before) ++t.failures;
    }
  }
  const double total_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  int failures = 0;
  for (int f = 0; f < kFamilyCount; ++f)
    for (int m = 0; m < 3; ++m) {
      const Tally& t = tally[f][m];
      failures += t.failures;
      std::printf(
          "[measure] %-13s %-10s ok %4d empty %4d no-interior %3d iteration-limit %3d "
          "failures %d | max vertex distance %.2g m, min direction gap %.2g m, max face gap - "
          "bound %.2g m\n",
          to_string(static_cast<Family>(f)), to_string(kMethods[m]), t.ok, t.empty, t.no_interior,
          t.iteration_limit, t.failures, t.max_vertex_distance, t.min_direction_gap,
          t.max_face_gap_over_bound);
    }
  std::printf(
      "[measure] families: stances %d..%d, %d with Y empty, %d stance-method failures; "
      "static %.0f ms, exact %.0f ms, projection %.0f ms, total with the oracle %.0f ms\n",
      first, first + count - 1, oracle_empty, failures, method_ms[0], method_ms[1], method_ms[2],
      total_ms);
}

// Regression test (issue 12): stances 1723 (step) and 6941 (knee or thigh) gave projection
// regions whose merged face outline was dented (a vertex 2.2 mm and 1.0 mm inside the chord of
// its neighbours). The support points of a face of Y are coplanar only to a few nm (the
// multiplier floors), so a small triangle of that face (2 mm high) had a normal 1.2e-6 rad off
// the face's, failed hull_facets()' 1e-6 angle test although its vertices were within the
// hull's eps of the plane, and stayed a separate face inside the big face's outline. Without
// the angle test, stance 986 (table palm) showed the other way to the same defect: two nearly
// coplanar facets (a vertex 3 eps off the plane) shared their triangles so that one was left
// dented by 4 mm; returned as its triangles, a needle among them (stance 2363, two vertices
// 1.2e-7 m apart) came out clockwise under the facet's plane. The class: these stances at other
// tolerances and cone sides (other support points, same faces).
TEST(RegionFamilies, ProjectionFaceOutlinesConvexWithNoisyCoplanarSupportPoints) {
  auto data = make_balance_data();
  ASSERT_TRUE(data);
  auto region = std::make_unique<Region>();
  for (const int i : {1723, 6941, 986, 2363}) {
    FamilyStance s = make_family_stance(kSeed, i);
    for (const int sides : {8, 6, 16}) {
      s.problem.friction_sides = sides;
      Oracle y(s.problem, false);  // Y of these linearised cones
      ASSERT_FALSE(y.empty());
      for (const double tol : {1e-3, 3e-4, 3e-3}) {
        RegionSettings settings;
        settings.tolerance_m = tol;
        const RegionStatus st =
            compute_region(s.problem, RegionMethod::kProjection, settings, *data, *region);
        const std::string text = "stance " + std::to_string(i) + ", " + std::to_string(sides) +
                                 " sides, tolerance " + std::to_string(tol);
        ASSERT_EQ(st, RegionStatus::kOk) << text;
        double max_dent = 0.0;
        EXPECT_EQ(check_region_structure(*region, kSlack, 1e-4, &max_dent), "") << text;
        // A convex outline up to the hull's eps (1e-8 of the extent), not merely up to 0.1 mm.
        EXPECT_LE(max_dent, 1e-7) << text;
        const int nv = region->vertices.size();
        for (int k = 0; k < nv; k += 1 + nv / 16) {  // about 16 vertices, all of small regions
          const Vector3d& v = region->vertices[k];
          double d = y.distance(v, false);
          if (!(d <= 1e-9)) d = y.distance(v, false, true);  // as the family test
          EXPECT_LE(d, kSlack) << text;
        }
      }
    }
  }
}

}  // namespace
}  // namespace balance::test
