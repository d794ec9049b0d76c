// SoftAligner / PatternAffinity: graded similarity through the distances of
// pattern representatives (engine/query/soft_alignment.h).
#include "engine/query/soft_alignment.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/query/pattern_library_util.h"

namespace motiondb::query {
namespace {

// Patterns 0 and 1 are near (0.1 apart), 2 is far from both; diameter 1.
pattern::PatternLibrary Library() { return testing_util::LibraryOf({{0.0f, 0.0f}, {0.1f, 0.0f}, {5.0f, 5.0f}}); }

struct List {
  std::vector<Symbol> symbols;
  std::vector<FrameRange> ranges;
  List(std::vector<Symbol> s, uint32_t frames_each = 10) : symbols(std::move(s)) {
    for (size_t i = 0; i < symbols.size(); ++i)
      ranges.push_back({uint32_t(i) * frames_each, uint32_t(i + 1) * frames_each});
  }
  PatternListView view() const { return {symbols, ranges}; }
};

float Score(const List& q, const List& s) {
  const pattern::PatternLibrary lib = Library();
  PatternAffinity affinity(lib, 1.0f, q.symbols);
  return SoftAligner(q.view()).Score(s.view(), affinity);
}

TEST(PatternAffinity, IsAGaussianOfTheRepresentativeDistanceWithinTwoDiameters) {
  const pattern::PatternLibrary lib = Library();
  const std::vector<Symbol> q = {0, 2, 9};
  const PatternAffinity a(lib, 1.0f, q);
  EXPECT_FLOAT_EQ(a.Of(0, 0), 1.0f);
  EXPECT_NEAR(a.Of(0, 1), std::exp(-0.01f), 1e-6f);
  EXPECT_EQ(a.Of(1, 0), 0.0f);  // 7.1 apart: beyond two diameters
  EXPECT_EQ(a.Of(0, 7), 0.0f);  // not in the library
  EXPECT_EQ(a.Of(2, 0), 0.0f);  // the query symbol is not in the library
  // The merged neighbourhood: 0 and 1 (near 0), 2 (itself), best affinity each.
  const auto all = a.Neighbourhood();
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0], (std::pair<Symbol, float>{0, 1.0f}));
  EXPECT_EQ(all[1].first, 1u);
  EXPECT_EQ(all[2], (std::pair<Symbol, float>{2, 1.0f}));
}

TEST(SoftAligner, ContainedQueryScoresOneAndUnrelatedZero) {
  EXPECT_FLOAT_EQ(Score(List({0, 2}), List({2, 0, 2, 1})), 1.0f);
  EXPECT_EQ(Score(List({0, 0}), List({2, 2})), 0.0f);
}

TEST(SoftAligner, NearPatternsCountAlmostFully) {
  // Exact symbols differ (KMP would score 0), the representatives are 0.1 apart.
  EXPECT_NEAR(Score(List({0, 0}), List({1, 1})), std::exp(-0.01f), 1e-5f);
}

TEST(SoftAligner, KeepsTheQueryOrder) {
  // "0 then 2" against "2 then 0": only one of the two can be matched in order.
  EXPECT_NEAR(Score(List({0, 2}), List({2, 0})), 0.5f, 1e-5f);
}

TEST(SoftAligner, WeighsSymbolsByTheirFrames) {
  List q({0, 2});
  q.ranges = {{0, 30}, {30, 40}};  // 30 frames of pattern 0, 10 of pattern 2
  EXPECT_NEAR(Score(q, List({0})), 0.75f, 1e-5f);
  EXPECT_NEAR(Score(q, List({2})), 0.25f, 1e-5f);
}

TEST(SoftAligner, EmptyStringsScoreZero) {
  EXPECT_EQ(Score(List({}), List({0})), 0.0f);
  EXPECT_EQ(Score(List({0}), List({})), 0.0f);
}

// The reverse score is the forward score with the strings' roles swapped.
float Reverse(const List& q, const List& s) {
  const pattern::PatternLibrary lib = Library();
  PatternAffinity affinity(lib, 1.0f, q.symbols);
  return SoftAligner(q.view()).ScoreReverse(s.view(), affinity);
}

TEST(SoftAligner, ScoreReverseIsTheScoreOfTheStoredInTheQuery) {
  List q({0, 2});
  q.ranges = {{0, 30}, {30, 40}};
  for (const List& s : {List({0}), List({2, 0, 2, 1}), List({1, 1}), List({2, 0}), List({2, 2})})
    EXPECT_NEAR(Reverse(q, s), Score(s, q), 1e-5f);
  // A stored take holding the query among much else: 1 forwards, not back.
  EXPECT_FLOAT_EQ(Score(List({0}), List({2, 0, 2})), 1.0f);
  EXPECT_NEAR(Reverse(List({0}), List({2, 0, 2})), 1.0f / 3, 1e-5f);
  EXPECT_EQ(Reverse(List({}), List({0})), 0.0f);
  EXPECT_EQ(Reverse(List({0}), List({})), 0.0f);
}

}  // namespace
}  // namespace motiondb::query

namespace motiondb::query {
namespace {

TEST(Neighbourhoods, FoundOnceGiveTheAffinitiesOfASearch) {
  auto lib = std::make_shared<const pattern::PatternLibrary>(Library());
  const Neighbourhoods near(lib, 1.0f);
  const std::vector<Symbol> q = {0, 2, 9, 0};
  const PatternAffinity searched(*lib, 1.0f, q), cached(near, q);
  for (size_t i = 0; i < q.size(); ++i)
    for (Symbol s = 0; s < 4; ++s) EXPECT_EQ(cached.Of(i, s), searched.Of(i, s)) << i << " " << s;
  EXPECT_EQ(cached.Neighbourhood(), searched.Neighbourhood());
  // The same span on every call: found once, kept.
  EXPECT_EQ(near.Of(0).data(), near.Of(0).data());
  EXPECT_EQ(near.Of(0).size(), 2u);
  EXPECT_TRUE(near.Of(9).empty());  // not a pattern of the library
}

}  // namespace
}  // namespace motiondb::query
