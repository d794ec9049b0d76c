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
#include "engine/ingest/labels.h"
#include "motiondb/database.h"
#include "motiondb/motion.h"
#include "motiondb/status.h"

namespace motiondb::eval {

// 10 fps keeps the 0.5-3 Hz band of everyday movement (gait at ~1 stride/s,
// waving at 2-3 Hz) below the 5 Hz Nyquist limit, and makes full DTW 9x
// cheaper than at the 30 fps of most captures. The reference figures
// were measured at this rate.
inline constexpr double kBaselineFps = 10.0;
// The root-motion columns appended with BaselineOptions::root_motion.
inline constexpr int kRootMotionColumns = 5;

struct BaselineOptions {
  Node node = Node::kBody;   // whose points are compared (all points for kBody)
  bool root_motion = false;  // append the root-motion columns
  float band = 1.0f;         // Sakoe-Chiba band as in query::DtwOptions; >= 1: full DTW
};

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

  size_t size() const { return ids_.size(); }
  bool Holds(uint64_t id) const { return row_of_.count(id) > 0; }
  // "name: why" for each stored sequence that could not be featurised.
  const std::vector<std::string>& skipped() const { return skipped_; }
  const BaselineOptions& options() const { return options_; }

 private:
  BaselineOptions options_;
  std::vector<uint64_t> ids_;
  std::vector<Eigen::MatrixXf> features_;
  std::unordered_map<uint64_t, size_t> row_of_;
  std::vector<std::string> skipped_;
};

// What EvaluateDtwBaseline did besides the report.
struct BaselineRun {
  size_t sequences = 0;               // featurised
  double feature_seconds = 0;         // computing every sequence's features
  std::vector<std::string> skipped;   // as DtwBaseline::skipped()
};

// evaluate.h's protocol and measures (`options`; its query field is not used)
// with the baseline of `baseline` as the method: the features of every stored
// sequence, then one brute-force k-NN query per labelled sequence. Latency is
// the k-NN search alone (the distances to every other sequence and the sort):
// a stored query's features are computed beforehand, like an index.
Status EvaluateDtwBaseline(const Database& db, const ingest::LabelTable& labels, const EvalOptions& options,
                           const BaselineOptions& baseline, EvalReport* report, BaselineRun* run);

}  // namespace motiondb::eval
