// Variants of real captures (variants.h).
#include "tools/synth/variants.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <numbers>
#include <sstream>

#include "engine/core/rotation.h"
#include "engine/io/import.h"
#include "motiondb/ingest.h"
#include "tools/synth/random.h"

namespace motiondb::synth {

namespace {

bool InRange(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

// The stream of random draws of one variant (independent of every other).
Rng VariantRng(const Motion& source, uint64_t seed, uint64_t index) {
  // The source's identity is its size and first values, so two captures of
  // one collection draw differently with the same seed.
  uint64_t h = SplitMix64(source.frame_count) ^ SplitMix64(source.values.size());
  for (size_t i = 0; i < std::min<size_t>(source.values.size(), 64); ++i) {
    uint32_t bits;
    std::memcpy(&bits, &source.values[i], sizeof bits);
    h = SplitMix64(h ^ bits);
  }
  return Rng(seed ^ h, index);
}

// The world's vertical axis: the axis along which the first pose is tallest
// (a person standing, walking or waving is taller than wide or deep).
int UpAxis(const Motion& m) {
  Pose pose;
  ForwardKinematics(m.skeleton, m.frame(0), &pose);
  Eigen::Vector3d lo = pose.position[0], hi = pose.position[0];
  for (const Eigen::Vector3d& p : pose.position) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  return axis;
}

// The chain from the root to the first joint with two or more children (the
// pelvis of every rig we know): those joints carry the trajectory and are
// scaled with the whole body only.
std::vector<bool> TrajectoryChain(const Skeleton& s) {
  std::vector<int> children(s.joints.size(), 0);
  for (const Joint& j : s.joints)
    if (j.parent >= 0) ++children[static_cast<size_t>(j.parent)];
  std::vector<bool> chain(s.joints.size(), false);
  for (size_t j = 0; j < s.joints.size(); ++j) {
    chain[j] = true;
    if (children[j] != 1) break;
  }
  return chain;
}

// Frames [begin, end) of `m` resampled at `speed` source frames per output
// frame: positions linearly, rotations by slerp, written back as channels
// nearest to the linear blend of the source's (so no 360-degree jumps).
void Resample(const Motion& m, uint32_t begin, uint32_t end, double speed, Motion* out) {
  const Skeleton& sk = m.skeleton;
  const size_t cc = m.channel_count();
  const uint32_t span = end - begin;
  const uint32_t frames = 1 + static_cast<uint32_t>(std::floor((span - 1) / speed));
  out->frame_count = frames;
  out->values.assign(size_t{frames} * cc, 0.0f);
  std::vector<float> blend(cc);
  for (uint32_t i = 0; i < frames; ++i) {
    const double t = std::min(i * speed, double(span - 1));
    const uint32_t f0 = begin + static_cast<uint32_t>(std::floor(t));
    const uint32_t f1 = std::min(f0 + 1, end - 1);
    const double w = t - std::floor(t);
    const float* a = m.frame(f0).data();
    const float* b = m.frame(f1).data();
    for (size_t c = 0; c < cc; ++c) blend[c] = static_cast<float>((1 - w) * a[c] + w * b[c]);
    float* o = out->frame(i).data();
    std::copy(blend.begin(), blend.end(), o);
    for (size_t j = 0; j < sk.joints.size(); ++j) {
      const Joint& joint = sk.joints[j];
      const size_t off = sk.channel_offset(j);
      const Eigen::Quaterniond qa = LocalRotation(sk, joint, a + off), qb = LocalRotation(sk, joint, b + off);
      RotationChannelsFor(sk, joint, qa.slerp(w, qb), blend.data() + off, o + off);
    }
  }
}

// Smooth joint-angle noise of amplitude `amplitude` (file angle units).
void AddNoise(Motion* m, uint64_t key, double amplitude) {
  const Skeleton& sk = m->skeleton;
  for (size_t j = 0; j < sk.joints.size(); ++j) {
    const Joint& joint = sk.joints[j];
    const size_t off = sk.channel_offset(j);
    for (size_t c = 0; c < joint.channels.size(); ++c) {
      if (!IsRotation(joint.channels[c])) continue;
      const uint64_t k = SplitMix64(key ^ SplitMix64(off + c));
      for (uint32_t f = 0; f < m->frame_count; ++f) {
        const double t = f * m->frame_time;
        const double n = SmoothNoise(k, t / 0.7) + 0.5 * SmoothNoise(~k, t / 0.25);
        m->frame(f)[off + c] += static_cast<float>(amplitude * n / 1.5);
      }
    }
  }
}

// Scales every bone: the trajectory chain by `scale`, the others by
// scale * bone[j]; offsets, end sites and position channels alike.
void ScaleBones(Motion* m, double scale, const std::vector<double>& bone) {
  Skeleton& sk = m->skeleton;
  const std::vector<bool> chain = TrajectoryChain(sk);
  for (size_t j = 0; j < sk.joints.size(); ++j) {
    Joint& joint = sk.joints[j];
    const double f = chain[j] ? scale : scale * bone[j];
    for (double& o : joint.offset) o *= f;
    if (joint.end_site)
      for (double& e : *joint.end_site) e *= scale * bone[j];
    const size_t off = sk.channel_offset(j);
    for (size_t c = 0; c < joint.channels.size(); ++c) {
      if (IsRotation(joint.channels[c])) continue;
      for (uint32_t fr = 0; fr < m->frame_count; ++fr) m->frame(fr)[off + c] *= static_cast<float>(f);
    }
  }
}

// Turns the whole capture by `radians` about the vertical axis `up` through
// the root's first position, then moves it by `shift`. False when the root
// cannot be turned (its rotation channels do not span every orientation).
bool Place(Motion* m, int up, double radians, const Eigen::Vector3d& shift) {
  const Skeleton& sk = m->skeleton;
  const Joint& root = sk.joints[0];
  const Eigen::Quaterniond turn = AxisRotation(up, radians);
  const size_t n = root.channels.size();
  std::vector<float> previous(m->frame(0).begin(), m->frame(0).begin() + n);
  const Eigen::Vector3d pivot = LocalTranslation(root, m->frame(0).data());
  for (uint32_t f = 0; f < m->frame_count; ++f) {
    float* ch = m->frame(f).data();
    const Eigen::Quaterniond r = turn * LocalRotation(sk, root, ch);
    std::vector<float> turned(ch, ch + n);
    if (!RotationChannelsFor(sk, root, r, previous.data(), turned.data())) return false;
    const Eigen::Vector3d p = turn * (LocalTranslation(root, ch) - pivot) + pivot + shift;
    for (size_t c = 0; c < n; ++c)
      if (!IsRotation(root.channels[c])) turned[c] = static_cast<float>(p[ChannelAxis(root.channels[c])]);
    std::copy(turned.begin(), turned.end(), ch);
    previous = turned;
  }
  return true;
}

}  // namespace

Status ValidateVariantOptions(const VariantOptions& o) {
  if (o.per_take < 1 || o.per_take > 100000) return Status::InvalidArgument("per-take must be in [1, 100000]");
  if (!InRange(o.tempo_min, 0.1, 10) || !InRange(o.tempo_max, o.tempo_min, 10))
    return Status::InvalidArgument("tempo range must satisfy 0.1 <= min <= max <= 10");
  if (!InRange(o.body_scale, 0, 0.5)) return Status::InvalidArgument("body scale must be in [0, 0.5]");
  if (!InRange(o.noise_degrees, 0, 30)) return Status::InvalidArgument("noise must be in [0, 30] degrees");
  if (!InRange(o.max_trim, 0, 0.5)) return Status::InvalidArgument("max trim must be in [0, 0.5]");
  return Status::OK();
}

Status MakeVariant(const Motion& source, uint64_t index, const VariantOptions& o, Motion* out,
                   VariantDraw* draw) {
  if (source.frame_count < 4) return Status::InvalidArgument("a variant needs a capture of 4 frames or more");
  if (source.values.size() != size_t{source.frame_count} * source.channel_count())
    return Status::InvalidArgument("the capture's values do not match its skeleton");
  Rng rng = VariantRng(source, o.seed, index);
  VariantDraw d;
  d.speed = std::exp(rng.Uniform(std::log(o.tempo_min), std::log(o.tempo_max)));
  d.scale = rng.Uniform(1 - o.body_scale, 1 + o.body_scale);
  d.heading_degrees = rng.Uniform(-180, 180);
  d.trim_start = static_cast<uint32_t>(rng.Uniform(0, o.max_trim) * source.frame_count);
  d.trim_end = static_cast<uint32_t>(rng.Uniform(0, o.max_trim / 2) * source.frame_count);
  if (d.trim_start + d.trim_end + 4 > source.frame_count) d.trim_start = d.trim_end = 0;
  std::vector<double> bone(source.skeleton.joints.size());
  for (double& b : bone) b = 1 + rng.Uniform(-o.body_scale / 4, o.body_scale / 4);
  const uint64_t noise_key = rng.Next();
  const double shift_angle = rng.Uniform(0, 2 * std::numbers::pi), shift_radius = rng.Unit();

  *out = Motion();
  out->source = source.source;
  out->skeleton = source.skeleton;
  out->frame_time = source.frame_time;
  Resample(source, d.trim_start, source.frame_count - d.trim_end, d.speed, out);
  const double unit = source.skeleton.angles_in_radians ? std::numbers::pi / 180 : 1.0;
  AddNoise(out, noise_key, o.noise_degrees * unit);
  const int up = UpAxis(*out);
  ScaleBones(out, d.scale, bone);
  // Up to three pelvis heights away: the chain's height in the first pose.
  Pose pose;
  ForwardKinematics(out->skeleton, out->frame(0), &pose);
  const std::vector<bool> chain = TrajectoryChain(out->skeleton);
  const size_t pelvis = static_cast<size_t>(std::count(chain.begin(), chain.end(), true) - 1);
  const double height = std::abs(pose.position[pelvis][up] - pose.position[0][up]) + 1e-9;
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  shift[(up + 1) % 3] = 3 * height * shift_radius * std::cos(shift_angle);
  shift[(up + 2) % 3] = 3 * height * shift_radius * std::sin(shift_angle);
  if (!Place(out, up, d.heading_degrees * std::numbers::pi / 180, shift)) {
    d.heading_degrees = 0;
    Place(out, up, 0, shift);
  }
  if (draw) *draw = d;
  return Status::OK();
}

namespace {

Status WriteText(const std::filesystem::path& path, const std::string& text) {
  std::error_code ec;
  std::filesystem::create_directories(path.parent_path(), ec);
  if (ec) return Status::IOError(path.parent_path().string() + ": " + ec.message());
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    f.write(text.data(), static_cast<std::streamsize>(text.size()));
    if (!f.flush()) return Status::IOError(tmp.string() + ": write failed");
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) return Status::IOError(path.string() + ": " + ec.message());
  return Status::OK();
}

std::string TsvRow(const std::vector<std::string>& cells) {
  std::string row;
  for (size_t i = 0; i < cells.size(); ++i) row += (i ? "\t" : "") + cells[i];
  return row + "\n";
}

}  // namespace

Status WriteVariants(const std::filesystem::path& sources, const std::filesystem::path& labels,
                     const std::filesystem::path& outdir, const VariantOptions& options,
                     const std::function<void(uint64_t, uint64_t)>& progress) {
  MOTIONDB_RETURN_IF_ERROR(ValidateVariantOptions(options));
  std::vector<ingest::PlannedFile> files;
  MOTIONDB_RETURN_IF_ERROR(ingest::PlanPaths({sources.string()}, &files));
  ingest::LabelTable table;
  if (!labels.empty()) MOTIONDB_RETURN_IF_ERROR(ingest::ReadLabels(labels, &table));
  std::vector<std::string> header = {"file"};
  for (size_t c = 1; c < table.columns.size(); ++c) header.push_back(table.columns[c]);
  header.push_back("take");
  std::string tsv = TsvRow(header);
  const uint64_t total = uint64_t{files.size()} * options.per_take;
  uint64_t done = 0;
  for (const ingest::PlannedFile& file : files) {
    std::vector<std::string> tags;
    if (!labels.empty()) {
      const Tags* t = table.find(file.name);
      if (t == nullptr) return Status::InvalidArgument(labels.string() + ": no row for " + file.name);
      for (size_t c = 1; c < table.columns.size(); ++c) {
        auto it = std::find_if(t->begin(), t->end(), [&](const auto& kv) { return kv.first == table.columns[c]; });
        tags.push_back(it == t->end() ? std::string() : it->second);
      }
    }
    Motion source;
    MOTIONDB_RETURN_IF_ERROR(io::ImportFile(file.path, io::ImportOptions(), &source));
    std::filesystem::path stem = std::filesystem::path(file.name).replace_extension();
    for (uint32_t k = 0; k < options.per_take; ++k) {
      Motion v;
      Status s = MakeVariant(source, k, options, &v);
      if (!s.ok()) return Status::InvalidArgument(file.path.string() + ": " + s.message());
      char suffix[32];
      std::snprintf(suffix, sizeof suffix, "_v%02u.bvh", k);
      const std::string name = stem.string() + suffix;
      MOTIONDB_RETURN_IF_ERROR(WriteText(outdir / name, io::WriteBvh(v, 0, v.frame_count)));
      std::vector<std::string> row = {name};
      row.insert(row.end(), tags.begin(), tags.end());
      row.push_back(file.name);
      tsv += TsvRow(row);
      if (progress) progress(++done, total);
    }
  }
  return WriteText(outdir / "labels.tsv", tsv);
}

}  // namespace motiondb::synth
