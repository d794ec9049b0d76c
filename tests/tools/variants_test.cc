// Variants of a capture (tools/synth/variants.h): the same performance, turned,
// moved, rescaled, retimed and trimmed, exactly as promised and no more.
#include "tools/synth/variants.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "engine/core/rotation.h"
#include "engine/io/import.h"
#include "motiondb/ingest.h"
#include "testing/test_env.h"
#include "tools/synth/synth.h"

namespace motiondb::synth {
namespace {

Motion Source() {
  SynthOptions o;
  o.classes = {"walk"};
  o.chain_fraction = 0;
  o.min_seconds = o.max_seconds = 3;
  return Generate(0, o).motion;
}

// Placement only: no retiming, rescaling, noise or trimming.
VariantOptions PlacementOnly() {
  VariantOptions o;
  o.tempo_min = o.tempo_max = 1;
  o.body_scale = 0;
  o.noise_degrees = 0;
  o.max_trim = 0;
  return o;
}

std::vector<Pose> Poses(const Motion& m) {
  std::vector<Pose> out(m.frame_count);
  for (uint32_t f = 0; f < m.frame_count; ++f) ForwardKinematics(m.skeleton, m.frame(f), &out[f]);
  return out;
}

TEST(VariantsTest, SameIndexSameValuesOtherIndexDiffers) {
  const Motion m = Source();
  Motion a, b, c;
  ASSERT_TRUE(MakeVariant(m, 3, VariantOptions(), &a).ok());
  ASSERT_TRUE(MakeVariant(m, 3, VariantOptions(), &b).ok());
  ASSERT_TRUE(MakeVariant(m, 4, VariantOptions(), &c).ok());
  EXPECT_EQ(0, std::memcmp(a.values.data(), b.values.data(), a.values.size() * sizeof(float)));
  EXPECT_NE(a.values, c.values);
}

TEST(VariantsTest, PlacementTurnsAboutTheVerticalAndKeepsThePose) {
  const Motion m = Source();  // Y up
  for (uint64_t k = 0; k < 6; ++k) {
    Motion v;
    VariantDraw draw;
    ASSERT_TRUE(MakeVariant(m, k, PlacementOnly(), &v, &draw).ok());
    ASSERT_EQ(v.frame_count, m.frame_count);
    EXPECT_NE(draw.heading_degrees, 0);
    const std::vector<Pose> p = Poses(m), q = Poses(v);
    for (uint32_t f = 0; f < m.frame_count; f += 7) {
      for (size_t j = 1; j < p[f].position.size(); ++j) {
        // Heights above the root stay; distances between joints stay.
        const Eigen::Vector3d a = p[f].position[j] - p[f].position[0], b = q[f].position[j] - q[f].position[0];
        EXPECT_NEAR(a.y(), b.y(), 1e-3);
        EXPECT_NEAR(a.norm(), b.norm(), 1e-3);
      }
      // The body's facing turned by the drawn heading.
      const Eigen::Vector3d fa = p[f].rotation[0] * Eigen::Vector3d::UnitZ(), fb = q[f].rotation[0] * Eigen::Vector3d::UnitZ();
      const double turned = std::atan2(fa.z(), fa.x()) - std::atan2(fb.z(), fb.x());
      EXPECT_NEAR(std::remainder(turned * 180 / M_PI - draw.heading_degrees, 360.0), 0, 1e-2);
    }
    // Channels stay continuous: no 360-degree jumps between frames.
    for (uint32_t f = 1; f < v.frame_count; ++f)
      for (size_t c = 3; c < 6; ++c) EXPECT_LT(std::abs(v.frame(f)[c] - v.frame(f - 1)[c]), 90) << f;
  }
}

TEST(VariantsTest, TempoRetimesAndTrimmingCuts) {
  const Motion m = Source();
  VariantOptions o = PlacementOnly();
  o.tempo_min = 0.8, o.tempo_max = 1.25, o.max_trim = 0.15;
  for (uint64_t k = 0; k < 8; ++k) {
    Motion v;
    VariantDraw d;
    ASSERT_TRUE(MakeVariant(m, k, o, &v, &d).ok());
    EXPECT_GE(d.speed, 0.8);
    EXPECT_LE(d.speed, 1.25);
    EXPECT_LE(d.trim_start, 0.15 * m.frame_count);
    const uint32_t kept = m.frame_count - d.trim_start - d.trim_end;
    EXPECT_EQ(v.frame_count, 1 + static_cast<uint32_t>(std::floor((kept - 1) / d.speed)));
    EXPECT_EQ(v.frame_time, m.frame_time);
  }
}

TEST(VariantsTest, ScaleStaysInItsRange) {
  const Motion m = Source();
  VariantOptions o = PlacementOnly();
  o.body_scale = 0.1;
  for (uint64_t k = 0; k < 8; ++k) {
    Motion v;
    ASSERT_TRUE(MakeVariant(m, k, o, &v).ok());
    for (size_t j = 1; j < m.skeleton.joints.size(); ++j) {
      const auto& a = m.skeleton.joints[j].offset;
      const auto& b = v.skeleton.joints[j].offset;
      const double la = std::hypot(a[0], a[1], a[2]), lb = std::hypot(b[0], b[1], b[2]);
      if (la < 1e-6) continue;
      EXPECT_GE(lb / la, 0.9 * 0.975 - 1e-9);
      EXPECT_LE(lb / la, 1.1 * 1.025 + 1e-9);
    }
  }
}

TEST(VariantsTest, RefusesBadOptionsAndTinyCaptures) {
  VariantOptions o;
  o.tempo_min = 2, o.tempo_max = 1;
  EXPECT_FALSE(ValidateVariantOptions(o).ok());
  o = VariantOptions();
  o.per_take = 0;
  EXPECT_FALSE(ValidateVariantOptions(o).ok());
  Motion m = Source();
  m.frame_count = 3;
  m.values.resize(3 * m.channel_count());
  Motion v;
  EXPECT_TRUE(MakeVariant(m, 0, VariantOptions(), &v).IsInvalidArgument());
}

TEST(VariantsTest, WriteVariantsWritesFilesAndLabelsWithTheirTake) {
  testing::TempDir dir;
  const std::filesystem::path src = dir.path() / "src", out = dir.path() / "out";
  std::filesystem::create_directories(src);
  const Motion m = Source();
  { std::ofstream(src / "a.bvh") << io::WriteBvh(m, 0, m.frame_count); }
  { std::ofstream(src / "labels.tsv") << "file\tcontent\tstyle\na.bvh\twalk\tproud\n"; }
  VariantOptions o;
  o.per_take = 3;
  ASSERT_TRUE(WriteVariants(src, src / "labels.tsv", out, o, nullptr).ok());
  ingest::LabelTable t;
  ASSERT_TRUE(ingest::ReadLabels(out / "labels.tsv", &t).ok());
  ASSERT_EQ(t.columns, (std::vector<std::string>{"file", "content", "style", "take"}));
  ASSERT_EQ(t.rows.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    const std::string name = "a_v0" + std::to_string(k) + ".bvh";
    const Tags* tags = t.find(name);
    ASSERT_NE(tags, nullptr) << name;
    EXPECT_EQ(*tags, (Tags{{"content", "walk"}, {"style", "proud"}, {"take", "a.bvh"}}));
    Motion back;
    EXPECT_TRUE(io::ImportFile(out / name, io::ImportOptions(), &back).ok());
  }
  // A source without a row in the label table is an error naming it.
  { std::ofstream(src / "b.bvh") << io::WriteBvh(m, 0, m.frame_count); }
  const Status s = WriteVariants(src, src / "labels.tsv", dir.path() / "out2", o, nullptr);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("b.bvh"), std::string::npos);
}

}  // namespace
}  // namespace motiondb::synth
