#include "engine/query/kmp.h"

namespace motiondb::query {

std::vector<uint32_t> KmpTable(std::span<const Symbol> pattern) {
  std::vector<uint32_t> table(pattern.size(), 0);
  // Classic construction: `border` is the longest proper border of
  // pattern[0..i-1]; extend it by pattern[i] or fall back along the border chain.
  size_t border = 0;
  for (size_t i = 1; i < pattern.size(); ++i) {
    while (border > 0 && pattern[i] != pattern[border]) border = table[border - 1];
    if (pattern[i] == pattern[border]) ++border;
    table[i] = static_cast<uint32_t>(border);
  }
  return table;
}

KmpMatcher::KmpMatcher(std::span<const Symbol> pattern)
    : pattern_(pattern.begin(), pattern.end()), table_(KmpTable(pattern)) {}

bool KmpMatcher::Feed(Symbol s) {
  if (pattern_.empty()) return false;
  state_ = KmpStep(pattern_, table_, state_, s);
  return state_ == pattern_.size();
}

std::vector<size_t> KmpFindAll(std::span<const Symbol> text, std::span<const Symbol> pattern) {
  std::vector<size_t> starts;
  const std::vector<uint32_t> table = KmpTable(pattern);
  KmpFindAll(text, pattern, table, &starts);
  return starts;
}

void KmpFindAll(std::span<const Symbol> text, std::span<const Symbol> pattern,
                std::span<const uint32_t> table, std::vector<size_t>* out) {
  if (pattern.empty() || pattern.size() > text.size()) return;
  size_t state = 0;
  for (size_t t = 0; t < text.size(); ++t) {
    state = KmpStep(pattern, table, state, text[t]);
    if (state == pattern.size()) out->push_back(t + 1 - pattern.size());
  }
}

PrefixMatch KmpLongestPrefix(std::span<const Symbol> text, std::span<const Symbol> pattern,
                             std::span<const uint32_t> table) {
  PrefixMatch best;
  if (pattern.empty()) return best;
  // The state after each text symbol is the longest prefix ending there, so the
  // maximum state over the scan is the longest prefix occurring anywhere; the
  // first time it is reached is its leftmost occurrence.
  size_t state = 0;
  for (size_t t = 0; t < text.size(); ++t) {
    state = KmpStep(pattern, table, state, text[t]);
    if (state > best.length) {
      best.length = state;
      best.start = t + 1 - state;
      if (state == pattern.size()) break;
    }
  }
  return best;
}

size_t KmpLongestPrefixOccurrences(std::span<const Symbol> text, std::span<const Symbol> pattern,
                                   std::span<const uint32_t> table, std::vector<size_t>* starts) {
  starts->clear();
  if (pattern.empty()) return 0;
  size_t best = 0;
  size_t state = 0;
  for (size_t t = 0; t < text.size(); ++t) {
    state = KmpStep(pattern, table, state, text[t]);
    if (state < best || state == 0) continue;
    if (state > best) {
      best = state;
      starts->clear();
    }
    starts->push_back(t + 1 - state);
  }
  return best;
}

}  // namespace motiondb::query
