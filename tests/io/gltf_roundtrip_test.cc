// What a trip through glTF keeps (docs/gltf.md "Round trips"), on synthetic
// captures of tools/synth: BVH -> glTF -> Motion keeps every joint's world
// position; glTF -> store -> glTF keeps every joint's rest translation and
// animated TRS per key; BVH export of the stored capture is still lossless.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <map>

#include "engine/io/gltf.h"
#include "engine/io/import.h"
#include "io/gltf_testing.h"
#include "motiondb/database.h"
#include "testing/test_env.h"
#include "tools/synth/synth.h"

namespace motiondb::io {
namespace {

using testing::FromGlb;
using testing::MaxPositionError;

Motion Synth(uint64_t index, double seconds = 2) {
  synth::SynthOptions o;
  o.min_seconds = o.max_seconds = seconds;
  return synth::Generate(index, o).motion;
}

Motion ReadOne(const std::string& bytes) {
  std::vector<ImportedCapture> captures;
  Status s = ReadGltf(bytes, "t.glb", "", GltfReadOptions(), &captures);
  EXPECT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(captures.size(), 1u);
  return captures.empty() ? Motion() : std::move(captures[0].motion);
}

std::string Write(const Motion& m, double scale = 0, bool binary = true, uint32_t begin = 0,
                  uint32_t end = UINT32_MAX) {
  GltfWriteOptions o;
  o.scale = scale;
  o.binary = binary;
  o.animation_name = "take";
  std::string bytes;
  Status s = WriteGltf(m, begin, std::min(end, m.frame_count), o, &bytes);
  EXPECT_TRUE(s.ok()) << s.ToString();
  return bytes;
}

// Every (node name, path) -> its key values, and node name -> rest translation.
struct Animated {
  std::map<std::pair<std::string, std::string>, std::vector<float>> keys;
  std::map<std::string, std::vector<double>> rest;
  std::vector<float> times;
};

std::vector<float> Floats(const tinygltf::Model& m, int accessor) {
  const auto& a = m.accessors[static_cast<size_t>(accessor)];
  const auto& v = m.bufferViews[static_cast<size_t>(a.bufferView)];
  const size_t n = a.count * (a.type == TINYGLTF_TYPE_SCALAR ? 1 : a.type == TINYGLTF_TYPE_VEC3 ? 3 : 4);
  std::vector<float> out(n);
  std::memcpy(out.data(), m.buffers[0].data.data() + v.byteOffset + a.byteOffset, n * sizeof(float));
  return out;
}

Animated AnimationOf(const std::string& glb) {
  tinygltf::Model m = FromGlb(glb);
  Animated out;
  for (const auto& n : m.nodes) out.rest[n.name] = n.translation;
  const auto& anim = m.animations.at(0);
  for (const auto& c : anim.channels) {
    const auto& s = anim.samplers[static_cast<size_t>(c.sampler)];
    out.keys[{m.nodes[static_cast<size_t>(c.target_node)].name, c.target_path}] = Floats(m, s.output);
    out.times = Floats(m, s.input);
  }
  return out;
}

TEST(GltfRoundTrip, BvhCaptureKeepsWorldPositions) {
  for (uint64_t index : {0, 3, 5}) {  // walk, wave_left, punch
    const Motion src = Synth(index);
    const Motion back = ReadOne(Write(src, 0.01));
    SCOPED_TRACE(index);
    ASSERT_EQ(back.frame_count, src.frame_count);
    EXPECT_EQ(back.frame_time, src.frame_time);  // exact: the export records it
    EXPECT_EQ(back.source, SourceFormat::kGltf);
    ASSERT_EQ(back.skeleton.joints.size(), src.skeleton.joints.size());
    for (size_t j = 0; j < src.skeleton.joints.size(); ++j) {
      const Joint &a = src.skeleton.joints[j], &b = back.skeleton.joints[j];
      EXPECT_EQ(b.name, a.name);
      EXPECT_EQ(b.parent, a.parent);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(b.offset[c], a.offset[c] * 0.01, 1e-7);
      ASSERT_EQ(b.end_site.has_value(), a.end_site.has_value());
      if (a.end_site) {
        for (int c = 0; c < 3; ++c) EXPECT_NEAR((*b.end_site)[c], (*a.end_site)[c] * 0.01, 1e-7);
      }
    }
    // Metres, float32 along a chain of ~7 joints: within 2 microns (measured 0.27).
    EXPECT_LT(MaxPositionError(src, 0.01, back), 2e-6);
  }
}

TEST(GltfRoundTrip, GltfThroughTheStoreKeepsEveryKey) {
  testing::TempDir dir;
  std::unique_ptr<Database> db;
  OpenOptions open;
  open.create_if_missing = true;
  ASSERT_TRUE(Database::Open(dir.path() / "db", open, &db).ok());
  for (uint64_t index : {1, 4, 6}) {
    SCOPED_TRACE(index);
    const std::string first = Write(Synth(index), 0.01);  // a glTF file as another tool would give it
    const Motion read = ReadOne(first);
    IngestResult r;
    IngestOptions ingest;
    ingest.name = "capture" + std::to_string(index) + ".glb";
    ASSERT_TRUE(db->Ingest(read, ingest, &r).ok());
    Motion stored;
    ASSERT_TRUE(db->ReadMotion(r.id, 0, UINT32_MAX, &stored).ok());
    ASSERT_EQ(stored.values, read.values);  // the store itself is bit-exact
    const std::string second = Write(stored);  // a glTF capture is written at scale 1
    const Animated a = AnimationOf(first), b = AnimationOf(second);
    EXPECT_EQ(a.times, b.times);
    for (const auto& [name, t] : a.rest) {
      ASSERT_TRUE(b.rest.count(name)) << name;
      ASSERT_EQ(b.rest.at(name).size(), t.size()) << name;
      for (size_t c = 0; c < t.size(); ++c) EXPECT_NEAR(b.rest.at(name)[c], t[c], 1e-7) << name;
    }
    ASSERT_EQ(a.keys.size(), b.keys.size());
    for (const auto& [target, values] : a.keys) {
      ASSERT_TRUE(b.keys.count(target)) << target.first << " " << target.second;
      const std::vector<float>& other = b.keys.at(target);
      ASSERT_EQ(other.size(), values.size());
      // Quaternion components within 1e-6 (float32 through Euler degrees
      // and back: measured 6e-8); translations within a micron (measured 0).
      double worst = 0;
      for (size_t k = 0; k < values.size(); ++k) worst = std::max(worst, std::fabs(double(values[k]) - other[k]));
      EXPECT_LT(worst, 1e-6) << target.first << " " << target.second;
    }
    // And a second trip changes nothing further.
    const Motion again = ReadOne(second);
    EXPECT_LT(MaxPositionError(read, 1, again), 1e-6);
  }
}

TEST(GltfRoundTrip, FrameRangeIsAClipOfItsOwn) {
  const Motion src = Synth(2, 3);
  const Motion clip = ReadOne(Write(src, 0.01, true, 20, 50));
  ASSERT_EQ(clip.frame_count, 30u);
  Motion expected = src;
  expected.values.assign(src.values.begin() + 20 * src.channel_count(), src.values.begin() + 50 * src.channel_count());
  expected.frame_count = 30;
  EXPECT_LT(MaxPositionError(expected, 0.01, clip), 1e-5);
}

TEST(GltfRoundTrip, JsonGltfReadsLikeGlb) {
  const Motion src = Synth(7);
  const std::string json = Write(src, 0.01, false);
  ASSERT_EQ(json.front(), '{');
  std::vector<ImportedCapture> captures;
  ASSERT_TRUE(ReadGltf(json, "t.gltf", "", GltfReadOptions(), &captures).ok());
  const Motion from_glb = ReadOne(Write(src, 0.01, true));
  EXPECT_EQ(captures.at(0).motion.values, from_glb.values);
}

TEST(GltfRoundTrip, AutoScaleBringsABodyToMetres) {
  const Motion cm = Synth(0);  // tools/synth is in centimetres
  EXPECT_DOUBLE_EQ(GltfAutoScale(cm, 0), 0.01);
  const Motion m = ReadOne(Write(cm));
  EXPECT_DOUBLE_EQ(GltfAutoScale(m, 0), 1);  // a glTF capture keeps its units
  Motion mm = cm;
  for (Joint& j : mm.skeleton.joints)
    for (double& o : j.offset) o *= 10;
  for (size_t f = 0; f < mm.frame_count; ++f)
    for (int c = 0; c < 3; ++c) mm.values[f * mm.channel_count() + static_cast<size_t>(c)] *= 10;  // root position
  EXPECT_DOUBLE_EQ(GltfAutoScale(mm, 0), 0.001);
}

// A capture read from glTF holds BVH channels: exported as BVH it reads back
// bit for bit (and BVH's own round trip is untouched by glTF).
TEST(GltfRoundTrip, GltfCapturesExportToBvhLosslessly) {
  const Motion m = ReadOne(Write(Synth(4), 0.01));
  Motion bvh;
  ASSERT_TRUE(ReadBvh(WriteBvh(m, 0, m.frame_count), "g.bvh", ImportLimits(), &bvh).ok());
  ASSERT_EQ(bvh.values.size(), m.values.size());
  EXPECT_EQ(0, std::memcmp(bvh.values.data(), m.values.data(), m.values.size() * sizeof(float)));
  EXPECT_EQ(bvh.frame_time, m.frame_time);
}

}  // namespace
}  // namespace motiondb::io
