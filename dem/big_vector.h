// BigVector<T>: std::vector for the engine's large arrays (particle state, neighbour list, the
// L-BFGS vectors and history), backed by transparent huge pages where the kernel offers them.
//
// Why huge pages: at N = 10⁶ the engine streams about 40 arrays of 3N doubles per L-BFGS
// iteration (dem/lbfgs_history.h) and is bound by memory, not arithmetic. With 4 KiB pages each
// stream crosses a page every 512 doubles, and the hardware prefetchers and the TLB start over at
// every crossing. A blocked dot-product pass over 17 arrays of 3·10⁶ doubles (the shape of
// LbfgsHistory::renew) took 32 ms in 2 MiB pages against 40 ms in 4 KiB pages on this machine,
// 2 threads, with a 10⁶ relaxation running beside it (dem/NOTES.md, session 17, for the
// engine's own numbers).
//
// Why an allocator and not the system's setting: Debian ships THP as `madvise`, so memory gets
// huge pages only when the program asks for them before its first touch, and a std::vector
// touches its memory as it is constructed. The allocator asks (madvise MADV_HUGEPAGE) on
// 2 MiB-aligned blocks of at least kMinBytes. Where THP is off, or on another system, the advice
// is ignored and the arrays are ordinary memory. Values, and so every byte of a run, do not
// depend on it.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace granforce::dem {

template <class T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr std::size_t kPage = std::size_t{2} << 20;  // one x86-64 huge page
  static constexpr std::size_t kMinBytes = kPage;             // smaller arrays: the default allocator

  HugePageAllocator() noexcept = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kMinBytes) return std::allocator<T>().allocate(n);
    const std::size_t rounded = (bytes + kPage - 1) / kPage * kPage;
    void* p = nullptr;
    if (posix_memalign(&p, kPage, rounded) != 0) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    (void)madvise(p, rounded, MADV_HUGEPAGE);  // advice only: a refusal leaves ordinary pages
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kMinBytes)
      std::allocator<T>().deallocate(p, n);
    else
      std::free(p);
  }
};

template <class T, class U>
bool operator==(const HugePageAllocator<T>&, const HugePageAllocator<U>&) noexcept {
  return true;
}
template <class T, class U>
bool operator!=(const HugePageAllocator<T>&, const HugePageAllocator<U>&) noexcept {
  return false;
}

template <class T>
using BigVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace granforce::dem
