// The decimal model of the frame codec: a float32 channel value v is written as
// an integer k and a decimal exponent d such that v == DecimalToFloat(k, d), and
// k is predicted from the channel's previous values so that only a small
// residual is stored. See format/FORMAT.md, "Frame chunks".
//
// Capture files are text: every value was printed with some number of decimals
// (CMU: "%.4f") or significant digits (Bandai Namco: "%g", 6 digits), so k is a
// short integer and consecutive k differ by little, where the float bits differ
// in every mantissa bit. Nothing here is lossy by itself: the encoder checks
// DecimalToFloat against the original bits and escapes values that differ.
//
// Everything is integer arithmetic except the one IEEE division (or
// multiplication) in DecimalToFloat, which is correctly rounded and identical on
// every conforming platform, so a chunk decodes the same everywhere. Integer
// overflow is impossible by construction (saturation), whatever the input bytes.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

namespace motiondb::format {

// |d| <= 22: 10^22 is the largest power of ten a double holds exactly, so the
// conversion below is a single correctly rounded operation on exact operands.
inline constexpr int kMaxDecimalExponent = 22;

// The shortest decimal that reads back as v (std::to_chars, at most 9
// significant digits for float32): v == mantissa * 10^-decimals.
struct ShortestDecimal {
  int64_t mantissa = 0;
  int decimals = 0;       // digits after the point; negative for 1e+20 and the like
  int significant = 0;    // significant digits of mantissa (0 for zero)
  int exponent10 = 0;     // floor(log10(|v|)) of the printed value (0 for zero)
};
// nullopt for NaN and infinities, which have no decimal form.
std::optional<ShortestDecimal> ToShortestDecimal(float v);

// The float32 nearest to k * 10^-d, computed as float(double(k) / 10^d) (or
// `* 10^-d` for negative d). Returns false when d is out of range or the value
// does not fit a float32 (only corrupt input asks for that).
bool DecimalToFloat(int64_t k, int d, float* out);

// k rescaled from exponent `from` to exponent `to`: multiplied (saturating) or
// divided with rounding half away from zero.
int64_t RescaleDecimal(int64_t k, int from, int to);

// Predicts the next k of a channel from the ones before it (the same code runs
// in the encoder and the decoder, so both see the same predictions).
//   order 0: 0 (k itself is stored; for noise-like channels)
//   order 1: the previous k (steps; slow channels)
//   order 2: 2*k[-1] - k[-2], linear extrapolation (smooth motion at 30-120 fps)
//   order 3: k[-1] + 3/4 * (k[-1] - k[-2]), damped extrapolation: between 1
//            and 2 for channels whose velocity changes within a few frames
//            (captures sampled at 30 fps); 3/4 is exact in integer arithmetic
// The encoder tries every order per channel and chunk and keeps the cheapest.
// History is kept at the exponent of the latest value and rescaled when the
// exponent changes (a "%g" channel crossing a power of ten).
class DecimalPredictor {
 public:
  static constexpr int kMaxOrder = 3;
  static constexpr int kHistory = 2;  // values the predictors look back
  explicit DecimalPredictor(int order) : order_(order) {}

  int64_t Predict(int d) const;
  // What Predict(d) returns at every order, from this one history: the
  // history does not depend on the order, so the encoder prices all orders
  // in one walk.
  std::array<int64_t, kMaxOrder + 1> PredictEveryOrder(int d) const;
  void Push(int64_t k, int d);

 private:
  int order_;
  int count_ = 0;  // values in the history, up to kHistory
  int d_ = 0;      // exponent of last_ and before_last_
  int64_t last_ = 0;
  int64_t before_last_ = 0;
};

}  // namespace motiondb::format
