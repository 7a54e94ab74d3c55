// LargeVector: large blocks aligned for huge pages, small ones ordinary; both behave as vectors.
#include <gtest/gtest.h>

#include <cstdint>

#include "fcplan/core/large_buffer.hpp"

namespace fcplan {
namespace {

TEST(LargeBuffer, LargeBlocksAreHugePageAlignedAndVectorsBehave) {
  LargeVector<std::uint8_t> big(3u << 20, 7);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(big.data()) % LargeBufferAllocator<std::uint8_t>::kHugePage, 0u);
  EXPECT_EQ(big.front(), 7);
  EXPECT_EQ(big.back(), 7);
  LargeVector<float> small(100, 1.5f);
  EXPECT_EQ(small[99], 1.5f);
  // Growing across the threshold moves the contents from ordinary to large storage intact.
  LargeVector<std::uint32_t> grown;
  for (std::uint32_t i = 0; i < (1u << 19); ++i) grown.push_back(i);
  for (std::uint32_t i = 0; i < grown.size(); i += 4099) ASSERT_EQ(grown[i], i);
  LargeVector<std::uint8_t> copy = big;
  EXPECT_EQ(copy, big);
}

}  // namespace
}  // namespace fcplan
