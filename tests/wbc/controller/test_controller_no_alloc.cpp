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

// The held path of the per-tick change budget: from a cold start in the push stance (18
// changes) at a budget of 2 the solve is held and continued over several ticks (kQpContinued:
// the safe hold, the working set kept and carried into the next QP), then converges; no step
// allocates and Eigen's checks pass.
TEST(ControllerNoAlloc, HeldAndContinuedTicksNeverAllocate) {
  Hrp4Scene s;
  ASSERT_TRUE(s.ok);
  ASSERT_EQ(s.run_to(SceneStage::kPushBox), 0);
  s.settings.max_active_set_changes_per_tick = 2;
  s.data->qp_workspace.active_count = 0;  // cold: more changes than the budget
  const int eigen_before = g_eigen_assert_failures;
  Eigen::internal::set_is_malloc_allowed(false);
  balance::test::AllocationGuard guard;
  int held = 0, solved = 0, other = 0;
  for (int i = 0; i < 40; ++i) {
    const ControllerStatus st = update(*s.model, s.settings, *s.data, s.input, s.output);
    if (st == ControllerStatus::kQpContinued) {
      ++held;
      s.input.v.setZero();  // as the loop does on a held tick
    } else if (st == ControllerStatus::kOk) {
      ++solved;
      s.input.q = s.output.q_next;
      s.input.v = s.output.v_next;
    } else {
      ++other;
    }
  }
  const std::size_t n = guard.count();
  guard.release();
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_GE(held, 2);
  EXPECT_GE(solved, 1);
  EXPECT_EQ(other, 0);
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
