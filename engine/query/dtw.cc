#include "engine/query/dtw.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace motiondb::query {

namespace {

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

float DtwDistance(FrameView a, FrameView b, size_t radius, float abandon_above, const float* tail) {
  if (a.frames == 0 || b.frames == 0 || a.dims != b.dims) return kNoAlignment;
  const size_t n = a.frames, m = b.frames, d = a.dims;
  // Eigen sums a frame's squared differences in vector lanes.
  using Frame = Eigen::Map<const Eigen::VectorXf>;
  const Eigen::Index dims = static_cast<Eigen::Index>(d);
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
  constexpr size_t kStackDims = 256;
  std::array<float, kStackDims> x_stack;
  std::vector<float> x_heap;
  float* x_data = x_stack.data();
  if (d > kStackDims) x_heap.resize(d), x_data = x_heap.data();
  Eigen::Map<Eigen::VectorXf> x(x_data, dims);
  std::array<float, kStackFrames> cost_stack;
  std::vector<float> cost_heap;
  float* cost = cost_stack.data();
  if (m > kStackFrames) cost_heap.resize(m), cost = cost_heap.data();
  for (size_t i = 0; i < n; ++i) {
    std::fill(cur + cur_cells.lo, cur + cur_cells.hi + 1, kNoAlignment);
    const ColumnRange cols = BandColumns(i, n, m, radius);
    x = Frame(a.frame(i), dims) * a.scale;
    if (b.scale == 1.0f) {
      for (size_t j = cols.lo; j <= cols.hi; ++j) cost[j] = (x - Frame(b.frame(j), dims)).squaredNorm();
    } else {
      for (size_t j = cols.lo; j <= cols.hi; ++j) cost[j] = (x - Frame(b.frame(j), dims) * b.scale).squaredNorm();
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

float LbKeogh(FrameView upper, FrameView lower, FrameView candidate, float abandon_above, float* tail) {
  if (candidate.frames == 0 || candidate.frames != upper.frames || candidate.dims != upper.dims ||
      lower.frames != upper.frames || lower.dims != upper.dims) {
    return kNoAlignment;
  }
  using Row = Eigen::Map<const Eigen::ArrayXf>;
  const Eigen::Index d = static_cast<Eigen::Index>(candidate.dims);
  float sum = 0.0f;
  for (size_t i = 0; i < candidate.frames; ++i) {
    // Eigen sums a row in vector lanes (a plain float loop must add in order).
    const auto c = Row(candidate.frame(i), d) * candidate.scale;
    const Row u(upper.frame(i), d), l(lower.frame(i), d);
    const float term = ((c - u).max(0.0f).square() + (l - c).max(0.0f).square()).sum();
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

float LbEnhancedEnds(FrameView candidate, FrameView query, size_t radius, size_t bands, float rest,
                     float abandon_above) {
  const size_t n = candidate.frames;
  if (n == 0 || query.frames != n || 2 * bands > n || query.dims != candidate.dims) return kNoAlignment;
  using Row = Eigen::Map<const Eigen::ArrayXf>;
  const Eigen::Index d = static_cast<Eigen::Index>(candidate.dims);
  auto cell = [&](size_t i, size_t j) {
    return (Row(candidate.frame(i), d) * candidate.scale - Row(query.frame(j), d) * query.scale).square().sum();
  };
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
