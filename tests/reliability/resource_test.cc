// Resource bounds of the importers and the mapping reader on hostile input:
// every case is refused (ResourceLimit or InvalidArgument, one line naming the
// file) or handled, without crashing and within bounded memory. Each case runs
// in a forked child (bounded_run.h), so a stack overflow fails the test instead
// of killing the binary, and its peak RSS growth and largest single allocation
// are measured. Inputs are built in the parent, so the child's growth is the
// reader's alone. No case writes more than a few MB to disk.
//
// The limits under test are ImportLimits (engine/io/import.h), documented in
// README.md, "Limits".
#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "engine/body/body_map.h"
#include "engine/io/import.h"
#include "reliability/bounded_run.h"
#include "testing/test_env.h"
#include "tools/synth/synth.h"

namespace motiondb::reliability {
namespace {

namespace fs = std::filesystem;

constexpr uint64_t kMiB = uint64_t{1} << 20;

// A refusal decided from a header or a count must cost about what the bytes
// actually read cost: these inputs are a few MB at most, so 32 MiB of RSS
// growth leaves room for the allocator's and ASan's bookkeeping (quarantine,
// shadow pages) while being ~1000x below what honouring the hostile counts
// would take (10^9 frames x 6 channels x 4 B = 24 GB).
constexpr int64_t kRefusalRssBytes = 32 * kMiB;
// No single allocation may be sized from an unverified count: the largest
// legitimate one here is the input text itself or a growing vector of what was
// parsed so far; 8 MiB is above the largest input (~6 MB) and far below any
// count-sized allocation (>= 1 GB).
constexpr uint64_t kRefusalAllocationBytes = 8 * kMiB;

// 6 channels on the root, as every BVH exporter writes it.
std::string BvhHeaderWithFrames(const std::string& frames) {
  return "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n"
         "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
         "  End Site\n  {\n    OFFSET 0 10 0\n  }\n}\n"
         "MOTION\nFrames: " + frames + "\nFrame Time: 0.0333333\n";
}

// Prints what a case cost (for the record; nothing is asserted on time).
void Print(const BoundedResult& r) {
  std::printf("[ cost     ] %s\n", r.Describe().c_str());
}

void ExpectBoundedRefusal(const BoundedResult& r) {
  Print(r);
  EXPECT_TRUE(r.completed) << r.Describe();
  EXPECT_EQ(r.error, "") << r.Describe();
  EXPECT_LE(r.peak_rss_growth_bytes, kRefusalRssBytes) << r.Describe();
  EXPECT_LE(r.largest_allocation_bytes, kRefusalAllocationBytes) << r.Describe();
}

// "" when `s` is a refusal with `code` whose one-line message starts with `prefix`.
std::string CheckRefusal(const Status& s, Status::Code code, const std::string& prefix) {
  if (s.ok()) return "accepted, expected a refusal";
  if (s.code() != code) return "wrong code: " + s.ToString();
  if (s.message().rfind(prefix, 0) != 0) return "message does not start with '" + prefix + "': " + s.message();
  if (s.message().find('\n') != std::string::npos) return "message is not one line: " + s.message();
  return "";
}

// ---- size of the file ----

TEST(ResourceLimits, MultiGigabyteBvhIsRefusedBeforeReading) {
  testing::TempDir dir;
  const fs::path path = dir.path() / "huge.bvh";
  {
    std::ofstream f(path, std::ios::binary);
    f << BvhHeaderWithFrames("1") << "0 0 0 0 0 0\n";
  }
  // A sparse 3 GiB file: beyond the 2 GiB limit, yet it occupies no disk.
  ASSERT_EQ(truncate(path.c_str(), off_t{3} << 30), 0);
  BoundedResult r = RunBounded([&] {
    Motion m;
    return CheckRefusal(io::ImportFile(path, io::ImportOptions(), &m), Status::Code::kResourceLimit,
                        path.string() + ": 3221225472 bytes, beyond the limit");
  });
  ExpectBoundedRefusal(r);
}

TEST(ResourceLimits, FileOverALoweredLimitIsRefusedBeforeReading) {
  testing::TempDir dir;
  const fs::path path = dir.path() / "long.bvh";
  {
    std::ofstream f(path, std::ios::binary);
    const std::string line = "0.125 90.5 -3.25 10.5 -20.25 30.125\n";
    const uint64_t frames = 4 * kMiB / line.size();
    f << BvhHeaderWithFrames(std::to_string(frames));
    for (uint64_t i = 0; i < frames; ++i) f << line;
  }
  io::ImportOptions options;
  options.limits.max_file_bytes = kMiB;
  BoundedResult r = RunBounded([&] {
    Motion m;
    std::string why = CheckRefusal(io::ImportFile(path, options, &m), Status::Code::kResourceLimit,
                                   path.string() + ": ");
    // Refused on the size alone: nothing of the 4 MB was read into memory.
    if (why.empty() && LargestAllocation() >= kMiB) why = "the file was read before it was refused";
    return why;
  });
  ExpectBoundedRefusal(r);
}

// ---- counts announced by a header ----

TEST(ResourceLimits, BillionFramesAnnouncedIsRefusedByTheValueLimit) {
  const std::string text = BvhHeaderWithFrames("1000000000") + "0 0 0 0 0 0\n1 1 1 1 1 1\n";
  BoundedResult r = RunBounded([&] {
    Motion m;
    // Frames is line 12; 6 * 10^9 values is beyond 2^28.
    return CheckRefusal(io::ReadBvh(text, "frames.bvh", io::ImportLimits(), &m),
                        Status::Code::kResourceLimit, "frames.bvh:12: Frames: 1000000000 x 6 channels");
  });
  ExpectBoundedRefusal(r);
}

TEST(ResourceLimits, FramesWithinTheLimitButMissingCostOnlyWhatIsRead) {
  // 4 * 10^7 frames x 6 channels = 2.4 * 10^8 values, under the 2^28 limit: the
  // header is accepted, and the reader must not reserve 960 MB for it.
  const std::string text = BvhHeaderWithFrames("40000000") + "0 0 0 0 0 0\n1 1 1 1 1 1\n";
  BoundedResult r = RunBounded([&] {
    Motion m;
    return CheckRefusal(io::ReadBvh(text, "short.bvh", io::ImportLimits(), &m),
                        Status::Code::kInvalidArgument, "short.bvh:");
  });
  ExpectBoundedRefusal(r);
}

TEST(ResourceLimits, AmcFrameNumberJumpingToABillionIsRefused) {
  const std::string asf =
      ":version 1.10\n:name t\n:units\n  length 1\n  angle deg\n:root\n  order TX TY TZ RX RY RZ\n"
      "  axis XYZ\n  position 0 0 0\n  orientation 0 0 0\n:bonedata\n  begin\n    id 1\n    name a\n"
      "    direction 0 1 0\n    length 1\n    axis 0 0 0 XYZ\n    dof rx\n  end\n"
      ":hierarchy\n  begin\n    root a\n  end\n";
  Skeleton skeleton;
  ASSERT_TRUE(io::ReadAsf(asf, "t.asf", io::ImportLimits(), &skeleton).ok());
  const std::string amc = ":DEGREES\n1\nroot 0 0 0 0 0 0\na 1\n1000000000\nroot 0 0 0 0 0 0\na 2\n";
  BoundedResult r = RunBounded([&] {
    Motion m;
    return CheckRefusal(io::ReadAmc(amc, "jump.amc", skeleton, io::ImportLimits(), &m),
                        Status::Code::kInvalidArgument, "jump.amc:5: ");
  });
  ExpectBoundedRefusal(r);
}

// ---- skeleton size and nesting ----

// A root with `children` leaf joints side by side (no nesting).
std::string WideBvh(int children) {
  std::string text = "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\n";
  for (int j = 0; j < children; ++j)
    text += "JOINT j" + std::to_string(j) + "\n{\nOFFSET 0 1 0\nCHANNELS 1 Zrotation\nEnd Site\n{\nOFFSET 0 1 0\n}\n}\n";
  return text + "}\nMOTION\nFrames: 0\nFrame Time: 0.0333333\n";
}

TEST(ResourceLimits, HundredThousandJointsAreRefused) {
  const std::string text = WideBvh(100000);
  BoundedResult r = RunBounded([&] {
    Motion m;
    return CheckRefusal(io::ReadBvh(text, "wide.bvh", io::ImportLimits(), &m),
                        Status::Code::kResourceLimit, "wide.bvh:");
  });
  ExpectBoundedRefusal(r);
}

// A chain of `depth` joints, each inside the previous, never closed.
std::string DeepBvh(int depth) {
  std::string text = "HIERARCHY\nROOT j\n{\nOFFSET 0 0 0\n";
  for (int j = 0; j < depth; ++j) text += "JOINT j" + std::to_string(j) + "\n{\nOFFSET 0 1 0\n";
  return text;
}

TEST(ResourceLimits, HundredThousandDeepNestingIsRefused) {
  const std::string text = DeepBvh(100000);
  BoundedResult r = RunBounded([&] {
    Motion m;
    return CheckRefusal(io::ReadBvh(text, "deep.bvh", io::ImportLimits(), &m),
                        Status::Code::kResourceLimit, "deep.bvh:1538: joints nested deeper than 512");
  });
  ExpectBoundedRefusal(r);
}

TEST(ResourceLimits, DeepNestingDoesNotOverflowTheStackEvenWithLimitsLifted) {
  // A caller may lift the limits; the parser must still not recurse per level
  // (10^5 frames of recursion would overflow an 8 MB stack). The file is
  // refused for its unclosed braces instead, at its end.
  const std::string text = DeepBvh(100000);
  io::ImportLimits lifted;
  lifted.max_joints = 1u << 20;
  lifted.max_depth = 1u << 20;
  BoundedResult r = RunBounded([&] {
    Motion m;
    Status s = io::ReadBvh(text, "deep.bvh", lifted, &m);
    if (s.ok()) return std::string("accepted an unclosed hierarchy");
    if (s.message().rfind("deep.bvh:", 0) != 0) return "message does not name the file: " + s.message();
    return std::string();
  });
  Print(r);
  EXPECT_TRUE(r.completed) << r.Describe();
  EXPECT_EQ(r.error, "") << r.Describe();
}

// An ASF of `bones` bones, each the child of the one before.
std::string DeepAsf(int bones) {
  std::string text = ":version 1.10\n:name deep\n:units\n  length 1\n  angle deg\n:root\n"
                     "  order TX TY TZ RX RY RZ\n  axis XYZ\n  position 0 0 0\n  orientation 0 0 0\n"
                     ":bonedata\n";
  for (int b = 1; b <= bones; ++b)
    text += "begin\nid " + std::to_string(b) + "\nname b" + std::to_string(b) +
            "\ndirection 0 1 0\nlength 1\naxis 0 0 0 XYZ\ndof rx\nend\n";
  text += ":hierarchy\nbegin\nroot b1\n";
  for (int b = 1; b < bones; ++b) text += "b" + std::to_string(b) + " b" + std::to_string(b + 1) + "\n";
  return text + "end\n";
}

TEST(ResourceLimits, HundredThousandDeepAsfIsRefusedByTheBoneLimit) {
  const std::string text = DeepAsf(100000);
  BoundedResult r = RunBounded([&] {
    Skeleton s;
    return CheckRefusal(io::ReadAsf(text, "deep.asf", io::ImportLimits(), &s),
                        Status::Code::kResourceLimit, "deep.asf:");
  });
  ExpectBoundedRefusal(r);
}

TEST(ResourceLimits, DeepAsfHierarchyIsRefusedByDepth) {
  // Bones allowed, so the :hierarchy walk itself meets the nesting. 10^4
  // levels, not 10^5: parsing a :bonedata of n bones grows faster than
  // linearly (~0.2 s for 10^4, ~12 s for 10^5), harmless under the default
  // 4096-bone limit but too slow for a unit test; 10^4 is already 20x the
  // 512-level depth limit.
  const std::string text = DeepAsf(10000);
  io::ImportLimits limits;
  limits.max_joints = 1u << 20;
  BoundedResult r = RunBounded([&] {
    Skeleton s;
    return CheckRefusal(io::ReadAsf(text, "deep.asf", limits, &s), Status::Code::kResourceLimit,
                        "deep.asf:");
  });
  // 10^4 bones are parsed before the hierarchy: memory grows with them, so
  // only the absence of a crash and of count-sized allocations is asserted.
  Print(r);
  EXPECT_TRUE(r.completed) << r.Describe();
  EXPECT_EQ(r.error, "") << r.Describe();
  EXPECT_LE(r.largest_allocation_bytes, 64 * kMiB) << r.Describe();
}

// ---- mapping files ----

TEST(ResourceLimits, MillionLineMappingFileIsHandledInLinearMemory) {
  std::string text;
  const int lines = 1000000;
  for (int i = 0; i < lines; ++i) text += "rig" + std::to_string(i) + " = leaf:head\n";
  const Skeleton human = synth::Generate(0, synth::SynthOptions()).motion.skeleton;
  BoundedResult r = RunBounded([&] {
    body::MappingOverride o;
    Status s = body::ReadMappingFile(text, "big.map", &o);
    if (!s.ok()) return CheckRefusal(s, Status::Code::kInvalidArgument, "big.map:");
    if (o.leaves.size() != static_cast<size_t>(lines)) return std::string("lost statements");
    // Names the skeleton lacks are skipped: mapping must stay fast with them.
    body::BodyMap map;
    Status m = body::MapSkeleton(human, &o, &map);
    return m.ok() ? std::string() : "a human rig no longer maps: " + m.ToString();
  });
  Print(r);
  EXPECT_TRUE(r.completed) << r.Describe();
  EXPECT_EQ(r.error, "") << r.Describe();
  // Each statement keeps one name and one hash-map entry (~85 B measured,
  // allocator overhead included); 512 B per line bounds that with room for
  // ASan's redzones, and catches anything quadratic or count-sized.
  EXPECT_LE(r.peak_rss_growth_bytes, int64_t{512} * lines) << r.Describe();
}

TEST(ResourceLimits, MillionLineMappingFileWithADuplicateStopsAtIt) {
  std::string text;
  for (int i = 0; i < 1000000; ++i) text += "Hips = pelvis\n";
  BoundedResult r = RunBounded([&] {
    body::MappingOverride o;
    return CheckRefusal(body::ReadMappingFile(text, "dup.map", &o), Status::Code::kInvalidArgument,
                        "dup.map:2: ");
  });
  ExpectBoundedRefusal(r);
}

}  // namespace
}  // namespace motiondb::reliability
