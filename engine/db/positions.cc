// ComputePositions, Database::Positions and Database::Curve: what pictures of
// motion are drawn from (positions.h).
#include "motiondb/positions.h"

#include <algorithm>

#include "engine/body/body_map.h"
#include "engine/core/rotation.h"
#include "engine/db/database_impl.h"
#include "engine/db/frame_range.h"
#include "engine/features/features.h"
#include "engine/index/index_store.h"
#include "engine/segment/segment.h"
#include "engine/store/catalog.h"
#include "motiondb/database.h"

namespace motiondb {

namespace {

// Each joint's leaf: the leaf of its nearest landmark, itself or an ancestor
// (a finger belongs to the hand, a spine joint between two landmarks to the
// torso). The landmarks alone decide it, so a sequence mapped by a mapping
// file is drawn as it was indexed.
std::vector<Node> JointLeaves(const Skeleton& skeleton, const std::array<int, body::kLandmarkCount>& landmarks) {
  const size_t n = skeleton.joints.size();
  std::vector<int> landmark_of(n, -1);
  for (int l = 0; l < body::kLandmarkCount; ++l)
    if (landmarks[l] >= 0 && static_cast<size_t>(landmarks[l]) < n) landmark_of[landmarks[l]] = l;
  std::vector<Node> leaves(n, Node::kBody);
  for (size_t j = 0; j < n; ++j) {  // parents come before their children
    if (landmark_of[j] >= 0) leaves[j] = body::LandmarkLeaf(static_cast<body::Landmark>(landmark_of[j]));
    else if (skeleton.joints[j].parent >= 0) leaves[j] = leaves[skeleton.joints[j].parent];
  }
  return leaves;
}

Status Positions(const Motion& motion, const std::vector<Node>& joint_leaves, uint32_t first_frame,
                 JointPositions* out) {
  const Skeleton& sk = motion.skeleton;
  if (motion.values.size() != static_cast<size_t>(motion.frame_count) * sk.channel_count())
    return Status::InvalidArgument("motion has " + std::to_string(motion.values.size()) + " values, not frames x channels");
  JointPositions p;
  std::vector<int> end_sites;  // joints with an end site, in order
  for (size_t j = 0; j < sk.joints.size(); ++j) {
    p.names.push_back(sk.joints[j].name);
    p.parents.push_back(sk.joints[j].parent);
    p.nodes.push_back(joint_leaves[j]);
    if (sk.joints[j].end_site) end_sites.push_back(static_cast<int>(j));
  }
  for (int j : end_sites) {
    p.names.push_back(sk.joints[j].name + ".end");
    p.parents.push_back(j);
    p.nodes.push_back(joint_leaves[j]);
  }
  p.first_frame = first_frame;
  p.frame_count = motion.frame_count;
  p.frame_time = motion.frame_time;
  p.xyz.reserve(static_cast<size_t>(motion.frame_count) * p.points() * 3);
  Pose pose;
  for (uint32_t f = 0; f < motion.frame_count; ++f) {
    ForwardKinematics(sk, motion.frame(f), &pose);
    auto put = [&](const Eigen::Vector3d& v) {
      for (int a = 0; a < 3; ++a) p.xyz.push_back(static_cast<float>(v[a]));
    };
    for (const auto& v : pose.position) put(v);
    for (int j : end_sites) put(EndSitePosition(sk, pose, j));
  }
  *out = std::move(p);
  return Status::OK();
}

}  // namespace

Status ComputePositions(const Motion& motion, JointPositions* out) {
  body::BodyMap map;
  std::array<int, body::kLandmarkCount> landmarks;
  landmarks.fill(-1);
  // As ingest and query map it: from names and the capture's own standing poses.
  if (body::MapMotion(motion, nullptr, &map).ok()) landmarks = map.landmarks;
  return Positions(motion, JointLeaves(motion.skeleton, landmarks), 0, out);
}

Status Database::Positions(uint64_t id, uint32_t begin, uint32_t end, JointPositions* out) const {
  return impl_->Call([&]() -> Status {
    std::unique_ptr<store::ReadTxn> txn;
    MOTIONDB_RETURN_IF_ERROR(impl_->env->BeginRead(&txn));
    store::SequenceRow row;
    MOTIONDB_RETURN_IF_ERROR(store::LoadSequence(*txn, id, &row));
    MOTIONDB_RETURN_IF_ERROR(ResolveFrameRange(id, row.info.frame_count, begin, &end));
    Motion motion;
    MOTIONDB_RETURN_IF_ERROR(store::LoadMotion(*txn, row, begin, end, &motion));
    body::BodyMap map;
    std::array<int, body::kLandmarkCount> landmarks;
    landmarks.fill(-1);
    if (index::StoredBodyMap(row, motion.skeleton, &map).ok()) landmarks = map.landmarks;
    return motiondb::Positions(motion, JointLeaves(motion.skeleton, landmarks), begin, out);
  });
}

Status Database::Curve(uint64_t id, Node node, NodeCurve* out) const {
  MOTIONDB_RETURN_IF_ERROR(CheckNode(node));
  std::unique_ptr<store::ReadTxn> txn;
  MOTIONDB_RETURN_IF_ERROR(impl_->env->BeginRead(&txn));
  index::IndexMeta meta;
  bool exists = false;
  MOTIONDB_RETURN_IF_ERROR(index::LoadIndexMeta(*txn, &meta, &exists));
  if (!exists) return Status::NotFound("the database has no index (run `motiondb index build`)");
  store::SequenceRow row;
  MOTIONDB_RETURN_IF_ERROR(store::LoadSequence(*txn, id, &row));
  index::PatternList list;
  MOTIONDB_RETURN_IF_ERROR(index::LoadPatternList(*txn, id, node, &list));
  Motion motion;
  MOTIONDB_RETURN_IF_ERROR(store::LoadMotion(*txn, row, 0, row.info.frame_count, &motion));
  txn.reset();  // the analysis below may take a while: do not hold the snapshot
  body::BodyMap map;
  MOTIONDB_RETURN_IF_ERROR(index::StoredBodyMap(row, motion.skeleton, &map));
  features::SequenceFeatures features;
  MOTIONDB_RETURN_IF_ERROR(features::ComputeFeatures(motion, map, &features));
  segment::SegmentAnalysis analysis;
  if (features.frames > 0)
    MOTIONDB_RETURN_IF_ERROR(segment::AnalyzeSequence(features.Node(node), meta.params.segment, &analysis));
  NodeCurve c;
  c.node = node;
  c.fps = features.fps;
  c.dims = std::min<int>(3, static_cast<int>(analysis.embedding.cols()));
  for (Eigen::Index f = 0; f < analysis.embedding.rows(); ++f) {
    std::array<float, 3> p{};
    for (int d = 0; d < c.dims; ++d) p[d] = analysis.embedding(f, d);
    c.points.push_back(p);
    c.source_frames.push_back(features.SourceFrame(static_cast<uint32_t>(f)));
  }
  for (size_t i = 0; i < list.patterns.size(); ++i) {
    c.begins.push_back(list.begins[i]);
    c.ends.push_back(list.ends[i]);
    c.patterns.push_back(list.patterns[i]);
    c.cuts.push_back(i == 0 ? 0 : features.AnalysisFrame(list.begins[i]));
  }
  *out = std::move(c);
  return Status::OK();
}

}  // namespace motiondb
