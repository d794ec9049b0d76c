#include "engine/core/halves.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

namespace motiondb {
namespace {

// Every one of the 65,536 halves converts to the same float in bulk (the
// F16C path where the CPU has it) as one at a time (the portable path), at
// every offset a run can start at: the index's readers rely on both giving
// the same bits.
TEST(Halves, BulkConversionGivesTheBitsOfThePortableOneForEveryHalf) {
  std::vector<uint16_t> all(65536 + 7);
  for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<uint16_t>(i);
  for (size_t offset : {0, 1, 3, 7}) {
    const size_t n = all.size() - offset;
    std::vector<float> bulk(n);
    HalvesToFloats(all.data() + offset, n, bulk.data());
    for (size_t i = 0; i < n; ++i) {
      const float one = HalfToFloat(all[offset + i]);
      if (std::isnan(one)) {
        ASSERT_TRUE(std::isnan(bulk[i])) << "half bits " << all[offset + i];
      } else {
        ASSERT_EQ(std::bit_cast<uint32_t>(bulk[i]), std::bit_cast<uint32_t>(one)) << "half bits " << all[offset + i];
      }
    }
  }
  EXPECT_EQ(HalfToFloat(0x3c00), 1.0f);
  EXPECT_EQ(HalfToFloat(0xc000), -2.0f);
  EXPECT_EQ(HalfToFloat(0x7bff), 65504.0f);
  EXPECT_EQ(HalfToFloat(0x0001), std::ldexp(1.0f, -24));  // the smallest subnormal
  EXPECT_TRUE(std::signbit(HalfToFloat(0x8000)));          // -0
}

}  // namespace
}  // namespace motiondb
