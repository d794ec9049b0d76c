#include "format/decimal_plan.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>

#include "format/decimal_model.h"
#include "format/varint.h"  // ZigZagEncode

namespace motiondb::format {
namespace {

// |k| <= 10^15 < 2^53: double(k) is exact, so DecimalToFloat rounds once (to
// double) before the float conversion; float32 values need at most 9
// significant digits, so real channels never come near this.
constexpr int64_t kMaxK = 1'000'000'000'000'000;

// How many of the largest digit counts a channel shows are tried per rule
// kind. The largest expresses every value; the next ones trade a few escapes
// (a stray long value) for shorter k everywhere else. Beyond 3 the saving per
// extra trial is nil on text captures, whose digit counts differ by at most a
// couple (trailing zeros dropped by the shortest form).
constexpr size_t kCandidatesPerRule = 3;

// Cost estimates, in bits. A residual costs its bit length (the bits stored
// plus the implied leading 1 standing in for its length symbol, which zstd's
// Huffman stage codes in a few bits) plus kLengthSymbolBits for the rest of
// that symbol; an escape its length symbol and 32 bits of float; an exponent
// change one byte zstd cannot remove (unchanged exponents form runs it
// compresses to nearly nothing).
constexpr uint64_t kLengthSymbolBits = 2;
constexpr uint64_t kEscapeBits = 8 + 32;
constexpr uint64_t kExponentChangeBits = 8;

enum class RuleKind { kFixedDecimals, kSignificantDigits };
struct Rule {
  RuleKind kind;
  int digits;
};

struct Analyzed {
  float v;
  std::optional<ShortestDecimal> dec;  // nullopt: NaN or infinity
};

bool Pow10Times(int64_t m, int shift, int64_t* out) {
  if (shift < 0 || shift > 15) return false;
  int64_t scale = 1;
  for (int i = 0; i < shift; ++i) scale *= 10;
  if (m > kMaxK / scale || m < -kMaxK / scale) return false;
  *out = m * scale;
  return true;
}

// v as (k, d) under `rule`; escaped when the rule cannot express it exactly.
DecimalValue Express(const Analyzed& a, Rule rule, int previous_d) {
  DecimalValue escaped{0, 0, true};
  if (!a.dec) return escaped;
  const ShortestDecimal& s = *a.dec;
  DecimalValue out;
  if (s.significant == 0) {
    if (std::signbit(a.v)) return escaped;  // -0.0 has no integer form
    out.d = static_cast<int8_t>(previous_d);  // zero fits any exponent: keep the run
    return out;
  }
  int d = 0;
  int shift = 0;
  if (rule.kind == RuleKind::kFixedDecimals) {
    d = rule.digits;
    shift = d - s.decimals;
  } else {
    d = rule.digits - 1 - s.exponent10;
    shift = rule.digits - s.significant;
  }
  if (d > kMaxDecimalExponent || d < -kMaxDecimalExponent) return escaped;
  if (!Pow10Times(s.mantissa, shift, &out.k)) return escaped;
  float back = 0;
  if (!DecimalToFloat(out.k, d, &back) ||
      std::bit_cast<uint32_t>(back) != std::bit_cast<uint32_t>(a.v)) {
    return escaped;
  }
  out.d = static_cast<int8_t>(d);
  return out;
}

// The column under `rule` into *out, with its escapes counted into *escapes;
// false (and *out unfinished) as soon as the escapes reach `escape_limit`.
bool ApplyRule(const std::vector<Analyzed>& column, Rule rule, uint64_t escape_limit,
               std::vector<DecimalValue>* out, uint64_t* escapes) {
  out->clear();
  out->reserve(column.size());
  *escapes = 0;
  if (escape_limit == 0) return false;
  int previous_d = rule.kind == RuleKind::kFixedDecimals ? rule.digits : 0;
  for (const Analyzed& a : column) {
    out->push_back(Express(a, rule, previous_d));
    if (!out->back().escaped) {
      previous_d = out->back().d;
    } else if (++*escapes >= escape_limit) {
      return false;
    }
  }
  return true;
}

// The fewest escapes with which a plan of n values cannot cost less than
// `bound`: every escape costs kEscapeBits and every other value at least its
// length symbol, so such a rule cannot win and is abandoned there (the
// plans chosen are the same as without the limit, only found sooner).
uint64_t EscapeLimit(uint64_t n, uint64_t bound) {
  const uint64_t floor = n * kLengthSymbolBits;  // the cost with no escapes
  if (bound <= floor) return 0;
  const uint64_t per_escape = kEscapeBits - kLengthSymbolBits;
  return std::min(n, (bound - floor + per_escape - 1) / per_escape);
}

// Estimated bits of `values` with each predictor order (the writer's walk,
// all orders at once: they share one history).
std::array<uint64_t, DecimalPredictor::kMaxOrder + 1> CostPerOrder(
    const std::vector<DecimalValue>& values) {
  DecimalPredictor history(0);
  std::array<uint64_t, DecimalPredictor::kMaxOrder + 1> cost{};
  int previous_d = 0;
  for (const DecimalValue& v : values) {
    if (v.escaped) {
      for (uint64_t& c : cost) c += kEscapeBits;
      continue;
    }
    const auto predictions = history.PredictEveryOrder(v.d);
    const uint64_t exponent_bits = v.d != previous_d ? kExponentChangeBits : 0;
    for (size_t order = 0; order < cost.size(); ++order) {
      const uint64_t residual =
          static_cast<uint64_t>(v.k) - static_cast<uint64_t>(predictions[order]);
      cost[order] += std::bit_width(ZigZagEncode(static_cast<int64_t>(residual))) +
                     kLengthSymbolBits + exponent_bits;
    }
    previous_d = v.d;
    history.Push(v.k, v.d);
  }
  return cost;
}

// The kCandidatesPerRule largest distinct values of field(dec) in the column.
// Fields are digit counts of a float32's shortest decimal, within +-kFieldRange
// (decimals: -38..53; significant digits: 1..9), so presence flags replace a
// sort of the whole column.
constexpr int kFieldRange = 64;
template <typename Field>
std::vector<int> TopDigitCounts(const std::vector<Analyzed>& column, Field field) {
  std::array<bool, 2 * kFieldRange + 1> seen{};
  for (const Analyzed& a : column) {
    if (a.dec && a.dec->significant > 0) {
      seen[std::clamp(field(*a.dec), -kFieldRange, kFieldRange) + kFieldRange] = true;
    }
  }
  std::vector<int> counts;
  for (int i = 2 * kFieldRange; i >= 0 && counts.size() < kCandidatesPerRule; --i) {
    if (seen[i]) counts.push_back(i - kFieldRange);
  }
  return counts;
}

std::vector<Rule> CandidateRules(const std::vector<Analyzed>& column) {
  std::vector<Rule> rules;
  for (int d : TopDigitCounts(column, [](const ShortestDecimal& s) { return s.decimals; })) {
    if (d >= -kMaxDecimalExponent && d <= kMaxDecimalExponent) {
      rules.push_back({RuleKind::kFixedDecimals, d});
    }
  }
  for (int n : TopDigitCounts(column, [](const ShortestDecimal& s) { return s.significant; })) {
    rules.push_back({RuleKind::kSignificantDigits, n});
  }
  // A column of zeros only: any rule works.
  if (rules.empty()) rules.push_back({RuleKind::kFixedDecimals, 0});
  return rules;
}

}  // namespace

std::optional<DecimalPlan> PlanDecimalChannel(std::span<const float> column) {
  std::vector<Analyzed> analyzed;
  analyzed.reserve(column.size());
  for (float v : column) analyzed.push_back({v, ToShortestDecimal(v)});

  std::optional<DecimalPlan> best;
  std::vector<DecimalValue> values;
  for (const Rule& rule : CandidateRules(analyzed)) {
    // Without a plan yet, a rule that escapes every value has none to offer.
    const uint64_t limit = best ? EscapeLimit(column.size(), best->cost_bits) : column.size();
    uint64_t escapes = 0;
    if (!ApplyRule(analyzed, rule, limit, &values, &escapes)) continue;
    const auto costs = CostPerOrder(values);
    bool improved = false;
    for (int order = 0; order <= DecimalPredictor::kMaxOrder; ++order) {
      if (best && costs[order] >= best->cost_bits) continue;
      if (!best) best.emplace();
      best->order = order;
      best->cost_bits = costs[order];
      best->escapes = escapes;
      improved = true;
    }
    if (improved) std::swap(best->values, values);
  }
  return best;
}

}  // namespace motiondb::format
