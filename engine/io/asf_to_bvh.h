// ConvertAsfToBvhConvention: an ASF/AMC motion re-expressed as a plain BVH
// motion, for WriteBvh.
//
// BVH has no axis frames, so each joint's local rotation C * R(dof) * C^-1 is
// baked per frame into three Euler channels "Zrotation Xrotation Yrotation"
// (the CMU BVH order) in degrees; the root's translation becomes
// "Xposition Yposition Zposition" with the rest offset filled in where the AMC
// has no channel. Joints without rotation channels get none (their local
// rotation is the identity whatever C is). Names, hierarchy, offsets and end
// sites are kept, in file length units. The angles are recomputed, so the
// values differ from the AMC's; WriteAmc/WriteAsf (amc_writer.h) are lossless.
// Forward kinematics of the result equal the source's to float precision.
#pragma once

#include <cstdint>

#include "motiondb/motion.h"

namespace motiondb::io {

// Frames [begin, end) of `motion` (any source; BVH motions come out with the
// same poses too). REQUIRES: begin <= end <= motion.frame_count.
Motion ConvertAsfToBvhConvention(const Motion& motion, uint32_t begin, uint32_t end);

}  // namespace motiondb::io
