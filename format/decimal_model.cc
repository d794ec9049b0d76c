#include "format/decimal_model.h"

#include <array>
#include <charconv>
#include <cmath>
#include <limits>

namespace motiondb::format {
namespace {

// History and predictions stay within +-2^61 so that 2*a - b can never
// overflow an int64 (3 * 2^61 < 2^63). Real k are below 10^15 (the encoder
// refuses larger ones), far inside the bound; only corrupt chunks reach it.
constexpr int64_t kSaturation = int64_t{1} << 61;

int64_t Saturate(int64_t v) {
  if (v > kSaturation) return kSaturation;
  if (v < -kSaturation) return -kSaturation;
  return v;
}

// 10^0 .. 10^22, all exact in a double.
constexpr std::array<double, kMaxDecimalExponent + 1> kPow10Double = [] {
  std::array<double, kMaxDecimalExponent + 1> p{};
  double v = 1;
  for (auto& x : p) {
    x = v;
    v *= 10;
  }
  return p;
}();

// 10^0 .. 10^18, the powers of ten an int64 holds.
constexpr int kMaxPow10Int = 18;
constexpr std::array<int64_t, kMaxPow10Int + 1> kPow10Int = [] {
  std::array<int64_t, kMaxPow10Int + 1> p{};
  p[0] = 1;
  for (size_t i = 1; i < p.size(); ++i) p[i] = p[i - 1] * 10;
  return p;
}();

}  // namespace

std::optional<ShortestDecimal> ToShortestDecimal(float v) {
  if (!std::isfinite(v)) return std::nullopt;
  ShortestDecimal out;
  if (v == 0) return out;  // both zeros; the caller checks the sign bit
  // Scientific form of the shortest round trip: "-d.ddddde-XX".
  std::array<char, 32> buf;
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v,
                                       std::chars_format::scientific);
  if (ec != std::errc()) return std::nullopt;
  const char* p = buf.data();
  const bool negative = *p == '-';
  if (negative) ++p;
  for (; p < end && *p != 'e'; ++p) {
    if (*p == '.') continue;
    out.mantissa = out.mantissa * 10 + (*p - '0');
    ++out.significant;
  }
  int exponent = 0;
  if (p < end) std::from_chars(p + 1 + (p[1] == '+'), end, exponent);
  out.exponent10 = exponent;
  out.decimals = out.significant - 1 - exponent;
  if (negative) out.mantissa = -out.mantissa;
  return out;
}

bool DecimalToFloat(int64_t k, int d, float* out) {
  if (d > kMaxDecimalExponent || d < -kMaxDecimalExponent) return false;
  const double x = d >= 0 ? static_cast<double>(k) / kPow10Double[d]
                          : static_cast<double>(k) * kPow10Double[-d];
  if (!(std::fabs(x) <= std::numeric_limits<float>::max())) return false;
  *out = static_cast<float>(x);
  return true;
}

int64_t RescaleDecimal(int64_t k, int from, int to) {
  k = Saturate(k);
  if (to == from || k == 0) return k;
  if (to > from) {
    const int shift = to - from;
    if (shift > kMaxPow10Int) return k > 0 ? kSaturation : -kSaturation;
    const int64_t scale = kPow10Int[shift];
    if (k > kSaturation / scale) return kSaturation;
    if (k < -kSaturation / scale) return -kSaturation;
    return k * scale;
  }
  const int shift = from - to;
  if (shift > kMaxPow10Int) return 0;
  const int64_t scale = kPow10Int[shift];
  const int64_t half = scale / 2;
  return k >= 0 ? (k + half) / scale : -((-k + half) / scale);
}

int64_t DecimalPredictor::Predict(int d) const {
  if (order_ == 0 || count_ == 0) return 0;
  const int64_t a = RescaleDecimal(last_, d_, d);
  if (order_ == 1 || count_ == 1) return a;
  const int64_t b = RescaleDecimal(before_last_, d_, d);
  if (order_ == 2) return Saturate(2 * a - b);
  const int64_t velocity = a - b;  // |a - b| <= 2^62: no overflow below
  return Saturate(a + (velocity - (velocity >> 2)));
}

std::array<int64_t, DecimalPredictor::kMaxOrder + 1> DecimalPredictor::PredictEveryOrder(int d) const {
  if (count_ == 0) return {0, 0, 0, 0};
  const int64_t a = RescaleDecimal(last_, d_, d);
  if (count_ == 1) return {0, a, a, a};
  const int64_t b = RescaleDecimal(before_last_, d_, d);
  const int64_t velocity = a - b;
  return {0, a, Saturate(2 * a - b), Saturate(a + (velocity - (velocity >> 2)))};
}

void DecimalPredictor::Push(int64_t k, int d) {
  before_last_ = RescaleDecimal(last_, d_, d);
  last_ = Saturate(k);
  d_ = d;
  if (count_ < kHistory) ++count_;
}

}  // namespace motiondb::format
