// The encoder's side of the decimal model: how to write one channel's values as
// (k, d) pairs, and what it would cost (internal to the frame codec).
//
// A capture exporter prints either a fixed number of decimals ("%.4f": d is
// the same for every value) or a fixed number of significant digits ("%g":
// d = digits - 1 - floor(log10|v|), so d changes only where |v| crosses a power
// of ten). PlanDecimalChannel tries both kinds of rule, with the few digit
// counts the channel's own values suggest, and each predictor order, and keeps
// the cheapest. Values a rule cannot express exactly (NaN, -0.0, a stray value
// with more digits) become escapes; each (k, d) is verified with the decoder's
// DecimalToFloat, so a plan is lossless whatever the rule.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace motiondb::format {

struct DecimalValue {
  int64_t k = 0;
  int8_t d = 0;
  bool escaped = false;
};

struct DecimalPlan {
  std::vector<DecimalValue> values;  // one per frame
  int order = 2;                     // DecimalPredictor order
  uint64_t cost_bits = 0;            // estimated stored size after zstd
  uint64_t escapes = 0;
};

// The cheapest plan for `column`, or nullopt when every value would escape.
std::optional<DecimalPlan> PlanDecimalChannel(std::span<const float> column);

}  // namespace motiondb::format
