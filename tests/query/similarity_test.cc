// Pattern-list similarity: the cases engine/query/README.md promises (repeats,
// partial matches, empty strings, soft classes), the matching range, and the
// score against a naive implementation of the definition on random strings.
#include "engine/query/similarity.h"

#include <gtest/gtest.h>

#include <random>

namespace motiondb::query {
namespace {

// A pattern list with owned storage; segment i covers `frames[i]` frames,
// consecutive from frame `first`.
struct List {
  std::vector<Symbol> symbols;
  std::vector<FrameRange> ranges;
  PatternListView view() const { return {symbols, ranges}; }
};
List MakeList(std::vector<Symbol> symbols, std::vector<uint32_t> frames = {}, uint32_t first = 0) {
  List l;
  l.symbols = std::move(symbols);
  uint32_t at = first;
  for (size_t i = 0; i < l.symbols.size(); ++i) {
    const uint32_t len = frames.empty() ? 10 : frames[i];
    l.ranges.push_back({at, at + len});
    at += len;
  }
  return l;
}

SimilarityResult Sim(const List& q, const List& s, const SimilarityOptions& o = {}) {
  return PatternSimilarity(q.view(), s.view(), o);
}

TEST(SimilarityTest, IdenticalStringsScoreOneOverTheirWholeRange) {
  const List a = MakeList({4, 8, 15, 16, 23, 42});
  const SimilarityResult r = Sim(a, a);
  EXPECT_FLOAT_EQ(r.score, 1.0f);
  EXPECT_EQ(r.symbol_begin, 0u);
  EXPECT_EQ(r.symbol_end, 6u);
  EXPECT_EQ(r.range, (FrameRange{0, 60}));
}

TEST(SimilarityTest, UnrelatedStringsScoreZero) {
  const SimilarityResult r = Sim(MakeList({1, 2, 3}), MakeList({4, 5, 6, 7}));
  EXPECT_EQ(r.score, 0.0f);
  EXPECT_TRUE(r.range.empty());
}

TEST(SimilarityTest, EmptyStringsScoreZero) {
  const List empty;
  const List some = MakeList({1, 2});
  EXPECT_EQ(Sim(empty, some).score, 0.0f);
  EXPECT_EQ(Sim(some, empty).score, 0.0f);
  EXPECT_EQ(Sim(empty, empty).score, 0.0f);
}

TEST(SimilarityTest, QueryInsideALongerCaptureScoresOneAtItsPlace) {
  const List query = MakeList({7, 8, 9});
  const List stored = MakeList({1, 2, 3, 7, 8, 9, 4, 5}, {}, 100);
  const SimilarityResult r = Sim(query, stored);
  EXPECT_FLOAT_EQ(r.score, 1.0f);
  EXPECT_EQ(r.symbol_begin, 3u);
  EXPECT_EQ(r.symbol_end, 6u);
  EXPECT_EQ(r.range, (FrameRange{130, 160}));
}

TEST(SimilarityTest, OneCycleAgainstALongWalkScoresOne) {
  EXPECT_FLOAT_EQ(Sim(MakeList({1, 2}), MakeList({1, 2, 1, 2, 1, 2, 1, 2})).score, 1.0f);
}

TEST(SimilarityTest, ManyCyclesAgainstOneStoredCycleScoreHighButLess) {
  // Every frame is covered, but the B->A transitions are not evidenced: with
  // equal segment lengths 3 of the 5 transitions match, so 0.5·(1 + 3/5).
  const SimilarityResult r = Sim(MakeList({1, 2, 1, 2, 1, 2}), MakeList({1, 2}));
  EXPECT_FLOAT_EQ(r.coverage, 1.0f);
  EXPECT_FLOAT_EQ(r.order, 0.6f);
  EXPECT_FLOAT_EQ(r.score, 0.8f);
  EXPECT_FLOAT_EQ(MutualSimilarity(MakeList({1, 2, 1, 2, 1, 2}).view(), MakeList({1, 2}).view()), 0.8f);
}

TEST(SimilarityTest, ContiguousBeatsScattered) {
  const List query = MakeList({1, 2, 3, 4});
  const SimilarityResult contiguous = Sim(query, MakeList({9, 1, 2, 3, 4, 9}));
  const SimilarityResult scattered = Sim(query, MakeList({4, 9, 3, 9, 2, 9, 1}));
  EXPECT_FLOAT_EQ(contiguous.score, 1.0f);
  EXPECT_FLOAT_EQ(scattered.coverage, 1.0f);
  EXPECT_FLOAT_EQ(scattered.order, 0.0f);
  EXPECT_FLOAT_EQ(scattered.score, 0.5f);
}

TEST(SimilarityTest, OneWrongSymbolInALongQueryCostsLittle) {
  std::vector<Symbol> symbols(30);
  for (size_t i = 0; i < symbols.size(); ++i) symbols[i] = static_cast<Symbol>(i);
  const List stored = MakeList(symbols);
  symbols[15] = 999;  // a segment mapped to another pattern
  const SimilarityResult r = Sim(MakeList(symbols), stored);
  EXPECT_GT(r.score, 0.9f);
  EXPECT_LT(r.score, 1.0f);
  // The two halves chain across the wrong symbol: the range is the whole take.
  EXPECT_EQ(r.symbol_begin, 0u);
  EXPECT_EQ(r.symbol_end, 30u);
}

TEST(SimilarityTest, LongSegmentsWeighMoreThanShortOnes) {
  const List stored = MakeList({1, 2});
  const float long_matched = Sim(MakeList({1, 7}, {90, 10}), stored).score;
  const float short_matched = Sim(MakeList({1, 7}, {10, 90}), stored).score;
  EXPECT_GT(long_matched, short_matched);
  EXPECT_FLOAT_EQ(Sim(MakeList({1, 7}, {90, 10}), stored).coverage, 0.9f);
}

TEST(SimilarityTest, RangeIsTheHeaviestChainNotTheFirstOccurrence) {
  // The first "1 2" stands alone; the second is followed (after the query's one
  // unmatched symbol) by "3 4": that chain is the match.
  const List query = MakeList({1, 2, 50, 3, 4});
  const List stored = MakeList({1, 2, 9, 9, 9, 1, 2, 3, 4});
  const SimilarityResult r = Sim(query, stored);
  EXPECT_EQ(r.symbol_begin, 5u);
  EXPECT_EQ(r.symbol_end, 9u);
  EXPECT_EQ(r.range, (FrameRange{50, 90}));
}

TEST(SimilarityTest, ChainsDoNotJumpBackwardsOrFarAhead) {
  const List query = MakeList({1, 2, 3, 4});
  // "3 4" before "1 2", and far after it: two separate chains of equal weight,
  // the earliest wins.
  const SimilarityResult r = Sim(query, MakeList({3, 4, 9, 1, 2, 9, 9, 9, 9, 3, 4}));
  EXPECT_EQ(r.symbol_begin, 0u);
  EXPECT_EQ(r.symbol_end, 2u);
}

TEST(SimilarityTest, SymbolClassesMakeNearPatternsEqual) {
  SimilarityOptions soft;
  soft.symbol_class = [](Symbol s) { return s >= 10 && s < 20 ? Symbol{10} : s; };
  const List query = MakeList({11, 2, 13});
  const List stored = MakeList({12, 2, 19});
  // Exact ids: only the middle symbol matches, with no transition.
  EXPECT_FLOAT_EQ(Sim(query, stored).score, 0.5f * (1.0f / 3.0f));
  EXPECT_FLOAT_EQ(Sim(query, stored, soft).score, 1.0f);
}

TEST(SimilarityTest, MalformedRangesWeighOneFrame) {
  List q;
  q.symbols = {1, 2};
  q.ranges = {{5, 5}, {9, 3}};  // empty and inverted
  const List stored = MakeList({1, 3});
  const SimilarityResult r = Sim(q, stored);
  EXPECT_FLOAT_EQ(r.coverage, 0.5f);
  EXPECT_FALSE(r.range.empty());
}

TEST(SimilarityTest, ScorerIsReusableAcrossStoredStrings) {
  const List query = MakeList({1, 2, 3});
  QueryScorer scorer(query.view());
  const List a = MakeList({1, 2, 3});
  const List b = MakeList({5, 6});
  const List c = MakeList({3, 1, 2});
  for (int round = 0; round < 2; ++round) {
    EXPECT_FLOAT_EQ(scorer.Score(a.view()).score, Sim(query, a).score);
    EXPECT_FLOAT_EQ(scorer.Score(b.view()).score, Sim(query, b).score);
    EXPECT_FLOAT_EQ(scorer.Score(c.view()).score, Sim(query, c).score);
  }
}

// The definition, written naively: greedy longest pieces found by brute force.
std::pair<float, float> NaiveCoverageOrder(const List& q, const List& s) {
  const size_t m = q.symbols.size();
  std::vector<float> w(m);
  for (size_t i = 0; i < m; ++i) w[i] = std::max<float>(1.0f, static_cast<float>(q.ranges[i].size()));
  auto occurs = [&](size_t i, size_t len) {
    for (size_t j = 0; j + len <= s.symbols.size(); ++j) {
      if (std::equal(q.symbols.begin() + static_cast<std::ptrdiff_t>(i),
                     q.symbols.begin() + static_cast<std::ptrdiff_t>(i + len),
                     s.symbols.begin() + static_cast<std::ptrdiff_t>(j))) {
        return true;
      }
    }
    return false;
  };
  float total = 0, covered = 0, trans_total = 0, trans = 0;
  for (size_t i = 0; i < m; ++i) total += w[i];
  for (size_t i = 1; i < m; ++i) trans_total += w[i - 1] + w[i];
  for (size_t i = 0; i < m;) {
    size_t len = 0;
    while (i + len < m && occurs(i, len + 1)) ++len;
    if (len == 0) {
      ++i;
      continue;
    }
    for (size_t k = i; k < i + len; ++k) covered += w[k];
    for (size_t k = i + 1; k < i + len; ++k) trans += w[k - 1] + w[k];
    i += len;
  }
  const float coverage = covered / total;
  return {coverage, trans_total > 0 ? trans / trans_total : coverage};
}

TEST(SimilarityTest, MatchesTheNaiveDefinitionOnRandomStrings) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 2000; ++trial) {
    const uint32_t alphabet = 2 + trial % 5;
    std::uniform_int_distribution<uint32_t> symbol(0, alphabet - 1);
    std::uniform_int_distribution<uint32_t> frames(1, 40);
    std::vector<Symbol> qs(1 + trial % 12), ss(trial % 40);
    std::vector<uint32_t> qf(qs.size());
    for (auto& x : qs) x = symbol(rng);
    for (auto& x : ss) x = symbol(rng);
    for (auto& f : qf) f = frames(rng);
    const List q = MakeList(qs, qf);
    const List s = MakeList(ss);
    const SimilarityResult r = Sim(q, s);
    if (ss.empty()) {
      EXPECT_EQ(r.score, 0.0f);
      continue;
    }
    const auto [coverage, order] = NaiveCoverageOrder(q, s);
    EXPECT_NEAR(r.coverage, coverage, 1e-5f) << "trial " << trial;
    EXPECT_NEAR(r.order, order, 1e-5f) << "trial " << trial;
    EXPECT_GE(r.score, 0.0f);
    EXPECT_LE(r.score, 1.0f);
    if (r.score > 0) {
      ASSERT_LT(r.symbol_begin, r.symbol_end);
      ASSERT_LE(r.symbol_end, ss.size());
      EXPECT_EQ(r.range.begin, s.ranges[r.symbol_begin].begin);
      EXPECT_EQ(r.range.end, s.ranges[r.symbol_end - 1].end);
    }
  }
}

}  // namespace
}  // namespace motiondb::query
