// The input layout of fuzz/record_fuzz.cc, shared with the seed generator
// (fuzz/make_seeds.cc) so that seeds are records the target can actually open.
//
//   input := selector:u8 rest:bytes
//
// selector & 0x0f picks the decoder (RecordCase below; 14-15 wrap to meta):
// the store's records and the index's (engine/index/index_records.h).
// selector & 0x10 set: `rest` is a FlatBuffer payload, and the target seals it
// in a valid envelope (type, version, XXH3 checksum) under the case's fixed
// key before decoding. Without it `rest` is the whole stored value, checksum
// included. Sealing matters because a random mutation almost never keeps the
// checksum valid, so without it the fuzzer would only ever test the checksum
// comparison and never the FlatBuffer verifier or a record's own invariants.
//
// Every record is checked under one fixed key per case: the checksum covers the
// key, so a seed encoded under another key would never open.
#pragma once

#include <cstdint>
#include <string>

#include "format/keys.h"
#include "format/record.h"

namespace motiondb::fuzz {

enum class RecordCase : uint8_t {
  kMeta = 0,
  kSkeleton = 1,
  kSequence = 2,
  kFrameChunk = 3,
  kNameRef = 4,
  kHashRef = 5,
  kSkeletonHashRef = 6,
  kIndexMeta = 7,
  kSequenceIndex = 8,
  kPattern = 9,
  kPatternList = 10,
  kPosting = 11,
  kSignature = 12,
  kSummaryBlock = 13,
};
inline constexpr int kRecordCaseCount = 14;
inline constexpr uint8_t kSealFlag = 0x10;

inline RecordCase CaseOf(uint8_t selector) {
  const int c = selector & 0x0f;
  return static_cast<RecordCase>(c < kRecordCaseCount ? c : 0);
}

// The sequence every fuzzed frame chunk claims to belong to: 100 frames in
// chunks of 64, so the fixed key names chunk 1, the last and partial one
// (frames 64..99) — the case where off-by-one errors in chunk bounds live.
inline constexpr uint64_t kSequenceId = 1;
inline constexpr uint32_t kSequenceFrames = 100;
inline constexpr uint32_t kChunkFrames = 64;
inline constexpr uint32_t kChunkIndex = 1;
inline constexpr uint32_t kChunkFirstFrame = kChunkIndex * kChunkFrames;
inline constexpr uint32_t kChunkFrameCount = kSequenceFrames - kChunkFirstFrame;
inline constexpr uint64_t kSkeletonId = 1;
inline constexpr uint64_t kContentHash = 0x0123456789abcdefULL;
// The index records' keys: node 3 (trunk; any node will do), pattern 5, and
// the posting chunk that starts at kSequenceId.
inline constexpr uint8_t kNode = 3;
inline constexpr uint32_t kPatternId = 5;

inline format::RecordType TypeOf(RecordCase c) {
  switch (c) {
    case RecordCase::kMeta: return format::RecordType::kMeta;
    case RecordCase::kSkeleton: return format::RecordType::kSkeleton;
    case RecordCase::kSequence: return format::RecordType::kSequence;
    case RecordCase::kFrameChunk: return format::RecordType::kFrameChunk;
    case RecordCase::kNameRef: return format::RecordType::kNameRef;
    case RecordCase::kHashRef: return format::RecordType::kHashRef;
    case RecordCase::kSkeletonHashRef: return format::RecordType::kSkeletonHashRef;
    case RecordCase::kIndexMeta: return format::RecordType::kIndexMeta;
    case RecordCase::kSequenceIndex: return format::RecordType::kSegments;
    case RecordCase::kPattern: return format::RecordType::kPattern;
    case RecordCase::kPatternList: return format::RecordType::kPatternList;
    case RecordCase::kPosting: return format::RecordType::kPosting;
    case RecordCase::kSignature: return format::RecordType::kSignature;
    case RecordCase::kSummaryBlock: return format::RecordType::kSummaryBlock;
  }
  return format::RecordType::kMeta;
}

inline std::string KeyOf(RecordCase c) {
  switch (c) {
    case RecordCase::kMeta: return std::string(format::kMetaKey);
    case RecordCase::kSkeleton: return format::IdKey(kSkeletonId);
    case RecordCase::kSequence: return format::IdKey(kSequenceId);
    case RecordCase::kFrameChunk: return format::ChunkKey(kSequenceId, kChunkIndex);
    case RecordCase::kNameRef: return "walk_01.bvh";
    case RecordCase::kHashRef: return format::IdKey(kContentHash);
    case RecordCase::kSkeletonHashRef: return format::IdKey(kContentHash);
    case RecordCase::kIndexMeta: return std::string(format::kIndexMetaKey);
    case RecordCase::kSequenceIndex: return format::IdKey(kSequenceId);
    case RecordCase::kPattern: return format::PatternKey(kNode, kPatternId);
    case RecordCase::kPatternList: return format::PatternListKey(kSequenceId, kNode);
    case RecordCase::kPosting: return format::PostingChunkKey(kNode, kPatternId, kSequenceId);
    case RecordCase::kSignature: return format::IdKey(kSequenceId);
    case RecordCase::kSummaryBlock: return format::IdKey(0);  // the block of kSequenceId, whatever its size
  }
  return std::string();
}

}  // namespace motiondb::fuzz
