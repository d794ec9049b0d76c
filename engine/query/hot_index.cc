#include "engine/query/hot_index.h"

#include <lmdb.h>

#include "engine/index/index_records.h"
#include "engine/query/motion_distance.h"
#include "engine/store/catalog.h"
#include "format/keys.h"

namespace motiondb::query {

HotIndex::HotIndex(const HotIndex& other)
    : txn_id_(other.txn_id_),
      generation_(other.generation_),
      rows_(other.rows_),
      shapes_(other.shapes_),
      row_of_(other.row_of_) {}

std::span<const float> HotIndex::GlobalTable(Node node) const {
  const int n = static_cast<int>(node);
  std::lock_guard<std::mutex> lock(tables_mutex_);
  if (!tables_[n]) {
    const size_t width = static_cast<size_t>(GlobalTermsWidth(node));
    auto table = std::make_unique<HugeVector<float>>(rows_.size() * width);
    features::NodeGlobals scratch;
    for (size_t r = 0; r < rows_.size(); ++r) {
      features::GlobalsOf(rows_[r].summary, node, &scratch);
      GlobalTerms(scratch, node, table->data() + r * width);
    }
    tables_[n] = std::move(table);
  }
  return *tables_[n];
}

namespace {

// Every indexed sequence (a segments record) has a signature record: a query
// that read only the signatures would otherwise miss sequences silently.
Status CheckEverySequenceHasASignature(const store::Txn& txn, size_t signatures) {
  MDB_stat st;
  MOTIONDB_RETURN_IF_ERROR(txn.TableStat(store::Table::kSegments, &st));
  if (st.ms_entries == signatures) return Status::OK();
  return Status::Corruption(std::to_string(st.ms_entries) + " indexed sequences but " + std::to_string(signatures) +
                            " signature records; " + std::string(index::kRebuildIndex));
}

}  // namespace

uint64_t HotIndex::SnapshotId(const store::Txn& txn) { return mdb_txn_id(txn.raw()); }

int64_t HotIndex::RowOf(uint64_t id) const {
  auto it = row_of_.find(id);
  return it == row_of_.end() ? -1 : static_cast<int64_t>(it->second);
}

Status HotIndex::Append(const store::Txn& txn, uint64_t id, std::string_view key, std::string_view value) {
  features::SequenceSignature signature;
  MOTIONDB_RETURN_IF_ERROR(index::DecodeSignature(key, value, &signature));
  store::SequenceRow sequence;
  MOTIONDB_RETURN_IF_ERROR(store::LoadSequence(txn, id, &sequence));
  row_of_[id] = rows_.size();
  rows_.push_back({id, sequence.info.frame_count, features::SummaryOf(signature), std::move(sequence.info.tags)});
  shapes_.insert(shapes_.end(), signature.shape.data(), signature.shape.data() + kShapeValues);
  return Status::OK();
}

Status HotIndex::Load(const store::Txn& txn, uint64_t generation, std::shared_ptr<const HotIndex>* out) {
  auto hot = std::make_shared<HotIndex>();
  hot->txn_id_ = SnapshotId(txn);
  hot->generation_ = generation;
  MDB_stat st;
  MOTIONDB_RETURN_IF_ERROR(txn.TableStat(store::Table::kSignatures, &st));
  MOTIONDB_RETURN_IF_ERROR(CheckEverySequenceHasASignature(txn, st.ms_entries));
  hot->rows_.reserve(st.ms_entries);
  hot->shapes_.reserve(st.ms_entries * kShapeValues);
  // Each record decoded where the scan finds it: one read per sequence.
  Status appended;
  MOTIONDB_RETURN_IF_ERROR(txn.Scan(store::Table::kSignatures, "", [&](std::string_view key, std::string_view value) {
    const auto id = format::ParseIdKey(key);
    appended = id ? hot->Append(txn, *id, key, value) : Status::Corruption("signatures: a key that is not a sequence id");
    return appended.ok();
  }));
  MOTIONDB_RETURN_IF_ERROR(appended);
  *out = std::move(hot);
  return Status::OK();
}

Status HotIndex::Advance(const store::Txn& txn, uint64_t generation, std::shared_ptr<const HotIndex>* out) const {
  if (generation != generation_) return Load(txn, generation, out);
  auto hot = std::make_shared<HotIndex>(*this);
  hot->txn_id_ = SnapshotId(txn);
  // Ids only grow: the sequences indexed since are those above the last row.
  store::Meta meta;
  MOTIONDB_RETURN_IF_ERROR(store::LoadMeta(txn, &meta));
  const uint64_t last = rows_.empty() ? 0 : rows_.back().id;
  for (uint64_t id = last + 1; id < meta.next_sequence_id; ++id) {
    const std::string key = format::IdKey(id);
    std::string_view value;
    const Status s = txn.Get(store::Table::kSignatures, key, &value);
    if (s.IsNotFound()) continue;
    MOTIONDB_RETURN_IF_ERROR(s);
    MOTIONDB_RETURN_IF_ERROR(hot->Append(txn, id, key, value));
  }
  // Anything else (a removal) shows in the count: read it all again.
  MDB_stat st;
  MOTIONDB_RETURN_IF_ERROR(txn.TableStat(store::Table::kSignatures, &st));
  if (st.ms_entries != hot->rows_.size()) return Load(txn, generation, out);
  MOTIONDB_RETURN_IF_ERROR(CheckEverySequenceHasASignature(txn, hot->rows_.size()));
  *out = std::move(hot);
  return Status::OK();
}

Status HotIndexCache::Get(const store::Txn& txn, uint64_t generation, std::shared_ptr<const HotIndex>* out) {
  const uint64_t snapshot = HotIndex::SnapshotId(txn);
  std::shared_ptr<const HotIndex> current;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    current = current_;
  }
  if (current && current->txn_id() == snapshot && current->generation() == generation) {
    *out = std::move(current);
    return Status::OK();
  }
  std::shared_ptr<const HotIndex> next;
  if (current && current->txn_id() < snapshot) {
    MOTIONDB_RETURN_IF_ERROR(current->Advance(txn, generation, &next));
  } else {
    MOTIONDB_RETURN_IF_ERROR(HotIndex::Load(txn, generation, &next));
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!current_ || current_->txn_id() < next->txn_id()) current_ = next;
  }
  *out = std::move(next);
  return Status::OK();
}

}  // namespace motiondb::query
