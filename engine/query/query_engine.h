// Running a query inside a read transaction: the query's 18 pattern strings,
// candidates from the postings, KMP scores, fusion, ranking and optional DTW
// re-ranking. The public entry points are Database::Query / QueryStored.
#pragma once

#include <vector>

#include "engine/index/index_store.h"
#include "engine/store/lmdb_env.h"
#include "motiondb/motion.h"
#include "motiondb/query.h"
#include "motiondb/status.h"

namespace motiondb::query {

// What to match: a motion (a file), or frames [begin, end) of a stored sequence.
struct QueryExample {
  const Motion* motion = nullptr;
  uint64_t sequence_id = 0;
  uint32_t begin = 0, end = UINT32_MAX;
};

Status RunQuery(const store::Txn& txn, index::LibraryCache& libraries, const QueryExample& example,
                const QueryOptions& options, std::vector<QueryHit>* hits, QueryStats* stats);

}  // namespace motiondb::query
