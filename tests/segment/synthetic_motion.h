// Synthetic per-node feature sequences with known structure, for the segmenter's
// tests until the real feature pipeline exists: a chain of three "bones" whose
// unit directions swing periodically, plus their normalised velocities, in the
// layout the features stage produces (unit bone directions, then velocities).
//
// A sequence is a list of regimes (walk, run, jump...), each with its own
// frequency, amplitude, mean posture and wave shape; parameters cross-fade over
// 0.2 s at a regime change (real transitions take a step or two) and the phase
// is integrated, so the curve is continuous. Gaussian noise of 0.01 (about
// 0.6 degrees, typical optical mocap jitter) is added to each direction before
// renormalising. Everything is seeded: the same spec gives the same frames.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace motiondb::segment::testing {

struct Regime {
  double frequency_hz;  // cycles per second
  double amplitude;     // main swing, radians
  double lean;          // mean posture offset, radians
  double harmonic;      // weight of a second harmonic (wave shape), 0 = sine
  double seconds;       // duration
};

// Walking, running and repeated jumping, with distinct tempo, range and posture.
Regime Walk(double seconds);
Regime Run(double seconds);
Regime Jump(double seconds);

struct SyntheticSequence {
  Eigen::MatrixXf frames;              // frames x 18 (3 directions + 3 velocities)
  std::vector<uint32_t> transitions;   // first frame of each regime after the first
  std::vector<double> cycle;           // per frame: cycles completed in the current regime
};

// `jitter` scales every regime's frequency/amplitude by a seeded factor in
// [1 - jitter, 1 + jitter] (style variation between takes).
SyntheticSequence Synthesize(const std::vector<Regime>& regimes, double fps, uint64_t seed,
                             double jitter = 0.0);

}  // namespace motiondb::segment::testing
