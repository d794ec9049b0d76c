// The text readers behind motiondb/import.h (the public importers and
// exporters): BVH, ASF and AMC text -> Motion / Skeleton. Internal: callers
// outside the engine use ImportFile and ImportText.
//
// Every reader validates as it goes and refuses bad input with
// Status::InvalidArgument("<file>:<line>: <reason>") (or ResourceLimit for input
// beyond ImportLimits); on failure the output is left unspecified and nothing
// else is touched. Readers never crash, hang or allocate without bound,
// whatever the bytes.
//
// Lines of another exporter's dialect are skipped with warnings
// (motiondb/import.h, ImportWarnings).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "motiondb/import.h"
#include "motiondb/motion.h"
#include "motiondb/status.h"

namespace motiondb::io {

// Parses BVH text. `source` names the input in error messages.
Status ReadBvh(std::string_view text, std::string_view source, const ImportLimits& limits,
               Motion* out, ImportWarnings* warnings = nullptr);

// Parses an ASF skeleton: joint 0 is "root" (offset = :root position), then one
// joint per bone at the bone's start, depth-first in :hierarchy order; offsets
// are the parent bone's direction * length, leaf bones get an end site.
Status ReadAsf(std::string_view text, std::string_view source, const ImportLimits& limits,
               Skeleton* out, ImportWarnings* warnings = nullptr);

// Parses AMC frames for `skeleton` (from ReadAsf). Values are stored raw, in
// the AMC's angle unit; each joint's rotation channels are stored in reversed
// order, which turns Acclaim's "applied in listed order" into motiondb's
// composition order (see acclaim.h). frame_time is 1 / kDefaultAmcFramesPerSecond
// unless the file says ":SAMPLES-PER-SECOND n".
Status ReadAmc(std::string_view text, std::string_view source, const Skeleton& skeleton,
               const ImportLimits& limits, Motion* out);

// One capture of a file and the suffix its sequence name takes: "" for the
// only capture of a file, else "#<animation name>" (gltf.h).
struct ImportedCapture {
  std::string suffix;
  Motion motion;
};

// Every capture of one file, as ImportFile reads them: one for BVH and AMC,
// one per animation that moves a skin for glTF (what bulk ingest stores).
// ImportLimits::max_values bounds their values together.
Status ImportCaptures(const std::filesystem::path& path, const ImportOptions& options,
                      std::vector<ImportedCapture>* out);

}  // namespace motiondb::io
