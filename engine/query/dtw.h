// Multivariate dynamic time warping between sequences of frames (rows =
// frames, columns = feature dimensions), for the exact stage of a query
// (motion_distance.h) and the brute-force baseline (engine/eval):
//   DtwDistance     whole-to-whole DTW inside a Sakoe-Chiba band, with early
//                   abandoning against a best-so-far;
//   KeoghEnvelope + LbKeogh   the LB_Keogh lower bound (Keogh 2002) to skip
//                   candidates before running DTW at all.
// Each comes for frame-major memory (FrameView: frame i at data + i * dims,
// the layout the exact stage keeps) and for Eigen matrices.
//
// Cost: the sum, along the warping path, of squared Euclidean distances between
// the aligned frames (the UCR-suite convention; LbKeogh is on the same scale, so
// the two compare directly). Steps are (1,0), (0,1) and (1,1).
//
// Band: cell (i, j) of an n×m alignment is allowed when j is within `radius` of
// the scaled diagonal i·(m−1)/(n−1); radius = BandRadius(n, m, band). For n == m
// this is the classic |i − j| <= radius, the band LbKeogh assumes.
//
// Failure: every function returns +infinity (never NaN, never throws) when no
// alignment exists: an empty matrix, different column counts, or an alignment
// abandoned because it cannot beat `abandon_above`. Inputs are not modified.
// Thread safety: pure functions.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace motiondb::query {

inline constexpr float kNoAlignment = std::numeric_limits<float>::infinity();

// Default Sakoe-Chiba band: 10 % of the longer length. This is Sakoe & Chiba's
// (1978) original setting, and Ratanamahatana & Keogh (2004) found DTW accuracy
// to peak at or below it on most data; two renditions of one movement drift in
// tempo by a fraction of its length, not by a multiple of it.
inline constexpr float kDefaultDtwBand = 0.1f;

// Wherever a lower bound decides to give up on a candidate it is taken at
// this share of itself: the bound and what it bounds sum the same squares in
// different orders, and taking a little less keeps float rounding from ever
// abandoning what would have come in under the limit.
inline constexpr float kBoundShare = 0.9999f;

// kBoundShare times the sum of bounds[k + 1], bounds[k + 2], ...: what the
// parts after part k cost at least.
inline float BoundAfter(const float* bounds, size_t count, size_t k) {
  float sum = 0;
  for (size_t i = k + 1; i < count; ++i) sum += bounds[i];
  return kBoundShare * sum;
}

// Frames in memory: frame i is `scale` times the `dims` values from
// data + i * stride (stride 0: dims, frames side by side). A stride and a
// scale let the exact stage read an aspect in place: some adjacent columns of
// a wider frame, normalised (features::AspectSlice).
struct FrameView {
  const float* data = nullptr;
  size_t frames = 0;
  size_t dims = 0;
  size_t stride = 0;
  float scale = 1;
  // Each frame's values are followed by zeros up to PaddedWidth(dims), which
  // the kernels then read whole (PaddedFrames).
  bool padded = false;
  const float* frame(size_t i) const { return data + i * (stride ? stride : dims); }
};

// The kernels sum a frame's values in kLaneWidth fixed lanes (value k in
// lane k % kLaneWidth), one vector instruction per step on AVX2.
inline constexpr size_t kLaneWidth = 8;
inline constexpr size_t PaddedWidth(size_t dims) { return (dims + kLaneWidth - 1) / kLaneWidth * kLaneWidth; }

// A copy of a view's frames (times its scale), each frame followed by zeros
// up to PaddedWidth: the kernels read a frame's last values in one step
// instead of one by one, and give the same bits as on the view itself (the
// zeros add nothing). For the query's side, copied once per query.
class PaddedFrames {
 public:
  PaddedFrames() = default;
  explicit PaddedFrames(FrameView v);
  FrameView view() const { return {values_.data(), frames_, dims_, PaddedWidth(dims_), 1.0f, true}; }

 private:
  std::vector<float> values_;
  size_t frames_ = 0, dims_ = 0;
};

struct DtwOptions {
  float band = kDefaultDtwBand;  // fraction of max(n, m); >= 1 means unconstrained
};

// The band radius in frames for an n×m alignment: ceil(band·max(n, m)), but at
// least the slope ceil(max/min) of the diagonal so that the band stays connected
// (a path exists) for very unequal lengths, and at least 1.
size_t BandRadius(size_t n, size_t m, float band);

// Whether cell (i, j) lies in the band of an n×m alignment with `radius`.
bool InBand(size_t i, size_t j, size_t n, size_t m, size_t radius);

// DTW cost of aligning a to b in the band. Abandons (returns +inf) as soon as
// every cell of a row costs at least `abandon_above`, so with a best-so-far
// the result is exact whenever it is below it.
float DtwDistance(const Eigen::MatrixXf& a, const Eigen::MatrixXf& b,
                  const DtwOptions& options = {}, float abandon_above = kNoAlignment);
// The same on frame-major views, with the band radius in frames given
// (BandRadius): no allocation for sequences of up to 256 frames. With `tail`
// (a.frames + 1 values, tail[a.frames] = 0), tail[i] bounds from below what
// rows i.. of any path cost, and a row abandons as soon as its cheapest cell
// plus the rows after it reach `abandon_above` (the UCR suite's cascade:
// LbKeogh's per-frame terms, with `a` the candidate, are such a bound).
float DtwDistance(FrameView a, FrameView b, size_t radius, float abandon_above = kNoAlignment,
                  const float* tail = nullptr);

// Upper and lower envelopes of a query: upper(i, d) = max of query(j, d) over
// |i − j| <= radius (lower likewise with min).
struct KeoghEnvelope {
  Eigen::MatrixXf upper;
  Eigen::MatrixXf lower;
  size_t radius = 0;
};
KeoghEnvelope MakeKeoghEnvelope(const Eigen::MatrixXf& query, size_t radius);

// LB_Keogh: sum over candidate frames and dimensions of the squared excursion
// outside the query's envelope. For candidate.rows() == query.rows() it is a
// lower bound of DtwDistance(query, candidate) in a band of envelope.radius.
// Stops summing (returns a value >= abandon_above) once the bound reaches it.
// +inf when the shapes differ from the envelope's.
float LbKeogh(const KeoghEnvelope& envelope, const Eigen::MatrixXf& candidate,
              float abandon_above = kNoAlignment);
// The same with the envelope's bounds and the candidate as frame-major views
// (all of one shape). With `tail` (candidate.frames + 1 values), and when it
// does not stop early, tail[i] gets the bound's terms of frames i.. summed:
// the `tail` of DtwDistance(candidate, query).
float LbKeogh(FrameView upper, FrameView lower, FrameView candidate, float abandon_above = kNoAlignment,
              float* tail = nullptr);
// The ends of LB_Enhanced (Tan et al. 2019) for two sequences of n frames
// aligned in a band of `radius`: the exact minimum cell cost over each of the
// first and last `bands` L-shaped bands of the alignment (the cells whose
// larger index, or larger distance from the end, is b), summed. Every path
// crosses each of these bands, and they share no cell with each other nor
// with the rows in between, so this plus LB_Keogh of rows bands..n-bands-1
// is <= DtwDistance(candidate, query). Stops (returns a value >= the limit)
// once the bands so far and `rest` reach `abandon_above`. +inf unless
// 2 * bands <= n and the shapes agree.
float LbEnhancedEnds(FrameView candidate, FrameView query, size_t radius, size_t bands, float rest = 0,
                     float abandon_above = kNoAlignment);

}  // namespace motiondb::query
