// features_bench: time ComputeFeatures on every BVH capture under a folder
// (default: the shared data), and on the same captures padded to a 170-joint
// rig (finger/face-like joints the features never read), to show that only
// the landmarks' ancestors are posed. Prints source frames per second.
//
//   features_bench [DATA_DIR] [REPEATS]
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/body/body_map.h"
#include "engine/features/features.h"
#include "engine/io/import.h"

namespace {

using motiondb::Motion;
namespace fs = std::filesystem;

// The rig sizes of production skeletons with fingers and face (~170 joints).
constexpr size_t kBigRigJoints = 170;

// `m` with extra 3-channel joints hung under the root until it has `joints`.
Motion PadRig(const Motion& m, size_t joints) {
  Motion big = m;
  size_t extra = 0;
  while (big.skeleton.joints.size() < joints) {
    motiondb::Joint j;
    j.name = "pad" + std::to_string(big.skeleton.joints.size());
    j.parent = static_cast<int32_t>(big.skeleton.joints.size() - 1);
    j.offset = {1, 0, 0};
    j.channels = {motiondb::Channel::kZrotation, motiondb::Channel::kXrotation,
                  motiondb::Channel::kYrotation};
    big.skeleton.joints.push_back(j);
    extra += 3;
  }
  big.values.clear();
  for (uint32_t f = 0; f < m.frame_count; ++f) {
    auto src = m.frame(f);
    big.values.insert(big.values.end(), src.begin(), src.end());
    big.values.insert(big.values.end(), extra, 10.0f);
  }
  return big;
}

struct Case {
  std::string name;
  Motion motion;
  motiondb::body::BodyMap map;
};

double TimeAll(const std::vector<Case>& cases, int repeats, uint64_t* frames) {
  *frames = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int r = 0; r < repeats; ++r) {
    for (const Case& c : cases) {
      motiondb::features::SequenceFeatures f;
      motiondb::Status s = motiondb::features::ComputeFeatures(c.motion, c.map, &f);
      if (!s.ok()) std::fprintf(stderr, "%s: %s\n", c.name.c_str(), s.ToString().c_str());
      *frames += c.motion.frame_count;
    }
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  const fs::path dir = argc > 1 ? fs::path(argv[1]) : fs::path(MOTIONDB_SOURCE_DIR) / "../shared/data";
  const int repeats = argc > 2 ? std::stoi(argv[2]) : 3;
  std::vector<Case> cases, big;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.path().extension() != ".bvh") continue;
    std::ifstream in(entry.path(), std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    Case c{entry.path().filename().string(), {}, {}};
    if (!motiondb::io::ReadBvh(text.str(), c.name, {}, &c.motion).ok()) continue;
    if (!motiondb::body::MapSkeleton(c.motion.skeleton, nullptr, &c.map).ok()) continue;
    big.push_back({c.name, PadRig(c.motion, kBigRigJoints), c.map});
    cases.push_back(std::move(c));
  }
  std::printf("%-28s %8s %12s %14s\n", "set", "files", "frames", "frames/s");
  for (auto* set : {&cases, &big}) {
    uint64_t frames = 0;
    const double seconds = TimeAll(*set, repeats, &frames);
    std::printf("%-28s %8zu %12llu %14.0f\n",
                set == &cases ? "captures as they are" : "padded to 170 joints", set->size(),
                static_cast<unsigned long long>(frames / static_cast<uint64_t>(repeats)),
                static_cast<double>(frames) / seconds);
  }
  return 0;
}
