// An allocator for the large flat arrays of the core (voxel grids, search boxes): blocks of 1 MB or
// more are aligned to 2 MB and marked for transparent huge pages (madvise), smaller ones come from
// the standard allocator.
//
// Why: the first touch of fresh memory costs a page fault per 4 KB page, and on the benchmark's
// virtual machine a fault costs 5-25 us; a 3.6 MB byte grid (Pipe's map at 0.4 m) took about 20 ms to
// fault in, longer than filling it. With huge pages it is two faults. Linux only; elsewhere, or when
// the kernel declines, the memory is ordinary and only the alignment remains.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace fcplan {

template <class T>
struct LargeBufferAllocator {
  using value_type = T;
  static constexpr std::size_t kHugePage = std::size_t{2} << 20;
  static constexpr std::size_t kLarge = std::size_t{1} << 20;

  LargeBufferAllocator() = default;
  template <class U>
  LargeBufferAllocator(const LargeBufferAllocator<U>&) {}

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kLarge) return std::allocator<T>{}.allocate(n);
    const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    void* p = std::aligned_alloc(kHugePage, rounded);
    if (p == nullptr) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    madvise(p, rounded, MADV_HUGEPAGE);  // advice only: failure leaves ordinary pages
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) {
    if (n * sizeof(T) < kLarge) std::allocator<T>{}.deallocate(p, n);
    else std::free(p);
  }
  template <class U>
  bool operator==(const LargeBufferAllocator<U>&) const { return true; }
};

// A vector whose storage, once large, sits on huge pages.
template <class T>
using LargeVector = std::vector<T, LargeBufferAllocator<T>>;

}  // namespace fcplan
