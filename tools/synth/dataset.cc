// Options, names, labels.tsv rows, and writing a dataset to disk.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <system_error>

#include "engine/io/import.h"
#include "tools/synth/pose.h"
#include "tools/synth/synth.h"

namespace motiondb::synth {

namespace {

// Writes `text` to `path` through a temporary file and a rename, so a reader
// (or a crash) never sees a half-written file.
Status WriteFileAtomically(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) return Status::IOError(tmp.string() + ": " + std::strerror(errno));
  const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const int saved_errno = errno;
  if (std::fclose(f) != 0 || !written) {
    std::remove(tmp.c_str());
    return Status::IOError(tmp.string() + ": " + std::strerror(written ? errno : saved_errno));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    return Status::IOError(path.string() + ": " + ec.message());
  }
  return Status::OK();
}

bool InRange(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

}  // namespace

const std::vector<std::string>& ClassNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (int c = 0; c < kClassCount; ++c) v.emplace_back(ClassName(static_cast<MotionClass>(c)));
    return v;
  }();
  return names;
}

const std::vector<std::string>& StyleNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (int s = 0; s < kStyleCount; ++s) v.emplace_back(StyleAt(s).name);
    return v;
  }();
  return names;
}

Status ValidateOptions(const SynthOptions& o) {
  if (!InRange(o.fps, 1e-9, 1000)) return Status::InvalidArgument("fps must be in (0, 1000]");
  if (!InRange(o.min_seconds, 0.5, 600) || !InRange(o.max_seconds, o.min_seconds, 600))
    return Status::InvalidArgument("need 0.5 <= min_seconds <= max_seconds <= 600");
  if (!InRange(o.chain_fraction, 0, 1))
    return Status::InvalidArgument("chain_fraction must be in [0, 1]");
  if (!InRange(o.noise, 0, 10)) return Status::InvalidArgument("noise must be in [0, 10]");
  if (!InRange(o.rig.scale, 1e-9, 1000)) return Status::InvalidArgument("rig scale must be in (0, 1000]");
  for (const std::string& name : o.classes) {
    bool known = false;
    for (const std::string& c : ClassNames()) known = known || c == name;
    if (!known) return Status::InvalidArgument("unknown motion class '" + name + "'");
  }
  return Status::OK();
}

std::string FormatSegments(const SynthSequence& seq) {
  std::string out;
  for (const auto& [frame, label] : seq.segments) {
    if (!out.empty()) out += ',';
    out += std::to_string(frame) + ':' + label;
  }
  return out;
}

std::string LabelsRow(const SynthSequence& seq, const std::string& file, const std::string& rig) {
  return file + '\t' + seq.label + '\t' + seq.style + '\t' + FormatSegments(seq) + '\t' + rig;
}

RigVariant RigOf(uint64_t index, const SynthOptions& options) {
  return options.mixed_rigs ? MixedVariant(index) : options.rig;
}

Status WriteDataset(const std::filesystem::path& outdir, const SynthOptions& options,
                    const ProgressFn& progress) {
  MOTIONDB_RETURN_IF_ERROR(ValidateOptions(options));
  std::error_code ec;
  std::filesystem::create_directories(outdir, ec);
  if (ec) return Status::IOError(outdir.string() + ": " + ec.message());
  std::string labels = std::string(kLabelsHeader) + '\n';
  for (uint32_t i = 0; i < options.count; ++i) {
    const SynthSequence seq = Generate(i, options);
    const std::string file = seq.name + ".bvh";
    const RigVariant rig = RigOf(i, options);
    Motion on_rig;
    MOTIONDB_RETURN_IF_ERROR(ToRig(seq.motion, rig, &on_rig));
    MOTIONDB_RETURN_IF_ERROR(WriteFileAtomically(outdir / file, io::WriteBvh(on_rig, 0, on_rig.frame_count)));
    labels += LabelsRow(seq, file, VariantName(rig)) + '\n';
    if (progress) progress(i + 1, options.count);
  }
  return WriteFileAtomically(outdir / "labels.tsv", labels);
}

}  // namespace motiondb::synth
