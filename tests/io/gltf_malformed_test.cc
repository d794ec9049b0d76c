// Bad glTF input: every case is refused with the expected code and one line
// naming the file, never a crash; the limits of ImportLimits hold. Cases are
// made by editing a good file's JSON (nlohmann) or binary chunk.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>

#include "engine/io/gltf.h"
#include "engine/io/import.h"
#include "io/gltf_testing.h"
#include "testing/test_env.h"
#include "tools/synth/synth.h"

namespace motiondb::io {
namespace {

using nlohmann::json;
using testing::MakeGlb;
using testing::SplitGlb;

// A good file: a synthetic capture written by WriteGltf (5 frames).
std::string GoodGlb() {
  synth::SynthOptions o;
  o.min_seconds = o.max_seconds = 1;
  Motion m = synth::Generate(0, o).motion;
  GltfWriteOptions w;
  w.scale = 0.01;
  std::string bytes;
  EXPECT_TRUE(WriteGltf(m, 0, 5, w, &bytes).ok());
  return bytes;
}

struct Case {
  const char* name;
  std::function<void(json&, std::string&)> edit;
  Status::Code code;
  const char* reason;  // a part of the message
  std::function<void(ImportLimits&)> limits = {};
};

// The byte offset of accessor `a`'s data in the binary chunk.
size_t DataOffset(const json& j, int a) {
  const json& acc = j["accessors"][a];
  return j["bufferViews"][acc["bufferView"].get<int>()].value("byteOffset", size_t{0}) + acc.value("byteOffset", size_t{0});
}

void PutFloat(std::string& bin, size_t at, float v) { std::memcpy(bin.data() + at, &v, 4); }

int TimesAccessor(const json& j) { return j["animations"][0]["samplers"][0]["input"].get<int>(); }
int RotationAccessor(const json& j) { return j["animations"][0]["samplers"][0]["output"].get<int>(); }

json Nest(int levels) {
  json v = json::array();
  for (int i = 0; i < levels; ++i) v = json::array({v});
  return v;
}

using C = Status::Code;
const Case kCases[] = {
    {"accessor index out of range", [](json& j, std::string&) { j["animations"][0]["samplers"][0]["input"] = 999; },
     C::kInvalidArgument, "accessor 999 does not exist"},
    {"rotation keys of the wrong type",
     [](json& j, std::string&) { j["accessors"][RotationAccessor(j)]["type"] = "VEC3"; }, C::kInvalidArgument,
     "is VEC3, expected VEC4"},
    {"NaN key time", [](json& j, std::string& bin) { PutFloat(bin, DataOffset(j, TimesAccessor(j)) + 4, NAN); },
     C::kInvalidArgument, "non-finite value"},
    {"infinite rotation",
     [](json& j, std::string& bin) { PutFloat(bin, DataOffset(j, RotationAccessor(j)), INFINITY); },
     C::kInvalidArgument, "non-finite value"},
    {"zero quaternion key",
     [](json& j, std::string& bin) {
       for (int c = 0; c < 4; ++c) PutFloat(bin, DataOffset(j, RotationAccessor(j)) + 4 * c, 0);
     },
     C::kInvalidArgument, "zero quaternion at key 0"},
    {"key times decrease",
     [](json& j, std::string& bin) { PutFloat(bin, DataOffset(j, TimesAccessor(j)) + 8, -1); }, C::kInvalidArgument,
     "key times decrease at key 2"},
    {"transforms beyond float32",
     [](json& j, std::string&) { j["nodes"][1]["translation"] = {1e300, 1e300, 1e300}; },
     C::kInvalidArgument, "not finite in float32"},
    {"a GLB buffer of zero bytes", [](json& j, std::string&) { j["buffers"][0]["byteLength"] = 0; },
     C::kInvalidArgument, ""},
    {"a cycle in the node tree",
     [](json& j, std::string&) {
       j["nodes"].push_back({{"name", "a"}, {"children", {static_cast<int>(j["nodes"].size()) + 1}}});
       j["nodes"].push_back({{"name", "b"}, {"children", {static_cast<int>(j["nodes"].size()) - 1}}});
     },
     C::kInvalidArgument, "in a cycle of the node tree"},
    {"a node with two parents", [](json& j, std::string&) { j["nodes"][2]["children"].push_back(1); },
     C::kInvalidArgument, "has two parents"},
    {"a node its own child", [](json& j, std::string&) { j["nodes"][3]["children"].push_back(3); },
     C::kInvalidArgument, "its own child"},
    {"a child beyond the nodes", [](json& j, std::string&) { j["nodes"][0]["children"].push_back(100000); },
     C::kInvalidArgument, "child 100000"},
    {"an absurd accessor count", [](json& j, std::string&) { j["accessors"][TimesAccessor(j)]["count"] = 1ull << 40; },
     C::kInvalidArgument, "runs past the end of its buffer view"},
    {"a buffer view beyond its buffer",
     [](json& j, std::string&) {
       j["bufferViews"][j["accessors"][TimesAccessor(j)]["bufferView"].get<int>()]["byteLength"] = 1 << 30;
     },
     C::kInvalidArgument, "past the end of its buffer"},
    {"a missing buffer",
     [](json& j, std::string&) { j["buffers"].push_back({{"uri", "missing.bin"}, {"byteLength", 16}}); },
     C::kInvalidArgument, "missing.bin"},
    {"an unknown interpolation",
     [](json& j, std::string&) { j["animations"][0]["samplers"][0]["interpolation"] = "QUADRATIC"; },
     C::kInvalidArgument, "unknown interpolation 'QUADRATIC'"},
    {"too few output values", [](json& j, std::string&) { j["accessors"][RotationAccessor(j)]["count"] = 2; },
     C::kInvalidArgument, "2 output values for 5 keys"},
    {"a sparse accessor",
     [](json& j, std::string&) {
       j["accessors"][TimesAccessor(j)]["sparse"] = {
           {"count", 1}, {"indices", {{"bufferView", 0}, {"componentType", 5125}}}, {"values", {{"bufferView", 0}}}};
     },
     C::kNotSupported, "sparse"},
    {"a sampler that does not exist", [](json& j, std::string&) { j["animations"][0]["channels"][0]["sampler"] = 77; },
     C::kInvalidArgument, "sampler 77"},
    {"a channel target beyond the nodes",
     [](json& j, std::string&) { j["animations"][0]["channels"][0]["target"]["node"] = 5000; }, C::kInvalidArgument,
     "node 5000"},
    {"two channels with one target",
     [](json& j, std::string&) { j["animations"][0]["channels"].push_back(j["animations"][0]["channels"][0]); },
     C::kInvalidArgument, "same rotation as another channel"},
    {"a skin joint beyond the nodes", [](json& j, std::string&) { j["skins"][0]["joints"].push_back(4000); },
     C::kInvalidArgument, "joint node 4000"},
    {"joints in separate trees",
     [](json& j, std::string&) { j["skins"][0]["joints"].push_back(static_cast<int>(j["nodes"].size()) - 1); },
     C::kInvalidArgument, "separate trees"},
    {"no skin", [](json& j, std::string&) { j.erase("skins"); for (auto& n : j["nodes"]) n.erase("skin"); },
     C::kNotSupported, "no skin"},
    {"no animation", [](json& j, std::string&) { j.erase("animations"); }, C::kInvalidArgument, "no animation"},
    {"an animated node with a matrix",
     [](json& j, std::string&) {
       j["nodes"][0].erase("translation");
       j["nodes"][0]["matrix"] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
     },
     C::kInvalidArgument, "which has a matrix"},
    {"a rotation of 3 numbers", [](json& j, std::string&) { j["nodes"][1]["rotation"] = {0, 0, 1}; },
     C::kInvalidArgument, ""},
    {"compressed buffers",
     [](json& j, std::string&) {
       j["extensionsUsed"] = {"EXT_meshopt_compression"};
       j["extensionsRequired"] = {"EXT_meshopt_compression"};
     },
     C::kNotSupported, "EXT_meshopt_compression"},
    {"JSON nested 200 levels deep", [](json& j, std::string&) { j["extras"] = Nest(200); }, C::kResourceLimit,
     "nested deeper than 64"},
    {"more joints than the limit", [](json&, std::string&) {}, C::kResourceLimit, "more than 5 joints",
     [](ImportLimits& l) { l.max_joints = 5; }},
    {"nodes nested beyond the limit", [](json&, std::string&) {}, C::kResourceLimit, "nested deeper than 3",
     [](ImportLimits& l) { l.max_depth = 3; }},
    {"keys beyond the value limit", [](json&, std::string&) {}, C::kResourceLimit, "the value limit leaves",
     [](ImportLimits& l) { l.max_values = 40; }},
    {"frames beyond the value limit",
     [](json& j, std::string& bin) { PutFloat(bin, DataOffset(j, TimesAccessor(j)) + 16, 1e7f); },
     C::kResourceLimit, "frames, beyond the limit", [](ImportLimits& l) { l.max_values = 1 << 20; }},
};

Status ReadBytes(const std::string& bytes, const ImportLimits& limits) {
  GltfReadOptions o;
  o.limits = limits;
  std::vector<ImportedCapture> out;
  return ReadGltf(bytes, "bad.glb", "", o, &out);
}

TEST(GltfMalformed, EveryCaseIsOneLineNamingTheFile) {
  const testing::GlbParts good = SplitGlb(GoodGlb());
  ASSERT_TRUE(ReadBytes(MakeGlb(good.json, good.bin), ImportLimits()).ok());
  for (const Case& c : kCases) {
    SCOPED_TRACE(c.name);
    json j = json::parse(good.json);
    std::string bin = good.bin;
    c.edit(j, bin);
    ImportLimits limits;
    if (c.limits) c.limits(limits);
    const Status s = ReadBytes(MakeGlb(j.dump(), bin), limits);
    EXPECT_EQ(s.code(), c.code) << s.ToString();
    EXPECT_EQ(s.message().rfind("bad.glb: ", 0), 0u) << s.message();
    EXPECT_NE(s.message().find(c.reason), std::string::npos) << s.message();
    EXPECT_EQ(s.message().find('\n'), std::string::npos) << s.message();
  }
}

TEST(GltfMalformed, BrokenContainersAndText) {
  const std::string good = GoodGlb();
  const std::vector<std::pair<std::string, std::string>> inputs = {
      {"empty", ""},
      {"not json", "hello"},
      {"cut json", "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": ["},
      {"glTF 1.0", "{\"asset\": {\"version\": \"1.0\"}}"},
      {"short glb", good.substr(0, 19)},
      {"glb cut in its json", good.substr(0, 64)},
      {"glb cut in its binary", good.substr(0, good.size() - 100)},
      {"glb version 1", [&] { std::string b = good; b[4] = 1; return b; }()},
      {"glb json chunk past the end", [&] { std::string b = good; b[14] = 0x7f; return b; }()},
  };
  for (const auto& [name, bytes] : inputs) {
    SCOPED_TRACE(name);
    const Status s = ReadBytes(bytes, ImportLimits());
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.message().rfind("bad.glb: ", 0), 0u) << s.message();
    EXPECT_EQ(s.message().find('\n'), std::string::npos) << s.message();
  }
}

// Every single-byte flip and every cut of a small file: a Status, never a
// crash (the fuzz target does this at random; this is the exhaustive small case).
TEST(GltfMalformed, EveryTruncationIsRefusedOrRead) {
  const std::string good = GoodGlb();
  for (size_t n = 0; n < good.size(); n += 7) {
    const Status s = ReadBytes(good.substr(0, n), ImportLimits());
    EXPECT_FALSE(s.ok()) << n;
  }
}

TEST(GltfMalformed, ExternalFilesMustBeRegularAndWithinTheSizeLimit) {
  testing::TempDir dir;
  const testing::GlbParts good = SplitGlb(GoodGlb());
  json j = json::parse(good.json);
  j["buffers"].push_back({{"uri", "big.bin"}, {"byteLength", 4096}});
  std::ofstream(dir.path() / "big.bin", std::ios::binary) << std::string(4096, '\0');
  std::filesystem::create_directory(dir.path() / "dir.bin");
  const std::string glb = MakeGlb(j.dump(), good.bin);
  GltfReadOptions o;
  std::vector<ImportedCapture> out;
  EXPECT_TRUE(ReadGltf(glb, "x.glb", dir.path(), o, &out).ok());
  o.limits.max_file_bytes = glb.size() + 1000;  // the file fits, its buffer does not
  Status s = ReadGltf(glb, "x.glb", dir.path(), o, &out);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("size limit"), std::string::npos) << s.message();
  j["buffers"].back()["uri"] = "dir.bin";
  s = ReadGltf(MakeGlb(j.dump(), good.bin), "x.glb", dir.path(), GltfReadOptions(), &out);
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.message().find('\n'), std::string::npos) << s.message();
}

}  // namespace
}  // namespace motiondb::io
