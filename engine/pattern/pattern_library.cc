#include "engine/pattern/pattern_library.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "engine/pattern/point_set.h"
#include "engine/pattern/ball_tree.h"

namespace motiondb::pattern {
namespace {

// Patterns past the tree are scanned linearly until there are this many: a
// rebuild costs ~n log2 n distances and a query scans the tail, so a tail of
// sqrt(n log2 n) balances the two (amortised per added pattern); below 64 a
// scan is cheaper than any tree.
uint32_t TailLimit(uint32_t n) {
  const double balanced = std::sqrt(double(n) * std::log2(double(n) + 2.0));
  return std::max<uint32_t>(64, static_cast<uint32_t>(balanced));
}

}  // namespace

PatternLibrary::PatternLibrary(int descriptor_dim)
    : dim_(descriptor_dim), points_(std::make_unique<PointSet>(descriptor_dim)) {}
PatternLibrary::~PatternLibrary() = default;
PatternLibrary::PatternLibrary(PatternLibrary&&) noexcept = default;
PatternLibrary& PatternLibrary::operator=(PatternLibrary&&) noexcept = default;

Status PatternLibrary::FromClusters(const Eigen::MatrixXf& descriptors,
                                    const std::vector<Cluster>& clusters,
                                    PatternLibrary* out) {
  PatternLibrary library(static_cast<int>(descriptors.cols()));
  MOTIONDB_RETURN_IF_ERROR(library.AddClusters(descriptors, clusters));
  *out = std::move(library);
  return Status::OK();
}

Status PatternLibrary::AddClusters(const Eigen::MatrixXf& descriptors, const std::vector<Cluster>& clusters) {
  for (const Cluster& c : clusters) {
    if (c.representative >= descriptors.rows()) {
      return Status::InvalidArgument("pattern library: representative " +
                                     std::to_string(c.representative) + " out of range");
    }
  }
  std::vector<Pattern> patterns;
  for (const Cluster& c : clusters) {
    Pattern p;
    p.representative = descriptors.row(c.representative).transpose();
    p.count = static_cast<uint32_t>(c.members.size());
    p.radius = c.radius;
    patterns.push_back(std::move(p));
  }
  return AddAll(std::move(patterns));
}

Status PatternLibrary::AddAll(std::vector<Pattern> patterns) {
  for (const Pattern& p : patterns) MOTIONDB_RETURN_IF_ERROR(Check(p.representative));
  patterns_.reserve(patterns_.size() + patterns.size());
  for (Pattern& p : patterns) {
    points_->Append(p.representative.data());
    patterns_.push_back(std::move(p));
  }
  ReindexIfTailLong();
  return Status::OK();
}

Status PatternLibrary::Check(const Eigen::VectorXf& descriptor) const {
  if (descriptor.size() != dim_) {
    return Status::InvalidArgument("pattern library: descriptor has " +
                                   std::to_string(descriptor.size()) + " values, expected " +
                                   std::to_string(dim_));
  }
  if (!descriptor.allFinite()) {
    return Status::InvalidArgument("pattern library: non-finite descriptor value");
  }
  return Status::OK();
}

Status PatternLibrary::Add(Pattern pattern, uint32_t* id) {
  MOTIONDB_RETURN_IF_ERROR(Check(pattern.representative));
  const uint32_t new_id = points_->Append(pattern.representative.data());
  patterns_.push_back(std::move(pattern));
  if (id != nullptr) *id = new_id;
  ReindexIfTailLong();
  return Status::OK();
}

void PatternLibrary::ReindexIfTailLong() {
  const uint32_t indexed = tree_ ? tree_->size() : 0;
  if (size() - indexed > TailLimit(size())) tree_ = std::make_unique<BallTree>(*points_, size());
}

PatternMatch PatternLibrary::Nearest(const Eigen::VectorXf& descriptor) const {
  PatternMatch match;
  if (patterns_.empty() || descriptor.size() != dim_) return match;
  const std::vector<float> query = points_->Padded(descriptor);
  uint32_t best = std::numeric_limits<uint32_t>::max();
  float best_d2 = std::numeric_limits<float>::infinity();
  const uint32_t indexed = tree_ ? tree_->size() : 0;
  if (tree_) tree_->Nearest(query.data(), std::numeric_limits<uint32_t>::max(), &best, &best_d2);
  // The tail holds higher ids than the tree, so `<` keeps the lowest id on ties.
  for (uint32_t p = indexed; p < size(); ++p) {
    float d2;
    if (SquaredDistanceWithin(query.data(), points_->row(p), points_->padded_dim(), best_d2,
                              &d2) &&
        (d2 < best_d2 || best == std::numeric_limits<uint32_t>::max())) {
      best = p, best_d2 = d2;
    }
  }
  match.index = best;
  match.distance = std::sqrt(best_d2);
  return match;
}

std::vector<std::pair<uint32_t, float>> PatternLibrary::Within(const Eigen::VectorXf& descriptor,
                                                               float radius) const {
  std::vector<std::pair<uint32_t, float>> out;
  if (patterns_.empty() || descriptor.size() != dim_ || !(radius >= 0)) return out;
  const std::vector<float> query = points_->Padded(descriptor);
  const float radius2 = radius * radius;
  const uint32_t indexed = tree_ ? tree_->size() : 0;
  if (tree_) tree_->RadiusSearch(query.data(), radius2, std::numeric_limits<uint32_t>::max(), &out);
  for (uint32_t p = indexed; p < size(); ++p) {
    float d2;
    if (SquaredDistanceWithin(query.data(), points_->row(p), points_->padded_dim(), radius2, &d2))
      out.push_back({p, d2});
  }
  std::sort(out.begin(), out.end());
  return out;
}

Status PatternLibrary::Join(const Eigen::VectorXf& descriptor, float join_distance, uint32_t* id,
                            bool* joined) {
  MOTIONDB_RETURN_IF_ERROR(Check(descriptor));
  const PatternMatch match = Nearest(descriptor);
  *joined = match.index >= 0 && match.distance <= join_distance;
  if (!*joined) return Status::OK();
  Pattern& p = patterns_[match.index];
  ++p.count;
  p.radius = std::max(p.radius, match.distance);
  *id = static_cast<uint32_t>(match.index);
  return Status::OK();
}

Status PatternLibrary::Assign(const Eigen::VectorXf& descriptor, float join_distance,
                              uint32_t* id, bool* founded) {
  bool joined = false;
  MOTIONDB_RETURN_IF_ERROR(Join(descriptor, join_distance, id, &joined));
  *founded = !joined;
  if (joined) return Status::OK();
  Pattern p;
  p.representative = descriptor;
  return Add(std::move(p), id);
}

}  // namespace motiondb::pattern
