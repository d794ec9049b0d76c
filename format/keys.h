// LMDB key encoding (format/FORMAT.md, "Keys"). Integers in keys are big-endian
// so LMDB's byte-wise key order is numeric order: a cursor walks sequences by
// id and a sequence's chunks in frame order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace motiondb::format {

inline void PutBigEndian64(std::string* out, uint64_t v) {
  for (int shift = 56; shift >= 0; shift -= 8) out->push_back(static_cast<char>((v >> shift) & 0xff));
}
inline void PutBigEndian32(std::string* out, uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out->push_back(static_cast<char>((v >> shift) & 0xff));
}
inline uint64_t GetBigEndian(std::string_view bytes, size_t pos, size_t width) {
  uint64_t v = 0;
  for (size_t i = 0; i < width; ++i) v = (v << 8) | static_cast<uint8_t>(bytes[pos + i]);
  return v;
}

// Lowercase hex of the first `max_bytes` bytes, "..." appended when cut (for
// naming keys in messages and dumps).
inline std::string HexBytes(std::string_view bytes, size_t max_bytes = SIZE_MAX) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  for (size_t i = 0; i < bytes.size() && i < max_bytes; ++i) {
    out.push_back(kHex[static_cast<uint8_t>(bytes[i]) >> 4]);
    out.push_back(kHex[static_cast<uint8_t>(bytes[i]) & 15]);
  }
  if (bytes.size() > max_bytes) out += "...";
  return out;
}

// sequences/, skeletons/, hashes/: one 8-byte id or hash.
inline std::string IdKey(uint64_t id) {
  std::string k;
  PutBigEndian64(&k, id);
  return k;
}
inline std::optional<uint64_t> ParseIdKey(std::string_view key) {
  if (key.size() != 8) return std::nullopt;
  return GetBigEndian(key, 0, 8);
}

// frames/: sequence id then chunk index.
inline std::string ChunkKey(uint64_t sequence_id, uint32_t chunk) {
  std::string k = IdKey(sequence_id);
  PutBigEndian32(&k, chunk);
  return k;
}
struct ChunkKeyParts {
  uint64_t sequence_id;
  uint32_t chunk;
};
inline std::optional<ChunkKeyParts> ParseChunkKey(std::string_view key) {
  if (key.size() != 12) return std::nullopt;
  return ChunkKeyParts{GetBigEndian(key, 0, 8), static_cast<uint32_t>(GetBigEndian(key, 8, 4))};
}

// The keys of meta/: the database record, the index record, the slot of the
// index tables the index is in, and the claim of a build writing the other
// slot (FORMAT.md, "Index slots").
inline constexpr std::string_view kMetaKey = "db";
inline constexpr std::string_view kIndexMetaKey = "index";
inline constexpr std::string_view kIndexSlotKey = "index_slot";
inline constexpr std::string_view kIndexBuildKey = "index_build";

// patterns/ and postings/: node (1 byte) then pattern id.
inline std::string PatternKey(uint8_t node, uint32_t pattern) {
  std::string k(1, static_cast<char>(node));
  PutBigEndian32(&k, pattern);
  return k;
}
struct PatternKeyParts {
  uint8_t node;
  uint32_t pattern;
};
inline std::optional<PatternKeyParts> ParsePatternKey(std::string_view key) {
  if (key.size() != 5) return std::nullopt;
  return PatternKeyParts{static_cast<uint8_t>(key[0]), static_cast<uint32_t>(GetBigEndian(key, 1, 4))};
}

// postings/: a chunk of one pattern's posting, keyed by the pattern's key then
// the chunk's first sequence id, so a pattern's chunks are contiguous and in
// sequence order.
inline std::string PostingChunkKey(uint8_t node, uint32_t pattern, uint64_t first_sequence) {
  std::string k = PatternKey(node, pattern);
  PutBigEndian64(&k, first_sequence);
  return k;
}
struct PostingChunkKeyParts {
  uint8_t node;
  uint32_t pattern;
  uint64_t first_sequence;
};
inline std::optional<PostingChunkKeyParts> ParsePostingChunkKey(std::string_view key) {
  if (key.size() != 13) return std::nullopt;
  return PostingChunkKeyParts{static_cast<uint8_t>(key[0]), static_cast<uint32_t>(GetBigEndian(key, 1, 4)),
                              GetBigEndian(key, 5, 8)};
}

// pattern_lists/: sequence id then node (1 byte).
inline std::string PatternListKey(uint64_t sequence_id, uint8_t node) {
  std::string k = IdKey(sequence_id);
  k.push_back(static_cast<char>(node));
  return k;
}

}  // namespace motiondb::format
