#pragma once
// Force-included (-include) into every translation unit of the no-allocation test build,
// library sources included: Eigen then checks at run time that it never allocates while
// Eigen::internal::set_is_malloc_allowed(false) is in force, and a failed check is recorded
// (eigen_assert is empty in Release builds otherwise) instead of aborting.
#define EIGEN_RUNTIME_NO_MALLOC
void balance_test_eigen_assert_failed();
#define eigen_assert(x)                       \
  do {                                        \
    if (!(x)) ::balance_test_eigen_assert_failed(); \
  } while (false)
