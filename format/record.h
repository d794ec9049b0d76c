// The record envelope: every value motiondb stores in LMDB is
//
//   value := type:u8 version:u8 payload:bytes checksum:u64le
//
// where payload is a FlatBuffer of the record's table (fbs/records.fbs) and
// checksum = XXH3-64(key || type || version || payload, seed = type). Because the
// key is covered, a record copied under another key fails verification too.
// See format/FORMAT.md, "Record envelope".
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "motiondb/status.h"

namespace motiondb::format {

// Record types. Persisted: DO NOT CHANGE THESE VALUES.
enum class RecordType : uint8_t {
  kMeta = 1,
  kSkeleton = 2,
  kSequence = 3,
  kFrameChunk = 4,
  kNameRef = 5,
  kHashRef = 6,
  kSkeletonHashRef = 7,
  // 8.. reserved for the index (segments, patterns, pattern lists, postings).
  kSegments = 8,
  kPattern = 9,
  kPatternList = 10,
  kPosting = 11,
  kIndexMeta = 12,
  kSignature = 13,
  kSummaryBlock = 14,
  kIndexSlot = 15,   // meta/index_slot: an IdRecord holding the slot
  kIndexBuild = 16,  // meta/index_build: an IdRecord holding the build's claim
};

// Current version of each record's payload layout (all 1 in format version 1).
inline constexpr uint8_t kRecordVersion = 1;
inline constexpr size_t kEnvelopeOverhead = 2 + 8;

std::string_view RecordTypeName(RecordType type);

// Wraps `payload` for storage under `key`.
std::string SealRecord(RecordType type, std::string_view key, std::string_view payload);

// Checks the envelope of `value` stored under `key`: size, type, version and
// checksum. On success *payload views the payload inside `value`.
// Returns Corruption naming the record on any mismatch.
Status OpenRecord(RecordType expected, std::string_view key, std::string_view value,
                  std::string_view* payload);

}  // namespace motiondb::format
