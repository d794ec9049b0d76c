// Capture files in and out: BVH, ASF/AMC and glTF -> Motion (import), and
// Motion -> BVH, ASF and AMC text (export; glTF: motiondb/gltf.h).
//
//   motiondb::Motion m;
//   motiondb::Status s = motiondb::io::ImportFile("walk_01.bvh", {}, &m);
//   if (!s.ok()) std::cerr << s.message() << "\n";   // "walk_01.bvh:12: ..."
//
// Every reader validates as it goes and refuses bad input with
// InvalidArgument("<source>:<line>: <reason>"), or ResourceLimit for input
// beyond ImportLimits; on failure *out is left unspecified and nothing else is
// touched. Readers never crash, hang or allocate without bound, whatever the
// bytes: memory grows with the data actually read (a whole input is held in
// memory, so an import peaks near its size plus 4 bytes per value).
//
// Thread safety: every function is reentrant; distinct calls may run in
// parallel on distinct outputs.
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "motiondb/motion.h"
#include "motiondb/status.h"

namespace motiondb::io {

// Bounds on what an importer accepts (README "Limits"). A library caller may
// change them per call.
struct ImportLimits {
  uint64_t max_file_bytes = uint64_t{2} << 30;  // 2 GiB of text (a file, or a stream)
  uint32_t max_joints = 4096;                   // BVH joints, ASF bones
  uint32_t max_depth = 512;                     // joint nesting
  uint64_t max_values = uint64_t{1} << 28;      // frames * channels (1 GiB of float32)
};

// CMU records AMC at 120 frames per second, and the AMC format has no field
// for the rate: an AMC that does not say ":SAMPLES-PER-SECOND n" is read at
// this rate unless ImportOptions::amc_frames_per_second says otherwise.
inline constexpr double kDefaultAmcFramesPerSecond = 120.0;

// Lines of other exporters' dialects that the readers skip, one message each:
// a BVH hierarchy line whose first word is no BVH keyword ("JOINT_ORIENT ...",
// before ROOT or inside a joint or End Site), an ASF section, :root or bone
// entry, or unit of another dialect (":skin", "scale 1 1 1"). Each reads
// "<source>:<line>: unknown ... (skipped)". A malformed line with a known
// keyword still fails, and so does an unknown line that opens or closes a
// block (what it would enclose cannot be known).
using ImportWarnings = std::vector<std::string>;

struct ImportOptions {
  ImportLimits limits;
  // Where the readers report the lines they skipped; null: not reported.
  ImportWarnings* warnings = nullptr;
  // For AMC: the skeleton to use. Empty: ImportFile looks for the .asf beside
  // the .amc (see ImportFile); ImportText has no folder to look in and needs it.
  std::filesystem::path asf_override;
  // For AMC: frames per second; 0 means the file's ":SAMPLES-PER-SECOND" if
  // present, else kDefaultAmcFramesPerSecond.
  double amc_frames_per_second = 0;
  // For glTF (.gltf, .glb): the rate animations with uneven keys are
  // resampled at; 0 means kGltfDefaultResampleFps (30, motiondb/gltf.h).
  double gltf_frames_per_second = 0;
};

// True for the files a directory ingest treats as captures (.bvh, .amc, .gltf,
// .glb; not .asf, which holds a skeleton), by extension, case-insensitive.
bool IsCaptureFile(const std::filesystem::path& path);

// Reads one capture file, choosing the reader by extension (case-insensitive).
// An .amc finds its skeleton in options.asf_override, else in the .asf beside
// it named by the motion's prefix ("01_01.amc" -> "01.asf"), else in the only
// .asf in its folder. A glTF file holds one capture per animation (docs/gltf.md):
// "clips.glb#run" (when no file has that name) reads its animation "run" (or
// number), and a file of several animations needs one named that way
// (InvalidArgument lists them). On success *out holds the capture exactly as
// the file gives it (a glTF capture as BVH channels). NotFound for a missing file or skeleton; NotSupported for an
// unknown extension; InvalidArgument / ResourceLimit naming the file and line.
Status ImportFile(const std::filesystem::path& path, const ImportOptions& options, Motion* out);

// What a capture's bytes look like, for input without a file name (standard
// input): BVH when its first word is "HIERARCHY"; AMC when its first line that
// is not a '#' comment is an AMC header keyword (":FULLY-SPECIFIED",
// ":DEGREES", ":RADIANS", ":SAMPLES-PER-SECOND") or a frame number; glTF when
// it starts with a GLB header or a JSON object. nullopt for anything else, an
// ASF skeleton included.
std::optional<SourceFormat> SniffFormat(std::string_view text);

// Reads one capture of `format` from `text`; `source` names it in errors (for
// standard input, "<stdin>": errors read "<stdin>:12: reason"). An AMC needs
// options.asf_override (InvalidArgument without it). Same checks, limits and
// errors as ImportFile, max_file_bytes included.
Status ImportText(std::string_view text, SourceFormat format, std::string_view source,
                  const ImportOptions& options, Motion* out);

// Reads `stream` (e.g. stdin) to its end into *out. ResourceLimit, without
// reading further, once it holds more than limits.max_file_bytes; IOError when
// a read fails. `source` names the stream in both.
Status ReadStream(std::FILE* stream, std::string_view source, const ImportLimits& limits, std::string* out);

// Writes frames [begin, end) of `motion` as BVH text. Values are printed in the
// shortest form that reads back as the same float32, so importing the text
// gives back the motion's values bit for bit. An ASF/AMC motion cannot be:
// BVH has no axis frames, so each joint's local rotation C * R(dof) * C^-1 is
// re-expressed per frame as "Zrotation Xrotation Yrotation" degrees. The poses
// are the same to float precision but the values change; WriteAmc is the
// lossless export of those.
// REQUIRES: begin <= end <= motion.frame_count.
std::string WriteBvh(const Motion& motion, uint32_t begin, uint32_t end);

// Lossless export of ASF/AMC captures. WriteAsf writes a skeleton read from an
// ASF (bones as direction + length recovered from the offsets, so the geometry
// is equal to rounding, not the same text); WriteAmc writes frames
// [begin, end) with every value exactly as stored, so reading it back with the
// same skeleton gives back the motion's values bit for bit.
// REQUIRES: motion.source == SourceFormat::kAsfAmc; begin <= end <= frame_count.
std::string WriteAsf(const Skeleton& skeleton);
std::string WriteAmc(const Motion& motion, uint32_t begin, uint32_t end);

}  // namespace motiondb::io
