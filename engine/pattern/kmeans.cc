#include "engine/pattern/kmeans.h"

#include <algorithm>
#include <limits>
#include <map>
#include <random>
#include <string>

namespace motiondb::pattern {
namespace {

double Uniform01(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

// k-means++: each next center is drawn with probability proportional to the
// squared distance to the nearest center chosen so far.
Eigen::MatrixXf SeedCenters(const Eigen::MatrixXf& points, int k, uint64_t seed) {
  std::mt19937_64 rng(seed);
  const Eigen::Index n = points.rows();
  Eigen::MatrixXf centers(k, points.cols());
  centers.row(0) = points.row(static_cast<Eigen::Index>(Uniform01(rng) * n));
  Eigen::VectorXd nearest = (points.rowwise() - centers.row(0)).rowwise().squaredNorm().cast<double>();
  for (int c = 1; c < k; ++c) {
    const double total = nearest.sum();
    Eigen::Index pick = n - 1;
    if (total > 0.0) {
      double target = Uniform01(rng) * total;
      for (Eigen::Index i = 0; i < n; ++i) {
        target -= nearest[i];
        if (target < 0.0) { pick = i; break; }
      }
    } else {
      pick = static_cast<Eigen::Index>(Uniform01(rng) * n);  // all points coincide
    }
    centers.row(c) = points.row(pick);
    nearest = nearest.cwiseMin(
        (points.rowwise() - centers.row(c)).rowwise().squaredNorm().cast<double>());
  }
  return centers;
}

// Assigns every point to its nearest center; returns whether anything changed.
bool AssignNearest(const Eigen::MatrixXf& points, const Eigen::MatrixXf& centers,
                   std::vector<uint32_t>* assignment) {
  // |x - c|^2 = |x|^2 - 2 x.c + |c|^2; |x|^2 is the same for every center.
  const Eigen::MatrixXf cross = points * centers.transpose();
  const Eigen::VectorXf center_norm = centers.rowwise().squaredNorm();
  bool changed = false;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    Eigen::Index best;
    (center_norm.transpose() - 2.0f * cross.row(i)).minCoeff(&best);
    if ((*assignment)[i] != static_cast<uint32_t>(best)) {
      (*assignment)[i] = static_cast<uint32_t>(best);
      changed = true;
    }
  }
  return changed;
}

void UpdateCenters(const Eigen::MatrixXf& points, const std::vector<uint32_t>& assignment,
                   Eigen::MatrixXf* centers) {
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(centers->rows(), centers->cols());
  std::vector<int64_t> count(centers->rows(), 0);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    sum.row(assignment[i]) += points.row(i).cast<double>();
    ++count[assignment[i]];
  }
  for (Eigen::Index c = 0; c < centers->rows(); ++c) {
    // An emptied cluster keeps its center (it may win points back).
    if (count[c] > 0) centers->row(c) = (sum.row(c) / double(count[c])).cast<float>();
  }
}

// Minimum-cost assignment of each of the `rows` rows to a distinct column
// (rows <= cols), cost(r, c) given row-major; O(rows^2 cols). Returns the column
// of each row.
std::vector<int> Hungarian(const std::vector<int64_t>& cost, int rows, int cols) {
  const int64_t inf = std::numeric_limits<int64_t>::max() / 4;
  std::vector<int64_t> u(rows + 1, 0), v(cols + 1, 0);
  std::vector<int> match(cols + 1, 0), way(cols + 1, 0);  // match[c]: row (1-based) at c
  for (int r = 1; r <= rows; ++r) {
    match[0] = r;
    int c0 = 0;
    std::vector<int64_t> minv(cols + 1, inf);
    std::vector<char> used(cols + 1, 0);
    do {
      used[c0] = 1;
      const int r0 = match[c0];
      int64_t delta = inf;
      int c1 = 0;
      for (int c = 1; c <= cols; ++c) {
        if (used[c]) continue;
        const int64_t cur = cost[size_t(r0 - 1) * cols + (c - 1)] - u[r0] - v[c];
        if (cur < minv[c]) minv[c] = cur, way[c] = c0;
        if (minv[c] < delta) delta = minv[c], c1 = c;
      }
      for (int c = 0; c <= cols; ++c) {
        if (used[c]) u[match[c]] += delta, v[c] -= delta;
        else minv[c] -= delta;
      }
      c0 = c1;
    } while (match[c0] != 0);
    do {
      const int c1 = way[c0];
      match[c0] = match[c1];
      c0 = c1;
    } while (c0 != 0);
  }
  std::vector<int> column(rows, -1);
  for (int c = 1; c <= cols; ++c) {
    if (match[c] != 0) column[match[c] - 1] = c - 1;
  }
  return column;
}

}  // namespace

