// Retrieval does not depend on the rig a capture was exported on: the same
// motions on other conventions (tools/synth/rig_variant.h) ingest, index and
// query exactly as on the synthetic performer's own rig.
#include <gtest/gtest.h>

#include "motiondb/database.h"
#include "testing/test_env.h"
#include "tools/synth/rig_variant.h"
#include "tools/synth/synth.h"

namespace motiondb {
namespace {

using synth::NamingScheme;
using synth::RestFrames;
using synth::RigVariant;

constexpr uint32_t kCaptures = 16;  // two of each class

std::vector<Motion> Performances() {
  synth::SynthOptions o;
  o.min_seconds = 3;
  o.max_seconds = 4;
  o.chain_fraction = 0;
  std::vector<Motion> out;
  for (uint32_t i = 0; i < kCaptures; ++i) out.push_back(synth::Generate(i, o).motion);
  return out;
}

std::unique_ptr<Database> IndexedDatabase(const std::filesystem::path& dir, const std::vector<Motion>& motions,
                                          bool mixed_rigs) {
  OpenOptions open;
  open.create_if_missing = true;
  std::unique_ptr<Database> db;
  EXPECT_TRUE(Database::Open(dir, open, &db).ok());
  for (size_t i = 0; i < motions.size(); ++i) {
    Motion m = motions[i];
    if (mixed_rigs) {
      EXPECT_TRUE(synth::ToRig(motions[i], synth::MixedVariant(i), &m).ok());
    }
    IngestOptions options;
    options.name = "capture_" + std::to_string(i);
    IngestResult result;
    Status st = db->Ingest(m, options, &result);
    EXPECT_TRUE(st.ok()) << st.ToString() << " " << synth::VariantName(synth::MixedVariant(i));
  }
  IndexBuildReport report;
  EXPECT_TRUE(db->BuildIndex({}, &report).ok());
  return db;
}

std::vector<uint64_t> Ids(const std::vector<QueryHit>& hits) {
  std::vector<uint64_t> ids;
  for (const QueryHit& h : hits) ids.push_back(h.id);
  return ids;
}

TEST(RigRetrieval, QueriesOnOtherRigsFindWhatThePerformersRigFinds) {
  testing::TempDir dir;
  const std::vector<Motion> motions = Performances();
  std::unique_ptr<Database> db = IndexedDatabase(dir.path() / "db", motions, false);
  QueryOptions options;
  options.top_k = 5;
  const RigVariant variants[] = {
      {NamingScheme::kCharacterCreator, RestFrames::kBoneAlongX, 1.0, true, 1},
      {NamingScheme::kAnonymous, RestFrames::kRandom, 1.0, false, 2},
      {NamingScheme::kBiped, RestFrames::kBoneAlongY, 0.01, false, 3},
      {NamingScheme::kBlender, RestFrames::kBoneAlongX, 1 / 2.54, true, 4},
  };
  for (uint32_t q : {0u, 3u, 6u}) {
    std::vector<QueryHit> expected, got;
    QueryStats stats;
    ASSERT_TRUE(db->Query(motions[q], options, &expected, &stats).ok());
    ASSERT_FALSE(expected.empty());
    EXPECT_EQ(expected.front().id, q + 1) << "the capture itself comes first";
    for (const RigVariant& v : variants) {
      SCOPED_TRACE(synth::VariantName(v));
      Motion m;
      ASSERT_TRUE(synth::ToRig(motions[q], v, &m).ok());
      Status st = db->Query(m, options, &got, &stats);
      ASSERT_TRUE(st.ok()) << st.ToString();
      EXPECT_EQ(Ids(got), Ids(expected));
      for (size_t i = 0; i < std::min(got.size(), expected.size()); ++i)
        EXPECT_NEAR(got[i].score, expected[i].score, 1e-3);
    }
  }
}

// A database of the same captures exported on every convention in turn cuts
// them into the same segments and answers stored queries the same way.
TEST(RigRetrieval, ADatabaseOfMixedRigsIndexesLikeThePerformersRig) {
  testing::TempDir dir;
  const std::vector<Motion> motions = Performances();
  std::unique_ptr<Database> standard = IndexedDatabase(dir.path() / "standard", motions, false);
  std::unique_ptr<Database> mixed = IndexedDatabase(dir.path() / "mixed", motions, true);
  for (uint64_t id = 1; id <= kCaptures; ++id) {
    for (Node node : {Node::kBody, Node::kLeftArm, Node::kRightLeg, Node::kHead}) {
      std::vector<SegmentInfo> a, b;
      ASSERT_TRUE(standard->Segments(id, node, &a).ok());
      ASSERT_TRUE(mixed->Segments(id, node, &b).ok());
      EXPECT_EQ(a, b) << "capture " << id << " " << NodeName(node);
    }
  }
  QueryOptions options;
  options.top_k = 5;
  for (uint64_t id : {1, 4, 8}) {
    std::vector<QueryHit> a, b;
    QueryStats stats;
    ASSERT_TRUE(standard->QueryStored(id, 0, UINT32_MAX, options, &a, &stats).ok());
    ASSERT_TRUE(mixed->QueryStored(id, 0, UINT32_MAX, options, &b, &stats).ok());
    EXPECT_EQ(Ids(a), Ids(b)) << "capture " << id;
  }
}

}  // namespace
}  // namespace motiondb
