// SegmentSequence: cuts one body node's feature sequence into primitive clips
// (docs/design.md#segmentation) — ISOMAP embedding, then an automatic, deterministic cut
// rule on the embedded curve.
//
// The rule (details in curve_analysis.h and cut_rule.h):
//   * embed the frames with ISOMAP (the landmark variant above
//     landmark_threshold frames, so the cost stays ~O(n m log n));
//   * smooth the curve lightly and take its speed;
//   * transitions between motion types (novelty peaks) are forced cuts;
//   * salient speed minima (pauses, reversals, extreme poses) are cut greedily,
//     most salient first, no two closer than min_clip_seconds;
//   * clips longer than max_clip_seconds are split at their most salient
//     interior minimum, or evenly when there is none (a node that holds still).
//
// Output: cuts[0] = 0 < cuts[1] < ... < cuts.back() = frames; clip i is
// [cuts[i], cuts[i+1]). Zero frames give {0} (no clip); fewer than two minimum
// clip lengths give one clip. Every clip is at most max_clip_seconds long and,
// unless the whole sequence is shorter, at least min_clip_seconds.
//
// Errors (InvalidArgument, outputs untouched): options out of range (see
// ValidateOptions), a non-finite frame value.
//
// Deterministic: the same frames and options give the same cuts.
// Thread safety: pure functions; distinct calls may run concurrently.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "engine/segment/timings.h"
#include "motiondb/status.h"

namespace motiondb::segment {

struct SegmentOptions {
  // Frame rate of `frames` (the analysis rate), frames per second.
  double fps = 30;
  // k of the k-NN graph. At 20-30 fps the 10 nearest frames of a pass span about
  // +-0.2 s of it, shorter than the shortest primitive, so the graph also links
  // the same pose in other cycles (the loop ISOMAP needs); scikit-learn's default
  // of 5 leaves slow passes as disconnected strands. It counts frames at fps:
  // a strided embedding (isomap_stride) links neighbors / isomap_stride of its
  // frames, the same span of each pass.
  int neighbors = 10;
  // Embedding dimensions: a periodic motion is a loop (2), a change of motion
  // type another loop beside it; 6 holds a few such regimes without folding
  // them onto each other.
  int dims = 6;
  // Human movement primitives last ~0.25-2 s: 0.25 s is half a cycle of a 2 Hz
  // movement (a fast step or wave), about the fastest whole-limb repetition;
  // 2 s covers slow primitives (a bow, a stand-up, a walking cycle of ~1.1 s).
  double min_clip_seconds = 0.25;
  double max_clip_seconds = 2.0;
  // Full ISOMAP up to this many embedded frames, landmark ISOMAP above. All-pairs
  // geodesics cost O(n^3) (Floyd-Warshall), landmarks O(m n k log n):
  // measured (CPU time, tools/bench/segment_bench), full ISOMAP takes ~7 ms at
  // 200 frames, ~41 ms at 400 and ~123 ms at 600, while the landmark variant
  // stays under ~20 ms up to 1000 frames. 300 keeps every length up to 1000
  // frames within the same budget and uses the exact method where it is cheap.
  uint32_t landmark_threshold = 300;
  // Landmarks for long sequences: triangulating into dims axes needs at least
  // dims + 1 of them (de Silva & Tenenbaum); a few times dims makes it stable
  // against unlucky placements; each one costs a Dijkstra.
  uint32_t landmarks = 40;
  // ISOMAP embeds every isomap_stride-th frame (and the last), and the curve
  // between them is interpolated linearly. The cut rule smooths the curve to
  // 1 / min_clip_seconds (4 Hz), so frames at fps / 2 (15 Hz, Nyquist 7.5 Hz)
  // hold everything it sees, while the graph, geodesics and eigen-solve cost
  // ~4x, ~8x and ~4x less (docs/experiments.md, "Index build wall time").
  // 1 embeds every frame (indexes built before the option existed).
  uint32_t isomap_stride = 2;
};

// The intermediate results, for tests, tools and tuning by eye.
struct SegmentAnalysis {
  Eigen::MatrixXf embedding;          // frames x dims (empty for trivial sequences)
  std::vector<double> speed;          // per frame, on the smoothed curve
  std::vector<double> novelty;        // per frame, see NoveltyScores
  std::vector<uint32_t> transitions;  // changes of motion type that became cuts, by frame
  std::vector<uint32_t> cuts;
};

// OK, or InvalidArgument naming the bad field: fps must be in (0, 10000];
// neighbors >= 1; dims in [1, 64] (beyond that the embedding is no longer
// low-dimensional, and the curve analysis is O(frames * dims)); min_clip_seconds > 0; max_clip_seconds >=
// 2 * min_clip_seconds (so a long clip can always be split into legal clips);
// landmarks > dims; isomap_stride in [1, 64]; the clip lengths at most 1 hour.
Status ValidateOptions(const SegmentOptions& options);

// Adds its CPU time per step to *timings when given (timings.h).
Status SegmentSequence(const Eigen::MatrixXf& frames, const SegmentOptions& options,
                       std::vector<uint32_t>* cuts, SegmentTimings* timings = nullptr);

// As SegmentSequence, keeping the intermediate results.
Status AnalyzeSequence(const Eigen::MatrixXf& frames, const SegmentOptions& options,
                       SegmentAnalysis* analysis, SegmentTimings* timings = nullptr);

}  // namespace motiondb::segment
