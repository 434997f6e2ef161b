// The in-the-loop parts of balance/: region queries, contact-force ramps, the worker thread and
// the exact method's section thread. Oracles: analytic regions (boxes), direct computation
// (single-threaded, bit for bit), finite differences, the allocation hook.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <random>
#include <thread>

#include "alloc_counter.hpp"
#include "balance/balance_region.hpp"
#include "balance/contact_transition.hpp"
#include "balance/region_queries.hpp"
#include "balance/region_worker.hpp"
#include "balance/section_thread.hpp"
#include "region_family_stances.hpp"

namespace balance::test {
namespace {

using Eigen::Vector3d;

// Two flat feet (8 points), one zero acceleration, default CoM box.
BalanceProblem two_feet() {
  BalanceProblem p;
  p.mass_kg = 39.0;
  set_com_box(p, Vector3d(-1, -1, 0), Vector3d(1, 1, 2));
  for (const double y : {0.095, -0.095}) {
    const Vector3d c[4] = {
        {0.11, y + 0.06, 0}, {-0.11, y + 0.06, 0}, {-0.11, y - 0.06, 0}, {0.11, y - 0.06, 0}};
    EXPECT_TRUE(add_surface_contact(p, c, 4, Vector3d::UnitZ(), 0.7, 0.0, kInfinity));
  }
  (void)p.com_accelerations_mps2.push_back(Vector3d::Zero());
  return p;
}

// A region that is exactly the box [lo, hi] (built by hand: the analytic oracle).
std::unique_ptr<Region> box_region(const Vector3d& lo, const Vector3d& hi) {
  auto r = std::make_unique<Region>();
  r->status = RegionStatus::kOk;
  r->dimension = 3;
  for (int a = 0; a < 3; ++a) {
    Halfspace3 h;
    h.normal = Vector3d::Unit(a);
    h.offset = hi[a];
    EXPECT_TRUE(r->halfspaces.push_back(h));
    h.normal = -Vector3d::Unit(a);
    h.offset = -lo[a];
    EXPECT_TRUE(r->halfspaces.push_back(h));
  }
  return r;
}

TEST(RegionQueries, SignedMarginIsTheDistanceToTheBoxBoundary) {
  const Vector3d lo(-0.2, -0.1, 0.3), hi(0.4, 0.5, 1.1);
  auto r = box_region(lo, hi);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.5, 1.5);
  for (int k = 0; k < 1000; ++k) {
    const Vector3d c(u(rng), u(rng), u(rng));
    const Vector3d below = c - lo, above = hi - c;
    const double inside = std::min(below.minCoeff(), above.minCoeff());
    // Inside: exact distance to the boundary; outside: minus the largest violation.
    EXPECT_NEAR(signed_margin_m(*r, c), inside, 1e-15);
    EXPECT_EQ(contains(*r, c), inside >= 0.0);
  }
  Region empty;
  EXPECT_EQ(signed_margin_m(empty, Vector3d::Zero()), -kInfinity);
}

TEST(RegionQueries, ChebyshevCentreOfABoxAndOfTheStaticPolygon) {
  auto data = make_balance_data();
  ASSERT_TRUE(data);
  auto r = box_region(Vector3d(-0.2, -0.1, 0.3), Vector3d(0.4, 0.5, 1.1));
  Ball ball;
  ASSERT_EQ(chebyshev_center(*r, *data, &ball), RegionStatus::kOk);
  EXPECT_NEAR(ball.radius_m, 0.3, 1e-12);     // half the smallest side (0.6 in x and y)
  EXPECT_GE(ball.center_m.z(), 0.6 - 1e-12);  // any z in [0.6, 0.8] is a centre
  EXPECT_LE(ball.center_m.z(), 0.8 + 1e-12);
  EXPECT_NEAR(signed_margin_m(*r, ball.center_m), 0.3, 1e-12);

  // Static polygon of two 0.22 x 0.12 m feet 0.19 m apart (ample friction): the hull of the
  // contacts, a 0.22 x 0.31 m rectangle, whose inscribed disc has radius 0.11 m.
  auto poly = std::make_unique<Region>();
  RegionSettings s;
  ASSERT_EQ(compute_region(two_feet(), RegionMethod::kStaticPolygon, s, *data, *poly),
            RegionStatus::kOk);
  ASSERT_EQ(chebyshev_center(*poly, *data, &ball), RegionStatus::kOk);
  EXPECT_NEAR(ball.radius_m, 0.11, 1e-6);
  EXPECT_NEAR(ball.center_m.x(), 0.0, 1e-6);
  EXPECT_NEAR(signed_margin_m(*poly, ball.center_m), ball.radius_m, 1e-9);
}

TEST(ContactTransition, SmoothStepEndpointsMonotoneAndFlatAtBothEnds) {
  const ForceBoundRamp in = ramp_in(1.0, 0.5, 200.0);
  EXPECT_EQ(ramp_bounds(in, 0.0).fmax_N, 0.0);
  EXPECT_EQ(ramp_bounds(in, 1.0).fmax_N, 0.0);
  EXPECT_EQ(ramp_bounds(in, 1.5).fmax_N, 200.0);
  EXPECT_EQ(ramp_bounds(in, 9.0).fmax_N, 200.0);
  EXPECT_NEAR(ramp_bounds(in, 1.25).fmax_N, 100.0, 1e-12);
  double prev = -1.0;
  for (int k = 0; k <= 100; ++k) {
    const double f = ramp_bounds(in, 1.0 + 0.005 * k).fmax_N;
    EXPECT_GE(f, prev);
    prev = f;
  }
  // Zero slope at both ends (finite differences), so forces start and stop smoothly.
  // The mid-ramp slope is 1.5 * 200 N / 0.5 s = 600 N/s; at the ends it is O(h).
  const double h = 1e-7;
  const double mid_slope =
      (ramp_bounds(in, 1.25 + h).fmax_N - ramp_bounds(in, 1.25 - h).fmax_N) / (2 * h);
  EXPECT_NEAR(mid_slope, 600.0, 1e-3);
  EXPECT_LT((ramp_bounds(in, 1.0 + h).fmax_N - ramp_bounds(in, 1.0).fmax_N) / h, 1e-3);
  EXPECT_LT((ramp_bounds(in, 1.5).fmax_N - ramp_bounds(in, 1.5 - h).fmax_N) / h, 1e-3);
  const ForceBoundRamp out = ramp_out(0.0, 1.0, 20.0, 200.0);
  const ForceBounds mid = ramp_bounds(out, 0.5);
  EXPECT_NEAR(mid.fmin_N, 10.0, 1e-12);
  EXPECT_NEAR(mid.fmax_N, 100.0, 1e-12);
  EXPECT_LE(mid.fmin_N, mid.fmax_N);
  BalanceProblem p = two_feet();
  EXPECT_FALSE(apply_ramp(p, 6, 4, in, 0.0));  // past the last contact
  EXPECT_FALSE(apply_ramp(p, -1, 1, in, 0.0));
}

// Ramping a hand contact in moves the static polygon continuously: from the feet-only polygon
// (fmax = 0 carries no force) to the polygon with the hand, by small steps.
TEST(ContactTransition, RegionEvolvesContinuouslyWhenAHandIsRampedIn) {
  auto data = make_balance_data();
  ASSERT_TRUE(data);
  const BalanceProblem feet = two_feet();
  BalanceProblem p = feet;
  const Vector3d hand[4] = {
      {0.43, -0.28, 0.7}, {0.37, -0.28, 0.7}, {0.37, -0.32, 0.7}, {0.43, -0.32, 0.7}};
  ASSERT_TRUE(add_surface_contact(p, hand, 4, Vector3d::UnitZ(), 0.5, 0.0, 0.0));
  RegionSettings s;
  auto base = std::make_unique<Region>(), r = std::make_unique<Region>(),
       prev = std::make_unique<Region>();
  ASSERT_EQ(compute_region(feet, RegionMethod::kStaticPolygon, s, *data, *base), RegionStatus::kOk);
  const ForceBoundRamp ramp = ramp_in(0.0, 1.0, 30.0);
  auto support = [](const Region& reg, const Vector3d& d) {
    double best = -kInfinity;
    for (const Vector3d& v : reg.vertices) best = std::max(best, d.dot(v));
    return best;
  };
  const Vector3d toward_hand = Vector3d(0.4, -0.3, 0.0).normalized();
  double last = -kInfinity;
  for (int k = 0; k <= 20; ++k) {
    ASSERT_TRUE(apply_ramp(p, 8, 4, ramp, 0.05 * k));
    ASSERT_EQ(compute_region(p, RegionMethod::kStaticPolygon, s, *data, *r), RegionStatus::kOk);
    const double reach = support(*r, toward_hand);
    if (k == 0) {
      EXPECT_NEAR(reach, support(*base, toward_hand), 1e-6);  // fmax 0: as if absent
    }
    EXPECT_GE(reach, last - 1e-9);  // grows monotonically with fmax
    if (k > 0) {
      EXPECT_LT(reach - last, 0.05);  // and by small steps (0.05 s apart)
    }
    last = reach;
    std::swap(r, prev);
  }
  EXPECT_GT(last, support(*base, toward_hand) + 0.05);  // the hand really extends the region
}

TEST(RegionWorker, PublishesTheNewestRegionComputedFromTheLatestSubmission) {
  RegionWorker worker;
  RegionSettings s;
  ASSERT_TRUE(worker.start(RegionMethod::kExact, s));
  EXPECT_EQ(worker.acquire_latest(), nullptr);
  BalanceProblem p = two_feet();
  for (int k = 1; k <= 5; ++k) {
    p.contacts[0].position_m.x() = 0.11 + 0.01 * k;  // the contact set moves every cycle
    worker.submit(p);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  const Region* r = nullptr;
  while (std::chrono::steady_clock::now() < deadline) {
    r = worker.acquire_latest();
    if (r != nullptr && worker.latest_sequence() == 5) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_NE(r, nullptr);
  ASSERT_EQ(worker.latest_sequence(), 5u);  // the newest submission wins
  EXPECT_GE(worker.computed_count(), 1u);
  EXPECT_LE(worker.computed_count(), 5u);
  // Same result as computing directly from the last submission.
  auto data = make_balance_data();
  auto direct = std::make_unique<Region>();
  ASSERT_EQ(compute_region(p, RegionMethod::kExact, s, *data, *direct), RegionStatus::kOk);
  ASSERT_EQ(r->status, RegionStatus::kOk);
  ASSERT_EQ(r->vertices.size(), direct->vertices.size());
  for (int i = 0; i < r->vertices.size(); ++i) EXPECT_EQ(r->vertices[i], direct->vertices[i]);
  worker.stop();
  worker.stop();  // idempotent
}

TEST(RegionWorker, SubmitAndAcquireDoNotAllocateOnTheControlThread) {
  RegionWorker worker;
  RegionSettings s;
  ASSERT_TRUE(worker.start(RegionMethod::kStaticPolygon, s));
  const BalanceProblem p = two_feet();
  std::size_t allocations = 0;
  {
    AllocationGuard guard;  // counts this (control) thread only
    for (int k = 0; k < 200; ++k) {
      worker.submit(p);
      (void)worker.acquire_latest();
    }
    allocations = guard.count();
    guard.release();
  }
  EXPECT_EQ(allocations, 0u);
  worker.stop();
}

// The same bits: status, vertices, half-spaces, faces and the counts.
void expect_same_region(const Region& a, const Region& b, int index) {
  SCOPED_TRACE(index);
  ASSERT_EQ(a.status, b.status);
  EXPECT_EQ(a.stats.lp_solves, b.stats.lp_solves);
  EXPECT_EQ(a.stats.pivots, b.stats.pivots);
  EXPECT_EQ(a.stats.iterations, b.stats.iterations);
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  for (int i = 0; i < a.vertices.size(); ++i) EXPECT_EQ(a.vertices[i], b.vertices[i]);
  ASSERT_EQ(a.halfspaces.size(), b.halfspaces.size());
  for (int i = 0; i < a.halfspaces.size(); ++i) {
    EXPECT_EQ(a.halfspaces[i].normal, b.halfspaces[i].normal);
    EXPECT_EQ(a.halfspaces[i].offset, b.halfspaces[i].offset);
  }
  ASSERT_EQ(a.face_start.size(), b.face_start.size());
  for (int i = 0; i < a.face_start.size(); ++i) EXPECT_EQ(a.face_start[i], b.face_start[i]);
  ASSERT_EQ(a.face_indices.size(), b.face_indices.size());
  for (int i = 0; i < a.face_indices.size(); ++i) EXPECT_EQ(a.face_indices[i], b.face_indices[i]);
}

// Random stances of every family (1 / 4 / 8 accelerations): the exact method
// with the cross-sections shared between two threads gives the single-thread call's bits, and
// the section thread really computed some of them.
TEST(SectionThread, TwoThreadRegionIsBitIdenticalToTheSingleThreadOne) {
  SectionThread helper;
  ASSERT_TRUE(helper.start());
  EXPECT_FALSE(helper.start());  // already running
  auto single = make_balance_data();
  auto shared = make_balance_data();
  ASSERT_TRUE(single && shared);
  attach_section_thread(*shared, &helper);
  auto a = std::make_unique<Region>();
  auto b = std::make_unique<Region>();
  RegionSettings s;
  int multi = 0;
  for (int i = 0; i < 150; ++i) {
    const FamilyStance stance = make_family_stance(20261224u, i);
    multi += stance.problem.com_accelerations_mps2.size() > 1 ? 1 : 0;
    (void)compute_region(stance.problem, RegionMethod::kExact, s, *single, *a);
    (void)compute_region(stance.problem, RegionMethod::kExact, s, *shared, *b);
    expect_same_region(*a, *b, i);
  }
  EXPECT_GT(multi, 50);
  // A failing section in the middle (an acceleration the unilateral contacts cannot produce:
  // downwards, faster than gravity): the same status and counts.
  int failed = 0;
  for (int i = 0; i < 30; ++i) {
    FamilyStance stance = make_family_stance(20261224u, i);
    auto& acc = stance.problem.com_accelerations_mps2;
    if (acc.size() < 4) continue;
    acc[2] = Vector3d(0.0, 0.0, -30.0);
    (void)compute_region(stance.problem, RegionMethod::kExact, s, *single, *a);
    (void)compute_region(stance.problem, RegionMethod::kExact, s, *shared, *b);
    failed += a->status != RegionStatus::kOk ? 1 : 0;
    expect_same_region(*a, *b, 1000 + i);
  }
  EXPECT_GT(failed, 0);
  EXPECT_GT(helper.sections_computed(), 0u);
  // A stopped thread: the caller computes every section, the same bits again.
  helper.stop();
  const std::uint64_t computed = helper.sections_computed();
  for (int i = 0; i < 12; ++i) {
    const FamilyStance stance = make_family_stance(20261224u, i);
    (void)compute_region(stance.problem, RegionMethod::kExact, s, *single, *a);
    (void)compute_region(stance.problem, RegionMethod::kExact, s, *shared, *b);
    expect_same_region(*a, *b, i);
  }
  EXPECT_EQ(helper.sections_computed(), computed);
}

TEST(SectionThread, SharedCallDoesNotAllocate) {
  SectionThread helper;
  ASSERT_TRUE(helper.start());
  auto data = make_balance_data();
  ASSERT_TRUE(data);
  attach_section_thread(*data, &helper);
  const FamilyStance stance = make_family_stance(7u, 3);  // a box push
  auto r = std::make_unique<Region>();
  RegionSettings s;
  (void)compute_region(stance.problem, RegionMethod::kExact, s, *data, *r);
  std::size_t allocations = 0;
  {
    AllocationGuard guard;  // counts this (calling) thread only
    for (int k = 0; k < 20; ++k)
      (void)compute_region(stance.problem, RegionMethod::kExact, s, *data, *r);
    allocations = guard.count();
    guard.release();
  }
  EXPECT_EQ(allocations, 0u);
}

TEST(TripleBuffer, ReaderAlwaysSeesACompleteNewestValue) {
  TripleBuffer<std::array<int, 64>> buffer;
  ASSERT_TRUE(buffer.create());
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (int v = 1; v <= 20000; ++v) {
      buffer.back().fill(v);
      buffer.publish();
    }
    done = true;
  });
  int last = 0;
  bool torn = false, backwards = false;
  auto check = [&] {
    const auto& f = buffer.front();
    for (int x : f) torn = torn || (x != f[0]);
    backwards = backwards || f[0] < last;
    last = f[0];
  };
  while (!done.load()) {
    if (buffer.acquire()) check();
  }
  writer.join();
  if (buffer.acquire()) check();
  EXPECT_FALSE(torn);
  EXPECT_FALSE(backwards);
  EXPECT_EQ(buffer.front()[0], 20000);
}

}  // namespace
}  // namespace balance::test
