#include "engine/query/dtw.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <vector>

#include "engine/segment/simd.h"

namespace motiondb::query {

namespace {

// Eight floats as one value: GCC lowers its operations to one
// AVX2 instruction in the AVX2 clones (simd.h) and to two SSE2 ones in the
// baseline, lane by lane alike, so a sum over lanes has the same bits in
// every clone.
typedef float Lanes __attribute__((vector_size(kLaneWidth * sizeof(float))));
#define MOTIONDB_LANES inline __attribute__((always_inline))

MOTIONDB_LANES Lanes Load(const float* p) {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
// The first `count` values of p (< kLaneWidth) and zeros: a frame's last
// values where no padding follows them.
MOTIONDB_LANES Lanes LoadFirst(const float* p, size_t count) {
  Lanes v = {};
  for (size_t l = 0; l < count; ++l) v[l] = p[l];
  return v;
}
// Values [at, at + count) of frame i, zero-filled to kLaneWidth. A frame
// before the last of a view at least kLaneWidth wide (or apart) is followed
// by at least kLaneWidth - 1 values of the view's own, so its last values
// are read whole and the rest cleared.
MOTIONDB_LANES Lanes Read(const FrameView& v, size_t i, size_t at, size_t count) {
  const float* p = v.frame(i) + at;
  if (count == kLaneWidth || v.padded) return Load(p);
  if (i + 1 < v.frames && std::max(v.stride, v.dims) >= kLaneWidth) {
    typedef int32_t Mask __attribute__((vector_size(sizeof(Lanes))));
    const Mask lane = {0, 1, 2, 3, 4, 5, 6, 7};
    return reinterpret_cast<Lanes>(reinterpret_cast<Mask>(Load(p)) & (lane < static_cast<int32_t>(count)));
  }
  return LoadFirst(p, count);
}
MOTIONDB_LANES Lanes Positive(Lanes v) { return v > Lanes{} ? v : Lanes{}; }
// The lanes summed in a fixed tree (as AVX2 halves them: 128-bit halves,
// then 64-bit, then 32-bit).
MOTIONDB_LANES float Sum(Lanes v) {
  typedef float Half __attribute__((vector_size(sizeof(Lanes) / 2)));
  const Half low = {v[0], v[1], v[2], v[3]}, high = {v[4], v[5], v[6], v[7]};
  const Half quarters = low + high;  // lanes 0+4, 1+5, 2+6, 3+7
  const Half pairs = quarters + __builtin_shufflevector(quarters, quarters, 2, 3, 2, 3);
  return pairs[0] + pairs[1];
}
// The sum over a frame's d values of term(at, count), chunk by chunk: the
// chunk [at, at + count), count == kLaneWidth but for the last. One
// accumulator, so value k always lands in lane k % kLaneWidth, in order.
template <class Term>
MOTIONDB_LANES float ChunkSum(size_t d, Term term) {
  Lanes sum = {};
  size_t at = 0;
  for (; at + kLaneWidth <= d; at += kLaneWidth) sum += term(at, kLaneWidth);
  if (at < d) sum += term(at, d - at);
  return Sum(sum);
}

// The chunks' terms of the kernels (functors, not lambdas: GCC 12's UBSan
// reports a lambda's closure as a null pointer inside a target clone).
// DTW's cell cost: row frame x (scaled, padded) against frame j of b.
struct CellCost {
  const float* x;
  const FrameView& b;
  size_t j;
  MOTIONDB_LANES Lanes operator()(size_t at, size_t count) const {
    const Lanes e = Load(x + at) - Read(b, j, at, count) * b.scale;
    return e * e;
  }
};
// LB_Keogh's row term: frame i of the candidate outside the envelope on
// either side (at most one of the two is > 0).
struct OutsideEnvelope {
  const FrameView &candidate, &upper, &lower;
  size_t i;
  MOTIONDB_LANES Lanes operator()(size_t at, size_t count) const {
    const Lanes c = Read(candidate, i, at, count) * candidate.scale;
    const Lanes above = Positive(c - Read(upper, i, at, count)), below = Positive(Read(lower, i, at, count) - c);
    return above * above + below * below;
  }
};
// LB_Enhanced's cell cost: frame i of the candidate against frame j of the query.
struct ScaledCellCost {
  const FrameView &candidate, &query;
  size_t i, j;
  MOTIONDB_LANES Lanes operator()(size_t at, size_t count) const {
    const Lanes e = Read(candidate, i, at, count) * candidate.scale - Read(query, j, at, count) * query.scale;
    return e * e;
  }
};

int64_t FloorDiv(int64_t a, int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }
int64_t CeilDiv(int64_t a, int64_t b) { return -FloorDiv(-a, b); }

// Columns of row i inside the band: the cells with
// |i·(m−1) − j·(n−1)| <= radius·(min(n, m) − 1) (see InBand).
struct ColumnRange {
  size_t lo = 0;
  size_t hi = 0;  // inclusive
};
ColumnRange BandColumns(size_t i, size_t n, size_t m, size_t radius) {
  if (n == 1 || m == 1) return {0, m - 1};
  // Equal lengths (every exact-stage alignment): |i - j| <= radius, without
  // the two 64-bit divisions below.
  if (n == m) return {i > radius ? i - radius : 0, std::min(m - 1, i + radius)};
  const int64_t slack = static_cast<int64_t>(radius) * static_cast<int64_t>(std::min(n, m) - 1);
  const int64_t centre = static_cast<int64_t>(i) * static_cast<int64_t>(m - 1);
  const int64_t den = static_cast<int64_t>(n - 1);
  const int64_t lo = std::max<int64_t>(0, CeilDiv(centre - slack, den));
  const int64_t hi = std::min<int64_t>(static_cast<int64_t>(m) - 1, FloorDiv(centre + slack, den));
  return {static_cast<size_t>(lo), static_cast<size_t>(hi)};
}

bool Alignable(const Eigen::MatrixXf& a, const Eigen::MatrixXf& b) {
  return a.rows() > 0 && b.rows() > 0 && a.cols() == b.cols();
}

}  // namespace

PaddedFrames::PaddedFrames(FrameView v) : values_(v.frames * PaddedWidth(v.dims), 0.0f), frames_(v.frames), dims_(v.dims) {
  const size_t stride = PaddedWidth(v.dims);
  for (size_t i = 0; i < v.frames; ++i)
    for (size_t k = 0; k < v.dims; ++k) values_[i * stride + k] = v.frame(i)[k] * v.scale;
}

size_t BandRadius(size_t n, size_t m, float band) {
  const size_t longer = std::max(n, m);
  const size_t shorter = std::min(n, m);
  if (!(band < 1.0f)) return longer;  // also catches NaN: unconstrained
  size_t radius = static_cast<size_t>(std::ceil(std::max(0.0f, band) * static_cast<float>(longer)));
  // The diagonal advances `slope` cells of the longer axis per cell of the
  // shorter one; a narrower band would leave gaps no path can cross.
  if (shorter > 1) radius = std::max(radius, (longer - 1 + shorter - 2) / (shorter - 1));
  return std::max<size_t>(radius, 1);
}

bool InBand(size_t i, size_t j, size_t n, size_t m, size_t radius) {
  if (i >= n || j >= m) return false;
  const ColumnRange r = BandColumns(i, n, m, radius);
  return j >= r.lo && j <= r.hi;
}

MOTIONDB_AVX2_CLONE float DtwDistance(FrameView a, FrameView b, size_t radius, float abandon_above,
                                      const float* tail) {
  if (a.frames == 0 || b.frames == 0 || a.dims != b.dims) return kNoAlignment;
  const size_t n = a.frames, m = b.frames, d = a.dims;
  // prev[j + 1] / cur[j + 1] hold rows i-1 / i; index 0 is the virtual column -1.
  // Invariant: a buffer holds exactly one row's band cells, +inf elsewhere;
  // `*_cells` are the buffer indices that row wrote, so reuse clears only those.
  constexpr size_t kStackFrames = 256;
  std::array<float, 2 * (kStackFrames + 1)> stack;
  std::vector<float> heap;
  float* prev = stack.data();
  if (m > kStackFrames) heap.resize(2 * (m + 1)), prev = heap.data();
  float* cur = prev + m + 1;
  std::fill(prev, prev + 2 * (m + 1), kNoAlignment);
  prev[0] = 0.0f;  // virtual row -1: the free predecessor of cell (0, 0)
  ColumnRange cur_cells{0, 0};  // cur's stale cells (all +inf at first; harmless)
  ColumnRange prev_cells{0, 0};
  // Row i's frame of `a`, scaled once for the row, and the row's frame
  // distances, computed before the recursion runs through them (they do not
  // depend on each other; the recursion is one chain of adds and mins).
  // x holds the row's frame scaled and padded with zeros to whole lanes.
  constexpr size_t kStackDims = 256;
  const size_t padded = PaddedWidth(d);
  alignas(32) std::array<float, kStackDims> x_stack;
  std::vector<float> x_heap;
  float* x = x_stack.data();
  if (padded > kStackDims) x_heap.resize(padded), x = x_heap.data();
  std::fill(x + d, x + padded, 0.0f);
  std::array<float, kStackFrames> cost_stack;
  std::vector<float> cost_heap;
  float* cost = cost_stack.data();
  if (m > kStackFrames) cost_heap.resize(m), cost = cost_heap.data();
  for (size_t i = 0; i < n; ++i) {
    std::fill(cur + cur_cells.lo, cur + cur_cells.hi + 1, kNoAlignment);
    const ColumnRange cols = BandColumns(i, n, m, radius);
    const float* row = a.frame(i);
    for (size_t k = 0; k < d; ++k) x[k] = row[k] * a.scale;
    for (size_t j = cols.lo; j <= cols.hi; ++j) {
      cost[j] = ChunkSum(d, CellCost{x, b, j});
    }
    float row_min = kNoAlignment;
    for (size_t j = cols.lo; j <= cols.hi; ++j) {
      cur[j + 1] = cost[j] + std::min({prev[j], prev[j + 1], cur[j]});
      row_min = std::min(row_min, cur[j + 1]);
    }
    // Costs only grow along a path, and every path crosses every row.
    if (row_min + (tail ? kBoundShare * tail[i + 1] : 0.0f) >= abandon_above) return kNoAlignment;
    std::swap(prev, cur);
    cur_cells = prev_cells;
    prev_cells = {cols.lo + 1, cols.hi + 1};
  }
  return prev[m];
}

float DtwDistance(const Eigen::MatrixXf& a, const Eigen::MatrixXf& b, const DtwOptions& options,
                  float abandon_above) {
  if (!Alignable(a, b)) return kNoAlignment;
  // Frames as contiguous columns of the transposes.
  const Eigen::MatrixXf at = a.transpose();
  const Eigen::MatrixXf bt = b.transpose();
  const size_t d = static_cast<size_t>(a.cols());
  return DtwDistance(FrameView{at.data(), static_cast<size_t>(a.rows()), d},
                     FrameView{bt.data(), static_cast<size_t>(b.rows()), d},
                     BandRadius(static_cast<size_t>(a.rows()), static_cast<size_t>(b.rows()), options.band),
                     abandon_above);
}

KeoghEnvelope MakeKeoghEnvelope(const Eigen::MatrixXf& query, size_t radius) {
  KeoghEnvelope env;
  env.radius = radius;
  const Eigen::Index n = query.rows();
  env.upper.resize(n, query.cols());
  env.lower.resize(n, query.cols());
  const Eigen::Index r = static_cast<Eigen::Index>(std::min<size_t>(radius, static_cast<size_t>(n)));
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index lo = std::max<Eigen::Index>(0, i - r);
    const Eigen::Index hi = std::min<Eigen::Index>(n - 1, i + r);
    const auto window = query.middleRows(lo, hi - lo + 1);
    env.upper.row(i) = window.colwise().maxCoeff();
    env.lower.row(i) = window.colwise().minCoeff();
  }
  return env;
}

MOTIONDB_AVX2_CLONE float LbKeogh(FrameView upper, FrameView lower, FrameView candidate, float abandon_above,
                                  float* tail) {
  if (candidate.frames == 0 || candidate.frames != upper.frames || candidate.dims != upper.dims ||
      lower.frames != upper.frames || lower.dims != upper.dims) {
    return kNoAlignment;
  }
  const size_t d = candidate.dims;
  float sum = 0.0f;
  for (size_t i = 0; i < candidate.frames; ++i) {
    const float term = ChunkSum(d, OutsideEnvelope{candidate, upper, lower, i});
    if (tail) tail[i] = term;
    sum += term;
    if (sum >= abandon_above) return sum;
  }
  if (tail) {
    tail[candidate.frames] = 0.0f;
    for (size_t i = candidate.frames; i-- > 0;) tail[i] += tail[i + 1];
  }
  return sum;
}

MOTIONDB_AVX2_CLONE float LbEnhancedEnds(FrameView candidate, FrameView query, size_t radius, size_t bands,
                                         float rest, float abandon_above) {
  const size_t n = candidate.frames;
  if (n == 0 || query.frames != n || 2 * bands > n || query.dims != candidate.dims) return kNoAlignment;
  const size_t d = candidate.dims;
  auto cell = [&](size_t i, size_t j) { return ChunkSum(d, ScaledCellCost{candidate, query, i, j}); };
  float sum = 0.0f;
  for (size_t b = 0; b < bands; ++b) {
    const size_t e = n - 1 - b;  // the right band's corner
    float left = cell(b, b), right = cell(e, e);
    for (size_t k = b > radius ? b - radius : 0; k < b; ++k) {  // in the band only
      left = std::min({left, cell(b, k), cell(k, b)});
      right = std::min({right, cell(e, n - 1 - k), cell(n - 1 - k, e)});
    }
    sum += left + right;
    if (sum + rest >= abandon_above) return sum;
  }
  return sum;
}

float LbKeogh(const KeoghEnvelope& envelope, const Eigen::MatrixXf& candidate, float abandon_above) {
  if (candidate.rows() == 0 || candidate.rows() != envelope.upper.rows() ||
      candidate.cols() != envelope.upper.cols()) {
    return kNoAlignment;
  }
  const Eigen::MatrixXf u = envelope.upper.transpose(), l = envelope.lower.transpose(), c = candidate.transpose();
  const size_t n = static_cast<size_t>(candidate.rows()), d = static_cast<size_t>(candidate.cols());
  return LbKeogh(FrameView{u.data(), n, d}, FrameView{l.data(), n, d}, FrameView{c.data(), n, d}, abandon_above);
}

}  // namespace motiondb::query
