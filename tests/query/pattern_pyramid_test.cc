// PyramidOf / PyramidSimilarity: a pattern list's course through its
// patterns' representatives (engine/query/pattern_pyramid.h).
#include "engine/query/pattern_pyramid.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/query/pattern_library_util.h"

namespace motiondb::query {
namespace {

// Patterns at (0, 0), (1, 0) and (0, 2).
pattern::PatternLibrary Library() { return testing_util::LibraryOf({{0.0f, 0.0f}, {1.0f, 0.0f}, {0.0f, 2.0f}}); }

struct List {
  std::vector<Symbol> symbols;
  std::vector<FrameRange> ranges;
  PatternListView view() const { return {symbols, ranges}; }
};

TEST(PatternPyramid, IsTheFrameWeightedMeanOfTheWholeAndOfEachHalf) {
  const pattern::PatternLibrary lib = Library();
  // 30 frames of pattern 0, then 10 of pattern 1: the halves split at frame 20.
  const List l{{0, 1}, {{0, 30}, {30, 40}}};
  const std::vector<float> p = PyramidOf(l.view(), lib);
  ASSERT_EQ(p.size(), size_t(kPyramidParts * 2));
  EXPECT_FLOAT_EQ(p[0], 0.25f);  // whole: (30 * 0 + 10 * 1) / 40
  EXPECT_FLOAT_EQ(p[2], 0.0f);   // first half: pattern 0 alone
  EXPECT_FLOAT_EQ(p[4], 0.5f);   // second half: 10 frames of each
  // Within frames 30-40 only pattern 1 is left.
  const std::vector<float> w = PyramidOf(l.view(), lib, {30, 40});
  EXPECT_FLOAT_EQ(w[0], 1.0f);
  EXPECT_FLOAT_EQ(w[2], 1.0f);
}

TEST(PatternPyramid, SimilarityIsAGaussianOfTheMeanSquaredPartDistance) {
  const pattern::PatternLibrary lib = Library();
  const List a{{0}, {{0, 10}}}, b{{1}, {{0, 10}}}, c{{0, 1}, {{0, 10}, {10, 20}}};
  const std::vector<float> pa = PyramidOf(a.view(), lib), pb = PyramidOf(b.view(), lib);
  EXPECT_FLOAT_EQ(PyramidSimilarity(pa, pa, 1.0f), 1.0f);
  // Every part 1 apart: exp(-1) at a diameter of 1, exp(-1/4) at 2.
  EXPECT_NEAR(PyramidSimilarity(pa, pb, 1.0f), std::exp(-1.0f), 1e-6f);
  EXPECT_NEAR(PyramidSimilarity(pa, pb, 2.0f), std::exp(-0.25f), 1e-6f);
  // The same patterns in the other order differ in their halves, not the whole.
  const List d{{1, 0}, {{0, 10}, {10, 20}}};
  const float reordered = PyramidSimilarity(PyramidOf(c.view(), lib), PyramidOf(d.view(), lib), 1.0f);
  EXPECT_NEAR(reordered, std::exp(-2.0f / 3), 1e-6f);
}

TEST(PatternPyramid, EmptyOrForeignListsHaveNoPyramid) {
  const pattern::PatternLibrary lib = Library();
  EXPECT_TRUE(PyramidOf(List{}.view(), lib).empty());
  EXPECT_TRUE(PyramidOf(List{{7}, {{0, 10}}}.view(), lib).empty());    // not a pattern of the library
  EXPECT_TRUE(PyramidOf(List{{0}, {{0, 10}}}.view(), lib, {20, 30}).empty());  // no frame inside
  const std::vector<float> p = PyramidOf(List{{0}, {{0, 10}}}.view(), lib);
  EXPECT_EQ(PyramidSimilarity(p, {}, 1.0f), 0.0f);
  // One frame: both halves take the whole's mean.
  const std::vector<float> one = PyramidOf(List{{2}, {{5, 6}}}.view(), lib);
  EXPECT_FLOAT_EQ(one[3], 2.0f);
  EXPECT_FLOAT_EQ(one[5], 2.0f);
}

}  // namespace
}  // namespace motiondb::query
