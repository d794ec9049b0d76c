#include "engine/query/soft_alignment.h"

#include <algorithm>
#include <cmath>

namespace motiondb::query {

namespace {

// The distinct symbols of `query`, ascending, and each position's index among them.
std::vector<Symbol> Distinct(std::span<const Symbol> query, std::vector<uint32_t>* distinct_of) {
  std::vector<Symbol> distinct(query.begin(), query.end());
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  distinct_of->resize(query.size());
  for (size_t i = 0; i < query.size(); ++i)
    (*distinct_of)[i] =
        static_cast<uint32_t>(std::lower_bound(distinct.begin(), distinct.end(), query[i]) - distinct.begin());
  return distinct;
}

std::vector<std::pair<Symbol, float>> Search(const pattern::PatternLibrary& library, float diameter, Symbol p) {
  std::vector<std::pair<Symbol, float>> near;
  if (p >= library.size()) return near;  // not a pattern of this library: no neighbours
  const float inverse_squared_diameter = 1.0f / (diameter * diameter);
  for (const auto& [id, d2] : library.Within(library.pattern(p).representative, kNeighbourDiameters * diameter))
    near.push_back({id, std::exp(-d2 * inverse_squared_diameter)});
  return near;
}

}  // namespace

Neighbourhoods::Neighbourhoods(std::shared_ptr<const pattern::PatternLibrary> library, float diameter)
    : library_(std::move(library)), diameter_(diameter), found_(library_->size()) {}

std::span<const std::pair<Symbol, float>> Neighbourhoods::Of(Symbol p) const {
  if (p >= found_.size()) return {};
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (found_[p]) return *found_[p];
  }
  // Searched outside the lock; two threads may both search, the first stays.
  auto list = std::make_unique<const List>(Search(*library_, diameter_, p));
  std::lock_guard<std::mutex> lock(mutex_);
  if (!found_[p]) found_[p] = std::move(list);
  return *found_[p];
}

PatternAffinity::PatternAffinity(const Neighbourhoods& neighbourhoods, std::span<const Symbol> query_symbols) {
  const std::vector<Symbol> distinct = Distinct(query_symbols, &distinct_of_);
  near_.resize(distinct.size());
  for (size_t d = 0; d < distinct.size(); ++d) {
    const auto near = neighbourhoods.Of(distinct[d]);
    near_[d].assign(near.begin(), near.end());
  }
  Tabulate(neighbourhoods.library_size());
}

PatternAffinity::PatternAffinity(const pattern::PatternLibrary& library, float diameter,
                                 std::span<const Symbol> query_symbols) {
  const std::vector<Symbol> distinct = Distinct(query_symbols, &distinct_of_);
  near_.resize(distinct.size());
  for (size_t d = 0; d < distinct.size(); ++d) near_[d] = Search(library, diameter, distinct[d]);
  Tabulate(library.size());
}

void PatternAffinity::Tabulate(uint32_t library_size) {
  column_of_.assign(library_size, kNoColumn);
  for (const auto& near : near_) {
    for (const auto& [id, a] : near) {
      if (column_of_[id] == kNoColumn) column_of_[id] = static_cast<uint32_t>(columns_++);
    }
  }
  table_.assign(near_.size() * columns_, 0.0f);
  for (size_t d = 0; d < near_.size(); ++d) {
    for (const auto& [id, a] : near_[d]) table_[d * columns_ + column_of_[id]] = a;
  }
}

float PatternAffinity::Of(size_t q, Symbol stored) const {
  if (stored >= column_of_.size() || column_of_[stored] == kNoColumn) return 0.0f;
  return table_[distinct_of_[q] * columns_ + column_of_[stored]];
}

std::vector<std::pair<Symbol, float>> PatternAffinity::Neighbourhood() const {
  std::vector<std::pair<Symbol, float>> all;
  for (const auto& near : near_) all.insert(all.end(), near.begin(), near.end());
  // Ascending id, and for each id its best affinity first.
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first < b.first : a.second > b.second;
  });
  all.erase(std::unique(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.first == b.first; }),
            all.end());
  return all;
}

SoftAligner::SoftAligner(PatternListView query) {
  weight_.resize(query.size());
  for (size_t i = 0; i < query.size(); ++i) {
    weight_[i] = static_cast<float>(std::max<uint32_t>(query.ranges[i].size(), 1));
    total_weight_ += weight_[i];
  }
}

float SoftAligner::Score(PatternListView stored, const PatternAffinity& affinity) {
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

float SoftAligner::ScoreReverse(PatternListView stored, const PatternAffinity& affinity) {
  const size_t m = stored.size(), n = weight_.size();
  if (m == 0 || n == 0) return 0.0f;
  // As Score with the strings' roles swapped: rows are stored symbols, the
  // query's positions are assigned to them.
  row_.assign(n, 0.0f);
  float total = 0.0f;
  for (size_t i = 0; i < m; ++i) {
    const float w = static_cast<float>(std::max<uint32_t>(stored.ranges[i].size(), 1));
    total += w;
    float previous_best = 0.0f, running = 0.0f;
    for (size_t j = 0; j < n; ++j) {
      previous_best = std::max(previous_best, row_[j]);
      running = std::max(running, previous_best + w * affinity.Of(j, stored.symbols[i]));
      row_[j] = running;
    }
  }
  return std::clamp(row_[n - 1] / total, 0.0f, 1.0f);
}

}  // namespace motiondb::query
