// Every capture in ../shared/data maps, with anatomically right landmarks:
// thigh and shank of similar length, head above the pelvis, and the left
// landmarks on the actor's left (judged from the pose itself: up from pelvis
// to head, forward from ankle to toe).
#include <gtest/gtest.h>

#include "body/expect.h"
#include "engine/core/rotation.h"
#include "engine/io/import.h"
#include "testing/test_env.h"

namespace motiondb::body {
namespace {

using L = Landmark;
using V = Eigen::Vector3d;

struct Frame {
  const BodyMap* map;
  const Pose* pose;
  V At(L l) const { return pose->position[static_cast<size_t>(map->landmark(l))]; }
};

// Human thigh/shank length ratios lie within about 0.8-1.25; 0.7-1.4 leaves
// room for where a rig puts its knee joint.
void ExpectLegProportions(const Frame& f, const std::string& where) {
  for (auto [hip, knee, ankle] : {std::tuple{L::kLeftThigh, L::kLeftShin, L::kLeftFoot},
                                   std::tuple{L::kRightThigh, L::kRightShin, L::kRightFoot}}) {
    double thigh = (f.At(knee) - f.At(hip)).norm(), shank = (f.At(ankle) - f.At(knee)).norm();
    ASSERT_GT(shank, 0) << where;
    EXPECT_GT(thigh / shank, 0.7) << where;
    EXPECT_LT(thigh / shank, 1.4) << where;
  }
}

// The actor's left in one pose: up (pelvis -> head) x forward, where forward
// is the way the supporting foot points (ankle -> toe of the lower ankle; a
// swinging foot in a run can point anywhere).
V LeftAxis(const Frame& f) {
  V up = (f.At(L::kHead) - f.At(L::kPelvis)).normalized();
  bool left_lower = f.At(L::kLeftFoot).y() < f.At(L::kRightFoot).y();
  V d = left_lower ? V(f.At(L::kLeftToe) - f.At(L::kLeftFoot)) : V(f.At(L::kRightToe) - f.At(L::kRightFoot));
  return up.cross(d - d.dot(up) * up).normalized();
}

bool LeftIsLeft(const Frame& f, bool check_hands) {
  V left = LeftAxis(f);
  bool ok = (f.At(L::kLeftThigh) - f.At(L::kRightThigh)).dot(left) > 0 &&
            (f.At(L::kLeftUpperArm) - f.At(L::kRightUpperArm)).dot(left) > 0;
  return ok && (!check_hands || (f.At(L::kLeftHand) - f.At(L::kRightHand)).dot(left) > 0);
}

void ExpectUpright(const Frame& f, const std::string& where) {
  V up = (f.At(L::kHead) - f.At(L::kPelvis)).normalized();
  EXPECT_GT(up.y(), 0.5) << where << ": head not above pelvis (BVH is Y-up)";
}

// A single frame may twist the torso against the feet (a sprint start, a
// pivot, a crossing step), so sides are judged over the take: a swapped
// mapping agrees in almost no frame and a right one in most, and three in four
// separates the two with room to spare. Every 4th frame keeps it fast under
// the sanitizers.
void ExpectSidedOverTake(const Motion& motion, const BodyMap& map, const std::string& where) {
  Pose pose;
  uint32_t agree = 0, judged = 0;
  for (uint32_t i = 0; i < motion.frame_count; i += 4, ++judged) {
    ForwardKinematics(motion.skeleton, motion.frame(i), &pose);
    agree += LeftIsLeft(Frame{&map, &pose}, /*check_hands=*/false) ? 1 : 0;
  }
  EXPECT_GE(agree * 4, judged * 3) << where << ": " << agree << "/" << judged;
}

// Each present landmark is away from the one before it on its chain.
void ExpectDistinctSegments(const Frame& f, const std::string& where) {
  const std::pair<L, L> segments[] = {
      {L::kPelvis, L::kLeftThigh},        {L::kLeftThigh, L::kLeftShin},     {L::kLeftShin, L::kLeftFoot},
      {L::kChest, L::kLeftUpperArm},      {L::kLeftUpperArm, L::kLeftForearm},
      {L::kLeftForearm, L::kLeftHand},    {L::kPelvis, L::kChest},           {L::kChest, L::kHead}};
  for (auto [a, b] : segments) EXPECT_GT((f.At(a) - f.At(b)).norm(), 1e-3) << where << " " << LandmarkName(b);
}

std::string ExpectedMethod(const std::filesystem::path& p) {
  std::string s = p.string();
  if (s.find("/bandai/") != std::string::npos) return "bandai";
  if (s.find("/cmu/max/") != std::string::npos) return "cmu-max";
  if (s.find("/cmu/asf30/") != std::string::npos) return "cmu-asf";
  return "cmu";
}

TEST(RealData, EveryCaptureMapsWithAnatomicalLandmarks) {
  MOTIONDB_REQUIRE_DATA();
  auto files = motiondb::testing::FilesUnder(motiondb::testing::DataDir(), {".bvh"});
  ASSERT_FALSE(files.empty());
  for (const auto& path : files) {
    Motion motion;
    Status st = io::ImportFile(path, io::ImportOptions(), &motion);
    ASSERT_TRUE(st.ok()) << st.ToString();
    BodyMap map;
    st = MapSkeleton(motion.skeleton, nullptr, &map);
    ASSERT_TRUE(st.ok()) << path << ": " << st.ToString();
    const std::string where = path.filename().string();
    EXPECT_EQ(map.method, ExpectedMethod(path)) << where;
    testing::ExpectPartition(motion.skeleton, map);
    ASSERT_GT(motion.frame_count, 0u);
    Pose pose;
    ForwardKinematics(motion.skeleton, motion.frame(0), &pose);
    Frame first{&map, &pose};
    ExpectLegProportions(first, where + " frame 0");
    ExpectUpright(first, where + " frame 0");
    ExpectSidedOverTake(motion, map, where);
    ExpectDistinctSegments(first, where + " frame 0");
  }
}

// CMU skeletons stand in a T-pose at rest (zero rotations), so the landmark
// geometry can be checked there too, hands included. The topology mapper, run
// on the same skeletons with the names hidden, must agree with the tables.
TEST(RealData, CmuRestPoseAndTopologyAgreeWithTables) {
  MOTIONDB_REQUIRE_DATA();
  auto files = motiondb::testing::FilesUnder(motiondb::testing::DataDir() / "cmu", {".bvh"});
  ASSERT_FALSE(files.empty());
  for (const auto& path : files) {
    Motion motion;
    ASSERT_TRUE(io::ImportFile(path, io::ImportOptions(), &motion).ok());
    BodyMap map;
    ASSERT_TRUE(MapSkeleton(motion.skeleton, nullptr, &map).ok());
    std::vector<float> zero(motion.channel_count(), 0.0f);
    Pose pose;
    ForwardKinematics(motion.skeleton, zero, &pose);
    Frame rest{&map, &pose};
    const std::string where = path.filename().string() + " rest";
    ExpectLegProportions(rest, where);
    ExpectUpright(rest, where);
    EXPECT_TRUE(LeftIsLeft(rest, /*check_hands=*/true)) << where;

    Skeleton hidden = motion.skeleton;
    for (size_t j = 0; j < hidden.joints.size(); ++j) {
      // Keep the cues that say what a joint is not (fingers), drop the rest.
      bool finger = map.landmarks.end() == std::find(map.landmarks.begin(), map.landmarks.end(), static_cast<int>(j)) &&
                    std::find(map.ignored.begin(), map.ignored.end(), static_cast<int>(j)) != map.ignored.end();
      hidden.joints[j].name = (finger ? "finger" : "n") + std::to_string(j);
    }
    BodyMap by_topology;
    Status st = MapSkeleton(hidden, nullptr, &by_topology);
    ASSERT_TRUE(st.ok()) << where << ": " << st.ToString();
    for (L l : {L::kPelvis, L::kChest, L::kHead, L::kLeftThigh, L::kLeftShin, L::kLeftFoot, L::kRightThigh,
                L::kRightShin, L::kRightFoot, L::kLeftUpperArm, L::kLeftForearm, L::kLeftHand, L::kRightUpperArm,
                L::kRightForearm, L::kRightHand}) {
      V a = pose.position[static_cast<size_t>(map.landmark(l))];
      V b = pose.position[static_cast<size_t>(by_topology.landmark(l))];
      EXPECT_LT((a - b).norm(), 1e-6) << where << " " << LandmarkName(l);
    }
  }
}

// Bandai Namco's rig rotates every joint's rest frame (each bone lies along
// its local X), so its zero frame is no standing pose. With its names hidden,
// the topology mapper must read the body from the capture's own standing
// frames and agree with the name table, landmark for landmark. Every 8th take
// keeps it quick under the sanitizers.
TEST(RealData, BandaiTopologyFromTheCaptureAgreesWithItsTable) {
  MOTIONDB_REQUIRE_DATA();
  auto files = motiondb::testing::FilesUnder(motiondb::testing::DataDir() / "bandai", {".bvh"});
  ASSERT_FALSE(files.empty());
  for (size_t i = 0; i < files.size(); i += 8) {
    const std::string where = files[i].filename().string();
    Motion motion;
    ASSERT_TRUE(io::ImportFile(files[i], io::ImportOptions(), &motion).ok()) << where;
    BodyMap by_table;
    ASSERT_TRUE(MapSkeleton(motion.skeleton, nullptr, &by_table).ok()) << where;
    Motion hidden = motion;
    for (size_t j = 0; j < hidden.skeleton.joints.size(); ++j) {
      std::string& name = hidden.skeleton.joints[j].name;
      name = std::to_string(j);
      name.insert(0, 1, 'n');  // not "n" + ...: g++ 12 warns falsely (-Wrestrict)
    }
    BodyMap bare;
    EXPECT_FALSE(MapSkeleton(hidden.skeleton, nullptr, &bare).ok()) << where << ": the zero frame does not stand";
    BodyMap by_topology;
    Status st = MapMotion(hidden, nullptr, &by_topology);
    ASSERT_TRUE(st.ok()) << where << ": " << st.ToString();
    EXPECT_EQ(by_topology.method, "topology, from the capture's standing frames") << where;
    for (int l = 0; l < kLandmarkCount; ++l) {
      if (IsOptional(static_cast<Landmark>(l))) continue;
      EXPECT_EQ(by_topology.landmarks[static_cast<size_t>(l)], by_table.landmarks[static_cast<size_t>(l)])
          << where << " " << LandmarkName(static_cast<Landmark>(l));
    }
  }
}

}  // namespace
}  // namespace motiondb::body
