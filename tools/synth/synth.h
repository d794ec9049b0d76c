// motiondb::synth — procedural human motions with ground-truth labels.
//
// The project ships no third-party captures, so its README demo, tests,
// benchmarks and evaluation run on motions generated here: a 21-joint human of
// varied proportions (tools/synth/body.h) performing walk, run, jump,
// wave_left, wave_right, punch, kick and squat in six styles, with smooth
// noise, random start positions, headings and gentle turns. Some sequences
// chain several classes with blended transitions; their ground truth is the
// start frame and class of each part.
//
// Determinism: a sequence depends only on (options, index); the PRNG and noise
// are defined bit for bit in tools/synth/random.h, so a seed gives the same
// dataset with any compiler and standard library. (The motion model uses
// std::sin/cos/atan2; libm implementations that differ in the last ulp could
// in rare cases flip the last written decimal.)
//
// Errors: WriteDataset returns InvalidArgument for bad options and IOError
// naming the path for filesystem failures; each file is written to a
// temporary name and renamed, so no half-written file is ever left behind.
//
// Thread safety: Generate is a pure function; calls may run concurrently.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "motiondb/motion.h"
#include "motiondb/status.h"
#include "tools/synth/rig_variant.h"

namespace motiondb::synth {

struct SynthOptions {
  uint32_t count = 64;   // sequences in a dataset
  uint64_t seed = 1;
  double fps = 30;       // frames per second (the Bandai and CMU rate class)
  // Length of a single-class sequence, uniform in [min, max] seconds. The
  // default fits three or more cycles of the slowest periodic class.
  double min_seconds = 4;
  double max_seconds = 10;
  // Share of sequences that chain 2-4 classes (spread evenly over indices).
  double chain_fraction = 0.125;
  // Scale of the smooth perturbations (0 = none, 1 = about 1.5 degrees).
  double noise = 1;
  // Classes to draw from, by name (ClassNames()); empty = all eight.
  std::vector<std::string> classes;
  // The rig WriteDataset writes the files on (rig_variant.h): the performer's
  // own by default; with `mixed_rigs`, sequence i is on MixedVariant(i), a
  // collection of every convention. Generate() always gives the performer's.
  RigVariant rig;
  bool mixed_rigs = false;
};

// Checks ranges: fps in (0, 1000], 0.5 <= min_seconds <= max_seconds <= 600,
// chain_fraction in [0, 1], noise in [0, 10], known class names, rig.scale
// in (0, 1000].
Status ValidateOptions(const SynthOptions& options);

// The class names, in the order single-class sequences cycle through them.
const std::vector<std::string>& ClassNames();
// The style names ("neutral", "energetic", "tired", "crouched", "stiff", "asymmetric").
const std::vector<std::string>& StyleNames();

struct SynthSequence {
  std::string name;   // "synth_000042_walk_tired": unique per index, file-name safe
  std::string label;  // the class, or "chain" for a chained sequence
  std::string style;  // one of StyleNames()
  Motion motion;
  // Ground truth: start frame and class of each part, ascending; one entry
  // {0, label} for a single-class sequence. A part starts at the middle of
  // the blend that leads into it.
  std::vector<std::pair<uint32_t, std::string>> segments;
};

// Sequence `index` of the dataset described by `options`. Values are finite
// and rounded like exporter output (see tools/synth/solver.h).
// REQUIRES: ValidateOptions(options).ok() (out-of-range values are clamped).
SynthSequence Generate(uint64_t index, const SynthOptions& options);

// "0:walk,90:run,180:walk".
std::string FormatSegments(const SynthSequence& sequence);
// The labels.tsv header and one row (tab-separated; `file` relative to the
// dataset; `rig` is VariantName of the rig the file is on).
inline constexpr char kLabelsHeader[] = "file\tcontent\tstyle\tsegments\trig";
std::string LabelsRow(const SynthSequence& sequence, const std::string& file, const std::string& rig);
// The rig WriteDataset writes sequence `index` on.
RigVariant RigOf(uint64_t index, const SynthOptions& options);

// Called after each sequence written: (done, total).
using ProgressFn = std::function<void(uint64_t done, uint64_t total)>;

// Writes options.count sequences to `outdir` (created if missing) as
// <name>.bvh on RigOf(index), plus labels.tsv (kLabelsHeader, then one row per
// file in index order) — the columns of the Bandai Namco dataset's labels.tsv
// plus segments and rig.
// Existing files of the same names are replaced. `progress` may be empty.
Status WriteDataset(const std::filesystem::path& outdir, const SynthOptions& options,
                    const ProgressFn& progress = {});

}  // namespace motiondb::synth
