// A pattern list's course through its patterns' representatives: the
// frame-weighted mean representative of the whole list and of each half of
// its frames. Definition in README.md, section "Pattern pyramid".
//
// KMP and the soft alignment ask whether the query's patterns, or their
// neighbours in the library, come back in the stored list; a pattern id is a
// cell of the descriptor space about one QT diameter D wide, so two takes of
// one motion whose segments fall into cells a little more than D apart match
// neither by id nor, past 2 D, by affinity. The representatives are where the
// cells are: a list's mean representative, and its course from the first half
// to the second, compare such takes on a continuous scale. Two pyramids are
//
//   similarity = exp(-(Σ over the 3 parts of |a_k - b_k|²) / (3 D²))
//
// 1 for the same course, 0.37 when the parts are one diameter apart on average.
//
// Thread safety: pure functions.
#pragma once

#include <vector>

#include "engine/pattern/pattern_library.h"
#include "engine/query/similarity.h"

namespace motiondb::query {

// The parts of a pyramid: the whole and its two halves.
inline constexpr int kPyramidParts = 3;

// *out = the pyramid of the symbols of `list` inside frames `within` (each
// weighted by its frames inside it; an empty `within` means the whole list),
// as kPyramidParts blocks of library.descriptor_dim() values. Empty when no
// symbol of the library has a frame inside: such a pyramid has similarity 0.
// *out keeps its memory from call to call.
void PyramidOf(PatternListView list, const pattern::PatternLibrary& library, FrameRange within,
               std::vector<float>* out);
// The same, returned.
std::vector<float> PyramidOf(PatternListView list, const pattern::PatternLibrary& library, FrameRange within = {});

// The similarity above of two pyramids of one library; 0 when either is
// empty. REQUIRES: diameter > 0.
float PyramidSimilarity(const std::vector<float>& a, const std::vector<float>& b, float diameter);

}  // namespace motiondb::query
