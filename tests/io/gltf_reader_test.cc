// ReadGltf on files built in code the way other tools write them: a scaled,
// rotated "Armature" above the root, rest rotations on the bones, a node
// between joints that is not a joint, scale animation, every interpolation,
// uneven keys; expected world positions come from evaluating the glTF by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include "engine/io/gltf.h"
#include "engine/io/import.h"
#include "io/gltf_testing.h"
#include "testing/test_env.h"

namespace motiondb::io {
namespace {

using Eigen::Affine3d;
using Eigen::AngleAxisd;
using Eigen::Quaterniond;
using Eigen::Vector3d;
using testing::AddChannel;
using testing::ToGlb;
using testing::WorldPositions;

constexpr double kDeg = std::numbers::pi / 180;

std::vector<double> Q(const Quaterniond& q) { return {q.x(), q.y(), q.z(), q.w()}; }
std::vector<float> Qf(const Quaterniond& q) {
  return {float(q.x()), float(q.y()), float(q.z()), float(q.w())};
}
Quaterniond About(const Vector3d& axis, double degrees) { return Quaterniond(AngleAxisd(degrees * kDeg, axis)); }

// Node indices of the foreign rig.
enum { kArmature, kHips, kSpine, kHelper, kHead, kLeftLeg, kMesh, kNodes };

// Armature (rotated -90 degrees about X, Z-up to Y-up, scale 0.01: a
// centimetre rig) > Hips > Spine > helper (not a joint) > Head; Hips > LeftLeg.
// Bones carry rest rotations, as Blender's exporter writes them.
tinygltf::Model ForeignRig() {
  tinygltf::Model m;
  m.nodes.resize(kNodes);
  const char* names[kNodes] = {"Armature", "Hips", "Spine", "helper", "Head", "LeftLeg", "body"};
  for (int i = 0; i < kNodes; ++i) m.nodes[static_cast<size_t>(i)].name = names[i];
  m.nodes[kArmature].rotation = Q(About(Vector3d::UnitX(), -90));
  m.nodes[kArmature].scale = {0.01, 0.01, 0.01};
  m.nodes[kArmature].children = {kHips};
  m.nodes[kHips].translation = {0, 0, 95};
  m.nodes[kHips].rotation = Q(About(Vector3d::UnitX(), 90));
  m.nodes[kHips].children = {kSpine, kLeftLeg};
  m.nodes[kSpine].translation = {0, 12, 0};
  m.nodes[kSpine].rotation = Q(About(Vector3d::UnitZ(), 10));
  m.nodes[kSpine].children = {kHelper};
  m.nodes[kHelper].translation = {0, 20, 0};
  m.nodes[kHelper].children = {kHead};
  m.nodes[kHead].translation = {0, 25, 0};
  m.nodes[kLeftLeg].translation = {9, -5, 0};
  m.nodes[kLeftLeg].rotation = Q(About(Vector3d::UnitZ(), 180));
  m.nodes[kMesh].skin = 0;
  tinygltf::Skin skin;
  skin.joints = {kHips, kSpine, kHead, kLeftLeg};
  m.skins.push_back(skin);
  tinygltf::Scene scene;
  scene.nodes = {kArmature, kMesh};
  m.scenes.push_back(scene);
  m.defaultScene = 0;
  return m;
}

// The animation, and the same functions of time evaluated by hand.
double HipsAngle(double t) { return t <= 0.5 ? 60 * t : 30 + 120 * (t - 0.5); }  // keys 0, 30, 90 at 0, .5, 1
double SpineStep(double t) { return t < 0.3 ? 0 : 45; }
double SpineScale(double t) { return 1 + 0.5 * t; }
double HeadRise(double t) { return 25 + 10 * (3 * t * t - 2 * t * t * t); }  // CUBICSPLINE, zero tangents
Vector3d ArmatureTravel(double t) { return {0.4 * t, 0, 0}; }

void AddForeignAnimation(tinygltf::Model* m) {
  m->animations.emplace_back();
  m->animations[0].name = "walk";
  AddChannel(m, 0, kArmature, "translation", {0, 1}, {0, 0, 0, 0.4f, 0, 0});
  std::vector<float> hips;
  for (double a : {0.0, 30.0, 90.0}) {
    auto q = Qf(About(Vector3d::UnitY(), a));
    hips.insert(hips.end(), q.begin(), q.end());
  }
  AddChannel(m, 0, kHips, "rotation", {0, 0.5f, 1}, hips);
  std::vector<float> spine = Qf(Quaterniond::Identity());
  auto turned = Qf(About(Vector3d::UnitX(), 45));
  spine.insert(spine.end(), turned.begin(), turned.end());
  AddChannel(m, 0, kSpine, "rotation", {0, 0.3f}, spine, "STEP");
  AddChannel(m, 0, kSpine, "scale", {0, 1}, {1, 1, 1, 1.5f, 1.5f, 1.5f});
  // CUBICSPLINE: in-tangent, value, out-tangent per key.
  AddChannel(m, 0, kHead, "translation", {0, 1}, {0, 0, 0, 0, 25, 0, 0, 0, 0, 0, 0, 0, 0, 35, 0, 0, 0, 0},
             "CUBICSPLINE");
}

// World positions of the skeleton's joints (Hips, Spine, helper, Head,
// LeftLeg: depth-first, children in file order) at time t, by hand.
std::vector<Vector3d> ExpectedPositions(double t) {
  const auto trs = [](Vector3d tr, Quaterniond r, double s = 1) {
    return Affine3d(Eigen::Translation3d(tr) * r * Eigen::Scaling(s));
  };
  const Affine3d armature = trs(ArmatureTravel(t), About(Vector3d::UnitX(), -90), 0.01);
  const Affine3d hips = armature * trs({0, 0, 95}, About(Vector3d::UnitY(), HipsAngle(t)));
  const Affine3d spine = hips * trs({0, 12, 0}, About(Vector3d::UnitX(), SpineStep(t)), SpineScale(t));
  const Affine3d helper = spine * trs({0, 20, 0}, Quaterniond::Identity());
  const Affine3d head = helper * trs({0, HeadRise(t), 0}, Quaterniond::Identity());
  const Affine3d leg = hips * trs({9, -5, 0}, About(Vector3d::UnitZ(), 180));
  return {hips.translation(), spine.translation(), helper.translation(), head.translation(), leg.translation()};
}

Status Read(const std::string& bytes, std::vector<ImportedCapture>* out, double fps = 0) {
  GltfReadOptions o;
  o.resample_fps = fps;
  return ReadGltf(bytes, "rig.glb", "", o, out);
}

TEST(GltfReader, ForeignRigBecomesAWorldSpaceSkeleton) {
  tinygltf::Model m = ForeignRig();
  AddForeignAnimation(&m);
  std::vector<ImportedCapture> captures;
  Status s = Read(ToGlb(m), &captures);
  ASSERT_TRUE(s.ok()) << s.ToString();
  ASSERT_EQ(captures.size(), 1u);
  EXPECT_EQ(captures[0].suffix, "");
  const Motion& motion = captures[0].motion;
  const Skeleton& sk = motion.skeleton;
  ASSERT_EQ(sk.joints.size(), 5u);
  const char* names[] = {"Hips", "Spine", "helper", "Head", "LeftLeg"};
  const int parents[] = {-1, 0, 1, 2, 0};
  for (size_t j = 0; j < 5; ++j) {
    EXPECT_EQ(sk.joints[j].name, names[j]);
    EXPECT_EQ(sk.joints[j].parent, parents[j]);
  }
  // Keys are uneven (and differ between channels): resampled at 30 fps.
  EXPECT_DOUBLE_EQ(motion.frame_time, 1.0 / 30);
  ASSERT_EQ(motion.frame_count, 31u);
  // The root has positions; helper and Head move off their offsets (Spine's
  // scale, Head's own translation); Spine and LeftLeg only turn.
  const size_t channels[] = {6, 3, 6, 6, 3};
  for (size_t j = 0; j < 5; ++j) EXPECT_EQ(sk.joints[j].channels.size(), channels[j]) << names[j];
  double worst = 0;
  for (uint32_t f = 0; f < motion.frame_count; ++f) {
    const auto got = WorldPositions(motion, f);
    const auto want = ExpectedPositions(f / 30.0);
    for (size_t j = 0; j < 5; ++j) worst = std::max(worst, (got[j] - want[j]).norm());
  }
  EXPECT_LT(worst, 1e-6);  // metres: the armature's scale is baked in (measured 4e-8)
  // The zero frame (position channels at their offsets, as the body map
  // poses it) is the rest pose in world space: Hips 0.95 m up, the chain
  // above Spine tilted by Spine's rest turn.
  std::vector<float> zero;
  for (const Joint& j : sk.joints)
    for (Channel c : j.channels) zero.push_back(IsRotation(c) ? 0.0f : static_cast<float>(j.offset[ChannelAxis(c)]));
  Pose rest;
  ForwardKinematics(sk, zero, &rest);
  EXPECT_NEAR(rest.position[0].y(), 0.95, 1e-7);  // the root position channels are float32
  EXPECT_NEAR(rest.position[3].y(), 0.95 + 0.12 + 0.45 * std::cos(10 * kDeg), 1e-6);
  EXPECT_NEAR(rest.position[3].x(), -0.45 * std::sin(10 * kDeg), 1e-6);
}

TEST(GltfReader, ResamplingRateIsAnOption) {
  tinygltf::Model m = ForeignRig();
  AddForeignAnimation(&m);
  std::vector<ImportedCapture> captures;
  ASSERT_TRUE(Read(ToGlb(m), &captures, 120).ok());
  EXPECT_EQ(captures[0].motion.frame_count, 121u);
  EXPECT_DOUBLE_EQ(captures[0].motion.frame_time, 1.0 / 120);
}

// Keys every 1/24 s on every channel: frames at the keys, the rate exact, and
// each frame the key's own value.
TEST(GltfReader, UniformKeysAreTheFrames) {
  tinygltf::Model m = ForeignRig();
  m.animations.emplace_back();
  std::vector<float> times, rotations;
  for (int k = 0; k < 48; ++k) {
    times.push_back(static_cast<float>(k / 24.0));
    auto q = Qf(About(Vector3d(1, 2, 3).normalized(), 7.5 * k));
    rotations.insert(rotations.end(), q.begin(), q.end());
  }
  AddChannel(&m, 0, kHips, "rotation", times, rotations);
  AddChannel(&m, 0, kArmature, "translation", {0, times.back()}, {0, 0, 0, 1, 0, 0});
  std::vector<ImportedCapture> captures;
  ASSERT_TRUE(Read(ToGlb(m), &captures).ok());
  const Motion& motion = captures[0].motion;
  ASSERT_EQ(motion.frame_count, 48u);
  EXPECT_EQ(motion.frame_time, 1.0 / 24);
  for (uint32_t f = 0; f < 48; f += 7) {
    const auto got = WorldPositions(motion, f);
    const Affine3d armature(Eigen::Translation3d(Vector3d(f / 47.0, 0, 0)) * About(Vector3d::UnitX(), -90) *
                            Eigen::Scaling(0.01));
    const Affine3d hips = armature * Affine3d(Eigen::Translation3d(0, 0, 95) * About(Vector3d(1, 2, 3).normalized(), 7.5 * f));
    const Affine3d spine = hips * Affine3d(Eigen::Translation3d(0, 12, 0) * About(Vector3d::UnitZ(), 10));
    EXPECT_LT((got[1] - spine.translation()).norm(), 1e-6) << f;
  }
}

tinygltf::Model TwoAnimations() {
  tinygltf::Model m = ForeignRig();
  AddForeignAnimation(&m);
  m.animations.emplace_back();
  m.animations[1].name = "run";
  AddChannel(&m, 1, kHips, "rotation", {0, 2}, {0, 0, 0, 1, 0, 1, 0, 0});
  m.animations.emplace_back();  // moves no joint: no capture
  m.animations[2].name = "blink";
  AddChannel(&m, 2, kMesh, "translation", {0, 1}, {0, 0, 0, 1, 1, 1});
  return m;
}

TEST(GltfReader, EveryAnimationIsACapture) {
  std::vector<ImportedCapture> captures;
  ASSERT_TRUE(Read(ToGlb(TwoAnimations()), &captures).ok());
  ASSERT_EQ(captures.size(), 2u);
  EXPECT_EQ(captures[0].suffix, "#walk");
  EXPECT_EQ(captures[1].suffix, "#run");
  EXPECT_EQ(captures[1].motion.frame_count, 61u);
}

TEST(GltfReader, ImportFileNamesOneAnimation) {
  testing::TempDir dir;
  const auto path = dir.path() / "clips.glb";
  std::ofstream(path, std::ios::binary) << ToGlb(TwoAnimations());
  Motion m;
  Status s = ImportFile(path, ImportOptions(), &m);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message().rfind(path.string() + ": 2 animations; name one, as in " + path.string() + "#walk", 0), 0u)
      << s.message();
  ASSERT_TRUE(ImportFile(path.string() + "#run", ImportOptions(), &m).ok());
  EXPECT_EQ(m.frame_count, 61u);
  ASSERT_TRUE(ImportFile(path.string() + "#0", ImportOptions(), &m).ok());  // by number
  EXPECT_EQ(m.frame_count, 31u);
  s = ImportFile(path.string() + "#jump", ImportOptions(), &m);
  EXPECT_TRUE(s.IsNotFound()) << s.ToString();
  EXPECT_NE(s.message().find("walk, run, blink"), std::string::npos) << s.message();
  std::vector<ImportedCapture> all;
  ASSERT_TRUE(ImportCaptures(path, ImportOptions(), &all).ok());
  EXPECT_EQ(all.size(), 2u);
  EXPECT_TRUE(IsCaptureFile("a.GLB"));
  EXPECT_TRUE(IsCaptureFile("a.gltf"));
}

TEST(GltfReader, JsonWithAnExternalBuffer) {
  tinygltf::Model m = ForeignRig();
  AddForeignAnimation(&m);
  testing::TempDir dir;
  std::ofstream(dir.path() / "rig.bin", std::ios::binary)
      .write(reinterpret_cast<const char*>(m.buffers[0].data.data()), std::streamsize(m.buffers[0].data.size()));
  m.buffers[0].uri = "rig.bin";
  std::ostringstream json;
  tinygltf::TinyGLTF().WriteGltfSceneToStream(&m, json, true, false);
  // The stream writer embeds buffers; point it back at the file.
  std::string text = json.str();
  const size_t uri = text.find("data:application/octet-stream;base64,");
  ASSERT_NE(uri, std::string::npos);
  text.replace(uri, text.find('"', uri) - uri, "rig.bin");
  std::ofstream(dir.path() / "rig.gltf") << text;
  Motion motion;
  Status s = ImportFile(dir.path() / "rig.gltf", ImportOptions(), &motion);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(motion.frame_count, 31u);
  std::filesystem::remove(dir.path() / "rig.bin");
  s = ImportFile(dir.path() / "rig.gltf", ImportOptions(), &motion);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message().rfind((dir.path() / "rig.gltf").string() + ": ", 0), 0u) << s.message();
  EXPECT_NE(s.message().find("rig.bin"), std::string::npos) << s.message();
  EXPECT_EQ(s.message().find('\n'), std::string::npos);
}

}  // namespace
}  // namespace motiondb::io
