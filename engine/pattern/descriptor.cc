#include "engine/pattern/descriptor.h"

#include <cmath>
#include <string>

namespace motiondb::pattern {

Status SegmentDescriptor(const Eigen::MatrixXf& frames, uint32_t begin, uint32_t end,
                         Eigen::VectorXf* out) {
  if (begin >= end || end > frames.rows()) {
    return Status::InvalidArgument("segment descriptor: bad frame range [" +
                                   std::to_string(begin) + ", " + std::to_string(end) +
                                   ") of " + std::to_string(frames.rows()) + " frames");
  }
  const Eigen::Index dim = frames.cols();
  const uint32_t length = end - begin;
  Eigen::VectorXf descriptor(DescriptorDim(static_cast<int>(dim)));
  const float norm = 1.0f / std::sqrt(static_cast<float>(kDescriptorSamples));
  for (int s = 0; s < kDescriptorSamples; ++s) {
    // Instant s of M spans first..last frame; computed in double so that the
    // last sample lands exactly on the last frame.
    const double t = double(s) * double(length - 1) / double(kDescriptorSamples - 1);
    const uint32_t lo = static_cast<uint32_t>(std::floor(t));
    const uint32_t hi = std::min(lo + 1, length - 1);
    const float w = static_cast<float>(t - lo);
    descriptor.segment(s * dim, dim) =
        norm * ((1.0f - w) * frames.row(begin + lo) + w * frames.row(begin + hi)).transpose();
  }
  descriptor[descriptor.size() - 1] = kDurationScale * std::log(static_cast<float>(length));
  *out = std::move(descriptor);
  return Status::OK();
}

}  // namespace motiondb::pattern
