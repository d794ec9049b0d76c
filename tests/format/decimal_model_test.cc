#include "format/decimal_model.h"

#include <gtest/gtest.h>

#include <bit>
#include <limits>
#include <random>

namespace motiondb::format {
namespace {

TEST(ShortestDecimal, ReadsDigitsAndExponent) {
  auto d = ToShortestDecimal(-0.53398f);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->mantissa, -53398);
  EXPECT_EQ(d->decimals, 5);
  EXPECT_EQ(d->significant, 5);
  EXPECT_EQ(d->exponent10, -1);

  d = ToShortestDecimal(5.1072e-06f);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->mantissa, 51072);
  EXPECT_EQ(d->decimals, 10);
  EXPECT_EQ(d->exponent10, -6);

  d = ToShortestDecimal(1.5e20f);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->mantissa, 15);
  EXPECT_EQ(d->decimals, -19);

  EXPECT_FALSE(ToShortestDecimal(std::numeric_limits<float>::quiet_NaN()));
  EXPECT_FALSE(ToShortestDecimal(-std::numeric_limits<float>::infinity()));
  EXPECT_EQ(ToShortestDecimal(0.0f)->significant, 0);
}

TEST(DecimalToFloat, GivesTheNearestFloat) {
  float v = 0;
  ASSERT_TRUE(DecimalToFloat(935230, 4, &v));
  EXPECT_EQ(v, 93.523f);
  ASSERT_TRUE(DecimalToFloat(15, -19, &v));
  EXPECT_EQ(v, 1.5e20f);
  EXPECT_FALSE(DecimalToFloat(1, kMaxDecimalExponent + 1, &v));
  EXPECT_FALSE(DecimalToFloat(std::numeric_limits<int64_t>::max(), -kMaxDecimalExponent, &v));
}

TEST(RescaleDecimal, RoundsHalfAwayAndSaturates) {
  EXPECT_EQ(RescaleDecimal(12345, 3, 1), 123);
  EXPECT_EQ(RescaleDecimal(12350, 3, 1), 124);
  EXPECT_EQ(RescaleDecimal(-12350, 3, 1), -124);
  EXPECT_EQ(RescaleDecimal(12, 1, 3), 1200);
  EXPECT_EQ(RescaleDecimal(5, 0, 40), int64_t{1} << 61);
  EXPECT_EQ(RescaleDecimal(std::numeric_limits<int64_t>::min(), 0, 1), -(int64_t{1} << 61));
  EXPECT_EQ(RescaleDecimal(5, 40, 0), 0);
}

TEST(DecimalPredictor, ExtrapolatesAcrossExponentChanges) {
  DecimalPredictor p(2);
  EXPECT_EQ(p.Predict(4), 0);
  p.Push(100, 4);
  EXPECT_EQ(p.Predict(4), 100);
  p.Push(110, 4);
  EXPECT_EQ(p.Predict(4), 120);
  EXPECT_EQ(p.Predict(3), 12);   // same value, one digit fewer
  EXPECT_EQ(p.Predict(5), 1200);
  DecimalPredictor step(1);
  step.Push(7, 0);
  step.Push(9, 0);
  EXPECT_EQ(step.Predict(0), 9);
  EXPECT_EQ(DecimalPredictor(0).Predict(0), 0);
}

// The encoder prices every order with PredictEveryOrder and the decoder
// predicts with Predict: they must agree on every history, saturation and
// exponent changes included.
TEST(DecimalPredictor, EveryOrderAtOnceAgreesWithEachOrder) {
  std::mt19937_64 rng(22);
  std::uniform_int_distribution<int> exponent(-kMaxDecimalExponent, kMaxDecimalExponent);
  for (int run = 0; run < 200; ++run) {
    std::vector<DecimalPredictor> each;
    for (int order = 0; order <= DecimalPredictor::kMaxOrder; ++order) each.emplace_back(order);
    DecimalPredictor all(0);
    int d = exponent(rng);
    for (int step = 0; step < 20; ++step) {
      if (rng() % 4 == 0) d = exponent(rng);
      const auto predictions = all.PredictEveryOrder(d);
      for (int order = 0; order <= DecimalPredictor::kMaxOrder; ++order) {
        ASSERT_EQ(predictions[order], each[order].Predict(d)) << "order " << order;
      }
      // Small steps, huge values and extremes (saturated by Push).
      const uint64_t r = rng();
      const int64_t k = r % 3 == 0 ? static_cast<int64_t>(r) : static_cast<int64_t>(r % 20001) - 10000;
      all.Push(k, d);
      for (DecimalPredictor& p : each) p.Push(k, d);
    }
  }
}

}  // namespace
}  // namespace motiondb::format
