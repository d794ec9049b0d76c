// The one rule for a frame range of a stored sequence at the C++ API, as the
// CLI's --frames and Python's frames= follow it: a range outside the capture
// is an error naming it, never clamped.
#pragma once

#include <cstdint>
#include <string>

#include "motiondb/status.h"

namespace motiondb {

// Checks frames [begin, *end) of sequence `id`, which has `frame_count`
// frames, and resolves *end: UINT32_MAX means to the sequence's end. A range
// is begin < end <= frame_count; (0, UINT32_MAX) is every frame and (0, 0)
// none (the skeleton alone), also of a sequence without frames. Anything
// else is InvalidArgument "frames A:B are outside sequence ID, which has
// frames 0:N" (B left out when it was UINT32_MAX).
inline Status ResolveFrameRange(uint64_t id, uint32_t frame_count, uint32_t begin, uint32_t* end) {
  const bool to_the_end = *end == UINT32_MAX;
  if (begin == 0 && (to_the_end || *end == 0)) {
    if (to_the_end) *end = frame_count;
    return Status::OK();
  }
  const uint32_t last = to_the_end ? frame_count : *end;
  if (begin >= last || last > frame_count)
    return Status::InvalidArgument("frames " + std::to_string(begin) + ":" + (to_the_end ? "" : std::to_string(*end)) +
                                   " are outside sequence " + std::to_string(id) + ", which has frames 0:" +
                                   std::to_string(frame_count));
  *end = last;
  return Status::OK();
}

}  // namespace motiondb
