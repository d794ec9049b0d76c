#include "engine/segment/segment.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "engine/segment/curve_analysis.h"
#include "engine/segment/cut_rule.h"
#include "engine/segment/isomap.h"

namespace motiondb::segment {

namespace {

// A key point worth a cut without being forced: the curve's speed drops to at
// most half of the surrounding peaks, or the curve swings back along an axis by
// at least half of the path it travels to and from the extreme (a circle scores
// 0.64, a straight back-and-forth 1). Both are the relative form of
// zero-velocity-crossing segmentation (Fod, Mataric & Jenkins 2002): scale-free,
// so they hold for any skeleton, unit or studio. Weaker key points (ripples of a
// steady movement) only serve to split clips that would exceed the maximum.
constexpr double kKeyPointSalience = 0.5;
// A change of motion type: the frames after t are on average at least 3 times
// farther from the preceding window than a cycle of one motion is from the
// previous cycle. Within a regime that ratio is ~1 (its median defines 1), and
// 3 keeps a margin of the natural cycle-to-cycle variability (about +-50% in
// gait and gesture repetitions) on both sides.
constexpr double kTransitionRatio = 3.0;
// A second changepoint needs at least half a novelty window of each regime to
// be resolved, so peaks closer than that are one transition.
constexpr uint32_t kTransitionSeparationDivisor = 2;
// Sequence limits: clip lengths beyond an hour are not primitives.
constexpr double kMaxClipSecondsLimit = 3600.0;
constexpr double kMaxFps = 10000.0;
constexpr int kMaxDims = 64;
// A stride beyond 64 frames (2 s at 30 fps) would skip whole primitives.
constexpr uint32_t kMaxIsomapStride = 64;

struct FrameLimits {
  uint32_t min_frames;
  uint32_t max_frames;
};

FrameLimits ClipFrames(const SegmentOptions& options) {
  const uint32_t min_frames =
      std::max<uint32_t>(1, static_cast<uint32_t>(std::lround(options.min_clip_seconds * options.fps)));
  const uint32_t max_frames = std::max<uint32_t>(
      2 * min_frames, static_cast<uint32_t>(std::lround(options.max_clip_seconds * options.fps)));
  return {min_frames, max_frames};
}

// The smoothing keeps what the cut rule must see — a clip of min_clip_seconds
// is half a cycle, and its speed dips at twice the cycle rate, so content up to
// f = 1 / min_clip_seconds — and attenuates the faster jitter of capture noise
// and of graph geodesics. A Gaussian's gain is 1/sqrt(2) at f when
// sigma = sqrt(ln 2) / (2 pi f).
double SmoothingSigmaFrames(const SegmentOptions& options) {
  const double cutoff_hz = 1.0 / options.min_clip_seconds;
  return std::sqrt(std::numbers::ln2) / (2.0 * std::numbers::pi * cutoff_hz) * options.fps;
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  auto mid = values.begin() + values.size() / 2;
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

// Samples at twice the smoothing cutoff (Nyquist) resolve everything the
// smoothed curve still holds: stride = fps / (2 f) = fps * min_clip_seconds / 2.
uint32_t NyquistStrideFrames(const SegmentOptions& options) {
  return std::max<uint32_t>(1, static_cast<uint32_t>(options.fps * options.min_clip_seconds / 2));
}

Status EmbedEvery(const Eigen::MatrixXf& frames, const SegmentOptions& options,
                  Eigen::MatrixXf* embedding, SegmentTimings* timings) {
  if (frames.rows() <= static_cast<Eigen::Index>(options.landmark_threshold)) {
    return Isomap(frames, options.neighbors, options.dims, embedding, timings);
  }
  return LandmarkIsomap(frames, options.neighbors, options.dims,
                        static_cast<int>(options.landmarks), embedding, timings);
}

// The frames ISOMAP embeds: every stride-th one and the last.
std::vector<Eigen::Index> EmbeddedFrames(Eigen::Index n, Eigen::Index stride) {
  std::vector<Eigen::Index> at;
  for (Eigen::Index f = 0; f < n; f += stride) at.push_back(f);
  if (at.back() != n - 1) at.push_back(n - 1);
  return at;
}

// ISOMAP of every isomap_stride-th frame (SegmentOptions), interpolated
// linearly back to every frame. REQUIRES: frames.rows() >= 1.
Status Embed(const Eigen::MatrixXf& frames, const SegmentOptions& options,
             Eigen::MatrixXf* embedding, SegmentTimings* timings) {
  const Eigen::Index n = frames.rows();
  const Eigen::Index stride = options.isomap_stride;
  if (stride <= 1 || n <= 2) return EmbedEvery(frames, options, embedding, timings);
  // The same span of time per pass as `neighbors` frames at the full rate:
  // k = 10 at 15 fps reaches twice as far along each pass and links
  // neighbouring regimes (Segment.FindsTransitionsBetweenMotionTypes found 21
  // of its 24 transitions that way, all 24 with k = 5).
  SegmentOptions strided = options;
  strided.neighbors = std::max(1, options.neighbors / static_cast<int>(stride));
  const std::vector<Eigen::Index> at = EmbeddedFrames(n, stride);
  Eigen::MatrixXf sampled(static_cast<Eigen::Index>(at.size()), frames.cols());
  for (size_t i = 0; i < at.size(); ++i) sampled.row(static_cast<Eigen::Index>(i)) = frames.row(at[i]);
  Eigen::MatrixXf coarse;
  MOTIONDB_RETURN_IF_ERROR(EmbedEvery(sampled, strided, &coarse, timings));
  StageClock clock(timings != nullptr);
  embedding->resize(n, coarse.cols());
  for (size_t i = 0; i + 1 < at.size(); ++i) {
    const Eigen::Index a = at[i], b = at[i + 1];
    const auto from = coarse.row(static_cast<Eigen::Index>(i)), to = coarse.row(static_cast<Eigen::Index>(i + 1));
    for (Eigen::Index f = a; f < b; ++f) {
      const float w = static_cast<float>(f - a) / static_cast<float>(b - a);
      embedding->row(f) = (1.0f - w) * from + w * to;
    }
  }
  embedding->row(n - 1) = coarse.row(coarse.rows() - 1);
  if (timings) clock.Lap(&timings->eigen_solve);
  return Status::OK();
}

// NoveltyScores of the curve's embedded frames (EmbeddedFrames) with windows
// of window / stride of them, interpolated linearly back to every frame, and
// 0 where the shorter side is below min_side frames, as NoveltyScores scores
// it: the embedded frames are all the curve holds that the interpolation did
// not make, and the novelty's 2 s window costs n w square roots.
std::vector<double> StridedNovelty(const Eigen::MatrixXd& curve, uint32_t window, uint32_t min_side,
                                   uint32_t stride) {
  const Eigen::Index n = curve.rows();
  if (stride <= 1 || n <= 2) return NoveltyScores(curve, window, min_side);
  const std::vector<Eigen::Index> at = EmbeddedFrames(n, stride);
  Eigen::MatrixXd sampled(static_cast<Eigen::Index>(at.size()), curve.cols());
  for (size_t i = 0; i < at.size(); ++i) sampled.row(static_cast<Eigen::Index>(i)) = curve.row(at[i]);
  const std::vector<double> coarse =
      NoveltyScores(sampled, std::max<uint32_t>(1, window / stride), std::max<uint32_t>(1, min_side / stride));
  std::vector<double> novelty(static_cast<size_t>(n), 0.0);
  const Eigen::Index w = std::min<Eigen::Index>(window, n), side = std::max<uint32_t>(min_side, 1);
  for (size_t i = 0; i + 1 < at.size(); ++i) {
    const Eigen::Index a = at[i], b = at[i + 1];
    for (Eigen::Index f = a; f < b; ++f) {
      const Eigen::Index begin = std::max<Eigen::Index>(f - w, 0), end = std::min<Eigen::Index>(f + w, n);
      if (std::min(f - begin, end - f) < side) continue;
      const double t = static_cast<double>(f - a) / static_cast<double>(b - a);
      novelty[static_cast<size_t>(f)] = (1.0 - t) * coarse[i] + t * coarse[i + 1];
    }
  }
  return novelty;
}

}  // namespace

Status ValidateOptions(const SegmentOptions& o) {
  if (!(o.fps > 0 && o.fps <= kMaxFps)) {
    return Status::InvalidArgument("segment: fps must be in (0, 10000]");
  }
  if (o.neighbors < 1) return Status::InvalidArgument("segment: neighbors must be >= 1");
  if (o.dims < 1 || o.dims > kMaxDims) return Status::InvalidArgument("segment: dims must be in [1, 64]");
  if (!(o.min_clip_seconds > 0)) {
    return Status::InvalidArgument("segment: min_clip_seconds must be > 0");
  }
  if (!(o.max_clip_seconds >= 2 * o.min_clip_seconds && o.max_clip_seconds <= kMaxClipSecondsLimit)) {
    return Status::InvalidArgument(
        "segment: max_clip_seconds must be in [2 * min_clip_seconds, 3600]");
  }
  if (o.isomap_stride < 1 || o.isomap_stride > kMaxIsomapStride) {
    return Status::InvalidArgument("segment: isomap_stride must be in [1, 64]");
  }
  if (o.landmarks <= static_cast<uint32_t>(o.dims)) {
    return Status::InvalidArgument("segment: landmarks must be > dims");
  }
  return Status::OK();
}

Status AnalyzeSequence(const Eigen::MatrixXf& frames, const SegmentOptions& options,
                       SegmentAnalysis* analysis, SegmentTimings* timings) {
  MOTIONDB_RETURN_IF_ERROR(ValidateOptions(options));
  const FrameLimits limits = ClipFrames(options);
  const uint32_t n = static_cast<uint32_t>(frames.rows());
  SegmentAnalysis result;
  if (n < 2 * limits.min_frames) {
    // No interior cut could leave two legal clips (and n < max_frames).
    if (!frames.allFinite()) return Status::InvalidArgument("segment: a frame value is not finite");
    result.cuts = n == 0 ? std::vector<uint32_t>{0} : std::vector<uint32_t>{0, n};
    *analysis = std::move(result);
    return Status::OK();
  }
  MOTIONDB_RETURN_IF_ERROR(Embed(frames, options, &result.embedding, timings));
  StageClock clock(timings != nullptr);
  const Eigen::MatrixXd curve =
      SmoothAlongTime(result.embedding.cast<double>(), SmoothingSigmaFrames(options));
  result.speed = CurveSpeed(curve);
  const uint32_t window = limits.max_frames;
  result.novelty = StridedNovelty(curve, window, window / 2, options.isomap_stride);
  result.transitions = DetectTransitions(result.novelty, result.speed,
                                         window / kTransitionSeparationDivisor, kTransitionRatio);
  std::vector<KeyPoint> key_points = SpeedMinima(result.speed, limits.max_frames);
  // A swing shorter than the curve's typical travel in one shortest primitive
  // is jitter, not an extreme pose.
  const double floor_path = Median(result.speed) * limits.min_frames;
  const std::vector<KeyPoint> extremes =
      AxisExtrema(curve, limits.max_frames, floor_path, NyquistStrideFrames(options));
  key_points.insert(key_points.end(), extremes.begin(), extremes.end());
  result.cuts = AssembleCuts(n, result.transitions, key_points,
                             {limits.min_frames, limits.max_frames, kKeyPointSalience});
  // Report the transitions that became cuts, in frame order.
  std::erase_if(result.transitions, [&](uint32_t t) {
    return !std::binary_search(result.cuts.begin(), result.cuts.end(), t);
  });
  std::sort(result.transitions.begin(), result.transitions.end());
  if (timings) clock.Lap(&timings->cut_rule);
  *analysis = std::move(result);
  return Status::OK();
}

Status SegmentSequence(const Eigen::MatrixXf& frames, const SegmentOptions& options,
                       std::vector<uint32_t>* cuts, SegmentTimings* timings) {
  SegmentAnalysis analysis;
  MOTIONDB_RETURN_IF_ERROR(AnalyzeSequence(frames, options, &analysis, timings));
  *cuts = std::move(analysis.cuts);
  return Status::OK();
}

}  // namespace motiondb::segment
