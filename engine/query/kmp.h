// Knuth-Morris-Pratt matching over pattern-id strings (docs/design.md#queries).
//
// A pattern list is a string of uint32 pattern ids; queries compare such strings
// exactly, symbol by symbol, with KMP (Knuth, Morris & Pratt 1977): a failure
// table built once per pattern lets one left-to-right pass over the text find
// every occurrence in O(|text| + |pattern|), never re-reading a text symbol.
//
// The pieces, from low to high level:
//   KmpTable      the failure function of a pattern;
//   KmpStep       one transition of the matcher (pure; state = matched length);
//   KmpMatcher    an object that owns a pattern and its table and is fed a text
//                 one symbol at a time (for scans that cannot hold the text);
//   KmpFindAll    every (overlapping) occurrence of a pattern in a text;
//   KmpLongestPrefix(Occurrences)  the longest prefix of a pattern found
//                 anywhere in a text (and where), the primitive the similarity
//                 measure (similarity.h) is made of.
//
// Conventions: an empty pattern matches nothing (no |text|+1 meaningless hits).
// Functions taking a (pattern, table) pair REQUIRE table == KmpTable(pattern)
// or a prefix of it: the table of a prefix of P is the prefix of P's table, which
// is what lets a caller match any prefix of a pattern without rebuilding.
// Nothing here allocates except KmpTable, KmpFindAll and KmpMatcher's
// constructor. All functions are pure; distinct objects may be used from
// distinct threads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace motiondb::query {

using Symbol = uint32_t;

// table[i] = length of the longest proper prefix of pattern[0..i] that is also a
// suffix of it (the "next" function of the paper, shifted by one). Empty for an
// empty pattern.
std::vector<uint32_t> KmpTable(std::span<const Symbol> pattern);

// One step of the matcher: `state` is the length of the longest prefix of
// `pattern` that is a suffix of the text read so far (0 <= state <= size);
// returns the state after reading `s`. A returned state == pattern.size() means an
// occurrence ends at `s`; the next step continues with overlapping matches.
// REQUIRES: !pattern.empty(), table as described above.
inline size_t KmpStep(std::span<const Symbol> pattern, std::span<const uint32_t> table,
                      size_t state, Symbol s) {
  if (state == pattern.size()) state = table[state - 1];
  while (state > 0 && pattern[state] != s) state = table[state - 1];
  if (pattern[state] == s) ++state;
  return state;
}

// Streams a text through a fixed pattern. Owns copies of the pattern and its
// table, so the caller's buffers may go away.
class KmpMatcher {
 public:
  explicit KmpMatcher(std::span<const Symbol> pattern);

  size_t pattern_size() const { return pattern_.size(); }
  // The current state: how many pattern symbols the end of the text matches.
  size_t state() const { return state_; }
  // Reads one text symbol; returns true when an occurrence ends at it.
  bool Feed(Symbol s);
  // Forgets the text read so far.
  void Reset() { state_ = 0; }

 private:
  std::vector<Symbol> pattern_;
  std::vector<uint32_t> table_;
  size_t state_ = 0;
};

// Start positions of every occurrence of `pattern` in `text`, ascending,
// overlapping ones included ("AA" occurs at 0, 1, 2 in "AAAA").
std::vector<size_t> KmpFindAll(std::span<const Symbol> text, std::span<const Symbol> pattern);
// The same with a precomputed table, appending to *out (not cleared first).
void KmpFindAll(std::span<const Symbol> text, std::span<const Symbol> pattern,
                std::span<const uint32_t> table, std::vector<size_t>* out);

// The longest prefix of a pattern that occurs in a text, at its leftmost
// occurrence. length == 0 (and start == 0) when not even pattern[0] occurs.
struct PrefixMatch {
  size_t length = 0;
  size_t start = 0;  // position in the text of the occurrence's first symbol
};
// Stops reading the text as soon as the whole pattern has been found.
// O(|text|) with the table given.
PrefixMatch KmpLongestPrefix(std::span<const Symbol> text, std::span<const Symbol> pattern,
                             std::span<const uint32_t> table);

// The same in one full scan, also giving every occurrence of that longest
// prefix: *starts is replaced by their start positions, ascending (empty when
// the length is 0). Exact because the matcher's state after a text symbol is
// the longest prefix ending there, so the prefix of the maximal length L ends
// exactly where the state equals L.
size_t KmpLongestPrefixOccurrences(std::span<const Symbol> text, std::span<const Symbol> pattern,
                                   std::span<const uint32_t> table, std::vector<size_t>* starts);

}  // namespace motiondb::query
