// PointSet: descriptors laid out for fast, reproducible distance computation.
//
// Every clustering and search routine of this stage measures distances through
// the functions below, and only through them, so the fast QT clustering, the
// brute-force reference, the ball tree and the pattern library all see bit-identical
// distances: results can then be compared for exact equality.
//
// Rows are copied into one contiguous buffer, each padded with zeros to a
// multiple of kLanes floats. The squared distance sums lane l over coordinates
// l, l+kLanes, ... and then folds the lanes in a fixed tree; the order is fixed
// in source, so it is deterministic across runs and threads, and the compiler can
// still vectorise it (no -ffast-math reassociation needed).
//
// Ownership: a PointSet owns its copy. Thread safety: const methods may be called
// from many threads; Append must not race with anything.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace motiondb::pattern {

// Floats folded per lane group: 8 = one AVX register, two SSE registers.
inline constexpr int kLanes = 8;

// The canonical squared Euclidean distance of two padded rows.
float SquaredDistance(const float* a, const float* b, int padded_dim);

// True when SquaredDistance(a, b) <= limit, with the distance in *d2. Stops
// early once a partial sum exceeds `limit`: each lane only grows and the fold is
// monotone in each lane, so a partial fold is a lower bound of the final value in
// float arithmetic too, and the answer equals the full computation exactly.
bool SquaredDistanceWithin(const float* a, const float* b, int padded_dim, float limit,
                           float* d2);

class PointSet {
 public:
  explicit PointSet(int dim);
  // One point per row of `rows`.
  explicit PointSet(const Eigen::MatrixXf& rows);

  uint32_t size() const { return size_; }
  int dim() const { return dim_; }
  int padded_dim() const { return padded_dim_; }
  const float* row(uint32_t i) const { return data_.data() + size_t{i} * padded_dim_; }

  // Appends one point (`values` has dim() floats); returns its index.
  uint32_t Append(const float* values);

  // A padded copy of an outside point, for queries against this set.
  std::vector<float> Padded(const Eigen::VectorXf& point) const;

  float SquaredDistance(uint32_t a, uint32_t b) const {
    return pattern::SquaredDistance(row(a), row(b), padded_dim_);
  }

 private:
  int dim_;
  int padded_dim_;
  uint32_t size_ = 0;
  std::vector<float> data_;
};

}  // namespace motiondb::pattern
