// What every query reads of every indexed sequence, kept in memory: its id,
// its signature's summary (features/signature.h: what the cheap terms of the
// distance compare, ~1 KB), its signature's shape (what the alignment
// compares, 7.5 KB as floats), its length and its tags (for `where`
// filters); and, made on the first query of each node, the table of every
// row's global terms for that node (motion_distance.h, GlobalTerms; 0.5 KB
// per row for the whole body), which the bound stage reads in one pass.
// About 9 KB per sequence in all: 90 MB at 10,000 captures.
//
// A HotIndex is the state of one LMDB snapshot, named by its transaction id
// (mdb_txn_id: the last write committed before the snapshot), and never
// changes once made: queries and threads share one through a shared_ptr.
// HotIndexCache keeps the newest and moves it forward when a query runs on a
// later snapshot (another process or thread ingested or removed): sequences
// added since are read and appended; a removal or a new index generation
// reloads it whole. A query on an older snapshot than the cache's gets a
// HotIndex of its own, read from that snapshot, so every query sees exactly
// its snapshot.
//
// The rows are the sequences with a signature record (`signatures`): every
// indexed sequence of at least one coarse frame.
//
// Errors: those of reading the index's records (Corruption, I/O).
//
// Thread safety: HotIndex is immutable but for the node tables, which it
// makes under a lock; any number of threads may share one. HotIndexCache::Get
// may be called from any number of threads.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "engine/core/huge_pages.h"
#include "engine/features/signature.h"
#include "engine/store/lmdb_env.h"
#include "motiondb/options.h"
#include "motiondb/status.h"

namespace motiondb::query {

class HotIndex {
 public:
  struct Row {
    uint64_t id = 0;
    uint32_t source_frames = 0;  // the capture's frames
    features::SignatureSummary summary;
    Tags tags;
  };

  HotIndex() = default;
  // A copy of the rows (the node tables are made again on use).
  HotIndex(const HotIndex& other);
  HotIndex& operator=(const HotIndex&) = delete;

  // Reads every indexed sequence of `txn`'s snapshot.
  static Status Load(const store::Txn& txn, uint64_t generation, std::shared_ptr<const HotIndex>* out);
  // This index moved forward to `txn`'s later snapshot (see above).
  Status Advance(const store::Txn& txn, uint64_t generation, std::shared_ptr<const HotIndex>* out) const;

  uint64_t txn_id() const { return txn_id_; }
  uint64_t generation() const { return generation_; }
  size_t size() const { return rows_.size(); }
  const Row& row(size_t i) const { return rows_[i]; }
  // Row i's signature shape: kSignatureFrames x kSignatureDims floats, row-major.
  const float* shape(size_t i) const { return shapes_.data() + i * kShapeValues; }
  // Every row's GlobalTerms for `node`, row after row (GlobalTermsWidth(node)
  // values each), made on the first call for the node.
  std::span<const float> GlobalTable(Node node) const;
  // The row of sequence `id`, or -1 when it is not indexed.
  int64_t RowOf(uint64_t id) const;

  // The transaction id of `txn`'s snapshot.
  static uint64_t SnapshotId(const store::Txn& txn);

 private:
  static constexpr size_t kShapeValues = size_t{features::kSignatureFrames} * features::kSignatureDims;
  // Adds sequence `id`, whose signature record `value` is stored under `key`.
  Status Append(const store::Txn& txn, uint64_t id, std::string_view key, std::string_view value);
  uint64_t txn_id_ = 0;
  uint64_t generation_ = 0;
  // The large arrays in huge pages (core/huge_pages.h): a process's first
  // query fills them, and page faults were most of its time.
  template <typename T>
  using HugeVector = std::vector<T, HugePageAllocator<T>>;
  HugeVector<Row> rows_;                  // in id order
  HugeVector<float> shapes_;              // rows_.size() x kShapeValues
  std::unordered_map<uint64_t, size_t> row_of_;
  mutable std::mutex tables_mutex_;
  mutable std::array<std::unique_ptr<const HugeVector<float>>, kNodeCount> tables_;
};

class HotIndexCache {
 public:
  // The HotIndex of `txn`'s snapshot for index generation `generation`.
  Status Get(const store::Txn& txn, uint64_t generation, std::shared_ptr<const HotIndex>* out);

 private:
  std::mutex mutex_;
  std::shared_ptr<const HotIndex> current_;
};

}  // namespace motiondb::query
