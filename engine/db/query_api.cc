// Database::Query and QueryStored: a query in one read transaction.
#include <string>

#include "engine/db/database_impl.h"
#include "engine/query/query_engine.h"
#include "motiondb/database.h"

namespace motiondb {

namespace {

Status Run(Database::Impl& impl, const query::QueryExample& ex, const QueryOptions& options,
           std::vector<QueryHit>* hits, QueryStats* stats) {
  if (options.top_k == 0) return Status::InvalidArgument("top_k must be at least 1");
  MOTIONDB_RETURN_IF_ERROR(CheckNode(options.node));
  if (!(options.alpha >= 0 && options.alpha <= 1)) return Status::InvalidArgument("alpha must be in [0, 1]");
  std::unique_ptr<store::ReadTxn> txn;
  MOTIONDB_RETURN_IF_ERROR(impl.env->BeginRead(&txn));
  QueryStats local;
  return query::RunQuery(*txn, impl.read_libraries, ex, options, hits, stats ? stats : &local);
}

}  // namespace

Status Database::Query(const Motion& example, const QueryOptions& options, std::vector<QueryHit>* hits,
                       QueryStats* stats) const {
  query::QueryExample ex;
  ex.motion = &example;
  return Run(*impl_, ex, options, hits, stats);
}

Status Database::QueryStored(uint64_t id, uint32_t begin, uint32_t end, const QueryOptions& options,
                             std::vector<QueryHit>* hits, QueryStats* stats) const {
  if (begin >= end) return Status::InvalidArgument("empty frame range");
  query::QueryExample ex;
  ex.sequence_id = id;
  ex.begin = begin;
  ex.end = end;
  return Run(*impl_, ex, options, hits, stats);
}

}  // namespace motiondb
