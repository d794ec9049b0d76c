// Variable-length integers (LEB128, as in protobuf and leveldb's coding.h) and
// the zigzag map that makes small negative numbers short too.
//
// PutVarint* append to a std::string. GetVarint* read from the front of a
// string_view and advance it; they return false (leaving *in unspecified) when
// the input ends inside a varint or the encoding is longer than the type allows,
// so a decoder can turn bad bytes into Status::Corruption instead of reading
// past the end. Header-only: every function is a few lines on a hot path.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace motiondb::format {

// The longest varint of a 64-bit value: ceil(64 / 7) bytes.
inline constexpr size_t kMaxVarint64Bytes = 10;

inline void PutVarint64(std::string* out, uint64_t v) {
  while (v >= 0x80) {
    out->push_back(static_cast<char>(static_cast<uint8_t>(v) | 0x80));
    v >>= 7;
  }
  out->push_back(static_cast<char>(v));
}

inline size_t VarintLength(uint64_t v) {
  size_t n = 1;
  while (v >= 0x80) {
    v >>= 7;
    ++n;
  }
  return n;
}

inline bool GetVarint64(std::string_view* in, uint64_t* v) {
  uint64_t result = 0;
  for (size_t i = 0; i < kMaxVarint64Bytes && i < in->size(); ++i) {
    const uint64_t byte = static_cast<uint8_t>((*in)[i]);
    // The 10th byte may only carry the top bit of a 64-bit value.
    if (i == kMaxVarint64Bytes - 1 && byte > 1) return false;
    result |= (byte & 0x7F) << (7 * i);
    if (byte < 0x80) {
      in->remove_prefix(i + 1);
      *v = result;
      return true;
    }
  }
  return false;
}

inline bool GetVarint32(std::string_view* in, uint32_t* v) {
  uint64_t wide = 0;
  if (!GetVarint64(in, &wide) || wide > UINT32_MAX) return false;
  *v = static_cast<uint32_t>(wide);
  return true;
}

// Zigzag: 0, -1, 1, -2, 2 ... -> 0, 1, 2, 3, 4 ... (two's complement, so every
// int64 maps to a distinct uint64 and back).
inline uint64_t ZigZagEncode(int64_t v) {
  return (static_cast<uint64_t>(v) << 1) ^ static_cast<uint64_t>(v >> 63);
}
inline int64_t ZigZagDecode(uint64_t u) {
  return static_cast<int64_t>((u >> 1) ^ (~(u & 1) + 1));
}

// Little-endian fixed 32-bit words (float bits in escapes and constants).
inline void PutFixed32(std::string* out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>(v >> (8 * i)));
}
inline bool GetFixed32(std::string_view* in, uint32_t* v) {
  if (in->size() < 4) return false;
  uint32_t result = 0;
  for (int i = 0; i < 4; ++i) result |= uint32_t{static_cast<uint8_t>((*in)[i])} << (8 * i);
  in->remove_prefix(4);
  *v = result;
  return true;
}

}  // namespace motiondb::format
