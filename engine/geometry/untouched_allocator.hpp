#pragma once
// A polymorphic allocator whose value-initialisation leaves the memory as
// it is, so that resizing a vector touches none of its pages: the parallel
// passes that fill it then touch them first, each on its own thread, where
// a zero-fill would have faulted every page in on the calling one. The
// memory comes from the resource given (the default resource unless one
// is), so that a caller coding many tiles can hand every tile's large
// arrays the blocks the tile before freed (streaming/large_block_cache.hpp).
#include <memory_resource>
#include <new>
#include <utility>
#include <vector>

namespace sspc::engine {

template <class T>
struct UntouchedAllocator : std::pmr::polymorphic_allocator<T> {
  using std::pmr::polymorphic_allocator<T>::polymorphic_allocator;
  template <class U>
  struct rebind {
    using other = UntouchedAllocator<U>;
  };
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

// A vector of such memory.
template <class T>
using UntouchedVector = std::vector<T, UntouchedAllocator<T>>;

}  // namespace sspc::engine
