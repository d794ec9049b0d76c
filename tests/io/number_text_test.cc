// ParseFloatPrefix gives the float, and stops at the byte, that std::from_chars
// does, for every text its fast path takes and every text it hands on:
// capture-like decimals by the hundred thousand, integers that fall exactly
// halfway between two floats, and the edges of its rules.
#include <gtest/gtest.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "engine/io/number_text.h"

namespace motiondb::io {
namespace {

// What from_chars makes of `text` (a leading '+' skipped, as ParseFloatPrefix
// does): the float and the length, or -1 when no finite float starts it.
std::pair<uint32_t, long> Reference(const std::string& text) {
  const char* p = text.data();
  const char* end = p + text.size();
  if (end - p > 1 && *p == '+' && (p[1] == '.' || (p[1] >= '0' && p[1] <= '9'))) ++p;
  float v = 0;
  auto [next, ec] = std::from_chars(p, end, v);
  if (ec != std::errc() || !std::isfinite(v)) return {0, -1};
  return {std::bit_cast<uint32_t>(v), next - text.data()};
}

void ExpectSameAsFromChars(const std::string& text) {
  const auto [bits, length] = Reference(text);
  float v = 0;
  const char* next = ParseFloatPrefix(text.data(), text.data() + text.size(), &v);
  if (length < 0) {
    // Out of float's range: ParseFloatPrefix has its own rules (underflow
    // to a subnormal or zero); the fast path never sees such text.
    if (next != nullptr) {
      EXPECT_TRUE(std::fabs(v) < 1.2e-38f) << text;
    }
    return;
  }
  ASSERT_NE(next, nullptr) << text;
  EXPECT_EQ(next - text.data(), length) << text;
  EXPECT_EQ(std::bit_cast<uint32_t>(v), bits) << text << ": " << v;
}

TEST(ParseFloatPrefix, EdgesOfTheFastPath) {
  for (const char* t :
       {"0", "-0", "0.0", "-0.000", ".5", "5.", "-.5", "-5.", "16777216", "16777217", "16777219", "-16777217",
        "33554435", "9007199254740992", "9007199254740993", "9007199254740991.5", "0.1", "0.2", "0.3",
        "1234567.89", "0.0000000001", "0.00000000001", "0.0000000000000000000001", "0.00000000000000000000001",
        "1.00000000000000000000001", "99999999999999999999", "9999999999999999999", "18446744073709551615",
        "18446744073709551616", "00000000000000000000001.5", "340282346638528859811704183484516925440",
        "340282356779733661637539395458142568448", "3.4028235e38", "1e-50", "1.5e3", "1.5E-3", "1.5e", "1.5x",
        "1.2.3", "-", ".", "-.", "", "+1.5", "+.5", "+-1", "-+1", "inf", "nan", "1,5", "12 34", "-0.5\t"})
    ExpectSameAsFromChars(t);
}

TEST(ParseFloatPrefix, CaptureLikeDecimalsAsFromChars) {
  std::mt19937_64 rng(22);
  std::uniform_int_distribution<int> integer_digits(0, 9), fraction_digits(0, 14), digit(0, 9), coin(0, 1);
  for (int i = 0; i < 200000; ++i) {
    std::string t = coin(rng) ? "-" : "";
    const int a = integer_digits(rng), b = fraction_digits(rng);
    for (int k = 0; k < a; ++k) t += static_cast<char>('0' + digit(rng));
    if (b > 0 || coin(rng)) t += '.';
    for (int k = 0; k < b; ++k) t += static_cast<char>('0' + digit(rng));
    if (coin(rng)) t += ' ';
    ExpectSameAsFromChars(t);
  }
}

TEST(ParseFloatPrefix, HalfwayIntegersRoundOnceAsFromChars) {
  // Odd multiples of half a float step between 2^24 and 2^53: each is a
  // double that lies exactly halfway between two floats.
  std::mt19937_64 rng(7);
  for (int i = 0; i < 20000; ++i) {
    const int shift = static_cast<int>(rng() % 29);           // 2^(24 + shift) .. 2^(25 + shift)
    const uint64_t base = uint64_t{1} << (24 + shift);
    const uint64_t step = uint64_t{1} << (shift + 1);          // float spacing there
    const uint64_t k = rng() % (uint64_t{1} << 23);
    const uint64_t halfway = base + k * step + step / 2;
    for (uint64_t n : {halfway, halfway - 1, halfway + 1}) {
      ExpectSameAsFromChars(std::to_string(n));
      // The same value with a fraction: n / 10 and n / 100 as decimals.
      std::string t = std::to_string(n);
      ExpectSameAsFromChars(t.substr(0, t.size() - 1) + "." + t.back());
      ExpectSameAsFromChars(t.substr(0, t.size() - 2) + "." + t.substr(t.size() - 2));
    }
  }
}

TEST(ParseFloatPrefix, DecimalsNearestAHalfwayDoubleRoundOnceAsFromChars) {
  // A decimal of 16-18 digits whose nearest double is exactly halfway between
  // two floats, but which is not that double itself: rounding it to double and
  // then to float may pick the wrong float; from_chars rounds once.
  // Below 1 a halfway point needs more digits than 16, so the decimal is not
  // it (about half of these round the wrong way through double).
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> value(1e-3f, 1.0f);
  for (int i = 0; i < 20000; ++i) {
    const float f = value(rng);
    const double halfway = (double(f) + double(std::nextafter(f, 2e6f))) / 2;
    for (int digits : {15, 16, 17}) {
      char text[64];
      std::snprintf(text, sizeof text, "%.*g", digits, halfway);
      ExpectSameAsFromChars(text);
    }
  }
}

}  // namespace
}  // namespace motiondb::io
