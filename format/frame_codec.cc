#include "format/frame_codec.h"

#define ZSTD_STATIC_LINKING_ONLY  // ZSTD_getFrameHeader
#include <xxhash.h>
#include <zstd.h>

#include "format/channel_codec.h"
#include "format/varint.h"

namespace motiondb::format {
namespace {

// The largest payload `values` values in `channels` channels can need: per
// decimal value an exponent byte, a length byte and at most 63 residual bits
// (or 4 escape bytes instead of the bits), per raw value 4 bytes; per channel
// a 5-byte descriptor and a partial byte of bits; plus the bits-size varint.
// A declared size above this is corrupt, and it bounds the allocation before
// decompression.
uint64_t MaxPayloadBytes(uint64_t values, uint64_t channels) {
  return values * (2 + 8) + channels * (5 + 1) + kMaxVarint64Bytes;
}

// The chunk's own checksum: the low 32 bits of XXH3-64 of every byte before
// it. zstd's optional checksum covers only the decompressed content, so some
// flips of the compressed bytes (unused padding bits, equivalent entropy
// tables) would pass unnoticed; this one makes every damaged byte a
// Corruption. 32 bits miss a random corruption with probability 2^-32.
constexpr size_t kChecksumBytes = 4;
uint32_t ChunkChecksum(std::string_view bytes) {
  return static_cast<uint32_t>(XXH3_64bits(bytes.data(), bytes.size()));
}

Status VerifyChecksum(std::string_view* bytes) {
  if (bytes->size() < kChecksumBytes) return Status::Corruption("frame chunk: truncated");
  std::string_view stored = bytes->substr(bytes->size() - kChecksumBytes);
  bytes->remove_suffix(kChecksumBytes);
  uint32_t expected = 0;
  GetFixed32(&stored, &expected);
  if (ChunkChecksum(*bytes) != expected) return Status::Corruption("frame chunk: checksum mismatch");
  return Status::OK();
}

std::string Prefix(const std::string& message) { return "frame chunk: " + message; }

std::string AssemblePayload(std::span<const float> values, uint32_t frame_count,
                            uint32_t channel_count, FrameChunkStats* stats) {
  ChannelStreams streams;
  std::vector<float> column(frame_count);
  for (uint32_t c = 0; c < channel_count; ++c) {
    for (uint32_t f = 0; f < frame_count; ++f) column[f] = values[size_t{f} * channel_count + c];
    EncodeChannel(column, &streams, stats);
  }
  std::string payload = std::move(streams.descriptors);
  PutVarint64(&payload, streams.bits.size());
  payload += streams.exponents;
  payload += streams.lengths;
  payload += streams.bits;
  payload += streams.raw;
  payload += streams.escapes;
  return payload;
}

Status Decompress(std::string_view compressed, uint64_t payload_bytes, std::string* payload) {
  ZSTD_frameHeader frame;
  if (ZSTD_getFrameHeader(&frame, compressed.data(), compressed.size()) != 0 ||
      frame.frameType != ZSTD_frame) {
    return Status::Corruption(Prefix("bad zstd frame header"));
  }
  if (frame.frameContentSize != payload_bytes) {
    return Status::Corruption(Prefix("zstd frame size does not match the header"));
  }
  payload->resize(payload_bytes);
  const size_t got =
      ZSTD_decompress(payload->data(), payload->size(), compressed.data(), compressed.size());
  if (ZSTD_isError(got)) return Status::Corruption(Prefix(ZSTD_getErrorName(got)));
  if (got != payload_bytes) return Status::Corruption(Prefix("zstd frame is short"));
  return Status::OK();
}

Status DecodePayload(std::string_view payload, uint32_t frame_count, uint32_t channel_count,
                     std::vector<float>* out) {
  std::string_view descriptors, streams;
  MOTIONDB_RETURN_IF_ERROR(SplitDescriptors(payload, channel_count, &descriptors, &streams));
  ChannelStreamReader reader;
  MOTIONDB_RETURN_IF_ERROR(
      ChannelStreamReader::Open(descriptors, streams, frame_count, channel_count, &reader));
  out->resize(size_t{frame_count} * channel_count);
  for (uint32_t c = 0; c < channel_count; ++c) {
    MOTIONDB_RETURN_IF_ERROR(reader.DecodeChannel(*out, c, channel_count));
  }
  return reader.Finish();
}

// Checked before anything else: a newer version may lay out even its header
// and checksum differently.
Status CheckVersion(std::string_view bytes) {
  if (bytes.empty()) return Status::Corruption(Prefix("empty"));
  const auto version = static_cast<uint8_t>(bytes[0]);
  if (version != kFrameChunkVersion) {
    return Status::NotSupported(Prefix("version " + std::to_string(version) +
                                       " (this build reads " +
                                       std::to_string(kFrameChunkVersion) + ")"));
  }
  return Status::OK();
}

// Reads the header off the front of *bytes, leaving the zstd frame.
Status ParseHeader(std::string_view* bytes, FrameChunkHeader* header) {
  MOTIONDB_RETURN_IF_ERROR(CheckVersion(*bytes));
  header->version = static_cast<uint8_t>((*bytes)[0]);
  bytes->remove_prefix(1);
  if (!GetVarint32(bytes, &header->frame_count) || !GetVarint32(bytes, &header->channel_count) ||
      !GetVarint64(bytes, &header->payload_bytes)) {
    return Status::Corruption(Prefix("truncated header"));
  }
  return Status::OK();
}

}  // namespace

Status EncodeFrameChunk(std::span<const float> values, uint32_t frame_count,
                        uint32_t channel_count, int zstd_level, std::string* out,
                        FrameChunkStats* stats) {
  if (values.size() != uint64_t{frame_count} * channel_count) {
    return Status::InvalidArgument("EncodeFrameChunk: " + std::to_string(values.size()) +
                                   " values for " + std::to_string(frame_count) + " frames x " +
                                   std::to_string(channel_count) + " channels");
  }
  if (zstd_level < 1 || zstd_level > ZSTD_maxCLevel()) {
    return Status::InvalidArgument("EncodeFrameChunk: zstd level " + std::to_string(zstd_level));
  }
  FrameChunkStats local;
  if (stats == nullptr) stats = &local;
  *stats = FrameChunkStats{};
  const std::string payload = AssemblePayload(values, frame_count, channel_count, stats);

  out->clear();
  out->push_back(static_cast<char>(kFrameChunkVersion));
  PutVarint64(out, frame_count);
  PutVarint64(out, channel_count);
  PutVarint64(out, payload.size());
  const size_t header = out->size();
  out->resize(header + ZSTD_compressBound(payload.size()));
  const size_t written = ZSTD_compress(out->data() + header, out->size() - header, payload.data(),
                          payload.size(), zstd_level);
  if (ZSTD_isError(written)) {
    return Status::IOError(std::string("EncodeFrameChunk: zstd: ") + ZSTD_getErrorName(written));
  }
  out->resize(header + written);
  PutFixed32(out, ChunkChecksum(*out));
  stats->payload_bytes = payload.size();
  stats->chunk_bytes = out->size();
  return Status::OK();
}

Status ReadFrameChunkHeader(std::string_view bytes, FrameChunkHeader* header) {
  return ParseHeader(&bytes, header);
}

Status DecodeFrameChunk(std::string_view bytes, uint32_t expected_frames,
                        uint32_t expected_channels, std::vector<float>* out) {
  MOTIONDB_RETURN_IF_ERROR(CheckVersion(bytes));
  std::string_view compressed = bytes;
  MOTIONDB_RETURN_IF_ERROR(VerifyChecksum(&compressed));
  FrameChunkHeader header;
  MOTIONDB_RETURN_IF_ERROR(ParseHeader(&compressed, &header));
  if (header.frame_count != expected_frames || header.channel_count != expected_channels) {
    return Status::Corruption(Prefix(
        "holds " + std::to_string(header.frame_count) + " frames x " +
        std::to_string(header.channel_count) + " channels, expected " +
        std::to_string(expected_frames) + " x " + std::to_string(expected_channels)));
  }
  const uint64_t values = uint64_t{expected_frames} * expected_channels;
  if (header.payload_bytes > MaxPayloadBytes(values, expected_channels)) {
    return Status::Corruption(Prefix("payload size " + std::to_string(header.payload_bytes) +
                                     " impossible for its frames"));
  }
  std::string payload;
  MOTIONDB_RETURN_IF_ERROR(Decompress(compressed, header.payload_bytes, &payload));
  return DecodePayload(payload, expected_frames, expected_channels, out);
}

}  // namespace motiondb::format
