// The frame codec: a block of frames (frame_count x channel_count float32
// values, frame-major, as in Motion::values) <-> one compressed "frame chunk",
// the payload the store keeps in a kFrameChunk record. Byte layout: format/FORMAT.md,
// "Frame chunks".
//
// Lossless by construction: DecodeFrameChunk(EncodeFrameChunk(v)) gives back
// every value bit for bit, NaN payloads, -0.0, denormals and infinities
// included. The encoder models each channel (constant, decimal with a predicted
// integer, or raw float bits), checks every modelled value against the
// decoder's own reconstruction, and stores the bits of any value that does not
// match; zstd then compresses the residual streams.
//
// Decoding treats the bytes as untrusted: any inconsistency is
// Status::Corruption (a version it does not know is NotSupported); it never crashes,
// and allocates only what the caller's expected sizes allow (checked before any
// allocation). Functions are thread-safe (no shared state).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "motiondb/status.h"

namespace motiondb::format {

// The chunk format version written by default (the first byte of a chunk).
// Persisted: bump it for any layout change, and keep decoding old versions.
//   1: all streams in one zstd frame (written at level 19 until 2026-12).
//   2: each stream on its own, stored or in its own zstd frame.
inline constexpr uint8_t kFrameChunkVersion = 2;
// The oldest version this code still reads (and can write, for tests).
inline constexpr uint8_t kOldestFrameChunkVersion = 1;

// Frames per chunk the store cuts a sequence into. 1024 frames is ~34 s at
// 30 fps or ~8.5 s at 120 fps: long enough that the per-channel descriptors
// (a few bytes per channel) and zstd's frame header cost under 1% of a chunk
// and the predictors' warm-up (2 values per channel) is negligible, short
// enough that reading any single frame decodes at most ~0.6 MB of floats
// (150 channels), well under a millisecond.
inline constexpr uint32_t kDefaultChunkFrames = 1024;

// How a chunk is written. Any level decodes the same; only the size and the
// encoder's CPU time change.
struct FrameChunkOptions {
  uint8_t version = kFrameChunkVersion;  // kOldestFrameChunkVersion .. kFrameChunkVersion
  // zstd level 1..22 (ZSTD_maxCLevel) of every zstd frame, or 0 for the
  // version's default: version 2 compresses each stream at the level that
  // suits it (frame_codec.cc, kStreamLevels), version 1 its one frame at 19.
  int zstd_level = 0;
};

// What the encoder chose, for benchmarks, tests and `motiondb stat`.
struct FrameChunkStats {
  uint32_t constant_channels = 0;
  uint32_t decimal_channels = 0;
  uint32_t raw_channels = 0;
  uint64_t escaped_values = 0;   // decimal-channel values stored as raw bits
  uint64_t payload_bytes = 0;    // residual streams before zstd (all of them)
  uint64_t chunk_bytes = 0;      // the whole encoded chunk
};

// Encodes `values` (frame_count * channel_count float32, frame-major) into
// *out (replacing its contents). Returns InvalidArgument when values.size()
// != frame_count * channel_count or an option is out of range, and IOError if
// zstd fails (out of memory).
Status EncodeFrameChunk(std::span<const float> values, uint32_t frame_count,
                        uint32_t channel_count, const FrameChunkOptions& options,
                        std::string* out, FrameChunkStats* stats = nullptr);

// Decodes a chunk into *out (resized to expected_frames * expected_channels,
// frame-major). The chunk must declare exactly the expected sizes (the store
// knows them from the sequence record), so a chunk of another sequence or a
// corrupt size field is caught before anything is allocated. On error *out is
// unspecified.
Status DecodeFrameChunk(std::string_view bytes, uint32_t expected_frames,
                        uint32_t expected_channels, std::vector<float>* out);

// The sizes a chunk declares, without decompressing it (for dump tools).
struct FrameChunkHeader {
  uint8_t version = 0;
  uint32_t frame_count = 0;
  uint32_t channel_count = 0;
  uint64_t payload_bytes = 0;  // decompressed size of all the residual streams
};
Status ReadFrameChunkHeader(std::string_view bytes, FrameChunkHeader* header);

}  // namespace motiondb::format
