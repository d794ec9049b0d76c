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

// Floats to halves in bulk (F16C where the CPU has it) give the bits of the
// portable conversion, Eigen's rounding to nearest even saturated at 65504:
// every half, the midpoints between neighbouring halves (where ties go to
// even), their neighbouring floats, values past the largest half, float
// subnormals, and a sweep of bit patterns; at every offset a run can start.
TEST(Halves, BulkRoundingGivesTheBitsOfThePortableOneAndSaturates) {
  std::vector<float> values;
  for (uint32_t h = 0; h < 0x7c00; ++h) {  // every finite half, both signs
    for (float sign : {1.0f, -1.0f}) {
      const float a = sign * HalfToFloat(static_cast<uint16_t>(h));
      const float b = sign * HalfToFloat(static_cast<uint16_t>(h + 1));
      const float mid = a + (b - a) / 2;
      values.insert(values.end(), {a, mid, std::nextafter(mid, a), std::nextafter(mid, b)});
    }
  }
  for (uint32_t bits = 0; bits < 0xffffffffu - 9999991u; bits += 9999991u) values.push_back(std::bit_cast<float>(bits));
  values.insert(values.end(), {65504.0f, 65519.0f, 65520.0f, 1e6f, -1e9f, INFINITY, -INFINITY, 1e-40f, -1e-45f});
  for (size_t offset : {0, 1, 5}) {
    const size_t n = values.size() - offset;
    std::vector<uint16_t> bulk(n);
    FloatsToHalves(values.data() + offset, n, bulk.data());
    std::vector<float> rounded(values.begin() + static_cast<std::ptrdiff_t>(offset), values.end());
    RoundToHalves(rounded.data(), n);
    for (size_t i = 0; i < n; ++i) {
      const float v = values[offset + i];
      if (std::isnan(v)) {
        ASSERT_TRUE(std::isnan(HalfToFloat(bulk[i]))) << "float bits " << std::bit_cast<uint32_t>(v);
        ASSERT_TRUE(std::isnan(rounded[i]));
        continue;
      }
      ASSERT_EQ(bulk[i], FloatToHalf(v)) << "float bits " << std::bit_cast<uint32_t>(v);
      ASSERT_EQ(std::bit_cast<uint32_t>(rounded[i]), std::bit_cast<uint32_t>(HalfToFloat(FloatToHalf(v))));
    }
  }
  EXPECT_EQ(FloatToHalf(1.0f), 0x3c00);
  EXPECT_EQ(FloatToHalf(1e6f), 0x7bff);        // saturated, not infinite
  EXPECT_EQ(FloatToHalf(-INFINITY), 0xfbff);   // saturated too
  EXPECT_EQ(FloatToHalf(1.0f + std::ldexp(1.0f, -11)), 0x3c00);  // a tie goes to even
}

}  // namespace
}  // namespace motiondb
