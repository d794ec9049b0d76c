// What queries read of every indexed sequence, kept in memory: its id, its
// length, and its signature's summary (features/signature.h: what the cheap
// terms of the distance compare, ~1 KB), read from the summary blocks
// (index_records.h: 64 sequences to a record, so that loading them touches a
// few contiguous values, not a page per sequence); and, each on first use,
// the table of every row's global terms for a node (motion_distance.h,
// GlobalTerms; 0.5 KB per row for the whole body), which the bound stage reads
// in one pass, a row's signature shape (what the alignment compares, 7.5 KB as
// floats), read for the candidates the bounds let through, and every row's
// tags (for `where` filters). About 1.5 KB per sequence up front: 15 MB at
// 10,000 captures, plus 7.5 KB per sequence an alignment has reached.
//
// A HotIndex is the state of one LMDB snapshot, named by its transaction id
// (mdb_txn_id: the last write committed before the snapshot), and its rows
// never change once made: queries and threads share one through a
// shared_ptr. What it reads on first use (tables, shapes, tags) it reads from
// the snapshot of the query that asks, which holds the same records for its
// rows: a sequence's index records change only with a new index generation,
// which makes a new HotIndex. HotIndexCache keeps the newest and moves it
// forward when a query runs on a later snapshot (another process or thread
// ingested or removed): sequences added since are read and appended; a
// removal or a new index generation reloads it whole. A query on an older
// snapshot than the cache's gets a HotIndex of its own, read from that
// snapshot, so every query sees exactly its snapshot. From a Database
// handle's second query on, HotIndexCache reads the shapes no query has read
// yet on a thread of its own, in read transactions of its own of the same
// index generation (a sequence's shape is the same in every snapshot of one
// generation that holds it).
//
// The rows are the indexed sequences (one summary row each, one signature
// record each: a query refuses an index where the counts differ).
//
// Errors: those of reading the index's records (Corruption, I/O).
//
// Thread safety: any number of threads may share a HotIndex (what it makes
// on first use it makes under a lock). HotIndexCache::Get may be called from
// any number of threads.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "engine/core/huge_pages.h"
#include "engine/features/signature.h"
#include "engine/index/index_records.h"
#include "engine/store/lmdb_env.h"
#include "motiondb/options.h"
#include "motiondb/status.h"

namespace motiondb::query {

class HotIndex {
 public:
  // A sequence's id, frame count and summary, as its summary block holds it.
  using Row = index::SummaryRow;

  HotIndex() = default;
  ~HotIndex();
  HotIndex(const HotIndex&) = delete;
  HotIndex& operator=(const HotIndex&) = delete;

  // Reads every indexed sequence of `txn`'s snapshot.
  static Status Load(const store::Txn& txn, uint64_t generation, std::shared_ptr<const HotIndex>* out);
  // This index moved forward to `txn`'s later snapshot (see above).
  Status Advance(const store::Txn& txn, uint64_t generation, std::shared_ptr<const HotIndex>* out) const;

  uint64_t txn_id() const { return txn_id_; }
  uint64_t generation() const { return generation_; }
  size_t size() const { return rows_.size(); }
  const Row& row(size_t i) const { return rows_[i]; }
  // Row i's sequence id and coarse frames (row(i)'s), from arrays of their
  // own: the passes over every row read these, and a Row is ~1 KB.
  uint64_t sequence_id(size_t i) const { return ids_[i]; }
  uint32_t frames(size_t i) const { return frames_[i]; }
  // Row i's signature shape: kSignatureFrames x kSignatureDims floats,
  // row-major, read through `txn` on first use (see above).
  Status Shape(const store::Txn& txn, size_t i, const float** out) const;
  // Counts a query of this index (and of the one it advanced from): true
  // once, for the first query after one has run, from which reading every
  // shape not read yet pays (HotIndexCache::BeginQuery). A process that asks
  // one query (the CLI) reads only the shapes it aligns; one that asks many
  // (a server, a notebook, a benchmark) would otherwise read a few hundred
  // more with each of its next queries, which doubled their median at
  // 10,000 captures (docs/experiments.md).
  bool CountQuery() const;
  // Reads up to `limit` shapes not read yet, in row order from where the last
  // call stopped; *done once every shape is read.
  Status ReadShapes(const store::Txn& txn, size_t limit, bool* done) const;
  // Every row's tags, row by row, read through `txn` on first use.
  Status RowTags(const store::Txn& txn, std::span<const Tags>* out) const;
  // Every row's GlobalTerms for `node`, row after row (GlobalTermsWidth(node)
  // values each), made on the first call for the node.
  std::span<const float> GlobalTable(Node node) const;
  // The same rows' first GlobalKeyWidth(node) values, row after row: what
  // the bound stage reads of every row, in one stream (from GlobalTable it
  // reads a cache line of each 1 KB row, a miss per row at 100,000 rows).
  std::span<const float> GlobalKeys(Node node) const;
  // Every row's AspectParts for `node` (AspectPartsWidth(node) values each;
  // empty for a node of one aspect): with its GlobalTable row, all that
  // PartsBound reads of a candidate.
  std::span<const float> AspectPartsTable(Node node) const;

