#include "segment/synthetic_motion.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace motiondb::segment::testing {

namespace {

constexpr int kBones = 3;
constexpr double kCrossfadeSeconds = 0.2;
constexpr double kNoise = 0.01;
// Velocities are divided by the angular speed of a 1 Hz, 1 rad swing, so they
// are of the same order as the unit directions.
constexpr double kVelocityScale = 2.0 * std::numbers::pi;

struct Params {
  double frequency_hz, amplitude, lean, harmonic;
};

Params Blend(const Regime& a, const Regime& b, double w) {
  auto mix = [w](double x, double y) { return (1 - w) * x + w * y; };
  return {mix(a.frequency_hz, b.frequency_hz), mix(a.amplitude, b.amplitude),
          mix(a.lean, b.lean), mix(a.harmonic, b.harmonic)};
}

// Direction of bone b at phase phi: a hanging bone swung about X (the main
// swing, delayed along the chain) and about Z (a smaller sideways sway), so each
// cycle traces a loop rather than a line.
Eigen::Vector3d BoneDirection(const Params& p, int b, double phi) {
  const double delay = 0.6 * b;
  const double swing = p.lean * (1 + 0.3 * b) +
                       p.amplitude * (std::sin(phi - delay) + p.harmonic * std::sin(2 * (phi - delay)));
  const double sway = 0.3 * p.amplitude * std::cos(phi - delay);
  return Eigen::AngleAxisd(swing, Eigen::Vector3d::UnitX()) *
         (Eigen::AngleAxisd(sway, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d(0, -1, 0));
}

}  // namespace

Regime Walk(double seconds) { return {0.9, 0.45, 0.0, 0.0, seconds}; }
Regime Run(double seconds) { return {1.4, 0.85, 0.35, 0.2, seconds}; }
Regime Jump(double seconds) { return {0.7, 0.6, -0.4, 0.5, seconds}; }

SyntheticSequence Synthesize(const std::vector<Regime>& input, double fps, uint64_t seed,
                             double jitter) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> vary(1 - jitter, 1 + jitter);
  std::normal_distribution<double> noise(0.0, kNoise);
  std::vector<Regime> regimes = input;
  for (Regime& r : regimes) r.frequency_hz *= vary(rng), r.amplitude *= vary(rng);

  SyntheticSequence out;
  std::vector<uint32_t> regime_of_frame;
  for (size_t r = 0; r < regimes.size(); ++r) {
    if (r > 0) out.transitions.push_back(static_cast<uint32_t>(regime_of_frame.size()));
    const auto count = static_cast<uint32_t>(std::lround(regimes[r].seconds * fps));
    regime_of_frame.insert(regime_of_frame.end(), count, static_cast<uint32_t>(r));
  }
  const auto n = static_cast<Eigen::Index>(regime_of_frame.size());
  const auto fade = static_cast<int64_t>(std::lround(kCrossfadeSeconds * fps));
  Eigen::MatrixXd directions(n, 3 * kBones);
  out.cycle.resize(n);
  double phi = 0, cycles = 0;
  for (Eigen::Index t = 0; t < n; ++t) {
    const uint32_t r = regime_of_frame[t];
    Params p = Blend(regimes[r], regimes[r], 0);
    if (r > 0) {
      const int64_t since = t - out.transitions[r - 1];
      // The fade is centred on the transition frame.
      const double w = std::clamp((since + fade / 2.0) / fade, 0.0, 1.0);
      p = Blend(regimes[r - 1], regimes[r], w);
      if (since == 0) cycles = 0;
    } else if (r + 1 < regimes.size()) {
      const int64_t until = out.transitions[r] - t;
      if (until <= fade / 2) p = Blend(regimes[r], regimes[r + 1], (fade / 2.0 - until) / fade);
    }
    for (int b = 0; b < kBones; ++b) {
      Eigen::Vector3d d = BoneDirection(p, b, phi);
      d += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      directions.row(t).segment<3>(3 * b) = d.normalized().transpose();
    }
    out.cycle[t] = cycles;
    phi += 2 * std::numbers::pi * p.frequency_hz / fps;
    cycles += p.frequency_hz / fps;
  }
  out.frames.resize(n, 6 * kBones);
  for (Eigen::Index t = 0; t < n; ++t) {
    const Eigen::Index a = std::max<Eigen::Index>(t - 1, 0), b = std::min<Eigen::Index>(t + 1, n - 1);
    out.frames.row(t).head(3 * kBones) = directions.row(t).cast<float>();
    const double dt = (b - a) / fps;
    out.frames.row(t).tail(3 * kBones) =
        ((directions.row(b) - directions.row(a)) / (dt > 0 ? dt : 1.0) / kVelocityScale).cast<float>();
  }
  return out;
}

}  // namespace motiondb::segment::testing
