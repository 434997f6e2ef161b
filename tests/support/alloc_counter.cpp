// Counting replacements of the global allocation functions (see alloc_counter.hpp).
// Everything is in this one translation unit on purpose: the static library member is pulled
// into a test executable as a whole (the test references AllocationGuard), so either all the
// replacements are active or none.
#include "alloc_counter.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <new>

#if !defined(BALANCE_ALLOC_COUNTER_NO_MALLOC)
#include <malloc.h>
// glibc's allocator under its internal names; the replacements below forward to these so the
// blocks stay on glibc's heap.
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* ptr, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void* __libc_valloc(std::size_t size);
void* __libc_pvalloc(std::size_t size);
void __libc_free(void* ptr);
}
#endif

namespace balance::test {
namespace {

struct ThreadState {
  std::size_t allocations;
  std::size_t deallocations;
  std::size_t bytes;
  int pause_depth;
  int abort_depth;
  AllocationGuard* top;  // innermost guard of this thread
};
// Trivially initialised: no TLS constructor, safe to touch from inside malloc.
constinit thread_local ThreadState t_state{};

void write_stderr(const char* text) {
  std::size_t length = 0;
  while (text[length] != '\0') ++length;
  while (length > 0) {
    const ssize_t written = ::write(2, text, length);
    if (written <= 0) return;
    text += written;
    length -= static_cast<std::size_t>(written);
  }
}

// Decimal formatting without the heap.
char* put_number(char* out, std::size_t value) {
  char digits[24];
  int n = 0;
  do {
    digits[n++] = static_cast<char>('0' + value % 10);
    value /= 10;
  } while (value != 0);
  while (n > 0) *out++ = digits[--n];
  return out;
}

void note_allocation(AllocationKind kind, std::size_t size, const void* caller) {
  ThreadState& s = t_state;
  if (s.pause_depth > 0) return;
  ++s.allocations;
  s.bytes += size;
  AllocationGuard* g = s.top;
  while (g != nullptr && !g->active()) g = g->parent();
  if (g != nullptr) g->on_allocation(kind, size, caller);
  if (s.abort_depth > 0) {
    char message[160];
    char* p = message;
    for (const char* t = "AllocationGuard(kAbort): heap allocation ("; *t != '\0';) *p++ = *t++;
    for (const char* t = to_string(kind); *t != '\0';) *p++ = *t++;
    *p++ = ',';
    *p++ = ' ';
    p = put_number(p, size);
    for (const char* t = " bytes) while armed\n"; *t != '\0';) *p++ = *t++;
    *p = '\0';
    write_stderr(message);
    std::abort();
  }
}

void note_deallocation(const void* ptr) {
  ThreadState& s = t_state;
  if (ptr == nullptr || s.pause_depth > 0) return;
  ++s.deallocations;
}

#if defined(BALANCE_ALLOC_COUNTER_NO_MALLOC)
void* raw_malloc(std::size_t size) { return std::malloc(size); }
void* raw_aligned(std::size_t alignment, std::size_t size) {
  void* p = nullptr;
  return ::posix_memalign(&p, alignment, size) == 0 ? p : nullptr;
}
void raw_free(void* ptr) { std::free(ptr); }
#else
void* raw_malloc(std::size_t size) { return __libc_malloc(size); }
void* raw_aligned(std::size_t alignment, std::size_t size) {
  return __libc_memalign(alignment, size);
}
void raw_free(void* ptr) { __libc_free(ptr); }
#endif

// operator new semantics: retry through the new_handler, nullptr if there is none.
void* new_impl(std::size_t size, std::size_t alignment, AllocationKind kind, const void* caller) {
  note_allocation(kind, size, caller);
  if (size == 0) size = 1;
  for (;;) {
    void* p = alignment == 0 ? raw_malloc(size) : raw_aligned(alignment, size);
    if (p != nullptr) return p;
    std::new_handler handler = std::get_new_handler();
    if (handler == nullptr) return nullptr;
    handler();  // may throw std::bad_alloc
  }
}

void* new_or_throw(std::size_t size, std::size_t alignment, AllocationKind kind,
                   const void* caller) {
  void* p = new_impl(size, alignment, kind, caller);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

void* new_nothrow(std::size_t size, std::size_t alignment, AllocationKind kind,
                  const void* caller) noexcept {
  try {
    return new_impl(size, alignment, kind, caller);
  } catch (...) {
    return nullptr;
  }
}

void delete_impl(void* ptr) noexcept {
  note_deallocation(ptr);
  raw_free(ptr);
}

}  // namespace

const char* to_string(AllocationKind kind) {
  switch (kind) {
    case AllocationKind::kMalloc:
      return "malloc";
    case AllocationKind::kCalloc:
      return "calloc";
    case AllocationKind::kRealloc:
      return "realloc";
    case AllocationKind::kAlignedMalloc:
      return "aligned malloc";
    case AllocationKind::kNew:
      return "operator new";
    case AllocationKind::kNewArray:
      return "operator new[]";
    case AllocationKind::kNewAligned:
      return "aligned operator new";
    case AllocationKind::kNewArrayAligned:
      return "aligned operator new[]";
  }
  return "?";
}

AllocationGuard::AllocationGuard(AllocationPolicy policy) : policy_(policy) {
  ThreadState& s = t_state;
  parent_ = s.top;
  s.top = this;
  start_allocations_ = s.allocations;
  start_deallocations_ = s.deallocations;
  start_bytes_ = s.bytes;
  if (policy_ == AllocationPolicy::kAbort) ++s.abort_depth;
}

AllocationGuard::~AllocationGuard() {
  release();
  ThreadState& s = t_state;
  if (s.top == this) s.top = parent_;
}

void AllocationGuard::release() {
  if (!active_) return;
  ThreadState& s = t_state;
  end_allocations_ = s.allocations;
  end_deallocations_ = s.deallocations;
  end_bytes_ = s.bytes;
  active_ = false;
  if (policy_ == AllocationPolicy::kAbort) --s.abort_depth;
}

std::size_t AllocationGuard::count() const {
  return (active_ ? t_state.allocations : end_allocations_) - start_allocations_;
}
std::size_t AllocationGuard::deallocations() const {
  return (active_ ? t_state.deallocations : end_deallocations_) - start_deallocations_;
}
std::size_t AllocationGuard::bytes() const {
  return (active_ ? t_state.bytes : end_bytes_) - start_bytes_;
}

void AllocationGuard::on_allocation(AllocationKind kind, std::size_t size, const void* caller) {
  if (record_count_ < kMaxRecords) records_[record_count_++] = AllocationRecord{kind, size, caller};
}

const char* AllocationGuard::report() const {
  AllocationPause pause;  // snprintf does not normally allocate; make sure it is not counted
  int used = std::snprintf(report_, sizeof(report_), "%zu heap allocation(s), %zu byte(s)", count(),
                           bytes());
  for (int i = 0; i < record_count_ && used > 0 && used < static_cast<int>(sizeof(report_)); ++i) {
    used += std::snprintf(report_ + used, sizeof(report_) - static_cast<std::size_t>(used),
                          "; #%d %s %zu bytes from %p", i + 1, to_string(records_[i].kind),
                          records_[i].bytes, records_[i].caller);
  }
  return report_;
}

AllocationPause::AllocationPause() { ++t_state.pause_depth; }
AllocationPause::~AllocationPause() { --t_state.pause_depth; }

std::size_t thread_allocation_count() { return t_state.allocations; }

bool malloc_is_counted() {
#if defined(BALANCE_ALLOC_COUNTER_NO_MALLOC)
  return false;
#else
  return true;
#endif
}

}  // namespace balance::test

// ---------------------------------------------------------------------------------------------
// Global operator new / delete.
using balance::test::AllocationKind;

void* operator new(std::size_t size) {
  return balance::test::new_or_throw(size, 0, AllocationKind::kNew, __builtin_return_address(0));
}
void* operator new[](std::size_t size) {
  return balance::test::new_or_throw(size, 0, AllocationKind::kNewArray,
                                     __builtin_return_address(0));
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  return balance::test::new_nothrow(size, 0, AllocationKind::kNew, __builtin_return_address(0));
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  return balance::test::new_nothrow(size, 0, AllocationKind::kNewArray,
                                    __builtin_return_address(0));
}
void* operator new(std::size_t size, std::align_val_t alignment) {
  return balance::test::new_or_throw(size, static_cast<std::size_t>(alignment),
                                     AllocationKind::kNewAligned, __builtin_return_address(0));
}
void* operator new[](std::size_t size, std::align_val_t alignment) {
  return balance::test::new_or_throw(size, static_cast<std::size_t>(alignment),
                                     AllocationKind::kNewArrayAligned, __builtin_return_address(0));
}
void* operator new(std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  return balance::test::new_nothrow(size, static_cast<std::size_t>(alignment),
                                    AllocationKind::kNewAligned, __builtin_return_address(0));
}
void* operator new[](std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  return balance::test::new_nothrow(size, static_cast<std::size_t>(alignment),
                                    AllocationKind::kNewArrayAligned, __builtin_return_address(0));
}

void operator delete(void* ptr) noexcept { balance::test::delete_impl(ptr); }
void operator delete[](void* ptr) noexcept { balance::test::delete_impl(ptr); }
void operator delete(void* ptr, std::size_t) noexcept { balance::test::delete_impl(ptr); }
void operator delete[](void* ptr, std::size_t) noexcept { balance::test::delete_impl(ptr); }
void operator delete(void* ptr, const std::nothrow_t&) noexcept { balance::test::delete_impl(ptr); }
void operator delete[](void* ptr, const std::nothrow_t&) noexcept {
  balance::test::delete_impl(ptr);
}
void operator delete(void* ptr, std::align_val_t) noexcept { balance::test::delete_impl(ptr); }
void operator delete[](void* ptr, std::align_val_t) noexcept { balance::test::delete_impl(ptr); }
void operator delete(void* ptr, std::size_t, std::align_val_t) noexcept {
  balance::test::delete_impl(ptr);
}
void operator delete[](void* ptr, std::size_t, std::align_val_t) noexcept {
  balance::test::delete_impl(ptr);
}
void operator delete(void* ptr, std::align_val_t, const std::nothrow_t&) noexcept {
  balance::test::delete_impl(ptr);
}
void operator delete[](void* ptr, std::align_val_t, const std::nothrow_t&) noexcept {
  balance::test::delete_impl(ptr);
}

// ---------------------------------------------------------------------------------------------
// The C allocator (glibc interposition).
#if !defined(BALANCE_ALLOC_COUNTER_NO_MALLOC)
namespace {
bool is_power_of_two(std::size_t v) { return v != 0 && (v & (v - 1)) == 0; }
}  // namespace

extern "C" {

void* malloc(std::size_t size) noexcept {
  balance::test::note_allocation(AllocationKind::kMalloc, size, __builtin_return_address(0));
  return __libc_malloc(size);
}

void* calloc(std::size_t count, std::size_t size) noexcept {
  balance::test::note_allocation(AllocationKind::kCalloc, count * size,
                                 __builtin_return_address(0));
  return __libc_calloc(count, size);
}

// realloc(nullptr, n) and a resize count as an allocation; realloc(p, 0) as a deallocation.
void* realloc(void* ptr, std::size_t size) noexcept {
  if (ptr != nullptr && size == 0) {
    balance::test::note_deallocation(ptr);
  } else {
    balance::test::note_allocation(AllocationKind::kRealloc, size, __builtin_return_address(0));
  }
  return __libc_realloc(ptr, size);
}

void* reallocarray(void* ptr, std::size_t count, std::size_t size) noexcept {
  if (size != 0 && count > SIZE_MAX / size) {
    errno = ENOMEM;
    return nullptr;
  }
  if (ptr != nullptr && count * size == 0) {
    balance::test::note_deallocation(ptr);
  } else {
    balance::test::note_allocation(AllocationKind::kRealloc, count * size,
                                   __builtin_return_address(0));
  }
  return __libc_realloc(ptr, count * size);
}

void free(void* ptr) noexcept {
  balance::test::note_deallocation(ptr);
  __libc_free(ptr);
}

void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  if (!is_power_of_two(alignment)) {
    errno = EINVAL;
    return nullptr;
  }
  balance::test::note_allocation(AllocationKind::kAlignedMalloc, size, __builtin_return_address(0));
  return __libc_memalign(alignment, size);
}

int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  if (!is_power_of_two(alignment) || alignment % sizeof(void*) != 0) return EINVAL;
  balance::test::note_allocation(AllocationKind::kAlignedMalloc, size, __builtin_return_address(0));
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}

void* memalign(std::size_t alignment, std::size_t size) noexcept {
  balance::test::note_allocation(AllocationKind::kAlignedMalloc, size, __builtin_return_address(0));
  return __libc_memalign(alignment, size);
}

void* valloc(std::size_t size) noexcept {
  balance::test::note_allocation(AllocationKind::kAlignedMalloc, size, __builtin_return_address(0));
  return __libc_valloc(size);
}

void* pvalloc(std::size_t size) noexcept {
  balance::test::note_allocation(AllocationKind::kAlignedMalloc, size, __builtin_return_address(0));
  return __libc_pvalloc(size);
}

}  // extern "C"
#endif
