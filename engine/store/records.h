// Stored records <-> C++ values. Each Encode* returns the sealed LMDB value
// (format/record.h envelope around a FlatBuffer of fbs/records.fbs); each
// Decode* checks the envelope, verifies the FlatBuffer and the record's own
// invariants, and returns Corruption naming the record on any failure.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "format/record.h"
#include "motiondb/motion.h"
#include "motiondb/options.h"
#include "motiondb/status.h"
#include "motiondb/transaction.h"

namespace motiondb::store {

// The format version this build writes and reads (FORMAT.md).
inline constexpr uint32_t kFormatVersion = 1;
inline constexpr std::string_view kMagic = "motiondb";

struct Meta {
  uint32_t format_version = kFormatVersion;
  std::string library_version;
  int64_t created_unix_ms = 0;
  uint64_t next_sequence_id = 1;
  uint64_t next_skeleton_id = 1;
  uint32_t chunk_frames = 0;
  Tags params;
};

// body::kLandmarkCount (the store does not depend on the body stage).
inline constexpr size_t kStoredLandmarkCount = 21;

struct SequenceRow {
  SequenceInfo info;
  uint32_t chunk_frames = 0;
  uint32_t chunk_count = 0;
  // The body landmarks the capture was mapped with at ingest (a mapping file
  // may have chosen them), so an index build analyses it the same way.
  std::vector<int32_t> landmarks;
};

struct FrameChunk {
  uint64_t sequence_id = 0;
  uint32_t chunk_index = 0;
  uint32_t first_frame = 0;
  uint32_t frame_count = 0;
  uint32_t channel_count = 0;
  std::string_view data;  // codec bytes; views the decoded record's buffer
};

std::string EncodeMeta(const Meta& meta);
Status DecodeMeta(std::string_view value, Meta* out);

// The skeleton's content hash covers every field that FK or export reads.
uint64_t SkeletonHash(const Skeleton& skeleton);
std::string EncodeSkeleton(uint64_t id, const Skeleton& skeleton, std::string_view key);
Status DecodeSkeleton(std::string_view key, std::string_view value, uint64_t* id, Skeleton* out);

std::string EncodeSequence(const SequenceRow& row, std::string_view key);
Status DecodeSequence(std::string_view key, std::string_view value, SequenceRow* out);

std::string EncodeFrameChunk(const FrameChunk& chunk, std::string_view key);
// `scratch` keeps the aligned payload that out->data views.
Status DecodeFrameChunk(std::string_view key, std::string_view value, std::string* scratch,
                        FrameChunk* out);

// names/, hashes/, skeleton_hashes/: an id.
std::string EncodeIdRef(format::RecordType type, uint64_t id, std::string_view key);
Status DecodeIdRef(format::RecordType type, std::string_view key, std::string_view value,
                   uint64_t* id);

}  // namespace motiondb::store
