// Per-channel coding inside a frame chunk (internal to the frame codec; see
// format/frame_codec.h for the contract and format/FORMAT.md for the bytes).
//
// A chunk's payload is a set of streams shared by all channels, each holding
// one kind of data so that zstd sees homogeneous bytes:
//   descriptors  one mode byte per channel (+ constant bits / predictor order)
//   exponents    one byte per value of a decimal channel: the exponent delta
//   lengths      one byte per value of a decimal channel: the bit length of the
//                zigzagged residual z = zigzag(k - prediction), or an escape
//   bits         z without its leading 1 bit, packed (format/bit_stream.h)
//   raw          byte planes of XOR-delta float bits, raw channels
//   escapes      float bits of decimal-channel values the model cannot express
// Splitting each residual into a length (a small alphabet zstd's Huffman stage
// codes in ~3 bits) and its remaining bits (close to uniform noise, stored
// as is) costs about log2|residual| + 4 bits, where a varint costs 8 bits per
// 7 and zstd finds little to remove from it.
// The encoder appends to them channel by channel; the decoder reads them back
// in the same order through ChannelStreamReader, which checks every read.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "format/bit_stream.h"
#include "format/frame_codec.h"
#include "motiondb/status.h"

namespace motiondb::format {

// Persisted in the descriptors stream: DO NOT CHANGE THESE VALUES.
enum class ChannelMode : uint8_t {
  kConstant = 0,  // every value has the same bits: stored once
  kDecimal = 1,   // k * 10^-d, k predicted (format/decimal_model.h)
  kRaw = 2,       // float bits, XOR with the previous value, split in byte planes
};

// The length byte that marks an escaped value (its bits are in `escapes`);
// real lengths are 0..64.
inline constexpr uint8_t kEscapeSymbol = 0xFF;
inline constexpr uint8_t kMaxResidualBits = 64;

struct ChannelStreams {
  std::string descriptors;
  std::string exponents;
  std::string lengths;
  std::string bits;
  std::string raw;
  std::string escapes;
};

// The same streams as read back from a chunk (views into its payload).
struct ChannelStreamViews {
  std::string_view descriptors;
  std::string_view exponents;
  std::string_view lengths;
  std::string_view bits;
  std::string_view raw;
  std::string_view escapes;
};

// How many channels the descriptors declare of the two modes that own
// per-frame data: the exponents and lengths streams hold decimal * frames
// bytes each, the raw stream raw * frames * 4.
struct DescriptorCounts {
  uint64_t decimal = 0;
  uint64_t raw = 0;
};

// Chooses the cheapest mode for one channel's values (column[f] = frame f) and
// appends its data to *streams. Counts what it chose into *stats.
void EncodeChannel(std::span<const float> column, ChannelStreams* streams,
                   FrameChunkStats* stats);

// Reads channels back, in the order they were encoded. Every method returns
// Corruption when a stream ends early or holds an impossible value.
class ChannelStreamReader {
 public:
  // Checks that the streams have the sizes their descriptors imply (exactly
  // `channel_count` descriptors; exponents, lengths and raw of their exact
  // sizes; bits and escapes are checked as they are read and by Finish).
  static Status Open(const ChannelStreamViews& streams, uint32_t frame_count,
                     uint32_t channel_count, ChannelStreamReader* reader);

  // Decodes the next channel into frames[channel + f * stride] for every frame
  // f. Indexes rather than offsets a pointer: with no frames `frames` may be
  // empty (a null data()), where even forming data() + channel is undefined.
  Status DecodeChannel(std::span<float> frames, size_t channel, size_t stride);

  // Corruption unless every stream has been read to its end.
  Status Finish() const;

 private:
  Status DecodeDecimal(int order, std::span<float> frames, size_t channel, size_t stride);
  Status DecodeRaw(std::span<float> frames, size_t channel, size_t stride);

  uint32_t frame_count_ = 0;
  std::string_view descriptors_;
  std::string_view exponents_;
  std::string_view lengths_;
  std::string_view bits_;
  std::string_view raw_;
  std::string_view escapes_;
};

// Splits the descriptors stream off the front of a payload: the exact bytes
// `channel_count` descriptors occupy, or Corruption. Counts their modes.
Status SplitDescriptors(std::string_view payload, uint32_t channel_count,
                        std::string_view* descriptors, std::string_view* rest,
                        DescriptorCounts* counts);

}  // namespace motiondb::format
