// Large buffers: backed by huge pages where the kernel allows it (a hint that
// spares the page faults of a buffer's first writes; in a single-frame run,
// such as a thumbnail, those faults are a large part of the time), their
// unused room given back, and grown without a pass of zeros.
#pragma once

#include "platform/platform.hpp"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace glint {

// Reserves room for n elements, the new storage advised for huge pages
// before anything is written to it.
template <class T, class A>
void reserve_huge(std::vector<T, A>& v, std::size_t n) {
  if (v.capacity() >= n) return;
  v.reserve(n);
  platform::advise_huge_pages(v.data(), v.capacity() * sizeof(T));
}

// Gives the pages of v's room past its elements back to the kernel (they
// read as zeros if touched again): where a huge page was only partly
// written, the rest of it stops counting as memory in use (where the
// platform can give memory back).
template <class T, class A>
void release_unused(std::vector<T, A>& v) noexcept {
  platform::release_pages(v.data() + v.size(), (v.capacity() - v.size()) * sizeof(T));
}

// An allocator that leaves trivially constructible elements uninitialized
// when a vector grows: for buffers written in full before they are read,
// which then cost no pass of zeros (and take their page faults where they
// are written, in parallel).
template <class T>
struct uninitialized_allocator : std::allocator<T> {
  using value_type = T;
  uninitialized_allocator() noexcept = default;
  template <class U>
  uninitialized_allocator(const uninitialized_allocator<U>&) noexcept {}
  template <class U>
  struct rebind {
    using other = uninitialized_allocator<U>;
  };
  template <class U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};
template <class T>
using uninitialized_vector = std::vector<T, uninitialized_allocator<T>>;

}  // namespace glint
