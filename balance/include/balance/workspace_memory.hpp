#pragma once
// The one workspace convention of the project (HPIPM style): a workspace reports the bytes it
// needs (<name>_memsize), is laid over caller memory of any alignment (<name>_create) and needs
// no destruction (it ends with the memory). Programs that just want one on the heap use the
// owning helper make_<name>(), built on these two functions: one aligned block at configure
// time, freed with the returned pointer.
#include <cstddef>
#include <cstdint>
#include <new>

namespace balance {

inline constexpr std::size_t kWorkspaceAlign = 64;  // a cache line

// p rounded up to kWorkspaceAlign.
[[nodiscard]] inline std::uintptr_t align_workspace(std::uintptr_t p) {
  return (p + kWorkspaceAlign - 1) & ~static_cast<std::uintptr_t>(kWorkspaceAlign - 1);
}

// The owning helpers' block: aligned to kWorkspaceAlign (so create() puts the workspace at its
// start), nullptr if out of memory.
[[nodiscard]] inline void* allocate_workspace_memory(std::size_t bytes) {
  return ::operator new (bytes, std::align_val_t{kWorkspaceAlign}, std::nothrow);
}
inline void free_workspace_memory(void* memory) {
  ::operator delete (memory, std::align_val_t{kWorkspaceAlign});
}

}  // namespace balance
