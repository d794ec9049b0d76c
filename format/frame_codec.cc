#include "format/frame_codec.h"

#define ZSTD_STATIC_LINKING_ONLY  // ZSTD_getFrameHeader
#include <xxhash.h>
#include <zstd.h>

#include <array>
#include <memory>

#include "format/channel_codec.h"
#include "format/varint.h"

namespace motiondb::format {
namespace {

// The streams of a payload, in the order both versions lay them out.
constexpr size_t kStreams = 6;
using StreamArray = std::array<std::string_view, kStreams>;

StreamArray Streams(const ChannelStreams& s) {
  return {s.descriptors, s.exponents, s.lengths, s.bits, s.raw, s.escapes};
}
ChannelStreamViews Views(const StreamArray& a) { return {a[0], a[1], a[2], a[3], a[4], a[5]}; }

// Version 2's zstd level per stream, when the options ask for none. Measured
// per stream on the bandai captures (docs/experiments.md, "Ingest and index
// build speed (issue 22)"): the bits are noise no level shrinks (level 1
// sees that at ~1 ms per MB and the stream is stored); the lengths, a small
// alphabet zstd's entropy stage codes, gain 1% from level 1 to 9 for 6x the
// time and 4% to 19 for 28x; the mostly zero exponents and the descriptors
// gain 5-18% from level 1 to 7, where 19 saves 3-13% more for 25x the time.
constexpr std::array<int, kStreams> kStreamLevels = {
    7,  // descriptors
    7,  // exponents
    1,  // lengths
    1,  // bits
    7,  // raw
    1,  // escapes
};

// Version 1's level when the options ask for none: what its writer used.
constexpr int kVersion1Level = 19;

// How a version 2 stream is kept (persisted: DO NOT CHANGE THESE VALUES).
enum class StreamCoding : uint8_t {
  kStored = 0,  // the bytes as they are
  kZstd = 1,    // one zstd frame
};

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

struct CCtxFree {
  void operator()(ZSTD_CCtx* c) const { ZSTD_freeCCtx(c); }
};
using CCtx = std::unique_ptr<ZSTD_CCtx, CCtxFree>;

// Appends one zstd frame of `in` at `level` to *out.
Status AppendZstd(ZSTD_CCtx* cctx, std::string_view in, int level, std::string* out) {
  const size_t at = out->size();
  out->resize(at + ZSTD_compressBound(in.size()));
  const size_t written =
      ZSTD_compressCCtx(cctx, out->data() + at, out->size() - at, in.data(), in.size(), level);
  if (ZSTD_isError(written)) {
    return Status::IOError(std::string("EncodeFrameChunk: zstd: ") + ZSTD_getErrorName(written));
  }
  out->resize(at + written);
  return Status::OK();
}

ChannelStreams ModelChannels(std::span<const float> values, uint32_t frame_count,
                             uint32_t channel_count, FrameChunkStats* stats) {
  ChannelStreams streams;
  std::vector<float> column(frame_count);
  for (uint32_t c = 0; c < channel_count; ++c) {
    for (uint32_t f = 0; f < frame_count; ++f) column[f] = values[size_t{f} * channel_count + c];
    EncodeChannel(column, &streams, stats);
  }
  return streams;
}

// Version 1: payload_size, then the streams (with the bits' size between the
// descriptors and the rest) in one zstd frame.
Status AppendVersion1(const ChannelStreams& streams, int level, ZSTD_CCtx* cctx, std::string* out,
                      uint64_t* payload_bytes) {
  std::string payload = streams.descriptors;
  PutVarint64(&payload, streams.bits.size());
  for (size_t i = 1; i < kStreams; ++i) payload += Streams(streams)[i];
  PutVarint64(out, payload.size());
  *payload_bytes = payload.size();
  return AppendZstd(cctx, payload, level, out);
}

// Version 2: each stream as size, coding, and its bytes; zstd only where it
// makes the stream smaller.
Status AppendVersion2(const ChannelStreams& streams, int level, ZSTD_CCtx* cctx, std::string* out,
                      uint64_t* payload_bytes) {
  *payload_bytes = 0;
  std::string frame;
  for (size_t i = 0; i < kStreams; ++i) {
    const std::string_view stream = Streams(streams)[i];
    *payload_bytes += stream.size();
    PutVarint64(out, stream.size());
    frame.clear();
    if (!stream.empty()) {
      MOTIONDB_RETURN_IF_ERROR(AppendZstd(cctx, stream, level > 0 ? level : kStreamLevels[i], &frame));
    }
    if (!stream.empty() && VarintLength(frame.size()) + frame.size() < stream.size()) {
      out->push_back(static_cast<char>(StreamCoding::kZstd));
      PutVarint64(out, frame.size());
      *out += frame;
    } else {
      out->push_back(static_cast<char>(StreamCoding::kStored));
      out->append(stream);
    }
  }
  return Status::OK();
}

// Decompresses one zstd frame of exactly out.size() bytes into `out`.
Status Decompress(std::string_view compressed, std::span<char> out) {
  ZSTD_frameHeader frame;
  if (ZSTD_getFrameHeader(&frame, compressed.data(), compressed.size()) != 0 ||
      frame.frameType != ZSTD_frame) {
    return Status::Corruption(Prefix("bad zstd frame header"));
  }
  if (frame.frameContentSize != out.size()) {
    return Status::Corruption(Prefix("zstd frame size does not match the header"));
  }
  const size_t got = ZSTD_decompress(out.data(), out.size(), compressed.data(), compressed.size());
  if (ZSTD_isError(got)) return Status::Corruption(Prefix(ZSTD_getErrorName(got)));
  if (got != out.size()) return Status::Corruption(Prefix("zstd frame is short"));
  return Status::OK();
}

// Checked before anything else: a newer version may lay out even its header
// and checksum differently.
Status CheckVersion(std::string_view bytes) {
  if (bytes.empty()) return Status::Corruption(Prefix("empty"));
  const auto version = static_cast<uint8_t>(bytes[0]);
  if (version < kOldestFrameChunkVersion || version > kFrameChunkVersion) {
    return Status::NotSupported(Prefix("version " + std::to_string(version) + " (this build reads " +
                                       std::to_string(kOldestFrameChunkVersion) + " to " +
                                       std::to_string(kFrameChunkVersion) + ")"));
  }
  return Status::OK();
}

// A version 2 stream as its header declares it.
struct StoredStream {
  uint64_t size = 0;  // decompressed
  StreamCoding coding = StreamCoding::kStored;
  std::string_view body;  // the stored bytes, or the zstd frame
};

// Reads the six stream headers and bodies of a version 2 chunk (everything
// after its header, without the checksum); the bodies must end the chunk.
Status ParseStreams(std::string_view bytes, std::array<StoredStream, kStreams>* streams) {
  for (StoredStream& s : *streams) {
    uint8_t coding = 0;
    if (!GetVarint64(&bytes, &s.size) || bytes.empty()) return Status::Corruption(Prefix("truncated stream header"));
    coding = static_cast<uint8_t>(bytes[0]);
    bytes.remove_prefix(1);
    uint64_t body = s.size;
    if (coding == static_cast<uint8_t>(StreamCoding::kZstd)) {
      if (!GetVarint64(&bytes, &body)) return Status::Corruption(Prefix("truncated stream header"));
    } else if (coding != static_cast<uint8_t>(StreamCoding::kStored)) {
      return Status::Corruption(Prefix("unknown stream coding " + std::to_string(coding)));
    }
    if (body > bytes.size()) return Status::Corruption(Prefix("stream exceeds the chunk"));
    s.coding = static_cast<StreamCoding>(coding);
    s.body = bytes.substr(0, body);
    bytes.remove_prefix(body);
  }
  if (!bytes.empty()) return Status::Corruption(Prefix("trailing bytes after the streams"));
  return Status::OK();
}

// Reads the header off the front of *bytes (the checksum already removed, or
// not: the header's own fields come first either way), leaving the rest.
Status ParseHeader(std::string_view* bytes, FrameChunkHeader* header) {
  MOTIONDB_RETURN_IF_ERROR(CheckVersion(*bytes));
  header->version = static_cast<uint8_t>((*bytes)[0]);
  bytes->remove_prefix(1);
  if (!GetVarint32(bytes, &header->frame_count) || !GetVarint32(bytes, &header->channel_count)) {
    return Status::Corruption(Prefix("truncated header"));
  }
  if (header->version == 1 && !GetVarint64(bytes, &header->payload_bytes)) {
    return Status::Corruption(Prefix("truncated header"));
  }
  return Status::OK();
}

// Version 1's payload back into its streams.
Status SplitVersion1Payload(std::string_view payload, uint32_t frame_count, uint32_t channel_count,
                            ChannelStreamViews* views) {
  std::string_view rest;
  DescriptorCounts counts;
  MOTIONDB_RETURN_IF_ERROR(SplitDescriptors(payload, channel_count, &views->descriptors, &rest, &counts));
  uint64_t bit_bytes = 0;
  if (!GetVarint64(&rest, &bit_bytes)) return Status::Corruption(Prefix("bad residual stream size"));
  const uint64_t per_value_bytes = counts.decimal * frame_count;
  const std::array<uint64_t, 4> sizes = {per_value_bytes, per_value_bytes, bit_bytes,
                                         counts.raw * frame_count * 4};
  std::array<std::string_view*, 4> parts = {&views->exponents, &views->lengths, &views->bits, &views->raw};
  for (size_t i = 0; i < sizes.size(); ++i) {
    if (sizes[i] > rest.size()) return Status::Corruption(Prefix("streams exceed the payload"));
    *parts[i] = rest.substr(0, sizes[i]);
    rest.remove_prefix(sizes[i]);
  }
  views->escapes = rest;
  return Status::OK();
}

Status DecodeStreams(const ChannelStreamViews& views, uint32_t frame_count, uint32_t channel_count,
                     std::vector<float>* out) {
  ChannelStreamReader reader;
  MOTIONDB_RETURN_IF_ERROR(ChannelStreamReader::Open(views, frame_count, channel_count, &reader));
  out->resize(size_t{frame_count} * channel_count);
  for (uint32_t c = 0; c < channel_count; ++c) {
    MOTIONDB_RETURN_IF_ERROR(reader.DecodeChannel(*out, c, channel_count));
  }
  return reader.Finish();
}

Status CheckPayloadSize(uint64_t payload_bytes, uint32_t frames, uint32_t channels) {
  if (payload_bytes > MaxPayloadBytes(uint64_t{frames} * channels, channels)) {
    return Status::Corruption(Prefix("payload size " + std::to_string(payload_bytes) +
                                     " impossible for its frames"));
  }
  return Status::OK();
}

Status DecodeVersion1(std::string_view rest, const FrameChunkHeader& header, std::vector<float>* out) {
  MOTIONDB_RETURN_IF_ERROR(CheckPayloadSize(header.payload_bytes, header.frame_count, header.channel_count));
  std::string payload(header.payload_bytes, '\0');
  MOTIONDB_RETURN_IF_ERROR(Decompress(rest, payload));
  ChannelStreamViews views;
  MOTIONDB_RETURN_IF_ERROR(SplitVersion1Payload(payload, header.frame_count, header.channel_count, &views));
  return DecodeStreams(views, header.frame_count, header.channel_count, out);
}

Status DecodeVersion2(std::string_view rest, const FrameChunkHeader& header, std::vector<float>* out) {
  std::array<StoredStream, kStreams> stored;
  MOTIONDB_RETURN_IF_ERROR(ParseStreams(rest, &stored));
  // The sizes, each and in all, before anything is allocated (each is at
  // most the bound, so the sum cannot wrap).
  uint64_t total = 0;
  for (const StoredStream& s : stored) {
    MOTIONDB_RETURN_IF_ERROR(CheckPayloadSize(s.size, header.frame_count, header.channel_count));
    total += s.size;
  }
  MOTIONDB_RETURN_IF_ERROR(CheckPayloadSize(total, header.frame_count, header.channel_count));
  std::string payload(total, '\0');
  StreamArray streams;
  size_t at = 0;
  for (size_t i = 0; i < kStreams; ++i) {
    const StoredStream& s = stored[i];
    if (s.coding == StreamCoding::kStored) {
      streams[i] = s.body;  // ParseStreams sized it to s.size
      continue;
    }
    std::span<char> into(payload.data() + at, s.size);
    MOTIONDB_RETURN_IF_ERROR(Decompress(s.body, into));
    streams[i] = std::string_view(into.data(), into.size());
    at += s.size;
  }
  return DecodeStreams(Views(streams), header.frame_count, header.channel_count, out);
}

}  // namespace

Status EncodeFrameChunk(std::span<const float> values, uint32_t frame_count,
                        uint32_t channel_count, const FrameChunkOptions& options,
                        std::string* out, FrameChunkStats* stats) {
  if (values.size() != uint64_t{frame_count} * channel_count) {
    return Status::InvalidArgument("EncodeFrameChunk: " + std::to_string(values.size()) +
                                   " values for " + std::to_string(frame_count) + " frames x " +
                                   std::to_string(channel_count) + " channels");
  }
  if (options.zstd_level < 0 || options.zstd_level > ZSTD_maxCLevel()) {
    return Status::InvalidArgument("EncodeFrameChunk: zstd level " + std::to_string(options.zstd_level));
  }
  if (options.version < kOldestFrameChunkVersion || options.version > kFrameChunkVersion) {
    return Status::InvalidArgument("EncodeFrameChunk: chunk version " + std::to_string(options.version));
  }
  CCtx cctx(ZSTD_createCCtx());
  if (!cctx) return Status::IOError("EncodeFrameChunk: zstd: out of memory");
  FrameChunkStats local;
  if (stats == nullptr) stats = &local;
  *stats = FrameChunkStats{};
  const ChannelStreams streams = ModelChannels(values, frame_count, channel_count, stats);

  out->clear();
  out->push_back(static_cast<char>(options.version));
  PutVarint64(out, frame_count);
  PutVarint64(out, channel_count);
  if (options.version == 1) {
    const int level = options.zstd_level > 0 ? options.zstd_level : kVersion1Level;
    MOTIONDB_RETURN_IF_ERROR(AppendVersion1(streams, level, cctx.get(), out, &stats->payload_bytes));
  } else {
    MOTIONDB_RETURN_IF_ERROR(
        AppendVersion2(streams, options.zstd_level, cctx.get(), out, &stats->payload_bytes));
  }
  PutFixed32(out, ChunkChecksum(*out));
  stats->chunk_bytes = out->size();
  return Status::OK();
}

Status ReadFrameChunkHeader(std::string_view bytes, FrameChunkHeader* header) {
  MOTIONDB_RETURN_IF_ERROR(ParseHeader(&bytes, header));
  if (header->version == 1) return Status::OK();
  // Version 2 sums its streams' sizes (the checksum is not verified: only
  // decoding needs to trust the bytes).
  if (bytes.size() < kChecksumBytes) return Status::Corruption(Prefix("truncated"));
  bytes.remove_suffix(kChecksumBytes);
  std::array<StoredStream, kStreams> stored;
  MOTIONDB_RETURN_IF_ERROR(ParseStreams(bytes, &stored));
  header->payload_bytes = 0;
  for (const StoredStream& s : stored) header->payload_bytes += s.size;
  return Status::OK();
}

Status DecodeFrameChunk(std::string_view bytes, uint32_t expected_frames,
                        uint32_t expected_channels, std::vector<float>* out) {
  MOTIONDB_RETURN_IF_ERROR(CheckVersion(bytes));
  std::string_view rest = bytes;
  MOTIONDB_RETURN_IF_ERROR(VerifyChecksum(&rest));
  FrameChunkHeader header;
  MOTIONDB_RETURN_IF_ERROR(ParseHeader(&rest, &header));
  if (header.frame_count != expected_frames || header.channel_count != expected_channels) {
    return Status::Corruption(Prefix(
        "holds " + std::to_string(header.frame_count) + " frames x " +
        std::to_string(header.channel_count) + " channels, expected " +
        std::to_string(expected_frames) + " x " + std::to_string(expected_channels)));
  }
  return header.version == 1 ? DecodeVersion1(rest, header, out) : DecodeVersion2(rest, header, out);
}

}  // namespace motiondb::format
