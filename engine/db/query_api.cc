// Database::Query / QueryStored and Snapshot's: a query in one read
// transaction, the database's own or the caller's.
#include <cmath>
#include <string>

#include "engine/db/database_impl.h"
#include "engine/query/query_engine.h"
#include "motiondb/database.h"

namespace motiondb {

namespace {

Status CheckOptions(const QueryOptions& options) {
  if (options.top_k == 0) return Status::InvalidArgument("top_k must be at least 1");
  MOTIONDB_RETURN_IF_ERROR(CheckNode(options.node));
  if (!(options.alpha >= 0 && options.alpha <= 1)) return Status::InvalidArgument("alpha must be in [0, 1]");
  return Status::OK();
}

Status Run(const store::Txn& txn, Database::Impl& impl, const query::QueryExample& ex, const QueryOptions& options,
           std::vector<QueryHit>* hits, QueryStats* stats) {
  MOTIONDB_RETURN_IF_ERROR(CheckOptions(options));
  if (!ex.motion && ex.begin >= ex.end) return Status::InvalidArgument("empty frame range");
  QueryStats local;
  return query::RunQuery(txn, impl.query_caches, ex, options, hits, stats ? stats : &local);
}

query::QueryExample MotionExample(const Motion& m) {
  query::QueryExample ex;
  ex.motion = &m;
  return ex;
}

query::QueryExample StoredExample(uint64_t id, uint32_t begin, uint32_t end) {
  query::QueryExample ex;
  ex.sequence_id = id;
  ex.begin = begin;
  ex.end = end;
  return ex;
}

// In a read transaction of the database's own.
Status RunInOwnSnapshot(Database::Impl& impl, const query::QueryExample& ex, const QueryOptions& options,
                        std::vector<QueryHit>* hits, QueryStats* stats) {
  std::unique_ptr<store::ReadTxn> txn;
  MOTIONDB_RETURN_IF_ERROR(impl.env->BeginRead(&txn));
  return Run(*txn, impl, ex, options, hits, stats);
}

}  // namespace

Status Database::Query(const Motion& example, const QueryOptions& options, std::vector<QueryHit>* hits,
                       QueryStats* stats) const {
  return impl_->Call([&] { return RunInOwnSnapshot(*impl_, MotionExample(example), options, hits, stats); });
}

Status Database::QueryStored(uint64_t id, uint32_t begin, uint32_t end, const QueryOptions& options,
                             std::vector<QueryHit>* hits, QueryStats* stats) const {
  return impl_->Call([&] { return RunInOwnSnapshot(*impl_, StoredExample(id, begin, end), options, hits, stats); });
}

Status Database::Preload() const {
  return impl_->Call([&] {
    std::unique_ptr<store::ReadTxn> txn;
    MOTIONDB_RETURN_IF_ERROR(impl_->env->BeginRead(&txn));
    return query::PreloadQueries(*txn, impl_->query_caches);
  });
}

Status Snapshot::Query(const Motion& example, const QueryOptions& options, std::vector<QueryHit>* hits,
                       QueryStats* stats) const {
  Database::Impl& impl = internal::Access::Of(database());
  return impl.Call([&] { return Run(SnapshotTxn(*this), impl, MotionExample(example), options, hits, stats); });
}

Status Snapshot::QueryStored(uint64_t id, uint32_t begin, uint32_t end, const QueryOptions& options,
                             std::vector<QueryHit>* hits, QueryStats* stats) const {
  Database::Impl& impl = internal::Access::Of(database());
  return impl.Call(
      [&] { return Run(SnapshotTxn(*this), impl, StoredExample(id, begin, end), options, hits, stats); });
}

}  // namespace motiondb
