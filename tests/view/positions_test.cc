// What pictures are drawn from, through the public API: Database::Positions,
// ComputePositions and Database::Curve.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/core/rotation.h"
#include "motiondb/database.h"
#include "motiondb/positions.h"
#include "testing/test_env.h"
#include "tools/synth/synth.h"

namespace motiondb {
namespace {

class PositionsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    OpenOptions open;
    open.create_if_missing = true;
    ASSERT_TRUE(Database::Open(dir_.path() / "db", open, &db_).ok());
    synth::SynthOptions options;
    options.min_seconds = 3, options.max_seconds = 4;
    for (uint64_t i = 0; i < 4; ++i) {
      seqs_.push_back(synth::Generate(i, options));
      IngestResult r;
      IngestOptions ingest;
      ingest.name = seqs_.back().name;
      ASSERT_TRUE(db_->Ingest(seqs_.back().motion, ingest, &r).ok());
      ids_.push_back(r.id);
    }
  }
  testing::TempDir dir_;
  std::unique_ptr<Database> db_;
  std::vector<synth::SynthSequence> seqs_;
  std::vector<uint64_t> ids_;
};

TEST_F(PositionsTest, AreTheJointsWorldPositionsLabelledByLeaf) {
  const Motion& m = seqs_[0].motion;
  JointPositions p;
  ASSERT_TRUE(db_->Positions(ids_[0], 10, 20, &p).ok());
  EXPECT_EQ(p.first_frame, 10u);
  EXPECT_EQ(p.frame_count, 10u);
  EXPECT_DOUBLE_EQ(p.frame_time, m.frame_time);
  size_t end_sites = 0;
  for (const Joint& j : m.skeleton.joints) end_sites += j.end_site.has_value();
  ASSERT_EQ(p.points(), m.skeleton.joints.size() + end_sites);
  ASSERT_EQ(p.xyz.size(), p.points() * 3 * 10);
  // Frame 3 of the range is source frame 13.
  Pose pose;
  ForwardKinematics(m.skeleton, m.frame(13), &pose);
  for (size_t j = 0; j < m.skeleton.joints.size(); ++j)
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(p.at(3, j)[a], pose.position[j][a], 1e-4) << p.names[j];
  // Every leaf holds a joint, every point has a parent before it but the root.
  std::array<int, kNodeCount> per_node{};
  for (size_t j = 0; j < p.points(); ++j) {
    ++per_node[static_cast<int>(p.nodes[j])];
    EXPECT_LT(p.parents[j], static_cast<int>(j));
    if (j > 0) {
      EXPECT_GE(p.parents[j], 0);
    }
  }
  for (int n = kFirstLeaf; n < kNodeCount; ++n) EXPECT_GT(per_node[n], 0) << NodeName(static_cast<Node>(n));
  // A file's motion is labelled the same way.
  JointPositions q;
  ASSERT_TRUE(ComputePositions(m, &q).ok());
  EXPECT_EQ(q.nodes, p.nodes);
  EXPECT_EQ(q.frame_count, m.frame_count);
}

TEST_F(PositionsTest, RefuseRangesOutsideTheSequence) {
  JointPositions p;
  EXPECT_TRUE(db_->Positions(ids_[0], 5000, UINT32_MAX, &p).IsInvalidArgument());
  EXPECT_TRUE(db_->Positions(ids_[0], 20, 10, &p).IsInvalidArgument());
  // Past the end is an error naming the range and the frames, not clamped.
  const uint32_t n = seqs_[0].motion.frame_count;
  const Status past = db_->Positions(ids_[0], n - 5, n + 5, &p);
  EXPECT_TRUE(past.IsInvalidArgument());
  EXPECT_NE(past.message().find("frames " + std::to_string(n - 5) + ":" + std::to_string(n + 5) +
                                " are outside sequence " + std::to_string(ids_[0]) + ", which has frames 0:" +
                                std::to_string(n)),
            std::string::npos)
      << past.message();
  EXPECT_TRUE(db_->Positions(ids_[0], n, UINT32_MAX, &p).IsInvalidArgument());
  EXPECT_TRUE(db_->Positions(ids_[0], 7, 7, &p).IsInvalidArgument());
  ASSERT_TRUE(db_->Positions(ids_[0], n - 5, UINT32_MAX, &p).ok());
  EXPECT_EQ(p.frame_count, 5u);
  ASSERT_TRUE(db_->Positions(ids_[0], n - 5, n, &p).ok());
  EXPECT_EQ(p.first_frame, n - 5);
  EXPECT_TRUE(db_->Positions(999, 0, UINT32_MAX, &p).IsNotFound());
  Motion bad = seqs_[0].motion;
  bad.values.pop_back();
  EXPECT_TRUE(ComputePositions(bad, &p).IsInvalidArgument());
}

TEST_F(PositionsTest, CurveHasTheStoredCutsAndPatterns) {
  NodeCurve c;
  EXPECT_TRUE(db_->Curve(ids_[1], Node::kLeftArm, &c).IsNotFound());  // no index yet
  IndexBuildReport report;
  ASSERT_TRUE(db_->BuildIndex({}, &report).ok());
  std::vector<SegmentInfo> segments;
  ASSERT_TRUE(db_->Segments(ids_[1], Node::kLeftArm, &segments).ok());
  ASSERT_TRUE(db_->Curve(ids_[1], Node::kLeftArm, &c).ok());
  EXPECT_EQ(c.node, Node::kLeftArm);
  EXPECT_EQ(c.dims, 3);
  ASSERT_EQ(c.patterns.size(), segments.size());
  for (size_t i = 0; i < segments.size(); ++i) {
    EXPECT_EQ(c.patterns[i], segments[i].pattern);
    EXPECT_EQ(c.begins[i], segments[i].begin);
    EXPECT_EQ(c.ends[i], segments[i].end);
    if (i) {
      EXPECT_GT(c.cuts[i], c.cuts[i - 1]);
    }
  }
  EXPECT_EQ(c.cuts.front(), 0u);
  ASSERT_EQ(c.points.size(), c.source_frames.size());
  EXPECT_GT(c.points.size(), 60u);  // 3-4 s at the analysis rate
  EXPECT_LT(c.source_frames.back(), seqs_[1].motion.frame_count);
  for (const auto& point : c.points)
    for (float v : point) EXPECT_TRUE(std::isfinite(v));
  EXPECT_TRUE(db_->Curve(ids_[1], static_cast<Node>(42), &c).IsInvalidArgument());
}

}  // namespace
}  // namespace motiondb
