// Storage for the big per-cell arrays. Arrays of 4 MiB and more are aligned to 2 MiB and advised
// for transparent huge pages (madvise(MADV_HUGEPAGE); Debian's default THP mode is "madvise", so
// without the advice they get 4 KiB pages). A stencil sweep streams 7–10 such arrays at once;
// with 4 KiB pages the TLB misses cost the 128³ MG-PCG solve 15–25 % with two threads
// (bench_poisson --scaling-only: 0.27–0.29 s with 4 KiB pages, 0.22–0.24 s with huge pages).
// Smaller arrays use the ordinary allocator. The advice is only a hint: where THP is off the
// arrays simply get small pages.
#pragma once
#include <sys/mman.h>

#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

namespace sl {

template <class T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr std::size_t kHugePage = std::size_t{2} << 20;
  static constexpr std::size_t kThreshold = std::size_t{4} << 20;

  HugePageAllocator() noexcept = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}  // NOLINT: rebinding is implicit

  T* allocate(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kThreshold) return std::allocator<T>().allocate(n);
    // The size is not rounded up to whole huge pages: a partly used last huge page would be
    // resident in full (up to 2 MiB per array, 20 % of a 6.5 MB field); the tail beyond the last
    // whole huge page gets small pages instead.
    void* p = nullptr;
    if (posix_memalign(&p, kHugePage, bytes) != 0 || p == nullptr) throw std::bad_alloc();
    const std::size_t whole = bytes / kHugePage * kHugePage;
    if (whole > 0) madvise(p, whole, MADV_HUGEPAGE);  // a hint; failure (THP unavailable) is harmless
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kThreshold)
      std::allocator<T>().deallocate(p, n);
    else
      std::free(p);
  }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const noexcept {
    return true;
  }
  template <class U>
  bool operator!=(const HugePageAllocator<U>&) const noexcept {
    return false;
  }
};

// A std::vector whose big buffers get huge pages.
template <class T>
using BigVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace sl
