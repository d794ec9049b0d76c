// KMP against a naive matcher on random strings over small alphabets (where
// borders and overlapping matches are frequent), plus the documented edge cases.
#include "engine/query/kmp.h"

#include <gtest/gtest.h>

#include <random>

namespace motiondb::query {
namespace {

std::vector<size_t> NaiveFindAll(const std::vector<Symbol>& text, const std::vector<Symbol>& pattern) {
  std::vector<size_t> starts;
  if (pattern.empty()) return starts;
  for (size_t i = 0; i + pattern.size() <= text.size(); ++i) {
    if (std::equal(pattern.begin(), pattern.end(), text.begin() + static_cast<std::ptrdiff_t>(i))) {
      starts.push_back(i);
    }
  }
  return starts;
}

std::vector<uint32_t> NaiveTable(const std::vector<Symbol>& p) {
  std::vector<uint32_t> table(p.size(), 0);
  for (size_t i = 0; i < p.size(); ++i) {
    for (size_t k = i; k > 0; --k) {  // longest proper border of p[0..i]
      if (std::equal(p.begin(), p.begin() + static_cast<std::ptrdiff_t>(k),
                     p.begin() + static_cast<std::ptrdiff_t>(i + 1 - k))) {
        table[i] = static_cast<uint32_t>(k);
        break;
      }
    }
  }
  return table;
}

std::vector<Symbol> RandomString(std::mt19937* rng, size_t length, uint32_t alphabet) {
  std::uniform_int_distribution<uint32_t> symbol(0, alphabet - 1);
  std::vector<Symbol> s(length);
  for (Symbol& x : s) x = symbol(*rng);
  return s;
}

TEST(KmpTest, TableMatchesNaiveBorders) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 500; ++trial) {
    const auto p = RandomString(&rng, 1 + trial % 20, 1 + trial % 3);
    EXPECT_EQ(KmpTable(p), NaiveTable(p));
  }
}

TEST(KmpTest, FindAllMatchesNaiveOnRandomStrings) {
  std::mt19937 rng(2);
  for (int trial = 0; trial < 3000; ++trial) {
    const uint32_t alphabet = 1 + trial % 4;
    const auto text = RandomString(&rng, trial % 60, alphabet);
    const auto pattern = RandomString(&rng, 1 + trial % 7, alphabet);
    EXPECT_EQ(KmpFindAll(text, pattern), NaiveFindAll(text, pattern)) << "trial " << trial;
  }
}

TEST(KmpTest, OverlappingAndPeriodicMatches) {
  const std::vector<Symbol> text{7, 7, 7, 7};
  EXPECT_EQ(KmpFindAll(text, std::vector<Symbol>{7, 7}), (std::vector<size_t>{0, 1, 2}));
  const std::vector<Symbol> walk{1, 2, 1, 2, 1, 2, 1};
  EXPECT_EQ(KmpFindAll(walk, std::vector<Symbol>{1, 2, 1}), (std::vector<size_t>{0, 2, 4}));
}

TEST(KmpTest, EmptyPatternOrShortTextMatchesNothing) {
  const std::vector<Symbol> text{1, 2, 3};
  EXPECT_TRUE(KmpFindAll(text, {}).empty());
  EXPECT_TRUE(KmpFindAll({}, std::vector<Symbol>{1}).empty());
  EXPECT_TRUE(KmpFindAll(std::vector<Symbol>{1}, std::vector<Symbol>{1, 1}).empty());
  EXPECT_EQ(KmpLongestPrefix(text, {}, {}).length, 0u);
}

TEST(KmpTest, MatcherStreamsTheSameOccurrences) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 500; ++trial) {
    const auto text = RandomString(&rng, 40, 2);
    const auto pattern = RandomString(&rng, 1 + trial % 5, 2);
    KmpMatcher matcher(pattern);
    std::vector<size_t> ends;
    for (size_t t = 0; t < text.size(); ++t) {
      if (matcher.Feed(text[t])) ends.push_back(t + 1 - pattern.size());
    }
    EXPECT_EQ(ends, NaiveFindAll(text, pattern));
    matcher.Reset();
    EXPECT_EQ(matcher.state(), 0u);
  }
}

TEST(KmpTest, LongestPrefixIsLongestAndLeftmost) {
  std::mt19937 rng(4);
  for (int trial = 0; trial < 2000; ++trial) {
    const uint32_t alphabet = 2 + trial % 3;
    const auto text = RandomString(&rng, trial % 50, alphabet);
    const auto pattern = RandomString(&rng, 1 + trial % 9, alphabet);
    const PrefixMatch got = KmpLongestPrefix(text, pattern, KmpTable(pattern));
    // Naive: the longest prefix with any occurrence, and its first one.
    PrefixMatch want;
    for (size_t len = pattern.size(); len > 0; --len) {
      const auto hits = NaiveFindAll(text, std::vector<Symbol>(pattern.begin(), pattern.begin() + static_cast<std::ptrdiff_t>(len)));
      if (!hits.empty()) {
        want = {len, hits.front()};
        break;
      }
    }
    EXPECT_EQ(got.length, want.length) << "trial " << trial;
    EXPECT_EQ(got.start, want.start) << "trial " << trial;
  }
}

TEST(KmpTest, LongestPrefixOccurrencesAreAllOfThem) {
  std::mt19937 rng(6);
  std::vector<size_t> starts;
  for (int trial = 0; trial < 2000; ++trial) {
    const uint32_t alphabet = 1 + trial % 4;
    const auto text = RandomString(&rng, trial % 50, alphabet);
    const auto pattern = RandomString(&rng, 1 + trial % 8, alphabet);
    const auto table = KmpTable(pattern);
    const size_t length = KmpLongestPrefixOccurrences(text, pattern, table, &starts);
    const PrefixMatch longest = KmpLongestPrefix(text, pattern, table);
    EXPECT_EQ(length, longest.length) << "trial " << trial;
    const std::vector<Symbol> prefix(pattern.begin(), pattern.begin() + static_cast<std::ptrdiff_t>(length));
    EXPECT_EQ(starts, NaiveFindAll(text, prefix)) << "trial " << trial;
    if (length > 0) {
      EXPECT_EQ(starts.front(), longest.start);
    }
  }
}

TEST(KmpTest, PrefixOfTableMatchesPrefixOfPattern) {
  // The table of a prefix is the prefix of the table: callers rely on it.
  std::mt19937 rng(5);
  const auto pattern = RandomString(&rng, 30, 2);
  const auto table = KmpTable(pattern);
  for (size_t len = 1; len <= pattern.size(); ++len) {
    const std::vector<Symbol> prefix(pattern.begin(), pattern.begin() + static_cast<std::ptrdiff_t>(len));
    EXPECT_EQ(KmpTable(prefix), std::vector<uint32_t>(table.begin(), table.begin() + static_cast<std::ptrdiff_t>(len)));
  }
}

TEST(KmpTest, LargeSymbolValuesAreOrdinarySymbols) {
  const std::vector<Symbol> text{0xFFFFFFFFu, 0u, 0xFFFFFFFFu, 0u};
  EXPECT_EQ(KmpFindAll(text, std::vector<Symbol>{0xFFFFFFFFu, 0u}), (std::vector<size_t>{0, 2}));
}

}  // namespace
}  // namespace motiondb::query
