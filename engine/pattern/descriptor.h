// SegmentDescriptor: a fixed-length vector for a variable-length segment of a
// node's per-frame features, so segments of any duration can be clustered and
// compared with one Euclidean distance.
//
// The segment (rows [begin, end) of a frames x dim matrix, one row per frame) is
// resampled at kDescriptorSamples evenly spaced instants from its first to its
// last frame by linear interpolation; the samples are concatenated and divided by
// sqrt(kDescriptorSamples), so the distance between the pose parts of two
// descriptors is the RMS over time of the per-frame feature distance, in feature
// units, whatever the sample count. One more coordinate, kDurationScale *
// ln(frames), makes a 0.2 s twitch and a 2 s sway differ; only differences of it
// matter, so it is independent of the frame rate (both segments of one node come
// from captures resampled to the same analysis rate).
//
// Layout: [sample 0 (dim floats) | sample 1 | ... | sample M-1 | duration].
// Deterministic; errors are InvalidArgument naming the bad range, and *out is
// left untouched then.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "motiondb/status.h"

namespace motiondb::pattern {

// Samples per segment. A primitive segment spans at least a half-cycle of the
// motion; 8 samples over a half-cycle of a sinusoid leave 7 intervals of pi/7,
// and linear interpolation then errs by at most (pi/7)^2/8 = 2.5 % of the
// amplitude — below the noise of optical capture and of joint-angle fitting —
// while more samples would only add dimensions.
inline constexpr int kDescriptorSamples = 8;

// Weight of ln(duration). Chosen so that a factor 2 in duration (ln 2) counts
// 0.5 feature units: the chord between two unit direction vectors 29 degrees
// apart, i.e. doubling the tempo of a motion is as different as turning one bone
// by about 29 degrees over the whole segment.
inline constexpr float kDurationScale = 0.5f / 0.69314718f;

// The descriptor length for per-frame features of `frame_dim` floats.
inline int DescriptorDim(int frame_dim) { return kDescriptorSamples * frame_dim + 1; }

// The descriptor of rows [begin, end) of `frames`. REQUIRES nothing: an empty or
// out-of-range segment is an InvalidArgument.
Status SegmentDescriptor(const Eigen::MatrixXf& frames, uint32_t begin, uint32_t end,
                         Eigen::VectorXf* out);

}  // namespace motiondb::pattern
