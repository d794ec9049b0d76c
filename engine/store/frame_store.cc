#include "engine/store/frame_store.h"

#include "format/frame_codec.h"

namespace motiondb::store {

Status EncodeChunks(std::span<const float> values, uint32_t frame_count, uint32_t channel_count,
                    uint32_t chunk_frames, std::vector<std::string>* chunks) {
  chunks->clear();
  for (uint32_t first = 0; first < frame_count; first += chunk_frames) {
    const uint32_t n = std::min(chunk_frames, frame_count - first);
    std::string bytes;
    MOTIONDB_RETURN_IF_ERROR(format::EncodeFrameChunk(
        values.subspan(static_cast<size_t>(first) * channel_count, static_cast<size_t>(n) * channel_count), n,
        channel_count, format::FrameChunkOptions{}, &bytes));
    chunks->push_back(std::move(bytes));
  }
  return Status::OK();
}

Status DecodeChunk(const FrameChunk& chunk, const SequenceRow& row, uint32_t expected_index,
                   std::vector<float>* out) {
  const uint64_t id = row.info.id;
  const uint32_t first = expected_index * row.chunk_frames;
  const uint32_t frames = std::min(row.chunk_frames, row.info.frame_count - first);
  if (chunk.sequence_id != id || chunk.chunk_index != expected_index || chunk.first_frame != first ||
      chunk.frame_count != frames || chunk.channel_count != row.info.channel_count)
    return Status::Corruption("sequence " + std::to_string(id) + ": frame chunk " +
                              std::to_string(expected_index) + " does not belong where it is stored");
  Status s = format::DecodeFrameChunk(chunk.data, frames, row.info.channel_count, out);
  if (!s.ok())
    return Status::Corruption("sequence " + std::to_string(id) + ": frame chunk " +
                              std::to_string(expected_index) + ": " + s.message());
  return Status::OK();
}

}  // namespace motiondb::store
