// Database::Stat: counts and sizes per table (`motiondb stat`).
#include <filesystem>

#include "engine/store/catalog.h"
#include "engine/db/database_impl.h"
#include "motiondb/database.h"

namespace motiondb {

Status Database::Stat(DatabaseStats* out) const try {
  *out = DatabaseStats();
  std::unique_ptr<store::ReadTxn> txn;
  MOTIONDB_RETURN_IF_ERROR(impl_->env->BeginRead(&txn));
  store::Meta meta;
  MOTIONDB_RETURN_IF_ERROR(store::AsDamage(store::LoadMeta(*txn, &meta), impl_->data_file));
  out->format_version = meta.format_version;
  // Every table by its own name: slot 0 resolves each table to itself.
  txn->UseIndexSlot(0);
  for (int t = 0; t < store::kTableCount; ++t) {
    MDB_stat st;
    MOTIONDB_RETURN_IF_ERROR(txn->TableStat(static_cast<store::Table>(t), &st));
    TableStats ts;
    ts.name = std::string(store::TableName(static_cast<store::Table>(t)));
    ts.entries = st.ms_entries;
    ts.bytes = (st.ms_branch_pages + st.ms_leaf_pages + st.ms_overflow_pages) * uint64_t{st.ms_psize};
    out->tables.push_back(ts);
  }
  std::vector<store::SequenceRow> rows;
  MOTIONDB_RETURN_IF_ERROR(store::AsDamage(store::ListSequences(*txn, &rows), impl_->data_file));
  out->sequences = rows.size();
  for (const auto& r : rows) {
    out->frames += r.info.frame_count;
    out->raw_frame_bytes += uint64_t{r.info.frame_count} * r.info.channel_count * sizeof(float);
    out->stored_frame_bytes += r.info.stored_bytes;
  }
  out->skeletons = out->tables[static_cast<int>(store::Table::kSkeletons)].entries;
  std::error_code ec;
  out->file_bytes = std::filesystem::file_size(impl_->path / "data.mdb", ec);
  out->map_bytes = impl_->env->map_bytes();
  return Status::OK();
} catch (...) {
  return CurrentExceptionStatus(impl_->data_file);
}

}  // namespace motiondb
