// HugePageAllocator: a std::allocator for the arrays a million-frame run reads at random (the
// stored descriptors, their region sums, the sequence index's vectors): blocks of 4 MiB or more
// are aligned to 2 MiB and marked for transparent huge pages (madvise MADV_HUGEPAGE), so that
// where the kernel lets a process ask for them (THP "madvise" or "always") a random read costs
// one TLB entry per 2 MiB instead of per 4 KiB. Only a hint: without THP, or off Linux, the
// memory is as any other's; contents and results never depend on it. A block's untouched tail
// stays unbacked, so at most one 2 MiB page beyond the used size becomes resident.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace ratslam::engine {

template <typename T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr std::size_t kPage = std::size_t{2} << 20;       // a huge page, 2 MiB
  static constexpr std::size_t kThreshold = std::size_t{4} << 20;  // smaller blocks: as usual

  HugePageAllocator() = default;
  template <typename U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kThreshold) return std::allocator<T>().allocate(n);
    const std::size_t rounded = (bytes + kPage - 1) / kPage * kPage;
    void* p = std::aligned_alloc(kPage, rounded);
    if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    madvise(p, rounded, MADV_HUGEPAGE);  // a hint: its failure changes nothing but speed
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kThreshold)
      std::allocator<T>().deallocate(p, n);
    else
      std::free(p);
  }
};

template <typename T, typename U>
bool operator==(const HugePageAllocator<T>&, const HugePageAllocator<U>&) {
  return true;
}
template <typename T, typename U>
bool operator!=(const HugePageAllocator<T>&, const HugePageAllocator<U>&) {
  return false;
}

//! Marks the whole 2 MiB pages of [p, p + bytes) for transparent huge pages: for blocks another
//! library allocates (hnswlib's graph), so that its pages touched from now on are huge ones.
//! collapse: also back what is resident already with huge pages now (MADV_COLLAPSE, Linux 6.1+;
//! ignored where the kernel lacks it), a copy of the block: for one just loaded, not in a frame.
inline void advise_huge_pages(void* p, std::size_t bytes, bool collapse) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::size_t kPage = HugePageAllocator<char>::kPage;
  const auto at = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t first = (at + kPage - 1) / kPage * kPage, end = (at + bytes) / kPage * kPage;
  if (end <= first) return;
  char* aligned = static_cast<char*>(p) + (first - at);  // pointer arithmetic, not a cast back
  madvise(aligned, end - first, MADV_HUGEPAGE);
#if defined(MADV_COLLAPSE)
  constexpr int kCollapse = MADV_COLLAPSE;
#else
  constexpr int kCollapse = 25;  // MADV_COLLAPSE (linux/mman.h) where libc's headers predate it
#endif
  if (collapse) madvise(aligned, end - first, kCollapse);
#else
  (void)p;
  (void)bytes;
  (void)collapse;
#endif
}

}  // namespace ratslam::engine
