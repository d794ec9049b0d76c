// Running a query inside a read transaction: the index stage (the example's
// pattern strings, candidates from the postings), the bound stage (the cheap
// terms of the distance from the in-memory summaries), the exact stage (the
// whole distance, visited by increasing bound until no bound can beat the
// best k) and the index's own scores of the hits. README.md defines each.
// The public entry points are Database::Query / QueryStored and Snapshot's.
#pragma once

#include <array>
#include <memory>
#include <mutex>
#include <vector>

#include "engine/index/index_store.h"
#include "engine/query/hot_index.h"
#include "engine/query/soft_alignment.h"
#include "engine/store/lmdb_env.h"
#include "motiondb/motion.h"
#include "motiondb/query.h"
#include "motiondb/status.h"

namespace motiondb::query {

// What to match: a motion (a file), or frames [begin, end) of a stored sequence
// (end = UINT32_MAX: to its end).
struct QueryExample {
  const Motion* motion = nullptr;
  uint64_t sequence_id = 0;
  uint32_t begin = 0, end = UINT32_MAX;
};

// Each node's Neighbourhoods of the library `libraries` holds now: made again
// when the library is another (a new index generation).
class NeighbourhoodCache {
 public:
  Status Get(const store::Txn& txn, index::LibraryCache& libraries, Node node, const index::IndexMeta& meta,
             std::shared_ptr<const Neighbourhoods>* out);

 private:
  std::mutex mutex_;
  std::array<std::shared_ptr<const Neighbourhoods>, kNodeCount> of_;
};

// The caches a database keeps for its queries.
struct QueryCaches {
  index::IndexMetaCache meta;
  index::LibraryCache libraries;
  NeighbourhoodCache neighbourhoods;
  HotIndexCache hot;
};

// InvalidArgument for a frame range that is empty or runs past the stored
// sequence; NotFound without an index; NotSupported for an index this
// motiondb must rebuild first.
Status RunQuery(const store::Txn& txn, QueryCaches& caches, const QueryExample& example,
                const QueryOptions& options, std::vector<QueryHit>* hits, QueryStats* stats);

// Reads into `caches` what queries of `txn`'s snapshot keep in memory and
// would otherwise read as they go: every indexed sequence's summary and
// signature shape. NotFound without an index; NotSupported for an index to
// rebuild first.
Status PreloadQueries(const store::Txn& txn, QueryCaches& caches);

}  // namespace motiondb::query
