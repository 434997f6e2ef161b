// update() performs no heap allocation once init_controller() has run, checked two ways on the
// box-push stance: the process-wide counting hook (tests/support/alloc_counter) and
// EIGEN_RUNTIME_NO_MALLOC. The target is built from the libraries' own sources with
// tests/support/eigen_no_malloc.hpp force-included, so Eigen's run-time checks (no malloc, and
// every eigen_assert: index and size checks) instrument the controller, the dynamics and the QP
// solver themselves; a failed check is counted instead of aborting.
namespace {
int g_eigen_assert_failures = 0;
}  // namespace
void balance_test_eigen_assert_failed() { ++g_eigen_assert_failures; }

#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "hrp4_scenes.hpp"

namespace wbc::test {
namespace {

TEST(ControllerNoAlloc, ScriptedRunPassesEigensChecksAndStepsNeverAllocate) {
  Hrp4Scene s;
  ASSERT_TRUE(s.ok);
  // The whole script with Eigen's assertions armed (allocations allowed: the scene's region
  // updates and test scaffolding may allocate; the controller is checked below).
  EXPECT_EQ(s.run_to(SceneStage::kPushBox), 0);
  EXPECT_EQ(g_eigen_assert_failures, 0);

  const int eigen_before = g_eigen_assert_failures;
  Eigen::internal::set_is_malloc_allowed(false);
  balance::test::AllocationGuard guard;
  int failures = 0;
  for (int i = 0; i < 100; ++i) {
    if (update(*s.model, s.settings, *s.data, s.input, s.output) != ControllerStatus::kOk)
      ++failures;
    s.input.q = s.output.q_next;
    s.input.v = s.output.v_next;
  }
  const std::size_t n = guard.count();
  guard.release();
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(failures, 0);
  EXPECT_EQ(n, 0u) << guard.report();
  EXPECT_EQ(g_eigen_assert_failures - eigen_before, 0) << "Eigen allocated or failed a check";
}

// The check can fail: an Eigen operation that allocates is seen by both mechanisms.
TEST(ControllerNoAlloc, TheChecksSeeAnAllocation) {
  const int eigen_before = g_eigen_assert_failures;
  Eigen::internal::set_is_malloc_allowed(false);
  balance::test::AllocationGuard guard;
  Eigen::MatrixXd m(8, 8);
  m.setIdentity();
  const std::size_t n = guard.count();
  guard.release();
  Eigen::internal::set_is_malloc_allowed(true);
  // Under sanitizers the C allocator belongs to the sanitizer runtime and is not counted
  // (Eigen allocates with malloc); Eigen's own check still sees it.
  if (balance::test::malloc_is_counted()) {
    EXPECT_GE(n, 1u);
  }
  EXPECT_GE(g_eigen_assert_failures - eigen_before, 1);
  EXPECT_EQ(m(3, 3), 1.0);
}

}  // namespace
}  // namespace wbc::test
