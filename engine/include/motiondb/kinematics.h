// Kinematics of a Motion: whether it is consistent, and where its joints are.
//
//   std::vector<float> xyz;
//   motiondb::Status s = motiondb::JointPositions(motion, 0, motion.frame_count, &xyz);
//   // xyz[(f * joints + j) * 3 + axis]: joint j of frame f, in world space
//
// Positions follow the channels' conventions (motion.h): each joint's local
// translation (its offset, position channels replacing coordinates), then its
// local rotation (its rotation channels composed in order, conjugated by the
// ASF axis frame), composed from the root down. Lengths are the capture's own
// units (centimetres for most BVH, metres for glTF).
//
// Thread safety: pure functions of their arguments.
#pragma once

#include <cstdint>
#include <vector>

#include "motiondb/motion.h"
#include "motiondb/status.h"

namespace motiondb {

// OK when `motion` is what Database::Ingest and queries accept: at least one
// joint, joint 0 the only root and every parent before its child, a finite
// positive frame time, frame_count * channel_count values, all finite.
// InvalidArgument naming the first problem otherwise.
Status ValidateMotion(const Motion& motion);

// The world position of every joint in frames [begin, end) of `motion`:
// *out gets (end - begin) * joints * 3 floats, frame by frame, joints in
// skeleton order, x y z each. InvalidArgument for a motion ValidateMotion
// refuses or a range outside [0, frame_count]; *out is then unchanged.
Status JointPositions(const Motion& motion, uint32_t begin, uint32_t end, std::vector<float>* out);

}  // namespace motiondb
