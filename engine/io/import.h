// Importers: capture files (BVH, ASF/AMC) -> Motion, and Motion -> BVH text.
//
// Every reader validates as it goes and refuses bad input with
// Status::InvalidArgument("<file>:<line>: <reason>") (or ResourceLimit for input
// beyond ImportLimits); on failure the output is left unspecified and nothing
// else is touched. Readers never crash, hang or allocate without bound,
// whatever the bytes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "motiondb/motion.h"
#include "motiondb/status.h"

namespace motiondb::io {

// Bounds on what an importer accepts; documented in README.md ("Limits").
struct ImportLimits {
  uint64_t max_file_bytes = uint64_t{2} << 30;  // 2 GiB of text
  uint32_t max_joints = 4096;
  uint32_t max_depth = 512;                     // joint nesting
  uint64_t max_values = uint64_t{1} << 28;      // frames * channels (1 GiB of float32)
};

struct ImportOptions {
  ImportLimits limits;
  // For .amc files: the skeleton to use instead of the .asf found beside it.
  std::filesystem::path asf_override;
  // For .amc files: frames per second. AMC has no such field; 0 means the
  // file's ":SAMPLES-PER-SECOND" if present, else 120 (CMU's capture rate).
  double amc_frames_per_second = 0;
};

// Parses BVH text. `source` names the input in error messages.
Status ReadBvh(std::string_view text, std::string_view source, const ImportLimits& limits,
               Motion* out);

// Parses an ASF skeleton: joint 0 is "root" (offset = :root position), then one
// joint per bone at the bone's start, depth-first in :hierarchy order; offsets
// are the parent bone's direction * length, leaf bones get an end site.
Status ReadAsf(std::string_view text, std::string_view source, const ImportLimits& limits,
               Skeleton* out);

// Parses AMC frames for `skeleton` (from ReadAsf). Values are stored raw, in
// the AMC's angle unit; each joint's rotation channels are stored in reversed
// order, which turns Acclaim's "applied in listed order" into motiondb's
// composition order (see acclaim.h). frame_time is 1/120 s unless the file says
// ":SAMPLES-PER-SECOND n".
Status ReadAmc(std::string_view text, std::string_view source, const Skeleton& skeleton,
               const ImportLimits& limits, Motion* out);

// True for the files a directory ingest treats as captures (.bvh, .amc; not .asf).
bool IsCaptureFile(const std::filesystem::path& path);

// Reads one capture file, choosing the reader by extension (case-insensitive).
// An .amc finds its skeleton in options.asf_override, else in the .asf beside it
// named by the motion's prefix ("01_01.amc" -> "01.asf"), else in the only .asf
// in its folder.
Status ImportFile(const std::filesystem::path& path, const ImportOptions& options, Motion* out);

// Writes frames [begin, end) of `motion` as BVH text. Values are printed in the
// shortest form that reads back as the same float32, so ReadBvh(WriteBvh(m))
// gives back m's values bit for bit. An ASF/AMC motion cannot be: BVH has no
// axis frames, so each joint's local rotation C * R(dof) * C^-1 is re-expressed
// per frame as "Zrotation Xrotation Yrotation" degrees (asf_to_bvh.h). The
// poses are the same to float precision but the values change; WriteAmc is
// the lossless export.
// REQUIRES: begin <= end <= motion.frame_count.
std::string WriteBvh(const Motion& motion, uint32_t begin, uint32_t end);

// Lossless export of ASF/AMC captures. WriteAsf writes a skeleton from ReadAsf
// (bones as direction + length recovered from the offsets, so the geometry is
// equal to rounding, not the same text); WriteAmc writes frames [begin, end)
// with every value exactly as stored, so ReadAmc(WriteAmc(m)) with the same
// skeleton gives back m's values bit for bit.
// REQUIRES: motion.source == SourceFormat::kAsfAmc; begin <= end <= frame_count.
std::string WriteAsf(const Skeleton& skeleton);
std::string WriteAmc(const Motion& motion, uint32_t begin, uint32_t end);

}  // namespace motiondb::io
