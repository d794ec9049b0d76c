// ReadTracks, ChooseGrid, Sample (gltf_tracks.h).
#include "engine/io/gltf_tracks.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <utility>

#include "engine/io/gltf_model.h"

namespace motiondb::io::gltf {

namespace {

// A key this close to a sample time, as a share of its interval, is taken as
// the sample itself: frames on the file's keys give the keys' values exactly.
constexpr double kSnap = 1e-4;
// Keys within this share of a frame of a uniform grid are on it (float32
// times of a 120 fps clip an hour long are within 0.2 %).
constexpr double kGridTolerance = 0.01;
// Uniform keys sparser than this many per second (or than the resampling
// rate, if lower) are poses keyed by hand, not samples: they are resampled.
// 10 fps is the rate the re-ranking compares motions at (engine/query).
constexpr double kMinKeyRate = 10;
// A fitted rate within this relative distance of a whole number of frames
// per second is that number (float32 key times are off by ~1e-7).
constexpr double kWholeRateTolerance = 1e-4;

bool ParsePath(const std::string& text, Path* out) {
  if (text == "translation") *out = Path::kTranslation;
  else if (text == "rotation") *out = Path::kRotation;
  else if (text == "scale") *out = Path::kScale;
  else return false;  // "weights" (morph targets) and extension paths
  return true;
}

Status ParseInterpolation(const std::string& text, std::string_view source, const std::string& what,
                          Interpolation* out) {
  if (text == "LINEAR" || text.empty()) *out = Interpolation::kLinear;
  else if (text == "STEP") *out = Interpolation::kStep;
  else if (text == "CUBICSPLINE") *out = Interpolation::kCubicSpline;
  else return Invalid(source, what + ": unknown interpolation '" + text + "'");
  return Status::OK();
}

Status CheckKeys(const Track& t, std::string_view source, const std::string& what) {
  for (size_t k = 1; k < t.times.size(); ++k)
    if (t.times[k] < t.times[k - 1]) return Invalid(source, what + ": key times decrease at key " + std::to_string(k));
  const size_t groups = t.interpolation == Interpolation::kCubicSpline ? 3 : 1;
  if (t.values.size() != t.times.size() * groups * t.width())
    return Invalid(source, what + ": " + std::to_string(t.values.size() / t.width()) + " output values for " +
                               std::to_string(t.times.size()) + " keys");
  if (t.path == Path::kRotation)
    for (size_t k = 0; k < t.times.size(); ++k) {
      const float* q = t.key(k);
      if (!(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] > 1e-12f))
        return Invalid(source, what + ": a zero quaternion at key " + std::to_string(k));
    }
  return Status::OK();
}

Eigen::Quaterniond Quat(const float* q) {
  return Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized();
}

void Put(const Eigen::Quaterniond& q, double out[4]) {
  out[0] = q.x();
  out[1] = q.y();
  out[2] = q.z();
  out[3] = q.w();
}

void PutKey(const Track& t, size_t k, double out[4]) {
  if (t.path == Path::kRotation) return Put(Quat(t.key(k)), out);
  for (size_t c = 0; c < 3; ++c) out[c] = t.key(k)[c];
}

// Hermite spline between keys i and i + 1 at u in (0, 1), the glTF way:
// tangents are per second, so they are scaled by the interval.
void Cubic(const Track& t, size_t i, double u, double interval, double out[4]) {
  const size_t w = t.width();
  const float* v0 = t.key(i);
  const float* b0 = v0 + w;          // out-tangent of key i
  const float* v1 = t.key(i + 1);
  const float* a1 = v1 - w;          // in-tangent of key i + 1
  const double u2 = u * u, u3 = u2 * u;
  const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
  for (size_t c = 0; c < w; ++c)
    out[c] = h00 * v0[c] + h10 * interval * b0[c] + h01 * v1[c] + h11 * interval * a1[c];
  if (t.path != Path::kRotation) return;
  Eigen::Quaterniond q(out[3], out[0], out[1], out[2]);
  if (!(q.norm() > 1e-9)) return PutKey(t, i, out);  // a spline through zero: hold the key
  Put(q.normalized(), out);
}

}  // namespace

