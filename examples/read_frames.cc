// Example 4: read frames of a stored sequence and write them back out.
//
//   read_frames DB SEQUENCE BEGIN END [OUT.bvh]
//
// SEQUENCE is a name or a decimal id. The frames come back exactly as they
// were ingested (float32, the file's own channel order), so a BVH written
// from them reads back bit for bit.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>

#include "motiondb/database.h"
#include "motiondb/import.h"

int main(int argc, char** argv) {
  if (argc < 5 || argc > 6) {
    std::fprintf(stderr, "usage: read_frames DB SEQUENCE BEGIN END [OUT.bvh]\n");
    return 2;
  }
  std::unique_ptr<motiondb::Database> db;
  motiondb::Status s = motiondb::Database::Open(argv[1], {.read_only = true}, &db);
  if (!s.ok()) return std::fprintf(stderr, "read_frames: %s\n", s.message().c_str()), 1;

  // Find and read in one snapshot, so a concurrent `rm` cannot come between.
  std::unique_ptr<motiondb::Snapshot> snapshot;
  motiondb::SequenceInfo info;
  motiondb::Motion motion;
  const uint32_t begin = static_cast<uint32_t>(std::strtoul(argv[3], nullptr, 10));
  const uint32_t end = static_cast<uint32_t>(std::strtoul(argv[4], nullptr, 10));
  s = db->BeginSnapshot(&snapshot);
  if (s.ok()) s = snapshot->Find(argv[2], &info);           // NotFound for an unknown name
  if (s.ok()) s = snapshot->ReadMotion(info.id, begin, end, &motion);  // frames outside: InvalidArgument
  if (!s.ok()) return std::fprintf(stderr, "read_frames: %s\n", s.message().c_str()), 1;

  // motion.frame(f) is one frame's channel values; the root's come first,
  // usually its position then its rotation.
  const motiondb::Joint& root = motion.skeleton.joints[0];
  std::printf("%s: frames [%u, %u) of %u, root '%s' with %zu channels\n", info.name.c_str(), begin,
              begin + motion.frame_count, info.frame_count, root.name.c_str(), root.channels.size());
  for (uint32_t f = 0; f < motion.frame_count && f < 3; ++f) {
    std::printf("frame %u:", begin + f);
    for (size_t c = 0; c < root.channels.size(); ++c)
      std::printf(" %s %.3f", std::string(motiondb::ChannelName(root.channels[c])).c_str(), motion.frame(f)[c]);
    std::printf("\n");
  }

  if (argc == 6) {
    std::ofstream out(argv[5], std::ios::binary);
    out << motiondb::io::WriteBvh(motion, 0, motion.frame_count);
    if (!out.flush()) return std::fprintf(stderr, "read_frames: %s: cannot write\n", argv[5]), 1;
    std::printf("wrote %s\n", argv[5]);
  }
  return 0;
}
