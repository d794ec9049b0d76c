#include "tools/bench/scale_brute.h"

#include <algorithm>

#include "engine/body/body_map.h"
#include "engine/features/features.h"
#include "engine/query/dtw.h"

namespace motiondb::bench {

namespace {

// Whole-body features at 10 fps: DTW's cost grows with the square of the
// frame count, and 10 fps still resolves the 1-3 Hz of gait and gestures
// (Nyquist 5 Hz), which is the usual rate of DTW baselines on motion capture.
constexpr int kDecimation = static_cast<int>(features::kAnalysisFps / 10.0);

Status BodyFeatures(const Motion& motion, Eigen::MatrixXf* out) {
  body::BodyMap map;
  MOTIONDB_RETURN_IF_ERROR(body::MapSkeleton(motion.skeleton, nullptr, &map));
  features::SequenceFeatures f;
  MOTIONDB_RETURN_IF_ERROR(features::ComputeFeatures(motion, map, &f));
  const Eigen::MatrixXf all = f.Node(Node::kBody);
  const Eigen::Index rows = (all.rows() + kDecimation - 1) / kDecimation;
  out->resize(rows, all.cols());
  for (Eigen::Index r = 0; r < rows; ++r) out->row(r) = all.row(r * kDecimation);
  return Status::OK();
}

}  // namespace

Status BruteForceKnn::Add(uint64_t id, const Motion& motion) {
  Eigen::MatrixXf f;
  MOTIONDB_RETURN_IF_ERROR(BodyFeatures(motion, &f));
  ids_.push_back(id);
  features_.push_back(std::move(f));
  return Status::OK();
}

Status BruteForceKnn::Query(const Motion& motion, uint64_t exclude, size_t k,
                            std::vector<Neighbour>* out) const {
  Eigen::MatrixXf q;
  MOTIONDB_RETURN_IF_ERROR(BodyFeatures(motion, &q));
  out->clear();
  const auto nearer = [](const Neighbour& a, const Neighbour& b) { return a.cost < b.cost; };
  for (size_t i = 0; i < ids_.size(); ++i) {
    if (ids_[i] == exclude) continue;
    // Per-frame cost so that lengths compare; abandon above the k-th best.
    const float norm = static_cast<float>(std::max(q.rows(), features_[i].rows()));
    const float bound = out->size() < k ? query::kNoAlignment : out->back().cost * norm;
    const float cost = query::DtwDistance(q, features_[i], {}, bound);
    if (cost == query::kNoAlignment) continue;
    out->insert(std::upper_bound(out->begin(), out->end(), Neighbour{0, cost / norm}, nearer),
                Neighbour{ids_[i], cost / norm});
    if (out->size() > k) out->pop_back();
  }
  return Status::OK();
}

}  // namespace motiondb::bench