Status KMeans(const Eigen::MatrixXf& points, int k, uint64_t seed, KMeansResult* out,
              int max_iterations) {
  if (k < 1 || k > points.rows()) {
    return Status::InvalidArgument("k-means: k = " + std::to_string(k) + " for " +
                                   std::to_string(points.rows()) + " points");
  }
  if (!points.allFinite()) return Status::InvalidArgument("k-means: non-finite point");
  KMeansResult result;
  result.centers = SeedCenters(points, k, seed);
  result.assignment.assign(points.rows(), std::numeric_limits<uint32_t>::max());
  while (result.iterations < max_iterations &&
         AssignNearest(points, result.centers, &result.assignment)) {
    UpdateCenters(points, result.assignment, &result.centers);
    ++result.iterations;
  }
  *out = std::move(result);
  return Status::OK();
}

double Purity(const std::vector<int32_t>& labels, const std::vector<uint32_t>& assignment) {
  if (labels.empty()) return 1.0;
  std::map<uint32_t, std::map<int32_t, int64_t>> counts;
  for (size_t i = 0; i < labels.size(); ++i) ++counts[assignment[i]][labels[i]];
  int64_t majority = 0;
  for (const auto& [cluster, by_label] : counts) {
    int64_t best = 0;
    for (const auto& [label, n] : by_label) best = std::max(best, n);
    majority += best;
  }
  return double(majority) / double(labels.size());
}

double MatchedAccuracy(const std::vector<int32_t>& labels,
                       const std::vector<uint32_t>& assignment) {
  if (labels.empty()) return 1.0;
  std::map<int32_t, std::map<uint32_t, int64_t>> overlap;  // label -> cluster -> count
  for (size_t i = 0; i < labels.size(); ++i) ++overlap[labels[i]][assignment[i]];
  // Only each label's best L clusters can matter (L = number of labels): were a
  // label matched elsewhere, one of its best L would be free and at least as good.
  const size_t label_count = overlap.size();
  std::map<uint32_t, int> column_of;
  for (const auto& [label, by_cluster] : overlap) {
    std::vector<std::pair<int64_t, uint32_t>> ranked;
    for (const auto& [cluster, n] : by_cluster) ranked.emplace_back(-n, cluster);
    std::sort(ranked.begin(), ranked.end());
    for (size_t i = 0; i < std::min(label_count, ranked.size()); ++i) {
      column_of.emplace(ranked[i].second, 0);
    }
  }
  int cols = 0;
  for (auto& [cluster, column] : column_of) column = cols++;
  const int rows = static_cast<int>(label_count);
  cols = std::max(cols, rows);  // dummy columns: a label left without a cluster
  std::vector<int64_t> cost(size_t(rows) * cols, 0);
  int r = 0;
  for (const auto& [label, by_cluster] : overlap) {
    for (const auto& [cluster, n] : by_cluster) {
      auto it = column_of.find(cluster);
      if (it != column_of.end()) cost[size_t(r) * cols + it->second] = -n;
    }
    ++r;
  }
  const std::vector<int> column = Hungarian(cost, rows, cols);
  int64_t correct = 0;
  for (int row = 0; row < rows; ++row) correct -= cost[size_t(row) * cols + column[row]];
  return double(correct) / double(labels.size());
}

}  // namespace motiondb::pattern
