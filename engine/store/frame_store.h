// Cutting a sequence's frames into fixed-size chunks and back (FORMAT.md,
// "Frame chunks"): chunk i holds frames [i*chunk_frames, (i+1)*chunk_frames).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "engine/store/records.h"
#include "motiondb/status.h"

namespace motiondb::store {

// New databases cut sequences into chunks of format::kDefaultChunkFrames
// (format/frame_codec.h says why 1024).

// Encodes `values` (frame_count x channel_count, frame-major) into codec chunks.
Status EncodeChunks(std::span<const float> values, uint32_t frame_count, uint32_t channel_count,
                    uint32_t chunk_frames, std::vector<std::string>* chunks);

// Decodes one stored chunk, checking it against the sequence it belongs to.
Status DecodeChunk(const FrameChunk& chunk, const SequenceRow& row, uint32_t expected_index,
                   std::vector<float>* out);

}  // namespace motiondb::store
