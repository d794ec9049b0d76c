// The brute-force DTW baseline that motiondb's retrieval is compared against
// (`motiondb eval --baseline dtw`): multivariate DTW on heading-normalised
// joint positions at 10 fps, leave-one-out k-NN over every stored sequence.
//
// Features of one sequence (BaselineFeatures), one row per 10 fps frame:
//   - the world positions of the body points of the node (features/body_points.h:
//     landmark joints, hand ends) from forward kinematics, minus the pelvis,
//     written in the root's heading frame (forward, left, up; yaw only, from
//     the hip axis as in features/frame_features.h) and divided by the
//     sequence's leg length, so position, facing and body size cancel;
//   - with root motion, five more columns from the joint-angle features' root
//     travel (features.h, torso columns 6-10): pelvis velocity in the travel
//     heading frame in leg lengths per step, turn rate in radians per step,
//     pelvis height above the floor in leg lengths. All of them are, like the
//     positions, lengths in leg lengths (or radians ~ arc lengths), so every
//     column carries unit weight.
// The rows are low-passed and resampled to kBaselineFps by features/resample.h.
//
// Distance (BaselineDistance): query/dtw.h DtwDistance — the sum, along the
// warping path, of squared Euclidean frame distances — with the band of
// BaselineOptions (default unconstrained: full DTW, which is affordable at
// 10 fps and is the reference the comparison asks for).
//
// BaselineOptions, EvaluateDtwBaseline and kBaselineFps are public
// (motiondb/eval.h).
//
// DtwBaseline holds the features of every stored sequence and answers a
// brute-force k-NN query: the distances to all others, ascending.
//
// Failure: BaselineFeatures returns the features stage's InvalidArgument for a
// motion or body map that does not fit; DtwBaseline::Build returns store
// errors, and records sequences whose skeleton cannot be mapped in skipped()
// instead of failing (the index builder does the same).
// Thread safety: const methods of a built DtwBaseline may run concurrently.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "engine/body/body_map.h"
#include "engine/eval/evaluate.h"
#include "motiondb/database.h"
#include "motiondb/eval.h"
#include "motiondb/ingest.h"
#include "motiondb/motion.h"
#include "motiondb/status.h"

namespace motiondb::eval {

// The root-motion columns appended with BaselineOptions::root_motion.
inline constexpr int kRootMotionColumns = 5;

// The body points compared for `node`: the points of its leaves (features::Point
// values), in Point order. Excluded everywhere: the pelvis (the origin, always
// zero), the arm roots (a clavicle on some rigs, the chest on others, so not the
// same point across skeletons) and the toes (unresolved on rigs without toe or
// foot-end joints).
std::vector<int> BaselinePoints(Node node);

// Columns of a feature matrix for these options.
int BaselineColumns(const BaselineOptions& options);

// The baseline features of `motion`, mapped by `map`: rows = frames at
// kBaselineFps (0 for an empty motion), BaselineColumns(options) columns.
Status BaselineFeatures(const Motion& motion, const body::BodyMap& map,
                        const BaselineOptions& options, Eigen::MatrixXf* out);

// DTW cost between two feature matrices (+inf when either is empty).
float BaselineDistance(const Eigen::MatrixXf& a, const Eigen::MatrixXf& b,
                       const BaselineOptions& options);

struct Neighbor {
  uint64_t id = 0;
  float distance = 0;
};

class DtwBaseline {
 public:
  explicit DtwBaseline(const BaselineOptions& options) : options_(options) {}

  // Computes the features of every sequence stored in `db` (in one snapshot).
  Status Build(const Database& db);
  // Adds one sequence's features (for tests and benchmarks without a database);
  // replaces those of an id already held.
  void Add(uint64_t id, Eigen::MatrixXf features);

  // Every other held sequence by ascending distance to sequence `id` (ties by
  // id). NotFound when `id` is not held (never stored, or skipped).
  Status Neighbors(uint64_t id, std::vector<Neighbor>* out) const;
  // The same for an outside query's features.
  void NeighborsOf(const Eigen::MatrixXf& query, uint64_t exclude_id, std::vector<Neighbor>* out) const;
  // The `k` nearest other sequences to sequence `id`, exactly those of
  // Neighbors, as a brute-force k-NN search does it fast: over `threads`
  // threads, each candidate first bounded by LB_Kim (the first and the last
  // frames align in every path, so their distances bound DTW from below) and
  // skipped when the bound cannot beat the k-th best of its thread, else
  // aligned with early abandoning against it. NotFound as Neighbors.
  Status KNearest(uint64_t id, size_t k, int threads, std::vector<Neighbor>* out) const;

  size_t size() const { return ids_.size(); }
  bool Holds(uint64_t id) const { return row_of_.count(id) > 0; }
  // "name: why" for each stored sequence that could not be featurised.
  const std::vector<std::string>& skipped() const { return skipped_; }
  const BaselineOptions& options() const { return options_; }

 private:
  BaselineOptions options_;
  std::vector<uint64_t> ids_;
  std::vector<Eigen::MatrixXf> features_;
  std::vector<Eigen::MatrixXf> frames_;  // features_ transposed: each frame contiguous
  std::unordered_map<uint64_t, size_t> row_of_;
  std::vector<std::string> skipped_;
};


}  // namespace motiondb::eval
