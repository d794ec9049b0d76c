// motiondb::synth variants — many plausible relatives of each real capture.
//
// A retrieval test needs collections where each query has hundreds of relevant
// items; the captures we may use have a few dozen per class. A variant of a
// capture is the same performance as another actor, another session and
// another camera would have recorded it:
//   tempo        played 0.8-1.25x as fast (rotations slerped, positions lerped);
//   proportions  the whole body scaled by up to +-10 %, and each bone below the
//                pelvis by up to +-2.5 % more (real bodies differ bone by bone);
//   placement    turned about the vertical axis by any angle and moved on the
//                ground by up to three pelvis heights;
//   noise        smooth joint-angle noise of ~1 degree (two octaves, 0.7 s and
//                0.25 s), below what separates two takes of one action;
//   trimming     up to 15 % of the frames cut from the start and up to half of
//                that from the end, so cycles start at other phases.
// None of these changes what the performance is (its content and style), so a
// variant keeps its source's labels; a label `take` (the source file) lets an
// evaluation hide a query's own relatives (`eval --exclude-column take`).
//
// The ranges are those of the issue that asked for the collection (tempo
// 0.8-1.25x, bone lengths +-10 %): wide enough that a variant is not a
// near-duplicate (docs/experiments.md compares retrieval on variants and on
// real takes), narrow enough to stay the same performance.
//
// Determinism: a variant depends only on (source motion, seed, variant index);
// randomness comes from random.h.
//
// Thread safety: MakeVariant is a pure function; calls may run concurrently.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "motiondb/motion.h"
#include "motiondb/status.h"

namespace motiondb::synth {

struct VariantOptions {
  uint32_t per_take = 13;     // variants of each source capture
  uint64_t seed = 1;
  double tempo_min = 0.8;     // playback speed factor range
  double tempo_max = 1.25;
  double body_scale = 0.10;   // whole-body scale in [1 - s, 1 + s]; each bone +-s/4 more
  double noise_degrees = 1.0; // amplitude of the smooth joint-angle noise
  double max_trim = 0.15;     // share of the frames cut from the start at most (half that from the end)
};

// Checks ranges: per_take in [1, 100000], 0.1 <= tempo_min <= tempo_max <= 10,
// body_scale in [0, 0.5], noise_degrees in [0, 30], max_trim in [0, 0.5].
Status ValidateVariantOptions(const VariantOptions& options);

// What MakeVariant drew for one variant.
struct VariantDraw {
  double speed = 1;          // playback speed factor
  double scale = 1;          // whole-body scale
  double heading_degrees = 0;
  uint32_t trim_start = 0, trim_end = 0;  // source frames cut
};

// Variant `index` of `source`. InvalidArgument when the source has fewer than
// 4 frames or values that do not match its skeleton. A root whose rotation
// channels cannot take every orientation is not turned (heading 0).
// REQUIRES: ValidateVariantOptions(options).ok().
Status MakeVariant(const Motion& source, uint64_t index, const VariantOptions& options, Motion* out,
                   VariantDraw* draw = nullptr);

// Reads every capture under `sources` (BVH or ASF/AMC files, directories
// recursively), writes options.per_take variants of each to `outdir` as BVH
// (`<relative path without extension>_vNN.bvh`, subfolders kept) and a
// labels.tsv: `file`, then the columns of `labels` (a label table whose
// `file` column is relative to the source directory, or none) and `take`
// (the source's relative path). Files are written through a temporary name and
// a rename. Errors: the first unreadable source or failed write (naming the
// file); a capture without a row in `labels` is an error too.
Status WriteVariants(const std::filesystem::path& sources, const std::filesystem::path& labels,
                     const std::filesystem::path& outdir, const VariantOptions& options,
                     const std::function<void(uint64_t done, uint64_t total)>& progress);

}  // namespace motiondb::synth
