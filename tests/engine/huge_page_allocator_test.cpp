// HugePageAllocator (huge_page_allocator.hpp): large blocks start on a 2 MiB boundary (what
// lets the kernel back them with huge pages), small ones come from std::allocator, and a vector
// on it holds what a std::vector holds through growth; advise_huge_pages accepts any block.
#include "ratslam/engine/huge_page_allocator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace ratslam::engine {
namespace {

TEST(HugePageAllocator, LargeBlocksStartOnAHugePage) {
  HugePageAllocator<std::uint32_t> allocator;
  const std::size_t n = (std::size_t{5} << 20) / sizeof(std::uint32_t);  // 5 MiB
  std::uint32_t* p = allocator.allocate(n);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(p) % HugePageAllocator<char>::kPage, 0u);
  p[0] = 1;
  p[n - 1] = 2;  // the whole block is usable
  EXPECT_EQ(p[0] + p[n - 1], 3u);
  allocator.deallocate(p, n);
  std::uint32_t* small = allocator.allocate(16);
  small[15] = 7;
  EXPECT_EQ(small[15], 7u);
  allocator.deallocate(small, 16);
}

TEST(HugePageAllocator, AVectorGrowsThroughTheThresholdKeepingItsValues) {
  std::vector<std::uint8_t, HugePageAllocator<std::uint8_t>> grown;
  std::vector<std::uint8_t> want;
  for (std::size_t i = 0; i < (std::size_t{9} << 20); i += 4099) {  // past 4 MiB: three regrowths
    const std::size_t at = grown.size();
    grown.resize(at + 4099);
    want.resize(at + 4099);
    for (std::size_t k = 0; k < 4099; ++k)
      grown[at + k] = want[at + k] = static_cast<std::uint8_t>((at + k) * 31u);
  }
  ASSERT_EQ(grown.size(), want.size());
  EXPECT_TRUE(std::equal(grown.begin(), grown.end(), want.begin()));
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(grown.data()) % HugePageAllocator<char>::kPage, 0u);
  // A hint over any range, aligned or not, resident or not, collapsing or not: contents stay.
  advise_huge_pages(grown.data() + 1, grown.size() - 1, true);
  advise_huge_pages(grown.data(), 100, false);
  EXPECT_TRUE(std::equal(grown.begin(), grown.end(), want.begin()));
}

}  // namespace
}  // namespace ratslam::engine
