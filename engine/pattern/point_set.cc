#include "engine/pattern/point_set.h"

#include <algorithm>
#include <cassert>
#include <cstring>

namespace motiondb::pattern {
namespace {

int PaddedDim(int dim) { return std::max(kLanes, (dim + kLanes - 1) / kLanes * kLanes); }

// The kLanes lane sums as one 8-float vector (GCC/Clang vector extensions):
// one AVX register in the AVX2 clone, two SSE ones in the baseline, so that
// every block is a handful of instructions either way: lane l is still the
// sum of the squared differences of coordinates l, l + kLanes, ... in that
// order, whatever the compiler makes of it. (Held as two 4-float vectors,
// the AVX2 clone would not pair them into one register.)
typedef float Lanes8 __attribute__((vector_size(32)));
static_assert(kLanes == 8);

// The fixed fold of the lanes; monotone in every argument.
inline float Fold(const Lanes8& l) {
  return ((l[0] + l[1]) + (l[2] + l[3])) + ((l[4] + l[5]) + (l[6] + l[7]));
}

inline void AccumulateBlock(const float* a, const float* b, Lanes8* acc) {
  Lanes8 x, y;
  std::memcpy(&x, a, sizeof x);
  std::memcpy(&y, b, sizeof y);
  const Lanes8 d = x - y;
  *acc += d * d;
}

}  // namespace

// Both are called for every point a search or a clustering visits (the
// joins of an index build are most of the calls: docs/experiments.md, "Index
// build on a core without AVX-512"), hence the AVX2 clones (simd.h's kind;
// no FMA is enabled, so a product and a sum round as in the baseline).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define MOTIONDB_POINT_CLONE __attribute__((target_clones("avx2", "default")))
#else
#define MOTIONDB_POINT_CLONE
#endif

MOTIONDB_POINT_CLONE
float SquaredDistance(const float* a, const float* b, int padded_dim) {
  Lanes8 acc = {0, 0, 0, 0, 0, 0, 0, 0};
  for (int i = 0; i < padded_dim; i += kLanes) AccumulateBlock(a + i, b + i, &acc);
  return Fold(acc);
}

MOTIONDB_POINT_CLONE
bool SquaredDistanceWithin(const float* a, const float* b, int padded_dim, float limit,
                           float* d2) {
  // Checking after every second block keeps the horizontal fold (7 adds) cheap
  // next to the 16 multiply-adds it guards.
  constexpr int kCheckEvery = 2 * kLanes;
  Lanes8 acc = {0, 0, 0, 0, 0, 0, 0, 0};
  int i = 0;
  for (; i + kCheckEvery <= padded_dim; i += kCheckEvery) {
    AccumulateBlock(a + i, b + i, &acc);
    AccumulateBlock(a + i + kLanes, b + i + kLanes, &acc);
    if (i + kCheckEvery < padded_dim && Fold(acc) > limit) return false;
  }
  for (; i < padded_dim; i += kLanes) AccumulateBlock(a + i, b + i, &acc);
  *d2 = Fold(acc);
  return *d2 <= limit;
}

PointSet::PointSet(int dim) : dim_(dim), padded_dim_(PaddedDim(dim)) {}

PointSet::PointSet(const Eigen::MatrixXf& rows) : PointSet(static_cast<int>(rows.cols())) {
  size_ = static_cast<uint32_t>(rows.rows());
  data_.assign(size_t{size_} * padded_dim_, 0.0f);
  for (uint32_t i = 0; i < size_; ++i) {
    float* out = data_.data() + size_t{i} * padded_dim_;
    for (int c = 0; c < dim_; ++c) out[c] = rows(i, c);
  }
}

uint32_t PointSet::Append(const float* values) {
  data_.resize(data_.size() + padded_dim_, 0.0f);
  std::copy(values, values + dim_, data_.end() - padded_dim_);
  return size_++;
}

std::vector<float> PointSet::Padded(const Eigen::VectorXf& point) const {
  assert(point.size() == dim_);
  std::vector<float> out(padded_dim_, 0.0f);
  for (int c = 0; c < dim_; ++c) out[c] = point[c];
  return out;
}

}  // namespace motiondb::pattern
