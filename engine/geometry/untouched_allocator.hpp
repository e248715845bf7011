#pragma once
// A std::allocator whose value-initialisation leaves the memory as it is, so
// that resizing a vector touches none of its pages: the parallel passes
// that fill it then touch them first, each on its own thread, where a
// zero-fill would have faulted every page in on the calling one.
#include <memory>
#include <new>
#include <utility>

namespace sspc::engine {

template <class T>
struct UntouchedAllocator : std::allocator<T> {
  using std::allocator<T>::allocator;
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

}  // namespace sspc::engine
