// Snapshot: a read transaction — a consistent view of the database at the moment
// it was taken, unaffected by writes that commit after it. Reading through one
// never blocks writers or other readers (LMDB MVCC).
//
// RAII: the transaction ends when the Snapshot is destroyed. Keep snapshots
// short-lived: while one is open, the pages it sees cannot be reused, and a
// writer of this process that needs to enlarge the map waits for it.
//
// Ownership: Database::BeginSnapshot hands the caller a unique_ptr; the
// Snapshot must be destroyed before the Database it reads.
//
// Thread safety: a Snapshot may be used by one thread at a time (it may move
// between threads). Take one snapshot per thread for parallel reads.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "motiondb/motion.h"
#include "motiondb/options.h"
#include "motiondb/query.h"
#include "motiondb/status.h"

namespace motiondb {

// What the database knows about one stored sequence.
struct SequenceInfo {
  uint64_t id = 0;
  std::string name;
  uint32_t frame_count = 0;
  double frame_time = 0;   // seconds per frame, as ingested
  uint64_t skeleton_id = 0;
  uint32_t joint_count = 0;
  uint32_t channel_count = 0;
  SourceFormat source = SourceFormat::kBvh;
  Tags tags;
  uint64_t content_hash = 0;
  uint64_t stored_bytes = 0;  // bytes of its compressed frame records
  std::string source_path;
  int64_t ingested_unix_ms = 0;

  double fps() const { return frame_time > 0 ? 1.0 / frame_time : 0; }
  // The value of tag `key`, or "" when absent.
  std::string_view tag(std::string_view key) const;
};

class Database;
namespace internal { struct Access; }  // engine code's way in (engine/db/database_impl.h)

class Snapshot {
 public:
  ~Snapshot();
  Snapshot(const Snapshot&) = delete;
  Snapshot& operator=(const Snapshot&) = delete;

  // The database this snapshot reads (it must outlive the snapshot).
  const Database& database() const;

  // Every sequence, in id order.
  Status List(std::vector<SequenceInfo>* out) const;
  // A sequence by decimal id or by name. NotFound when neither matches.
  Status Find(std::string_view id_or_name, SequenceInfo* out) const;
  // The motion of sequence `id`, frames [begin, end): begin < end <= its
  // frame_count, end = UINT32_MAX to its end; (0, UINT32_MAX) is every frame
  // and (0, 0) none (the skeleton alone), also of a sequence without frames.
  // Any other range is InvalidArgument naming it and the sequence's frames
  // (a range past the end is not clamped).
  Status ReadMotion(uint64_t id, uint32_t begin, uint32_t end, Motion* out) const;

  // Database::Query and QueryStored, against this snapshot: what it sees is
  // what they rank, whatever has been written since. The database's caches
  // are shared: a query on the newest snapshot reuses them.
  Status Query(const Motion& example, const QueryOptions& options, std::vector<QueryHit>* hits,
               QueryStats* stats = nullptr) const;
  Status QueryStored(uint64_t id, uint32_t begin, uint32_t end, const QueryOptions& options,
                     std::vector<QueryHit>* hits, QueryStats* stats = nullptr) const;

 private:
  friend class Database;
  friend struct internal::Access;
  struct Impl;  // the read transaction, defined inside the engine
  explicit Snapshot(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace motiondb
