// Generate(): one sequence from (options, index) — the performer, the style,
// the timeline of segments with blended transitions, travel and turning, and
// smooth noise on top of the motion model.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "tools/synth/pose.h"
#include "tools/synth/random.h"
#include "tools/synth/solver.h"
#include "tools/synth/synth.h"

namespace motiondb::synth {

namespace {

constexpr double kRad = std::numbers::pi / 180;

// A chain's parts last 2.5-4 s: at least two cycles of the slowest walk
// (about 1 Hz) on each side of a blend.
constexpr double kPartMinSeconds = 2.5, kPartMaxSeconds = 4.0;
// Changing gait or action takes about one stride (0.6 s) of blending.
constexpr double kBlendSeconds = 0.6;
// Gentle turns: path curvature below 1 / (5 m), a wide curve at any speed.
constexpr double kMaxCurvature = 1.0 / 500;  // 1/cm
// Performers start anywhere in a 10 m x 10 m capture volume, facing anywhere.
constexpr double kStageHalfWidth = 500;  // cm
// Noise: joints wander about 1.5 degrees, the pelvis 0.5 cm and 1 degree, with
// knots 0.4 s apart (below 1.3 Hz: postural sway, not jitter).
constexpr double kNoiseKnotSeconds = 0.4;
constexpr double kJointNoiseDeg = 1.5;
constexpr double kPelvisNoiseCm = 0.5;
constexpr double kPelvisNoiseDeg = 1.0;

struct Part {
  ClassParams params;
  double start = 0;      // seconds: middle of the blend into this part (0 for the first)
  double curvature = 0;  // 1/cm, + turns left
};

MotionClass ClassFromName(const std::string& name) {
  for (int c = 0; c < kClassCount; ++c)
    if (ClassName(static_cast<MotionClass>(c)) == name) return static_cast<MotionClass>(c);
  return MotionClass::kWalk;
}

std::vector<MotionClass> AllowedClasses(const SynthOptions& options) {
  std::vector<MotionClass> classes;
  for (const std::string& name : options.classes) classes.push_back(ClassFromName(name));
  if (classes.empty())
    for (int c = 0; c < kClassCount; ++c) classes.push_back(static_cast<MotionClass>(c));
  return classes;
}

// Chains are spread evenly: index i is a chain when floor((i+1) f) steps up.
// The other indices cycle through the classes in order, so every class gets
// the same number of sequences (to within one).
bool IsChain(uint64_t index, double fraction) {
  return std::floor((index + 1) * fraction) > std::floor(index * fraction);
}
uint64_t SingleIndex(uint64_t index, double fraction) {
  return index - static_cast<uint64_t>(std::floor((index + 1) * fraction));
}

std::vector<MotionClass> ChainClasses(const std::vector<MotionClass>& allowed, Rng* rng) {
  const int parts = 2 + static_cast<int>(rng->Below(3));
  const bool has_walk = std::count(allowed.begin(), allowed.end(), MotionClass::kWalk) > 0;
  const bool has_run = std::count(allowed.begin(), allowed.end(), MotionClass::kRun) > 0;
  std::vector<MotionClass> classes;
  // Half the chains are gait changes (walk, run, walk, ...), the commonest
  // transitions in real captures; the rest mix any classes, never repeating.
  if (has_walk && has_run && rng->Chance(0.5)) {
    for (int i = 0; i < parts; ++i) classes.push_back(i % 2 ? MotionClass::kRun : MotionClass::kWalk);
    return classes;
  }
  for (int i = 0; i < parts; ++i) {
    MotionClass c = allowed[rng->Below(static_cast<uint32_t>(allowed.size()))];
    if (!classes.empty() && c == classes.back() && allowed.size() > 1)
      c = allowed[(std::find(allowed.begin(), allowed.end(), c) - allowed.begin() + 1) %
                  allowed.size()];
    classes.push_back(c);
  }
  return classes;
}

double DrawCurvature(const ClassParams& p, Rng* rng) {
  if (!IsLocomotion(p.motion) || rng->Chance(0.3)) return 0;  // some paths run straight
  return rng->Uniform(-kMaxCurvature, kMaxCurvature);
}

// The pose at time t, blending across part boundaries; also returns the gait
// rate and path curvature in effect.
struct Blended {
  BodyPose pose;
  double gait_rate = 0;
  double curvature = 0;
};

Blended PoseAt(const BodyDims& body, const std::vector<Part>& parts, double t, double phase) {
  size_t i = 0;
  while (i + 1 < parts.size() && t >= parts[i + 1].start) ++i;
  // Local clocks start when a part's blend-in begins.
  auto local = [&](size_t k) { return t - (k == 0 ? 0.0 : parts[k].start - kBlendSeconds / 2); };
  size_t a = i, b = i;
  double w = 0;
  if (i + 1 < parts.size() && t > parts[i + 1].start - kBlendSeconds / 2) {
    b = i + 1;
    w = SmoothStep((t - (parts[b].start - kBlendSeconds / 2)) / kBlendSeconds);
  } else if (i > 0 && t < parts[i].start + kBlendSeconds / 2) {
    a = i - 1;
    w = SmoothStep((t - (parts[i].start - kBlendSeconds / 2)) / kBlendSeconds);
  }
  Blended out;
  out.pose = PoseOf(body, parts[a].params, local(a), phase);
  if (a != b) out.pose = Mix(out.pose, PoseOf(body, parts[b].params, local(b), phase), w);
  // The gait phase advances at the rate of whichever parts are gaits.
  const bool gait_a = IsLocomotion(parts[a].params.motion);
  const bool gait_b = IsLocomotion(parts[b].params.motion);
  const double rate_a = gait_a ? parts[a].params.rate : (gait_b ? parts[b].params.rate : 0);
  const double rate_b = gait_b ? parts[b].params.rate : rate_a;
  out.gait_rate = rate_a + (rate_b - rate_a) * w;
  out.curvature = parts[a].curvature + (parts[b].curvature - parts[a].curvature) * w;
  return out;
}

void AddNoise(uint64_t key, double t, double scale, BodyPose* pose) {
  if (scale <= 0) return;
  const double knot = t / kNoiseKnotSeconds;
  auto noise = [&](uint64_t channel) { return SmoothNoise(SplitMix64(key + channel), knot); };
  for (int k = 0; k < 3; ++k) {
    pose->pelvis[k] += scale * kPelvisNoiseCm * noise(k);
    pose->pelvis_tilt[k] += scale * kPelvisNoiseDeg * noise(3 + k);
  }
  // Legs are left to the IK (the pelvis noise already moves them); toes too.
  for (int j = kSpine; j <= kRightHand; ++j)
    for (int k = 0; k < 3; ++k)
      pose->angles[j][k] += scale * kJointNoiseDeg * noise(8 + 3 * static_cast<uint64_t>(j) + k);
}

std::string SequenceName(uint64_t index, const std::string& label, const std::string& style) {
  char number[32];
  std::snprintf(number, sizeof number, "%06llu", static_cast<unsigned long long>(index));
  return "synth_" + std::string(number) + "_" + label + "_" + style;
}

}  // namespace

SynthSequence Generate(uint64_t index, const SynthOptions& options) {
  const double fps = std::clamp(options.fps, 1.0, 1000.0);
  const double min_s = std::clamp(options.min_seconds, 0.5, 600.0);
  const double max_s = std::clamp(options.max_seconds, min_s, 600.0);
  const double chain_fraction = std::clamp(options.chain_fraction, 0.0, 1.0);
  Rng rng(options.seed, index);
  const BodyDims body = DrawBody(&rng);
  const Style& style = StyleAt(static_cast<int>(rng.Below(kStyleCount)));
  const std::vector<MotionClass> allowed = AllowedClasses(options);

  std::vector<Part> parts;
  const bool chain = IsChain(index, chain_fraction);
  std::vector<MotionClass> classes =
      chain ? ChainClasses(allowed, &rng)
            : std::vector<MotionClass>{allowed[SingleIndex(index, chain_fraction) % allowed.size()]};
  double total = 0;
  for (MotionClass c : classes) {
    const double seconds = chain ? rng.Uniform(kPartMinSeconds, kPartMaxSeconds)
                                 : rng.Uniform(min_s, max_s);
    Part part;
    part.start = total;
    part.params = DrawParams(c, style, body, seconds, &rng);
    part.curvature = DrawCurvature(part.params, &rng);
    parts.push_back(part);
    total += seconds;
  }
  // A part's clock spans the blends on both of its sides.
  for (size_t k = 0; k < parts.size(); ++k) {
    const double begin = k == 0 ? 0 : parts[k].start - kBlendSeconds / 2;
    const double end = k + 1 == parts.size() ? total : parts[k + 1].start + kBlendSeconds / 2;
    parts[k].params.duration = end - begin;
  }

  SynthSequence seq;
  seq.label = chain ? "chain" : std::string(ClassName(classes[0]));
  seq.style = std::string(style.name);
  seq.name = SequenceName(index, seq.label, seq.style);
  Motion& m = seq.motion;
  m.skeleton = BuildSkeleton(body);
  m.frame_time = 1 / fps;
  m.frame_count = static_cast<uint32_t>(std::max(2.0, std::round(total * fps)));
  const size_t channels = m.skeleton.channel_count();
  m.values.assign(static_cast<size_t>(m.frame_count) * channels, 0.0f);
  for (const Part& part : parts)
    seq.segments.emplace_back(static_cast<uint32_t>(std::round(part.start * fps)),
                              std::string(ClassName(part.params.motion)));

  Travel travel{rng.Uniform(-kStageHalfWidth, kStageHalfWidth),
                rng.Uniform(-kStageHalfWidth, kStageHalfWidth), rng.Uniform(-180, 180)};
  double phase = rng.Unit();  // start anywhere in the gait cycle
  const uint64_t noise_key = rng.Next();
  const double noise = std::clamp(options.noise, 0.0, 10.0) * style.noise;
  SolverState state;
  const double dt = 1 / fps;
  for (uint32_t f = 0; f < m.frame_count; ++f) {
    const double t = f * dt;
    Blended b = PoseAt(body, parts, t, phase);
    AddNoise(noise_key, t, noise, &b.pose);
    SolveFrame(body, m.skeleton, b.pose, travel, &state, m.frame(f));
    // Advance the body frame to the next frame's time.
    const double h = travel.heading * kRad;
    travel.x += std::sin(h) * b.pose.forward_speed * dt;
    travel.z += std::cos(h) * b.pose.forward_speed * dt;
    travel.heading += b.curvature * b.pose.forward_speed * dt / kRad;
    phase += b.gait_rate * dt;
  }
  return seq;
}

}  // namespace motiondb::synth
