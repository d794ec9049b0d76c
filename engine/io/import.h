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
};

// Parses BVH text. `source` names the input in error messages.
Status ReadBvh(std::string_view text, std::string_view source, const ImportLimits& limits,
               Motion* out);

// Parses an ASF skeleton.
Status ReadAsf(std::string_view text, std::string_view source, const ImportLimits& limits,
               Skeleton* out);

// Parses AMC frames for `skeleton` (from ReadAsf).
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
// gives back m's values bit for bit. An ASF/AMC motion is written with its
// channels as stored (axis frames are folded into the rest pose where possible;
// see the .cc for the exact rule).
// REQUIRES: begin <= end <= motion.frame_count.
std::string WriteBvh(const Motion& motion, uint32_t begin, uint32_t end);

}  // namespace motiondb::io
