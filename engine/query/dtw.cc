#include "engine/query/dtw.h"

#include <algorithm>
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

float DtwDistance(const Eigen::MatrixXf& a, const Eigen::MatrixXf& b, const DtwOptions& options,
                  float abandon_above) {
  if (!Alignable(a, b)) return kNoAlignment;
  const size_t n = static_cast<size_t>(a.rows());
  const size_t m = static_cast<size_t>(b.rows());
  const size_t radius = BandRadius(n, m, options.band);
  // Frames as contiguous columns, so each cell's distance reads two runs of memory.
  const Eigen::MatrixXf at = a.transpose();
  const Eigen::MatrixXf bt = b.transpose();
  // prev[j + 1] / cur[j + 1] hold rows i−1 / i; index 0 is the virtual column −1.
  // Invariant: a buffer holds exactly one row's band cells, +inf elsewhere;
  // `*_cells` are the buffer indices that row wrote, so reuse clears only those.
  std::vector<float> prev(m + 1, kNoAlignment);
  std::vector<float> cur(m + 1, kNoAlignment);
  prev[0] = 0.0f;  // virtual row −1: the free predecessor of cell (0, 0)
  ColumnRange cur_cells{0, 0};  // cur's stale cells (all +inf at first; harmless)
  ColumnRange prev_cells{0, 0};
  for (size_t i = 0; i < n; ++i) {
    std::fill(cur.begin() + cur_cells.lo, cur.begin() + cur_cells.hi + 1, kNoAlignment);
    const ColumnRange cols = BandColumns(i, n, m, radius);
    float row_min = kNoAlignment;
    for (size_t j = cols.lo; j <= cols.hi; ++j) {
      const float best = std::min({prev[j], prev[j + 1], cur[j]});
      cur[j + 1] = (at.col(i) - bt.col(j)).squaredNorm() + best;
      row_min = std::min(row_min, cur[j + 1]);
    }
    // Costs only grow along a path, and every path crosses every row.
    if (row_min >= abandon_above) return kNoAlignment;
    std::swap(prev, cur);
    cur_cells = prev_cells;
    prev_cells = {cols.lo + 1, cols.hi + 1};
  }
  return prev[m];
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

float LbKeogh(const KeoghEnvelope& envelope, const Eigen::MatrixXf& candidate, float abandon_above) {
  if (candidate.rows() == 0 || candidate.rows() != envelope.upper.rows() ||
      candidate.cols() != envelope.upper.cols()) {
    return kNoAlignment;
  }
  float sum = 0.0f;
  for (Eigen::Index i = 0; i < candidate.rows(); ++i) {
    const auto c = candidate.row(i);
    sum += (c - envelope.upper.row(i)).cwiseMax(0.0f).squaredNorm() +
           (envelope.lower.row(i) - c).cwiseMax(0.0f).squaredNorm();
    if (sum >= abandon_above) return sum;
  }
  return sum;
}

SubsequenceMatch SubsequenceDtw(const Eigen::MatrixXf& query, const Eigen::MatrixXf& sequence) {
  SubsequenceMatch best;
  if (!Alignable(query, sequence)) return best;
  const size_t n = static_cast<size_t>(query.rows());
  const size_t m = static_cast<size_t>(sequence.rows());
  const Eigen::MatrixXf qt = query.transpose();
  const Eigen::MatrixXf st = sequence.transpose();
  // One column per sequence frame; cost[i] / start[i] for query frame i.
  std::vector<float> cost(n), prev_cost(n, kNoAlignment);
  std::vector<uint32_t> start(n), prev_start(n, 0);
  // Cheaper wins; on equal cost the later start (the tighter match) wins.
  auto pick = [](float c1, uint32_t s1, float c2, uint32_t s2, float* c, uint32_t* s) {
    if (c2 < c1 || (c2 == c1 && s2 > s1)) {
      *c = c2;
      *s = s2;
    } else {
      *c = c1;
      *s = s1;
    }
  };
  for (size_t j = 0; j < m; ++j) {
    // A match may start at any sequence frame at no cost (costs are >= 0, so
    // continuing an earlier start in row 0 is never cheaper).
    cost[0] = (qt.col(0) - st.col(j)).squaredNorm();
    start[0] = static_cast<uint32_t>(j);
    for (size_t i = 1; i < n; ++i) {
      float c;
      uint32_t s;
      pick(prev_cost[i - 1], prev_start[i - 1], prev_cost[i], prev_start[i], &c, &s);
      pick(c, s, cost[i - 1], start[i - 1], &c, &s);
      cost[i] = (qt.col(i) - st.col(j)).squaredNorm() + c;
      start[i] = s;
    }
    if (cost[n - 1] < best.cost) {
      best.cost = cost[n - 1];
      best.begin = start[n - 1];
      best.end = static_cast<uint32_t>(j + 1);
    }
    std::swap(cost, prev_cost);
    std::swap(start, prev_start);
  }
  return best;
}

}  // namespace motiondb::query
