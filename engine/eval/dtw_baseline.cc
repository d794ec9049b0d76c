#include "engine/eval/dtw_baseline.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <span>
#include <thread>

#include "engine/db/database_impl.h"
#include "engine/features/body_points.h"
#include "engine/features/features.h"
#include "engine/features/frame_features.h"
#include "engine/features/resample.h"
#include "engine/index/index_store.h"
#include "engine/query/dtw.h"
#include "engine/store/catalog.h"

namespace motiondb::eval {

namespace {

using features::Point;
using features::RowMatrix;

// The leaf each body point belongs to, following body::LandmarkLeaf's rule for
// the landmark it stands for (the elbow is the forearm's joint, so left_hand;
// the knee the shin's, so left_foot). Excluded points (see BaselinePoints) have
// no leaf.
struct PointLeaf {
  Point point;
  bool compared;
  Node leaf;
};
constexpr std::array<PointLeaf, features::kPointCount> kPointLeaves = {{
    {Point::kPelvis, false, Node::kTorso},
    {Point::kChest, true, Node::kTorso},
    {Point::kNeck, true, Node::kHead},
    {Point::kHead, true, Node::kHead},
    {Point::kLeftArmRoot, false, Node::kLeftArm},
    {Point::kLeftShoulder, true, Node::kLeftArm},
    {Point::kLeftElbow, true, Node::kLeftHand},
    {Point::kLeftWrist, true, Node::kLeftHand},
    {Point::kLeftHandEnd, true, Node::kLeftHand},
    {Point::kRightArmRoot, false, Node::kRightArm},
    {Point::kRightShoulder, true, Node::kRightArm},
    {Point::kRightElbow, true, Node::kRightHand},
    {Point::kRightWrist, true, Node::kRightHand},
    {Point::kRightHandEnd, true, Node::kRightHand},
    {Point::kLeftHip, true, Node::kLeftLeg},
    {Point::kLeftKnee, true, Node::kLeftFoot},
    {Point::kLeftAnkle, true, Node::kLeftFoot},
    {Point::kLeftToe, false, Node::kLeftFoot},
    {Point::kRightHip, true, Node::kRightLeg},
    {Point::kRightKnee, true, Node::kRightFoot},
    {Point::kRightAnkle, true, Node::kRightFoot},
    {Point::kRightToe, false, Node::kRightFoot},
}};

// Pelvis-relative positions of `points_used`, in the hips' heading frame of the
// same frame, in leg lengths: one row per source frame.
RowMatrix HeadingFramePositions(const features::BodyPoints& points, const std::vector<int>& points_used) {
  const features::BodyMeasure m = features::MeasureBody(points);
  const RowMatrix frame_rows = features::FrameRows(points, m);
  RowMatrix out(points.frames(), 3 * static_cast<Eigen::Index>(points_used.size()));
  for (uint32_t f = 0; f < points.frames(); ++f) {
    const double heading = frame_rows(f, features::kRowHeadingCol);
    Eigen::Matrix3d to_local;
    to_local.row(0) = features::HeadingForward(m, heading).transpose();
    to_local.row(1) = features::HeadingLeft(m, heading).transpose();
    to_local.row(2) = m.up.transpose();
    const Eigen::Vector3d origin = points.at(f, Point::kPelvis);
    for (size_t i = 0; i < points_used.size(); ++i) {
      const Eigen::Vector3d d = to_local * (points.at(f, static_cast<Point>(points_used[i])) - origin);
      out.block<1, 3>(f, 3 * static_cast<Eigen::Index>(i)) = (d / m.leg_length).transpose();
    }
  }
  return out;
}

// The root-travel columns of the joint-angle features, back in their units
// (features.h scales each term by TermWeight), at features::kAnalysisFps.
RowMatrix RootMotion(const features::SequenceFeatures& f) {
  const Eigen::MatrixXf& torso = f.Leaf(Node::kTorso);
  const double unweight = 1.0 / features::TermWeight(Node::kTorso);
  return (torso.middleCols(features::kTorsoVelocityCol, kRootMotionColumns).cast<double>() * unweight).eval();
}

}  // namespace

std::vector<int> BaselinePoints(Node node) {
  const std::span<const Node> leaves = NodeLeaves(node);
  std::vector<int> out;
  for (const PointLeaf& p : kPointLeaves)
    if (p.compared && std::find(leaves.begin(), leaves.end(), p.leaf) != leaves.end())
      out.push_back(static_cast<int>(p.point));
  return out;
}

int BaselineColumns(const BaselineOptions& options) {
  return 3 * static_cast<int>(BaselinePoints(options.node).size()) +
         (options.root_motion ? kRootMotionColumns : 0);
}

Status BaselineFeatures(const Motion& motion, const body::BodyMap& map, const BaselineOptions& options,
                        Eigen::MatrixXf* out) {
  // The joint-angle features validate the motion and map and carry the root
  // travel; computing them costs a second FK pass, which is small next to the
  // DTW this feeds (and keeps one definition of root travel).
  features::SequenceFeatures angle_features;
  MOTIONDB_RETURN_IF_ERROR(features::ComputeFeatures(motion, map, &angle_features));
  const int cols = BaselineColumns(options);
  const uint32_t frames =
      features::AnalysisFrameCount(motion.frame_count, angle_features.source_fps, kBaselineFps);
  out->setZero(frames, cols);
  if (frames == 0) return Status::OK();

  features::BodyPoints points;
  MOTIONDB_RETURN_IF_ERROR(points.Resolve(motion, map));
  const std::vector<int> used = BaselinePoints(options.node);
  const RowMatrix positions = features::ResampleRows(HeadingFramePositions(points, used),
                                                     angle_features.source_fps, kBaselineFps, frames);
  out->leftCols(positions.cols()) = positions.cast<float>();
  if (options.root_motion) {
    const RowMatrix root =
        features::ResampleRows(RootMotion(angle_features), angle_features.fps, kBaselineFps, frames);
    out->rightCols(kRootMotionColumns) = root.cast<float>();
  }
  return Status::OK();
}

float BaselineDistance(const Eigen::MatrixXf& a, const Eigen::MatrixXf& b, const BaselineOptions& options) {
  return query::DtwDistance(a, b, query::DtwOptions{.band = options.band});
}

Status DtwBaseline::Build(const Database& db) {
  std::unique_ptr<Snapshot> snapshot;
  MOTIONDB_RETURN_IF_ERROR(db.BeginSnapshot(&snapshot));
  std::vector<store::SequenceRow> rows;
  MOTIONDB_RETURN_IF_ERROR(store::ListSequences(SnapshotTxn(*snapshot), &rows));
  for (const store::SequenceRow& row : rows) {
    Motion motion;
    MOTIONDB_RETURN_IF_ERROR(store::LoadMotion(SnapshotTxn(*snapshot), row, 0, row.info.frame_count, &motion));
    // Mapped as the index maps it.
    body::BodyMap map;
    Status s = index::StoredBodyMap(row, motion.skeleton, &map);
    Eigen::MatrixXf f;
    if (s.ok()) s = BaselineFeatures(motion, map, options_, &f);
    if (s.ok())
      Add(row.info.id, std::move(f));
    else
      skipped_.push_back(row.info.name + ": " + s.message());
  }
  return Status::OK();
}

void DtwBaseline::Add(uint64_t id, Eigen::MatrixXf features) {
  auto [it, added] = row_of_.emplace(id, ids_.size());
  if (!added) {
    frames_[it->second] = features.transpose();
    features_[it->second] = std::move(features);
    return;
  }
  ids_.push_back(id);
  frames_.push_back(features.transpose());
  features_.push_back(std::move(features));
}

Status DtwBaseline::Neighbors(uint64_t id, std::vector<Neighbor>* out) const {
  auto it = row_of_.find(id);
  if (it == row_of_.end()) return Status::NotFound("dtw baseline: no features for sequence " + std::to_string(id));
  NeighborsOf(features_[it->second], id, out);
  return Status::OK();
}

void DtwBaseline::NeighborsOf(const Eigen::MatrixXf& query, uint64_t exclude_id, std::vector<Neighbor>* out) const {
  out->clear();
  out->reserve(ids_.size());
  for (size_t i = 0; i < ids_.size(); ++i)
    if (ids_[i] != exclude_id) out->push_back({ids_[i], BaselineDistance(query, features_[i], options_)});
  std::sort(out->begin(), out->end(), [](const Neighbor& a, const Neighbor& b) {
    return a.distance != b.distance ? a.distance < b.distance : a.id < b.id;
  });
}

namespace {

// DTW's first and last cells are on every path: a lower bound of it.
float LbKim(const Eigen::MatrixXf& a, const Eigen::MatrixXf& b) {
  if (a.rows() == 0 || b.rows() == 0) return query::kNoAlignment;
  const float first = (a.row(0) - b.row(0)).squaredNorm();
  if (a.rows() == 1 && b.rows() == 1) return first;
  return first + (a.row(a.rows() - 1) - b.row(b.rows() - 1)).squaredNorm();
}

bool Before(const Neighbor& a, const Neighbor& b) {
  return a.distance != b.distance ? a.distance < b.distance : a.id < b.id;
}

}  // namespace

Status DtwBaseline::KNearest(uint64_t id, size_t k, int threads, std::vector<Neighbor>* out) const {
  auto it = row_of_.find(id);
  if (it == row_of_.end()) return Status::NotFound("dtw baseline: no features for sequence " + std::to_string(id));
  const Eigen::MatrixXf& query = features_[it->second];
  const Eigen::MatrixXf& query_frames = frames_[it->second];
  threads = std::max(threads, 1);
  std::vector<std::vector<Neighbor>> best(static_cast<size_t>(threads));
  auto search = [&](int t) {
    std::vector<Neighbor>& heap = best[static_cast<size_t>(t)];  // max-heap by Before: the worst on top
    for (size_t i = static_cast<size_t>(t); i < ids_.size(); i += static_cast<size_t>(threads)) {
      if (ids_[i] == id) continue;
      const float worst = heap.size() < k ? query::kNoAlignment : heap.front().distance;
      if (!(LbKim(query, features_[i]) < worst)) continue;
      const size_t rows = static_cast<size_t>(query.rows()), m = static_cast<size_t>(features_[i].rows());
      const size_t dims = static_cast<size_t>(query.cols());
      const float d = query::DtwDistance(query::FrameView{query_frames.data(), rows, dims},
                                         query::FrameView{frames_[i].data(), m, dims},
                                         query::BandRadius(rows, m, options_.band), worst);
      const Neighbor n{ids_[i], d};
      if (heap.size() < k) {
        heap.push_back(n);
        std::push_heap(heap.begin(), heap.end(), Before);
      } else if (Before(n, heap.front())) {
        std::pop_heap(heap.begin(), heap.end(), Before);
        heap.back() = n;
        std::push_heap(heap.begin(), heap.end(), Before);
      }
    }
  };
  std::vector<std::thread> workers;
  for (int t = 1; t < threads; ++t) workers.emplace_back(search, t);
  search(0);
  for (std::thread& w : workers) w.join();
  out->clear();
  for (const auto& b : best) out->insert(out->end(), b.begin(), b.end());
  std::sort(out->begin(), out->end(), Before);
  if (out->size() > k) out->resize(k);
  return Status::OK();
}

Status EvaluateDtwBaseline(const Database& db, const ingest::LabelTable& labels, const EvalOptions& options,
                           const BaselineOptions& method, EvalReport* report, BaselineRun* run) {
  using Clock = std::chrono::steady_clock;
  DtwBaseline baseline(method);
  const auto start = Clock::now();
  MOTIONDB_RETURN_IF_ERROR(baseline.Build(db));
  run->feature_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  run->sequences = baseline.size();
  run->skipped = baseline.skipped();
  auto rank = [&](uint64_t id, std::vector<uint64_t>* ranked, double* seconds) {
    if (!baseline.Holds(id)) return Status::OK();  // skipped: ranks nothing
    std::vector<Neighbor> neighbors;
    const auto t0 = Clock::now();
    MOTIONDB_RETURN_IF_ERROR(baseline.Neighbors(id, &neighbors));
    *seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    for (const Neighbor& n : neighbors) ranked->push_back(n.id);
    return Status::OK();
  };
  return EvaluateRanker(db, labels, options, rank, report);
}

}  // namespace motiondb::eval
