#pragma once
// Counting allocation hook for "no heap allocation in the control step" tests (test-only).
//
// Linking the static library `alloc_counter` into a test executable replaces, for the whole
// process:
//   * every global operator new / new[] / delete / delete[] (plain, sized, nothrow, aligned,
//     aligned nothrow, aligned sized), and
//   * the C allocator: malloc, calloc, realloc, reallocarray, free, aligned_alloc,
//     posix_memalign, memalign, valloc, pvalloc.
// The C functions are interposed by defining them in the executable (glibc supports replacing
// malloc this way, and its own internal callers, e.g. strdup or fopen, go through the same
// symbols); the replacements forward to glibc's __libc_malloc / __libc_calloc /
// __libc_realloc / __libc_memalign / __libc_free, so every block still lives on glibc's heap
// and glibc's malloc_usable_size etc. keep working. `-Wl,--wrap=malloc` was not used: it only
// rewrites references in objects linked statically and misses libstdc++'s and Eigen-free
// library code. Operator new does not go through the counted malloc, so each allocation is
// counted exactly once, with its kind.
//
// When the tests are built with sanitizers (BALANCE_SANITIZE), the C functions are NOT
// replaced (the sanitizer runtime owns malloc); only operator new/delete are counted and
// malloc_is_counted() returns false.
//
// Counting is THREAD-LOCAL: a guard counts the allocations made by the thread that created it
// while it is alive (the control step runs on one thread; GoogleTest's or other threads'
// allocations do not pollute the count). Guards nest; each counts from its own construction.
//
// Usage:
//   balance::test::AllocationGuard guard;                 // counting mode
//   ... code under test ...
//   const std::size_t n = guard.count();
//   guard.release();                                      // stop counting before gtest output
//   EXPECT_EQ(n, 0u) << guard.report();                   // report() names the first few
//
//   balance::test::AllocationGuard strict(balance::test::AllocationPolicy::kAbort);
//   ... any allocation in this thread now prints what it was and calls std::abort() (use
//   EXPECT_DEATH, or run under a debugger to get the stack of the offending call) ...
//
//   { balance::test::AllocationPause pause; ... }         // allocations here are not counted
//                                                         // and do not abort
//
// Eigen and EIGEN_RUNTIME_NO_MALLOC: Eigen's heap blocks come from std::malloc (or
// std::realloc), so the guard counts them with no help from Eigen. The two mechanisms can be
// combined: compile the test target with EIGEN_RUNTIME_NO_MALLOC defined (for the whole target,
// before any Eigen header: the flag changes inline functions), then
//     Eigen::internal::set_is_malloc_allowed(false);
//     ... code under test ...
//     Eigen::internal::set_is_malloc_allowed(true);
// Eigen then fires eigen_assert before it allocates. In a Release (NDEBUG) build eigen_assert
// is empty, so also define eigen_assert yourself before including Eigen (see
// tests/unit/test_alloc_counter.cpp, which records the failure instead of aborting). Neither
// mechanism interferes with the other; the guard additionally sees non-Eigen allocations.
#include <cstddef>

namespace balance::test {

enum class AllocationPolicy {
  kCount,  // count and record (the test asserts count() == 0)
  kAbort,  // any allocation while armed writes a message to stderr and calls std::abort()
};

enum class AllocationKind : unsigned char {
  kMalloc,
  kCalloc,
  kRealloc,
  kAlignedMalloc,  // aligned_alloc, posix_memalign, memalign, valloc, pvalloc
  kNew,
  kNewArray,
  kNewAligned,
  kNewArrayAligned,
};

[[nodiscard]] const char* to_string(AllocationKind kind);

struct AllocationRecord {
  AllocationKind kind = AllocationKind::kMalloc;
  std::size_t bytes = 0;
  const void* caller = nullptr;  // return address in the allocating code (addr2line -e exe)
};

class AllocationGuard {
 public:
  static constexpr int kMaxRecords = 8;

  explicit AllocationGuard(AllocationPolicy policy = AllocationPolicy::kCount);
  ~AllocationGuard();
  AllocationGuard(const AllocationGuard&) = delete;
  AllocationGuard& operator=(const AllocationGuard&) = delete;

  // Allocations (any kind) by this thread since construction, up to release() if called.
  [[nodiscard]] std::size_t count() const;
  [[nodiscard]] std::size_t deallocations() const;  // free / delete of non-null pointers
  [[nodiscard]] std::size_t bytes() const;          // bytes requested by those allocations
  // Stops counting (and disarms kAbort); count() keeps its value. Idempotent.
  void release();
  [[nodiscard]] bool active() const { return active_; }

  // The first kMaxRecords allocations seen while this guard was the innermost active one.
  [[nodiscard]] int record_count() const { return record_count_; }
  [[nodiscard]] const AllocationRecord& record(int i) const { return records_[i]; }
  // Human-readable summary of count() and the records. Does not allocate (fixed buffer inside
  // the guard), so it may be called while the guard is active.
  [[nodiscard]] const char* report() const;

  // Internal: used by the hooks.
  void on_allocation(AllocationKind kind, std::size_t size, const void* caller);
  [[nodiscard]] AllocationGuard* parent() const { return parent_; }

 private:
  AllocationPolicy policy_;
  bool active_ = true;
  AllocationGuard* parent_ = nullptr;
  std::size_t start_allocations_ = 0, start_deallocations_ = 0, start_bytes_ = 0;
  std::size_t end_allocations_ = 0, end_deallocations_ = 0, end_bytes_ = 0;
  int record_count_ = 0;
  AllocationRecord records_[kMaxRecords];
  mutable char report_[1024] = {};
};

// Allocations inside a pause are neither counted nor aborted on (e.g. for a gtest assertion
// inside a guarded region). Pauses nest.
class AllocationPause {
 public:
  AllocationPause();
  ~AllocationPause();
  AllocationPause(const AllocationPause&) = delete;
  AllocationPause& operator=(const AllocationPause&) = delete;
};

// Allocation totals of the calling thread since it started (counted whether or not a guard is
// alive, except inside pauses).
[[nodiscard]] std::size_t thread_allocation_count();
// False when the C allocator is not replaced (sanitizer builds): malloc/calloc/realloc are not
// counted then, only operator new.
[[nodiscard]] bool malloc_is_counted();

}  // namespace balance::test
