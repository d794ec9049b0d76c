// Database::BuildIndex, IndexStat, Segments: the index through the public API.
#include "engine/db/database_impl.h"
#include "engine/features/features.h"
#include "engine/index/builder.h"
#include "engine/index/builder_memory.h"
#include "engine/index/index_store.h"
#include "engine/pattern/qt_internal.h"
#include "engine/store/catalog.h"
#include "format/keys.h"
#include "motiondb/database.h"

namespace motiondb {

using store::Table;

namespace {

// The parameters a build with `options` uses: a rebuild keeps those the index
// was built with; a first build takes the defaults.
Status BuildParams(const Database::Impl& impl, const IndexBuildOptions& options, index::IndexParams* out) {
  index::IndexParams params = index::DefaultIndexParams();
  {
    std::unique_ptr<store::ReadTxn> txn;
    MOTIONDB_RETURN_IF_ERROR(impl.env->BeginRead(&txn));
    index::IndexMeta meta;
    bool exists = false;
    MOTIONDB_RETURN_IF_ERROR(store::AsDamage(index::LoadIndexMeta(*txn, &meta, &exists), impl.data_file));
    if (exists) params = meta.params;
  }
  if (options.pattern_angle_degrees != 0) {
    if (!(options.pattern_angle_degrees > 0 && options.pattern_angle_degrees <= 180))
      return Status::InvalidArgument("pattern angle must be in (0, 180] degrees");
    params = index::WithPatternAngle(params, options.pattern_angle_degrees);
  }
  if (options.qt_exact_limit != 0) params.qt_exact_limit = options.qt_exact_limit;
  params.segment.isomap_stride =
      segment::SegmentOptions().isomap_stride;
  params.features_version = features::kFeaturesVersion;  // a build computes every feature anew
  params.layout_version = index::kIndexLayoutVersion;     // and writes every record anew
  *out = params;
  return Status::OK();
}

// The memory estimate of building the sequences stored now with `params`.
Status Estimate(const Database::Impl& impl, const index::IndexParams& params, const IndexBuildOptions& options,
                IndexBuildEstimate* out) {
  std::unique_ptr<store::ReadTxn> txn;
  MOTIONDB_RETURN_IF_ERROR(impl.env->BeginRead(&txn));
  out->limit_bytes = options.memory_limit_bytes != 0 ? options.memory_limit_bytes : index::DefaultMemoryLimitBytes();
  return store::AsDamage(index::EstimateBuildMemory(
                             *txn, params,
                             options.threads != 0 ? static_cast<int>(options.threads)
                                                  : pattern::internal::ThreadCount({}),
                             out),
                         impl.data_file);
}

}  // namespace

Status Database::EstimateIndexBuild(const IndexBuildOptions& options, IndexBuildEstimate* out) const try {
  index::IndexParams params;
  MOTIONDB_RETURN_IF_ERROR(BuildParams(*impl_, options, &params));
  return Estimate(*impl_, params, options, out);
} catch (...) {
  return CurrentExceptionStatus(impl_->data_file);
}

Status Database::BuildIndex(const std::function<void(size_t, size_t, const char*)>& progress,
                            IndexBuildReport* report, const IndexBuildOptions& options) try {
  index::IndexParams params;
  MOTIONDB_RETURN_IF_ERROR(BuildParams(*impl_, options, &params));
  // Refused before anything is read in bulk or written: the database stays
  // exactly as it was, and no allocation the limit forbids is attempted.
  IndexBuildEstimate estimate;
  MOTIONDB_RETURN_IF_ERROR(Estimate(*impl_, params, options, &estimate));
  if (Status refused = index::CheckMemoryLimit(estimate, params.qt_exact_limit); !refused.ok()) {
    *report = IndexBuildReport();
    report->estimate = estimate;
    return refused;
  }
  Status s = index::BuildIndex(*impl_->env, params, progress, report, static_cast<int>(options.threads),
                                options.write_batch_sequences);
  report->estimate = estimate;
  {
    std::lock_guard<std::mutex> lock(impl_->writer_mutex);
    impl_->writer_generation = 0;
  }
  return store::AsDamage(s, impl_->data_file);
} catch (...) {
  return CurrentExceptionStatus(impl_->data_file);
}

namespace {

Status IndexStatIn(const Database::Impl& impl, IndexStats* out) {
  *out = IndexStats();
  std::unique_ptr<store::ReadTxn> txn;
  MOTIONDB_RETURN_IF_ERROR(impl.env->BeginRead(&txn));
  index::IndexMeta meta;
  MOTIONDB_RETURN_IF_ERROR(index::LoadIndexMeta(*txn, &meta, &out->exists));
  if (!out->exists) return Status::OK();
  out->generation = meta.generation;
  MDB_stat st;
  MOTIONDB_RETURN_IF_ERROR(txn->TableStat(Table::kSegments, &st));
  out->sequences = st.ms_entries;
  out->nodes.resize(kNodeCount);
  for (int n = 0; n < kNodeCount; ++n) {
    out->nodes[n].node = static_cast<Node>(n);
    out->nodes[n].patterns = meta.pattern_count[n];
  }
  Status inner;
  MOTIONDB_RETURN_IF_ERROR(txn->Scan(Table::kPatternLists, "", [&](std::string_view k, std::string_view v) {
    index::PatternList list;
    inner = index::DecodePatternList(k, v, &list);
    if (inner.ok()) out->nodes[list.node].segments += list.patterns.size();
    return inner.ok();
  }));
  MOTIONDB_RETURN_IF_ERROR(inner);
  MOTIONDB_RETURN_IF_ERROR(txn->Scan(Table::kPostings, "", [&](std::string_view k, std::string_view v) {
    std::vector<index::PostingEntry> entries;
    inner = index::DecodePosting(k, v, &entries);
    if (!inner.ok()) return false;
    auto& node = out->nodes[static_cast<uint8_t>(k[0])];
    node.postings += entries.size();
    node.posting_bytes += v.size();
    ++node.posting_chunks;
    return true;
  }));
  return inner;
}

Status SegmentsIn(const Database::Impl& impl, uint64_t id, Node node, std::vector<SegmentInfo>* out) {
  out->clear();
  MOTIONDB_RETURN_IF_ERROR(CheckNode(node));
  std::unique_ptr<store::ReadTxn> txn;
  MOTIONDB_RETURN_IF_ERROR(impl.env->BeginRead(&txn));
  store::SequenceRow row;
  MOTIONDB_RETURN_IF_ERROR(store::LoadSequence(*txn, id, &row));
  index::IndexMeta meta;
  bool exists = false;
  MOTIONDB_RETURN_IF_ERROR(index::LoadIndexMeta(*txn, &meta, &exists));
  if (!exists) return Status::NotFound("the database has no index (run `motiondb index build`)");
  index::PatternList list;
  MOTIONDB_RETURN_IF_ERROR(index::LoadPatternList(*txn, id, node, &list));
  for (size_t i = 0; i < list.patterns.size(); ++i) out->push_back({list.begins[i], list.ends[i], list.patterns[i]});
  return Status::OK();
}

}  // namespace

Status Database::IndexStat(IndexStats* out) const {
  return impl_->Call([&] { return IndexStatIn(*impl_, out); });
}

Status Database::Segments(uint64_t id, Node node, std::vector<SegmentInfo>* out) const {
  return impl_->Call([&] { return SegmentsIn(*impl_, id, node, out); });
}

}  // namespace motiondb
