// The cut rule: from candidate key points and forced transition frames to the
// final clip boundaries, under minimum and maximum clip lengths. Pure integer
// logic, separate from the geometry (curve_analysis.h) so it can be tested alone.
//
// The rule, in order:
//   1. Forced cuts (transitions between motion types) are kept, except those
//      closer than min_frames to the sequence ends or to a stronger forced cut
//      (they arrive sorted by priority).
//   2. Key points whose salience reaches min_salience are added greedily, most
//      salient first (ties: earlier frame), when at least min_frames from every
//      cut so far.
//   3. Any clip longer than max_frames is split at its most salient candidate
//      (of any salience) that leaves min_frames on both sides, recursively; a
//      clip with no such candidate (a held pose) is split evenly.
// The result is deterministic and always well formed: cuts[0] = 0 < ... <
// cuts.back() = frames, every clip <= max_frames and, when frames >= min_frames,
// every clip >= min_frames. Zero frames give {0} (no clip).
//
// Thread safety: pure functions.
#pragma once

#include <cstdint>
#include <vector>

namespace motiondb::segment {

// A candidate cut: a frame and how clearly the movement pauses there, in [0, 1].
struct KeyPoint {
  uint32_t frame = 0;
  double salience = 0;
};

struct CutLimits {
  uint32_t min_frames = 1;  // REQUIRES: >= 1
  uint32_t max_frames = 2;  // REQUIRES: >= 2 * min_frames
  double min_salience = 0;  // voluntary cuts need at least this salience
};

// `forced` in priority order (strongest first); `candidates` in any order.
std::vector<uint32_t> AssembleCuts(uint32_t frames, const std::vector<uint32_t>& forced,
                                   const std::vector<KeyPoint>& candidates,
                                   const CutLimits& limits);

}  // namespace motiondb::segment
