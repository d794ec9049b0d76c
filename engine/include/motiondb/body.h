// The body model, as far as a user sees it: how a capture's skeleton maps onto
// the 18-node body tree (motion.h's Node), and the joint mapping files that
// override the built-in rules for a rig they miss.
//
// Mapping tries, in order: a mapping file, the built-in name tables of known
// conventions (CMU BVH and ASF, DAZ, Bandai Namco, Mixamo, LaFAN), and finally
// topology plus name cues, so unknown conventions map too. A rig that is not a
// human body is refused with the list of what could not be found.
//
// Mapping file (IngestOptions::body_mapping, `--map FILE`): one statement a
// line, '#' starts a comment:
//   Bip01 L Thigh = left_thigh     # joint name = landmark
//   Bip01 Ponytail1 = head         # joint name = leaf
//   ignore Bip01 Prop1             # the joint and its subtree are left out
// The full grammar is in engine/body/README.md of the source tree.
//
// Thread safety: pure functions; safe from any thread.
#pragma once

#include <string>
#include <string_view>

#include "motiondb/motion.h"
#include "motiondb/status.h"

namespace motiondb::body {

// Checks the text of a mapping file. OK when it parses; otherwise
// InvalidArgument("<source>:<line>: <reason>").
Status CheckMappingFile(std::string_view text, std::string_view source);

// Maps `skeleton` onto the body, with the mapping file `mapping_text` (named
// `mapping_source` in errors; empty: the built-in rules alone), and sets *out
// to a table of the result: each leaf's joints, each landmark's joint, the
// ignored joints and the method that found them (what `motiondb skeleton`
// prints). InvalidArgument for a bad mapping file, or naming the leaves and
// landmarks a rig lacks; *out is then unchanged.
Status DescribeBodyMapping(const Skeleton& skeleton, std::string_view mapping_text,
                           std::string_view mapping_source, std::string* out);

// The same for a whole capture, as ingest maps it: where the names leave the
// body open and the skeleton's zero frame is no standing pose (joint frames
// rotated at rest, as Character Creator, Maya and many game engines export
// them), the capture's own standing frames decide (engine/body/README.md).
Status DescribeBodyMapping(const Motion& motion, std::string_view mapping_text, std::string_view mapping_source,
                           std::string* out);

}  // namespace motiondb::body
