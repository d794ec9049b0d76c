// PatternLibrary: the motion patterns of one body node (docs/design.md#motion-patterns) and
// the nearest-pattern search that maps a new segment onto them.
//
// A pattern keeps the descriptor of its representative segment (the cluster's
// minimax medoid, qt_cluster.h), its member count and its radius. Patterns may
// be added at any time (incremental ingest); their ids are their insertion
// order and never change. Nearest-pattern queries use a ball tree over most
// patterns plus a linear scan of the ones added since it was last rebuilt, so
// they stay exact and fast as the library grows.
//
// Ownership: the library owns copies of the descriptors. Thread safety: const
// methods may be called concurrently; Add/Assign need exclusive access.
// Errors: InvalidArgument for a descriptor of the wrong length or with
// non-finite values; the library is unchanged then.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "engine/pattern/qt_cluster.h"
#include "motiondb/status.h"

namespace motiondb::pattern {

class PointSet;
class BallTree;

struct Pattern {
  Eigen::VectorXf representative;  // descriptor of the representative segment
  uint32_t count = 1;              // segments in the pattern
  float radius = 0.0f;             // max distance of a member to the representative
};

struct PatternMatch {
  int64_t index = -1;  // -1 for an empty library
  float distance = std::numeric_limits<float>::infinity();
};

// How far from a representative a new segment may join its pattern: half the
// clustering diameter. Two segments that both join are then within the diameter
// of each other (triangle inequality), so incremental growth keeps QT's bound
// between newcomers.
inline float DefaultJoinDistance(float max_diameter) { return 0.5f * max_diameter; }

class PatternLibrary {
 public:
  explicit PatternLibrary(int descriptor_dim);
  ~PatternLibrary();
  PatternLibrary(PatternLibrary&&) noexcept;
  PatternLibrary& operator=(PatternLibrary&&) noexcept;

  // One pattern per cluster of rows of `descriptors`, in cluster order.
  static Status FromClusters(const Eigen::MatrixXf& descriptors,
                             const std::vector<Cluster>& clusters, PatternLibrary* out);

  int descriptor_dim() const { return dim_; }
  uint32_t size() const { return static_cast<uint32_t>(patterns_.size()); }
  const Pattern& pattern(uint32_t id) const { return patterns_[id]; }

  // Appends one pattern per cluster of rows of `descriptors`, in cluster order
  // (ids size() onwards); nothing is added when a representative is out of range.
  Status AddClusters(const Eigen::MatrixXf& descriptors, const std::vector<Cluster>& clusters);

  // Adds a pattern; *id (optional) receives its id.
  Status Add(Pattern pattern, uint32_t* id = nullptr);
  // Adds patterns (ids size() onwards, in order), the ball tree rebuilt at
  // most once (adding one at a time rebuilds it every sqrt(n log n)); nothing
  // is added when any of them is malformed.
  Status AddAll(std::vector<Pattern> patterns);

  // The pattern whose representative is nearest to `descriptor` (lowest id among
  // equals); index -1 when the library is empty or the descriptor has the wrong
  // length.
  PatternMatch Nearest(const Eigen::VectorXf& descriptor) const;

  // Every pattern whose representative lies within `radius` of `descriptor`,
  // as (id, squared distance), ascending id; empty for a descriptor of the
  // wrong length.
  std::vector<std::pair<uint32_t, float>> Within(const Eigen::VectorXf& descriptor, float radius) const;

  // The segment joins its nearest pattern when it is within `join_distance`
  // (count + 1, radius widened if needed; *joined true, *id the pattern);
  // otherwise *joined is false and the library is unchanged.
  Status Join(const Eigen::VectorXf& descriptor, float join_distance, uint32_t* id, bool* joined);

  // Incremental use: the segment joins its nearest pattern when it is within
  // `join_distance` (count + 1, radius widened if needed) or founds a new
  // pattern with itself as representative. *id gets the pattern, *founded
  // whether it is new.
  Status Assign(const Eigen::VectorXf& descriptor, float join_distance, uint32_t* id,
                bool* founded);

 private:
  Status Check(const Eigen::VectorXf& descriptor) const;
  void ReindexIfTailLong();

  int dim_;
  std::vector<Pattern> patterns_;
  std::unique_ptr<PointSet> points_;  // representatives, in id order
  std::unique_ptr<BallTree> tree_;      // over ids [0, tree_->size())
};

// Free-function form of PatternLibrary::Nearest.
inline PatternMatch NearestPattern(const Eigen::VectorXf& descriptor,
                                   const PatternLibrary& patterns) {
  return patterns.Nearest(descriptor);
}

}  // namespace motiondb::pattern
