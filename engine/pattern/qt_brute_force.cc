// The QT rule of qt_cluster.h written as plainly as possible: every round grows
// a candidate from every remaining point over a full distance matrix. It is the
// reference the fast implementation is tested against; O(n^2) memory.
#include <algorithm>
#include <limits>

#include "engine/pattern/qt_internal.h"

namespace motiondb::pattern {
namespace {

// The candidate cluster grown from `seed` over the points still in `pool`.
std::vector<uint32_t> GrowCandidate(const std::vector<float>& d2, uint32_t n, uint32_t seed,
                                    const std::vector<uint32_t>& pool, float threshold2) {
  std::vector<uint32_t> members = {seed};
  std::vector<char> taken(n, 0);
  taken[seed] = 1;
  // key[q]: the largest squared distance from q to a member.
  std::vector<float> key(n, 0.0f);
  for (uint32_t q : pool) key[q] = d2[size_t{seed} * n + q];
  for (;;) {
    uint32_t next = n;
    for (uint32_t q : pool) {  // ascending, so `<` keeps the lowest index on ties
      if (!taken[q] && (next == n || key[q] < key[next])) next = q;
    }
    if (next == n || key[next] > threshold2) break;
    members.push_back(next);
    taken[next] = 1;
    for (uint32_t q : pool) key[q] = std::max(key[q], d2[size_t{next} * n + q]);
  }
  std::sort(members.begin(), members.end());
  return members;
}

}  // namespace

Status QtClusterBruteForce(const Eigen::MatrixXf& matrix, float max_diameter,
                           std::vector<Cluster>* clusters) {
  MOTIONDB_RETURN_IF_ERROR(internal::CheckQtInput(matrix, max_diameter));
  const PointSet points(matrix);
  const uint32_t n = points.size();
  std::vector<float> d2(size_t{n} * n);
  for (uint32_t a = 0; a < n; ++a) {
    for (uint32_t b = 0; b < n; ++b) d2[size_t{a} * n + b] = points.SquaredDistance(a, b);
  }
  const float threshold2 = internal::SquaredThreshold(max_diameter);
  std::vector<uint32_t> pool(n);
  for (uint32_t i = 0; i < n; ++i) pool[i] = i;
  std::vector<Cluster> out;
  while (!pool.empty()) {
    std::vector<uint32_t> best;
    for (uint32_t seed : pool) {
      std::vector<uint32_t> candidate = GrowCandidate(d2, n, seed, pool, threshold2);
      if (candidate.size() > best.size()) best = std::move(candidate);
    }
    std::vector<uint32_t> rest;
    std::set_difference(pool.begin(), pool.end(), best.begin(), best.end(),
                        std::back_inserter(rest));
    pool = std::move(rest);
    Cluster cluster;
    cluster.members = std::move(best);
    internal::SetMedoid(points, &cluster);
    out.push_back(std::move(cluster));
  }
  *clusters = std::move(out);
  return Status::OK();
}

}  // namespace motiondb::pattern