Status ReadTracks(const tinygltf::Model& model, size_t animation, const std::function<bool(int)>& wanted,
                  std::string_view source, uint64_t max_values, std::vector<Track>* out) {
  const tinygltf::Animation& anim = model.animations[animation];
  const std::string name = "animation " + std::to_string(animation);
  std::set<std::pair<int, Path>> targets;
  uint64_t budget = max_values;
  out->clear();
  for (size_t c = 0; c < anim.channels.size(); ++c) {
    const tinygltf::AnimationChannel& ch = anim.channels[c];
    const std::string what = name + " channel " + std::to_string(c);
    Track t;
    if (!ParsePath(ch.target_path, &t.path) || ch.target_node < 0) continue;
    if (static_cast<size_t>(ch.target_node) >= model.nodes.size())
      return Invalid(source, what + " targets node " + std::to_string(ch.target_node) + ", which does not exist");
    if (!wanted(ch.target_node)) continue;
    if (ch.sampler < 0 || static_cast<size_t>(ch.sampler) >= anim.samplers.size())
      return Invalid(source, what + " uses sampler " + std::to_string(ch.sampler) + ", which does not exist");
    if (!targets.insert({ch.target_node, t.path}).second)
      return Invalid(source, what + " targets the same " + ch.target_path + " as another channel");
    const tinygltf::AnimationSampler& sampler = anim.samplers[static_cast<size_t>(ch.sampler)];
    t.node = ch.target_node;
    MOTIONDB_RETURN_IF_ERROR(ParseInterpolation(sampler.interpolation, source, what, &t.interpolation));
    MOTIONDB_RETURN_IF_ERROR(ReadAccessor(model, sampler.input, TINYGLTF_TYPE_SCALAR, source, budget, &t.times));
    budget -= t.times.size();
    const int type = t.path == Path::kRotation ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3;
    MOTIONDB_RETURN_IF_ERROR(ReadAccessor(model, sampler.output, type, source, budget, &t.values));
    budget -= t.values.size();
    MOTIONDB_RETURN_IF_ERROR(CheckKeys(t, source, what));
    out->push_back(std::move(t));
  }
  return Status::OK();
}

FrameGrid ChooseGrid(const std::vector<Track>& tracks, double resample_fps, double hint) {
  FrameGrid g;
  double start = INFINITY, end = -INFINITY;
  const Track* densest = nullptr;
  for (const Track& t : tracks) {
    start = std::min(start, static_cast<double>(t.times.front()));
    end = std::max(end, static_cast<double>(t.times.back()));
    if (t.times.back() > t.times.front() && (densest == nullptr || t.times.size() > densest->times.size()))
      densest = &t;
  }
  if (densest == nullptr) {  // a still pose: one frame
    g.start = std::isfinite(start) ? start : 0;
    g.frame_time = g.step = hint > 0 ? hint : 1 / resample_fps;
    g.frames = 1;
    return g;
  }
  g.start = start;
  const double dt = (static_cast<double>(densest->times.back()) - densest->times.front()) /
                    static_cast<double>(densest->times.size() - 1);
  bool uniform = dt > 0;
  for (const Track& t : tracks) {
    for (size_t k = 0; uniform && k < t.times.size() && t.times.size() > 1; ++k) {
      const double at = (t.times[k] - start) / dt;
      uniform = std::fabs(at - std::round(at)) <= kGridTolerance &&
                (k == 0 || std::round(at) > std::round((t.times[k - 1] - start) / dt));
    }
  }
  // motiondb's own files say their frame time: their keys are frames at any rate.
  const bool hinted = hint > 0 && std::fabs(hint - dt) <= kWholeRateTolerance * dt;
  if (!uniform || (!hinted && 1 / dt < std::min(kMinKeyRate, resample_fps) * (1 - kWholeRateTolerance))) {
    g.resampled = true;
    g.frame_time = g.step = 1 / resample_fps;
    g.frames = std::floor((end - start) * resample_fps + kSnap) + 1;
    return g;
  }
  g.step = dt;
  g.frames = std::round((end - start) / dt) + 1;
  const double rate = std::round(1 / dt);
  if (hinted) g.frame_time = hint;
  else if (rate >= 1 && std::fabs(rate * dt - 1) <= kWholeRateTolerance) g.frame_time = 1 / rate;
  else g.frame_time = dt;
  return g;
}

void Sample(const Track& track, double t, size_t* cursor, double out[4]) {
  const std::vector<float>& times = track.times;
  const size_t n = times.size();
  if (*cursor >= n || times[*cursor] > t) *cursor = 0;
  while (*cursor + 1 < n && times[*cursor + 1] <= t) ++*cursor;
  const size_t i = *cursor;
  if (i + 1 >= n || t <= times[i]) return PutKey(track, i, out);
  const double interval = static_cast<double>(times[i + 1]) - times[i];
  const double u = (t - times[i]) / interval;
  if (u < kSnap) return PutKey(track, i, out);
  if (u > 1 - kSnap) return PutKey(track, i + 1, out);
  if (track.interpolation == Interpolation::kStep) return PutKey(track, i, out);
  if (track.interpolation == Interpolation::kCubicSpline) return Cubic(track, i, u, interval, out);
  if (track.path == Path::kRotation) return Put(Quat(track.key(i)).slerp(u, Quat(track.key(i + 1))), out);
  for (size_t c = 0; c < 3; ++c) out[c] = (1 - u) * track.key(i)[c] + u * track.key(i + 1)[c];
}

}  // namespace motiondb::io::gltf
