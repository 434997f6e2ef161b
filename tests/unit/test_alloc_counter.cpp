// Proves that the allocation hook (tests/support/alloc_counter.hpp) sees the allocations a
// control step could make by accident: std::vector growth, new, malloc, an Eigen dynamic
// matrix, and that it counts zero for stack-only work. Also shows how EIGEN_RUNTIME_NO_MALLOC
// combines with it.

// EIGEN_RUNTIME_NO_MALLOC must be defined before any Eigen header, for every translation unit
// of the executable that uses Eigen (this test has one). In a Release build eigen_assert is
// empty, so it is redefined to record the failure instead of aborting.
#define EIGEN_RUNTIME_NO_MALLOC
#include <cstddef>
namespace {
int g_eigen_assert_failures = 0;
void eigen_assert_failed() { ++g_eigen_assert_failures; }
}  // namespace
#define eigen_assert(x)                \
  do {                                 \
    if (!(x)) ::eigen_assert_failed(); \
  } while (false)

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <numeric>
#include <string>
#include <thread>
#include <vector>

#include "alloc_counter.hpp"

namespace balance::test {
namespace {

// Keeps the optimiser from eliding an allocation / deallocation pair (allowed for new
// expressions since C++14, and done by GCC for malloc/free).
template <typename T>
void escape(T* p) {
  asm volatile("" : : "g"(p) : "memory");
}

TEST(AllocCounter, StackWorkCountsZero) {
  AllocationGuard guard;
  std::array<double, 64> a{};
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = static_cast<double>(i) * 0.5;
  double sum = std::accumulate(a.begin(), a.end(), 0.0);
  escape(&sum);
  Eigen::Matrix<double, 6, 6> m = Eigen::Matrix<double, 6, 6>::Identity() * 2.0;
  Eigen::Matrix<double, 6, 1> v = m * Eigen::Matrix<double, 6, 1>::Ones();
  escape(&v);
  char buffer[32];
  std::memcpy(buffer, "no heap", 8);
  escape(buffer);
  EXPECT_EQ(sum, 1008.0);
  const std::size_t n = guard.count();
  guard.release();
  EXPECT_EQ(n, 0u) << guard.report();
  EXPECT_EQ(guard.deallocations(), 0u);
}

TEST(AllocCounter, CatchesVectorGrowth) {
  std::vector<int> v;
  v.reserve(4);
  AllocationGuard guard;
  for (int i = 0; i < 4; ++i) v.push_back(i);  // within capacity: no allocation
  const std::size_t within = guard.count();
  v.push_back(4);  // growth
  const std::size_t grown = guard.count();
  guard.release();
  EXPECT_EQ(within, 0u);
  EXPECT_EQ(grown, 1u) << guard.report();
  ASSERT_GE(guard.record_count(), 1);
  EXPECT_EQ(guard.record(0).kind, AllocationKind::kNew);
  EXPECT_EQ(guard.record(0).bytes, 8 * sizeof(int));  // libstdc++ doubles the capacity
  EXPECT_EQ(guard.deallocations(), 1u);               // the old block
}

TEST(AllocCounter, CatchesNewAndDeleteOfEveryForm) {
  AllocationGuard guard;
  int* a = new int(3);
  escape(a);
  delete a;
  double* b = new double[10];
  escape(b);
  delete[] b;
  int* c = new (std::nothrow) int(4);
  escape(c);
  delete c;
  struct alignas(64) Wide {
    double v[8];
  };
  Wide* d = new Wide{};
  escape(d);
  const bool d_aligned = reinterpret_cast<std::uintptr_t>(d) % 64 == 0;
  delete d;
  Wide* e = new Wide[3];
  escape(e);
  const bool e_aligned = reinterpret_cast<std::uintptr_t>(e) % 64 == 0;
  delete[] e;
  auto f = std::make_unique<long>(5);
  escape(f.get());
  f.reset();
  const std::size_t n = guard.count();
  const std::size_t freed = guard.deallocations();
  guard.release();
  EXPECT_EQ(n, 6u) << guard.report();
  EXPECT_EQ(freed, 6u);
  ASSERT_EQ(guard.record_count(), 6);
  EXPECT_EQ(guard.record(0).kind, AllocationKind::kNew);
  EXPECT_EQ(guard.record(1).kind, AllocationKind::kNewArray);
  EXPECT_EQ(guard.record(1).bytes, 10 * sizeof(double));
  EXPECT_EQ(guard.record(3).kind, AllocationKind::kNewAligned);
  EXPECT_EQ(guard.record(4).kind, AllocationKind::kNewArrayAligned);
  EXPECT_TRUE(d_aligned);
  EXPECT_TRUE(e_aligned);
  EXPECT_NE(guard.record(0).caller, nullptr);
}

TEST(AllocCounter, CatchesMallocFamily) {
  if (!malloc_is_counted()) GTEST_SKIP() << "sanitizer build: the C allocator is not replaced";
  AllocationGuard guard;
  void* a = std::malloc(100);
  escape(a);
  void* b = std::calloc(10, 8);
  escape(b);
  a = std::realloc(a, 1000);
  escape(a);
  void* c = std::aligned_alloc(64, 128);
  escape(c);
  const bool c_aligned = reinterpret_cast<std::uintptr_t>(c) % 64 == 0;
  void* d = nullptr;
  ASSERT_EQ(posix_memalign(&d, 32, 64), 0);
  escape(d);
  char* e = strdup("glibc calls malloc through the interposed symbol");
  escape(e);
  std::free(a);
  std::free(b);
  std::free(c);
  std::free(d);
  std::free(e);
  const std::size_t n = guard.count();
  const std::size_t freed = guard.deallocations();
  guard.release();
  EXPECT_EQ(n, 6u) << guard.report();
  EXPECT_EQ(freed, 5u);
  ASSERT_GE(guard.record_count(), 5);
  EXPECT_EQ(guard.record(0).kind, AllocationKind::kMalloc);
  EXPECT_EQ(guard.record(0).bytes, 100u);
  EXPECT_EQ(guard.record(1).kind, AllocationKind::kCalloc);
  EXPECT_EQ(guard.record(2).kind, AllocationKind::kRealloc);
  EXPECT_EQ(guard.record(3).kind, AllocationKind::kAlignedMalloc);
  EXPECT_TRUE(c_aligned);
}

TEST(AllocCounter, CatchesEigenDynamicMatrix) {
  if (!malloc_is_counted()) GTEST_SKIP() << "sanitizer build: Eigen allocates with std::malloc";
  AllocationGuard guard;
  Eigen::MatrixXd m(20, 30);
  m.setOnes();
  escape(m.data());
  const std::size_t n = guard.count();
  guard.release();
  EXPECT_GE(n, 1u) << guard.report();
  ASSERT_GE(guard.record_count(), 1);
  EXPECT_GE(guard.record(0).bytes, 20u * 30u * sizeof(double));
}

TEST(AllocCounter, EigenRuntimeNoMallocCombines) {
  g_eigen_assert_failures = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  AllocationGuard guard;
  {
    Eigen::Matrix3d fixed = Eigen::Matrix3d::Random();
    Eigen::Vector3d x = fixed * Eigen::Vector3d::Ones();
    escape(&x);
  }
  const int asserts_fixed = g_eigen_assert_failures;
  const std::size_t count_fixed = guard.count();
  {
    Eigen::VectorXd dynamic(50);
    dynamic.setZero();
    escape(dynamic.data());
  }
  const int asserts_dynamic = g_eigen_assert_failures;
  const std::size_t count_dynamic = guard.count();
  guard.release();
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(asserts_fixed, 0);
  EXPECT_EQ(count_fixed, 0u);
  EXPECT_GE(asserts_dynamic, 1) << "Eigen's own check fired";
  if (malloc_is_counted()) {
    EXPECT_EQ(count_dynamic, 1u) << "and the guard saw the allocation: " << guard.report();
  }
}

TEST(AllocCounter, GuardsNestAndCountFromTheirOwnStart) {
  AllocationGuard outer;
  int* a = new int(1);
  escape(a);
  std::size_t inner_count = 0;
  {
    AllocationGuard inner;
    int* b = new int(2);
    escape(b);
    delete b;
    inner_count = inner.count();
  }
  delete a;
  const std::size_t outer_count = outer.count();
  outer.release();
  EXPECT_EQ(inner_count, 1u);
  EXPECT_EQ(outer_count, 2u);
  // The inner allocation was recorded by the inner guard, not the outer one.
  EXPECT_EQ(outer.record_count(), 1);
}

TEST(AllocCounter, ReleaseFreezesAndPauseExempts) {
  AllocationGuard guard;
  {
    AllocationPause pause;
    std::string s(100, 'x');  // allocates, not counted
    escape(s.data());
  }
  EXPECT_EQ(guard.count(), 0u);
  guard.release();
  std::vector<int> v(100);  // after release: not counted by this guard
  escape(v.data());
  EXPECT_EQ(guard.count(), 0u);
  EXPECT_FALSE(guard.active());
}

TEST(AllocCounter, CountsOnlyTheGuardingThread) {
  AllocationGuard guard;
  std::thread other;
  {
    AllocationPause pause;  // creating the thread allocates its state in this thread
    other = std::thread([] {
      std::vector<int> v(1000);
      escape(v.data());
    });
    other.join();
  }
  const std::size_t n = guard.count();
  guard.release();
  EXPECT_EQ(n, 0u) << guard.report();
}

TEST(AllocCounter, ReportDoesNotAllocate) {
  AllocationGuard guard;
  int* p = new int(7);
  escape(p);
  delete p;
  const char* text = guard.report();
  EXPECT_EQ(guard.count(), 1u);
  guard.release();
  EXPECT_NE(std::strstr(text, "1 heap allocation"), nullptr) << text;
  EXPECT_NE(std::strstr(text, "operator new"), nullptr) << text;
}

using AllocCounterDeathTest = ::testing::Test;

TEST_F(AllocCounterDeathTest, AbortPolicyStopsAtTheFirstAllocation) {
  // "fast" (fork, no re-exec): under qemu-user without binfmt_misc the re-exec that the
  // "threadsafe" style needs fails with ENOEXEC. The test body is single-threaded.
  GTEST_FLAG_SET(death_test_style, "fast");
  EXPECT_DEATH(
      {
        AllocationGuard strict(AllocationPolicy::kAbort);
        int* p = new int(1);
        escape(p);
      },
      "heap allocation \\(operator new, 4 bytes\\) while armed");
  // Without allocations the abort policy is harmless.
  AllocationGuard strict(AllocationPolicy::kAbort);
  std::array<int, 16> a{};
  escape(a.data());
  strict.release();
  EXPECT_EQ(strict.count(), 0u);
}

}  // namespace
}  // namespace balance::test
