// compute_region() performs no heap allocation once the workspace exists (make_balance_data() or
// balance_data_create() over caller memory):
// all three methods on the 17-point stance, a warm-up call then a measured call, counted by the
// process-wide allocation hook (tests/support/alloc_counter) and by EIGEN_RUNTIME_NO_MALLOC.
//
// This test is built from the library's sources with tests/support/eigen_no_malloc.hpp
// force-included in every translation unit: EIGEN_RUNTIME_NO_MALLOC then instruments the
// library's Eigen code too, and the allocation hook sees every allocation of the thread.
namespace {
int g_eigen_assert_failures = 0;
}  // namespace
void balance_test_eigen_assert_failed() { ++g_eigen_assert_failures; }

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <vector>

#include "alloc_counter.hpp"
#include "balance/balance_region.hpp"
#include "region_test_stances.hpp"

namespace balance::test {
namespace {

struct Measured {
  std::size_t allocations = 0;
  std::string report;
  RegionStatus status = RegionStatus::kOk;
  int eigen_failures = 0;
};

Measured measure(const BalanceProblem& p, RegionMethod m, const RegionSettings& s,
                 BalanceData& data, Region& out) {
  Measured r;
  const int eigen_before = g_eigen_assert_failures;
  Eigen::internal::set_is_malloc_allowed(false);
  AllocationGuard guard;
  r.status = compute_region(p, m, s, data, out);
  const std::size_t n = guard.count();
  guard.release();
  Eigen::internal::set_is_malloc_allowed(true);
  r.allocations = n;
  r.report = guard.report();
  r.eigen_failures = g_eigen_assert_failures - eigen_before;
  return r;
}

TEST(RegionNoAlloc, ComputeRegionDoesNotAllocateAfterWarmUp) {
  const BalanceProblem p = seventeen_point_stance();
  ASSERT_EQ(p.contacts.size(), 17);
  BalanceDataPtr data = make_balance_data();
  ASSERT_TRUE(data);
  auto out = std::make_unique<Region>();
  for (RegionMethod m : kMethods) {
    RegionSettings s;
    s.tolerance_m = m == RegionMethod::kProjection ? 1e-3 : 1e-5;
    const RegionStatus warm = compute_region(p, m, s, *data, *out);
    ASSERT_EQ(warm, RegionStatus::kOk) << to_string(m);
    const Measured r = measure(p, m, s, *data, *out);
    EXPECT_EQ(r.status, RegionStatus::kOk) << to_string(m);
    EXPECT_EQ(r.allocations, 0u) << to_string(m) << ": " << r.report;
    EXPECT_EQ(r.eigen_failures, 0) << to_string(m) << ": Eigen wanted to allocate";
  }
}

// Also the first call after make_balance_data() (no warm-up), a different problem in the same
// workspace, and the error paths.
TEST(RegionNoAlloc, NoAllocationWithoutWarmUpNorOnErrors) {
  BalanceDataPtr data = make_balance_data();
  ASSERT_TRUE(data);
  auto out = std::make_unique<Region>();
  const BalanceProblem p = seventeen_point_stance();
  BalanceProblem bad = p;
  bad.friction_sides = 2;
  BalanceProblem empty = p;
  for (ContactPoint& c : empty.contacts) c.fmax_N = 1.0;
  std::mt19937 rng(5);
  const BalanceProblem other = make_stance(rng, StanceKind::kHandOnWall);
  for (RegionMethod m : kMethods) {
    RegionSettings s;
    s.tolerance_m = m == RegionMethod::kProjection ? 1e-3 : 1e-5;
    const BalanceProblem* problems[4] = {&p, &other, &bad, &empty};
    for (const BalanceProblem* q : problems) {
      const Measured r = measure(*q, m, s, *data, *out);
      EXPECT_EQ(r.allocations, 0u)
          << to_string(m) << " status " << to_string(r.status) << ": " << r.report;
      EXPECT_EQ(r.eigen_failures, 0) << to_string(m);
    }
  }
}

// The projection method with the volume measure (the paper's Table I baseline).
TEST(RegionNoAlloc, ProjectionWithTheVolumeMeasureDoesNotAllocate) {
  const BalanceProblem p = seventeen_point_stance();
  BalanceDataPtr data = make_balance_data();
  ASSERT_TRUE(data);
  auto out = std::make_unique<Region>();
  RegionSettings s;
  s.tolerance_m = 1e-3;
  s.measure = balance::ProjectionMeasure::kVolume;
  const Measured r = measure(p, RegionMethod::kProjection, s, *data, *out);
  EXPECT_EQ(r.status, RegionStatus::kOk);
  EXPECT_EQ(r.allocations, 0u) << r.report;
  EXPECT_EQ(r.eigen_failures, 0) << "Eigen wanted to allocate";
}

// The workspace over caller memory (balance_data_create): creating it allocates nothing, any
// alignment of the memory works and gives the region bit for bit the owning helper gives, and
// too little memory is refused.
TEST(RegionNoAlloc, CallerMemoryWorkspaceAllocatesNothing) {
  const std::size_t bytes = balance_data_memsize();
  ASSERT_GT(bytes, 0u);
  std::vector<std::byte> memory(bytes + 1);
  EXPECT_EQ(balance_data_create(nullptr, bytes), nullptr);
  EXPECT_EQ(balance_data_create(memory.data(), bytes - 1), nullptr);
  AllocationGuard guard;
  BalanceData* data = balance_data_create(memory.data() + 1, bytes);  // misaligned on purpose
  const std::size_t allocations = guard.count();
  guard.release();
  ASSERT_NE(data, nullptr);
  EXPECT_EQ(allocations, 0u) << guard.report();

  BalanceDataPtr owned = make_balance_data();
  ASSERT_TRUE(owned);
  const BalanceProblem p = seventeen_point_stance();
  auto a = std::make_unique<Region>(), b = std::make_unique<Region>();
  for (RegionMethod m : kMethods) {
    RegionSettings s;
    s.tolerance_m = m == RegionMethod::kProjection ? 1e-3 : 1e-5;
    ASSERT_EQ(compute_region(p, m, s, *data, *a), RegionStatus::kOk) << to_string(m);
    ASSERT_EQ(compute_region(p, m, s, *owned, *b), RegionStatus::kOk) << to_string(m);
    ASSERT_EQ(a->vertices.size(), b->vertices.size()) << to_string(m);
    for (int k = 0; k < a->vertices.size(); ++k) {
      EXPECT_EQ(a->vertices[k], b->vertices[k]) << to_string(m) << " vertex " << k;
    }
  }
}

TEST(RegionNoAlloc, TheHookSeesAnAllocation) {
  // The measurement can fail: an allocation inside the guard is counted.
  AllocationGuard guard;
  auto v = std::make_unique<std::vector<int>>(100, 1);
  const std::size_t n = guard.count();
  guard.release();
  EXPECT_GE(n, 2u);
  EXPECT_EQ((*v)[99], 1);
}

}  // namespace
}  // namespace balance::test

namespace balance::test {
namespace {

TEST(RegionNoAlloc, EigenRuntimeCheckSeesADynamicAllocation) {
  // The Eigen check can fail too: a dynamic-size matrix while malloc is disallowed is recorded.
  const int before = g_eigen_assert_failures;
  Eigen::internal::set_is_malloc_allowed(false);
  Eigen::MatrixXd m(7, 7);
  Eigen::internal::set_is_malloc_allowed(true);
  m.setZero();
  EXPECT_GT(g_eigen_assert_failures, before);
  EXPECT_EQ(m.sum(), 0.0);
}

}  // namespace
}  // namespace balance::test
