#include "engine/pattern/point_set.h"

#include <algorithm>
#include <cassert>

namespace motiondb::pattern {
namespace {

int PaddedDim(int dim) { return std::max(kLanes, (dim + kLanes - 1) / kLanes * kLanes); }

// The fixed fold of the lanes; monotone in every argument.
inline float Fold(const float* acc) {
  static_assert(kLanes == 8);
  return ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7]));
}

inline void AccumulateBlock(const float* a, const float* b, float* acc) {
  for (int l = 0; l < kLanes; ++l) {
    const float diff = a[l] - b[l];
    acc[l] += diff * diff;
  }
}

}  // namespace

float SquaredDistance(const float* a, const float* b, int padded_dim) {
  float acc[kLanes] = {};
  for (int i = 0; i < padded_dim; i += kLanes) AccumulateBlock(a + i, b + i, acc);
  return Fold(acc);
}

bool SquaredDistanceWithin(const float* a, const float* b, int padded_dim, float limit,
                           float* d2) {
  // Checking after every second block keeps the horizontal fold (7 adds) cheap
  // next to the 16 multiply-adds it guards.
  constexpr int kCheckEvery = 2 * kLanes;
  float acc[kLanes] = {};
  int i = 0;
  for (; i + kCheckEvery <= padded_dim; i += kCheckEvery) {
    AccumulateBlock(a + i, b + i, acc);
    AccumulateBlock(a + i + kLanes, b + i + kLanes, acc);
    if (i + kCheckEvery < padded_dim && Fold(acc) > limit) return false;
  }
  for (; i < padded_dim; i += kLanes) AccumulateBlock(a + i, b + i, acc);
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
