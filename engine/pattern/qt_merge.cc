// The second QT pass (docs/design.md#motion-patterns): near-duplicate clusters — the same
// motion split by the greedy order, or performed with small personal
// differences — are united by clustering their representatives.
#include <algorithm>

#include "engine/pattern/qt_internal.h"

namespace motiondb::pattern {

Status MergeClusters(const Eigen::MatrixXf& matrix, std::vector<Cluster> clusters,
                     float merge_diameter, std::vector<Cluster>* merged,
                     const QtOptions& options) {
  MOTIONDB_RETURN_IF_ERROR(internal::CheckQtInput(matrix, merge_diameter));
  Eigen::MatrixXf representatives(clusters.size(), matrix.cols());
  for (size_t c = 0; c < clusters.size(); ++c) {
    if (clusters[c].members.empty() || clusters[c].representative >= matrix.rows()) {
      return Status::InvalidArgument("merge clusters: cluster " + std::to_string(c) +
                                     " is empty or names a point out of range");
    }
    representatives.row(c) = matrix.row(clusters[c].representative);
  }
  std::vector<Cluster> groups;
  MOTIONDB_RETURN_IF_ERROR(QtCluster(representatives, merge_diameter, &groups, options));

  const PointSet points(matrix);
  std::vector<Cluster> out;
  out.reserve(groups.size());
  for (const Cluster& group : groups) {
    Cluster united;
    for (uint32_t c : group.members) {
      united.members.insert(united.members.end(), clusters[c].members.begin(),
                            clusters[c].members.end());
    }
    std::sort(united.members.begin(), united.members.end());
    if (group.members.size() == 1) {
      united.representative = clusters[group.members[0]].representative;
      united.radius = clusters[group.members[0]].radius;
    } else {
      internal::SetMedoid(points, &united);
    }
    out.push_back(std::move(united));
  }
  std::sort(out.begin(), out.end(), [](const Cluster& a, const Cluster& b) {
    if (a.members.size() != b.members.size()) return a.members.size() > b.members.size();
    return a.members.front() < b.members.front();
  });
  *merged = std::move(out);
  return Status::OK();
}

Status QtPatterns(const Eigen::MatrixXf& points, float max_diameter, float merge_diameter,
                  std::vector<Cluster>* patterns, const QtOptions& options) {
  std::vector<Cluster> clusters;
  MOTIONDB_RETURN_IF_ERROR(QtCluster(points, max_diameter, &clusters, options));
  return MergeClusters(points, std::move(clusters), merge_diameter, patterns, options);
}

}  // namespace motiondb::pattern
