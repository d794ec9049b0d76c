// The real guarantee behind "rigs as they come": a capture exported on another
// rig convention — other names, joint frames rotated in the rest pose, other
// units, helper joints — maps onto the same body joints and gives the same
// features as the same motion on the performer's own rig. Every variant of
// tools/synth/rig_variant.h is written as BVH text and read back, as a user's
// file would be.
#include <gtest/gtest.h>

#include <algorithm>

#include "body/expect.h"
#include "engine/body/body_map.h"
#include "engine/features/features.h"
#include "engine/io/import.h"
#include "motiondb/positions.h"
#include "tools/synth/rig_variant.h"
#include "tools/synth/synth.h"

namespace motiondb::body {
namespace {

using synth::NamingScheme;
using synth::RestFrames;
using synth::RigVariant;

// A walk, a one-arm wave and a squat (which spends most of its frames
// crouched), 2.5 s each.
std::vector<Motion> Performances() {
  synth::SynthOptions o;
  o.min_seconds = o.max_seconds = 2.5;
  o.chain_fraction = 0;
  std::vector<Motion> out;
  for (uint64_t index : {0, 3, 7}) out.push_back(synth::Generate(index, o).motion);
  return out;
}

Motion OnRig(const Motion& m, const RigVariant& v) {
  Motion variant, read;
  EXPECT_TRUE(synth::ToRig(m, v, &variant).ok());
  const std::string text = io::WriteBvh(variant, 0, variant.frame_count);
  Status st = io::ReadBvh(text, synth::VariantName(v), {}, &read);
  EXPECT_TRUE(st.ok()) << st.ToString();
  return read;
}

std::vector<RigVariant> AllVariants() {
  std::vector<RigVariant> out;
  for (int n = 0; n < synth::kNamingSchemeCount; ++n)
    for (int r = 0; r < synth::kRestFramesCount; ++r)
      for (bool helpers : {false, true}) {
        RigVariant v;
        v.naming = static_cast<NamingScheme>(n);
        v.rest_frames = static_cast<RestFrames>(r);
        v.helpers = helpers;
        v.scale = helpers ? 0.01 : 1.0;  // metres for half of them
        v.seed = static_cast<uint64_t>(n * 8 + r);
        out.push_back(v);
      }
  return out;
}

float MaxDifference(const features::SequenceFeatures& a, const features::SequenceFeatures& b) {
  float worst = 0;
  for (int i = 0; i < kLeafCount; ++i)
    worst = std::max(worst, (a.leaf[static_cast<size_t>(i)] - b.leaf[static_cast<size_t>(i)]).cwiseAbs().maxCoeff());
  return worst;
}

TEST(RigVariants, MapToTheSameJointsAndGiveTheSameFeatures) {
  const std::vector<Motion> performances = Performances();
  const std::vector<RigVariant> variants = AllVariants();
  for (size_t p = 0; p < performances.size(); ++p) {
    const Motion& performer = performances[p];
    BodyMap standard;
    ASSERT_TRUE(MapMotion(performer, nullptr, &standard).ok());
    features::SequenceFeatures expected;
    ASSERT_TRUE(features::ComputeFeatures(performer, standard, &expected).ok());
    for (size_t i = 0; i < variants.size(); ++i) {
#ifdef MOTIONDB_SANITIZED
      if (i % performances.size() != p) continue;  // every variant once, on one of the motions
#endif
      const RigVariant& v = variants[i];
      SCOPED_TRACE(synth::VariantName(v));
      const Motion m = OnRig(performer, v);
      const std::vector<int> joint = synth::PerformerJoints(v);
      BodyMap map;
      Status st = MapMotion(m, nullptr, &map);
      ASSERT_TRUE(st.ok()) << st.ToString();
      for (int l = 0; l < kLandmarkCount; ++l) {
        const int j = standard.landmarks[static_cast<size_t>(l)];
        EXPECT_EQ(map.landmarks[static_cast<size_t>(l)], j < 0 ? -1 : joint[static_cast<size_t>(j)])
            << LandmarkName(static_cast<Landmark>(l));
      }
      for (size_t j = 0; j < joint.size(); ++j)
        EXPECT_EQ(testing::LeafOf(map, joint[j]), testing::LeafOf(standard, static_cast<int>(j)))
            << performer.skeleton.joints[j].name;
      testing::ExpectPartition(m.skeleton, map);
      features::SequenceFeatures got;
      ASSERT_TRUE(features::ComputeFeatures(m, map, &got).ok());
      ASSERT_EQ(got.frames, expected.frames);
      EXPECT_LT(MaxDifference(got, expected), 1e-4f);
    }
  }
}

// Names alone make the body clear: a bare skeleton (no frames to read a pose
// from) maps whatever its rest frames, unless the names leave a part open —
// Blender's spine.006 does not say it is the head, and j7 says nothing.
TEST(RigVariants, NamedRigsMapWithoutAPose) {
  const Motion performer = Performances().front();
  for (const RigVariant& v : AllVariants()) {
    if (v.rest_frames == RestFrames::kIdentity) continue;
    SCOPED_TRACE(synth::VariantName(v));
    const Motion m = OnRig(performer, v);
    BodyMap map;
    Status st = MapSkeleton(m.skeleton, nullptr, &map);
    const bool named = v.naming != NamingScheme::kBlender && v.naming != NamingScheme::kAnonymous;
    EXPECT_EQ(st.ok(), named) << st.ToString();
    if (!named) {
      EXPECT_NE(st.message().find("not a biped"), std::string::npos) << st.message();
    }
  }
}

TEST(RigVariants, TheMethodSaysWhereTheGeometryCameFrom) {
  const Motion performer = Performances().front();
  RigVariant v;
  v.naming = NamingScheme::kAnonymous;
  BodyMap map;
  ASSERT_TRUE(MapMotion(OnRig(performer, v), nullptr, &map).ok());
  EXPECT_EQ(map.method, "topology");
  v.rest_frames = RestFrames::kBoneAlongX;
  ASSERT_TRUE(MapMotion(OnRig(performer, v), nullptr, &map).ok());
  EXPECT_EQ(map.method, "topology, from the capture's standing frames");
  v.naming = NamingScheme::kCharacterCreator;
  ASSERT_TRUE(MapMotion(OnRig(performer, v), nullptr, &map).ok());
  EXPECT_EQ(map.method, "topology");  // the names said everything
}

// Without names, a capture that never stands (here every frame is the folded
// zero pose of bones along X) cannot tell a person from a quadruped: refused.
TEST(RigVariants, AnUnnamedRigThatNeverStandsIsRefused) {
  RigVariant v;
  v.naming = NamingScheme::kAnonymous;
  v.rest_frames = RestFrames::kBoneAlongX;
  Motion m = OnRig(Performances().front(), v);
  const size_t root_channels = m.skeleton.joints[0].channels.size();
  for (uint32_t f = 0; f < m.frame_count; ++f)
    for (size_t c = root_channels; c < m.channel_count(); ++c) m.frame(f)[c] = 0;
  BodyMap map;
  Status st = MapMotion(m, nullptr, &map);
  ASSERT_TRUE(st.IsInvalidArgument()) << st.ToString();
  EXPECT_NE(st.message().find("not a biped"), std::string::npos) << st.message();
}

TEST(RigVariants, MappingAMotionIsDeterministicAndChecksItsValues) {
  RigVariant v;
  v.naming = NamingScheme::kAnonymous;
  v.rest_frames = RestFrames::kRandom;
  const Motion m = OnRig(Performances()[1], v);
  BodyMap a, b;
  ASSERT_TRUE(MapMotion(m, nullptr, &a).ok());
  ASSERT_TRUE(MapMotion(m, nullptr, &b).ok());
  EXPECT_EQ(a.landmarks, b.landmarks);
  EXPECT_EQ(a.leaf_joints, b.leaf_joints);
  Motion short_values = m;
  short_values.values.pop_back();
  EXPECT_TRUE(MapMotion(short_values, nullptr, &a).IsInvalidArgument());
}

// ComputePositions (query FILE --render, Python's Motion.positions) labels the
// points of a rig with rotated rest frames and no names by body part, as
// ingest maps it: the same leaves as on the performer's rig.
TEST(RigVariants, PositionsLabelTheBodyPartsOfARotatedRig) {
  RigVariant v;
  v.naming = NamingScheme::kAnonymous;
  v.rest_frames = RestFrames::kBoneAlongX;
  const Motion walk = Performances().front();
  const Motion m = OnRig(walk, v);
  JointPositions own, rotated;
  ASSERT_TRUE(ComputePositions(walk, &own).ok());
  ASSERT_TRUE(ComputePositions(m, &rotated).ok());
  ASSERT_EQ(own.nodes.size(), rotated.nodes.size());
  EXPECT_EQ(own.nodes, rotated.nodes);
  EXPECT_NE(std::count(rotated.nodes.begin(), rotated.nodes.end(), Node::kLeftFoot), 0);
}

}  // namespace
}  // namespace motiondb::body
