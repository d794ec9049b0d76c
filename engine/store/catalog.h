// Reading the catalog — meta, sequences, skeletons, frames — inside a
// transaction. Every read decodes and verifies the record (records.h).
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "engine/store/lmdb_env.h"
#include "engine/store/records.h"
#include "motiondb/motion.h"
#include "motiondb/status.h"

namespace motiondb::store {

Status LoadMeta(const Txn& txn, Meta* out);
// NotFound when there is no sequence `id`.
Status LoadSequence(const Txn& txn, uint64_t id, SequenceRow* out);
// By decimal id first, then by name.
Status FindSequence(const Txn& txn, std::string_view id_or_name, SequenceRow* out);
Status ListSequences(const Txn& txn, std::vector<SequenceRow>* out);
Status LoadSkeleton(const Txn& txn, uint64_t id, Skeleton* out);
// Frames [begin, end) of `row` (REQUIRES begin <= end <= frame_count), frame-major.
Status ReadFrames(const Txn& txn, const SequenceRow& row, uint32_t begin, uint32_t end,
                  std::vector<float>* out);
// The whole Motion for frames [begin, end).
Status LoadMotion(const Txn& txn, const SequenceRow& row, uint32_t begin, uint32_t end, Motion* out);

// The content hash that detects re-ingested captures: skeleton, frame time and
// every value's bits.
uint64_t ContentHash(const Motion& motion);

}  // namespace motiondb::store