  // The transaction id of `txn`'s snapshot.
  static uint64_t SnapshotId(const store::Txn& txn);

 private:
  static constexpr size_t kShapeValues = size_t{features::kSignatureFrames} * features::kSignatureDims;
  // Decodes the summary block stored under `key` into rows_, keeping the rows
  // with ids above `after` (rows_ is left as it was on an error).
  Status AppendBlock(std::string_view key, std::string_view value, uint64_t after);
  // Reads row i's shape into the next slot unless it is there; *slot gets
  // its slot + 1. The record is read outside shapes_mutex_, which is held
  // only to claim a slot and copy (a read takes tens of microseconds, and
  // queries and the warm-up must not wait for each other's).
  Status ReadShape(const store::Txn& txn, size_t i, uint32_t* slot) const;
  // Checks the rows against the index's record counts, then makes room for
  // their shapes, keeping those `previous` (whose rows are a prefix of these)
  // has read.
  Status Finish(const store::Txn& txn, const HotIndex* previous);
  uint64_t txn_id_ = 0;
  uint64_t generation_ = 0;
  // The large arrays in huge pages (core/huge_pages.h): a process's first
  // query fills them, and page faults were most of its time.
  template <typename T>
  using HugeVector = std::vector<T, HugePageAllocator<T>>;
  HugeVector<Row> rows_;  // in id order
  std::vector<uint64_t> ids_;     // rows_[i].sequence_id
  std::vector<uint32_t> frames_;  // rows_[i].summary.frames
  mutable std::mutex tables_mutex_;
  mutable std::array<std::unique_ptr<const HugeVector<float>>, kNodeCount> tables_, keys_, parts_;
  // Makes node n's table, keys and aspect parts unless made. REQUIRES: tables_mutex_ held.
  void MakeTables(int n) const;
  // Room for every row's shape (size() x kShapeValues floats, uninitialised),
  // filled in the order they are read, so that a query's few hundred shapes
  // share a huge page or two rather than one each (each zeroed whole on first
  // touch); slot_of_[i] is row i's slot + 1, or 0 until it is read. Filled
  // under shapes_mutex_.
  float* shapes_ = nullptr;
  std::unique_ptr<std::atomic<uint32_t>[]> slot_of_;
  mutable uint32_t next_slot_ = 0;
  mutable std::mutex shapes_mutex_;
  mutable std::atomic<uint64_t> queries_{0};
  mutable std::atomic<bool> warm_started_{false};
  mutable std::mutex unread_mutex_;
  mutable size_t next_unread_ = 0;  // ReadShapes' position, under unread_mutex_
  mutable std::mutex tags_mutex_;
  mutable std::unique_ptr<const std::vector<Tags>> tags_;
};

// Keeps the newest HotIndex, and reads the shapes its queries have not read
// yet on a thread of its own, so that no query waits for them.
class HotIndexCache {
 public:
  HotIndexCache() = default;
  ~HotIndexCache();  // stops the warm-up (within a chunk of shapes) and joins it
  HotIndexCache(const HotIndexCache&) = delete;
  HotIndexCache& operator=(const HotIndexCache&) = delete;

  // The database the warm-up reads from (its own read transactions). Without
  // one, the query that would start the warm-up reads the shapes itself.
  void WarmFrom(store::Env* env) { env_ = env; }
  // The HotIndex of `txn`'s snapshot for index generation `generation`.
  Status Get(const store::Txn& txn, uint64_t generation, std::shared_ptr<const HotIndex>* out);
  // Called by every query with the index it reads (HotIndex::CountQuery).
  Status BeginQuery(const store::Txn& txn, const std::shared_ptr<const HotIndex>& hot);

 private:
  // Reads `hot`'s missing shapes, a chunk at a time, in read transactions of
  // a few chunks each; stops at a request, at any error (the queries read
  // what is missing themselves) or at a snapshot of another index generation.
  void Warm(std::stop_token stop, std::shared_ptr<const HotIndex> hot);

  std::mutex mutex_;
  std::shared_ptr<const HotIndex> current_;
  store::Env* env_ = nullptr;
  std::mutex warm_mutex_;
  std::jthread warmer_;  // under warm_mutex_
};

}  // namespace motiondb::query
