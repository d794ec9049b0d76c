#include "engine/query/soft_alignment.h"

#include <algorithm>
#include <cmath>

namespace motiondb::query {

PatternAffinity::PatternAffinity(const pattern::PatternLibrary& library, float diameter,
                                 std::span<const Symbol> query_symbols)
    : library_(library),
      inverse_squared_diameter_(1.0f / (diameter * diameter)),
      query_(query_symbols.begin(), query_symbols.end()) {
  std::vector<Symbol> distinct = query_;
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  distinct_of_.resize(query_.size());
  for (size_t i = 0; i < query_.size(); ++i) {
    distinct_of_[i] = static_cast<uint32_t>(
        std::lower_bound(distinct.begin(), distinct.end(), query_[i]) - distinct.begin());
  }
  cache_.assign(distinct.size(), std::vector<float>(library.size(), -1.0f));
}

float PatternAffinity::Of(size_t q, Symbol stored) {
  const Symbol p = query_[q];
  if (p >= library_.size() || stored >= library_.size()) return 0.0f;
  float& slot = cache_[distinct_of_[q]][stored];
  if (slot < 0.0f) {
    const float d2 = (library_.pattern(p).representative - library_.pattern(stored).representative)
                         .squaredNorm();
    slot = std::exp(-d2 * inverse_squared_diameter_);
  }
  return slot;
}

SoftAligner::SoftAligner(PatternListView query) {
  weight_.resize(query.size());
  for (size_t i = 0; i < query.size(); ++i) {
    weight_[i] = static_cast<float>(std::max<uint32_t>(query.ranges[i].size(), 1));
    total_weight_ += weight_[i];
  }
}

float SoftAligner::Score(PatternListView stored, PatternAffinity& affinity) {
  const size_t m = weight_.size(), n = stored.size();
  if (m == 0 || n == 0) return 0.0f;
  // row_[j]: the best weighted sum over query symbols 0..i with symbol i at a
  // stored position <= j (a prefix maximum, so the next row may reuse any
  // earlier or equal position).
  row_.assign(n, 0.0f);
  for (size_t i = 0; i < m; ++i) {
    float previous_best = 0.0f;  // row_[j - 1] of the previous query row, as a prefix max
    float running = 0.0f;
    for (size_t j = 0; j < n; ++j) {
      previous_best = std::max(previous_best, row_[j]);
      const float here = previous_best + weight_[i] * affinity.Of(i, stored.symbols[j]);
      running = std::max(running, here);
      row_[j] = running;
    }
  }
  return std::clamp(row_[n - 1] / total_weight_, 0.0f, 1.0f);
}

}  // namespace motiondb::query
