// Deterministic randomness for the synthetic generator: a seeded PRNG and a
// smooth noise function, both defined bit for bit here.
//
// std::uniform_*_distribution and std::normal_distribution are deliberately not
// used: their output is implementation-defined, so the same seed would give
// different datasets with different standard libraries. Everything below is
// integer arithmetic plus IEEE multiplications, identical on every machine.
//
// Thread safety: a Rng is a plain value; use one per thread.
#pragma once

#include <cstdint>

namespace motiondb::synth {

// SplitMix64 (Steele, Lea & Flood 2014): a bijective 64-bit mixer. Used to
// derive independent streams from (seed, index) and as a stateless hash.
inline uint64_t SplitMix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// A uniform double in [0, 1) from the top 53 bits of a 64-bit word.
inline double UnitFromBits(uint64_t bits) {
  return static_cast<double>(bits >> 11) * 0x1.0p-53;
}

// xoshiro256** (Blackman & Vigna 2018): fast, small state, passes BigCrush.
class Rng {
 public:
  // Streams for different (seed, stream) pairs are independent.
  Rng(uint64_t seed, uint64_t stream) {
    uint64_t x = SplitMix64(seed) ^ SplitMix64(stream + 0x632be59bd9b4e019ULL);
    for (uint64_t& s : state_) {
      x = SplitMix64(x);
      s = x;
    }
  }

  uint64_t Next() {
    const uint64_t result = Rotl(state_[1] * 5, 7) * 9;
    const uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = Rotl(state_[3], 45);
    return result;
  }

  double Unit() { return UnitFromBits(Next()); }                    // [0, 1)
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Unit(); }
  bool Chance(double p) { return Unit() < p; }
  // A uniform integer in [0, n), n > 0 (the modulo bias is below 2^-40 for
  // the small n used here).
  uint32_t Below(uint32_t n) { return static_cast<uint32_t>(Next() % n); }
  double Sign() { return Chance(0.5) ? 1.0 : -1.0; }

 private:
  static uint64_t Rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t state_[4];
};

// Smooth 1-D value noise in [-1, 1]: random values at integer knots of `t`,
// joined by a C1 smoothstep, so perturbations have no jumps and no kinks.
// Stateless (a hash of key and knot), so any channel can be evaluated at any
// time without storing a table.
inline double SmoothNoise(uint64_t key, double t) {
  const double knot = t < 0 ? 0.0 : t;
  const uint64_t i = static_cast<uint64_t>(knot);
  const double f = knot - static_cast<double>(i);
  const double a = 2.0 * UnitFromBits(SplitMix64(key ^ SplitMix64(i))) - 1.0;
  const double b = 2.0 * UnitFromBits(SplitMix64(key ^ SplitMix64(i + 1))) - 1.0;
  const double s = f * f * (3.0 - 2.0 * f);
  return a + (b - a) * s;
}

}  // namespace motiondb::synth
