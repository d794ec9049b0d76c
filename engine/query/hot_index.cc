#include "engine/query/hot_index.h"

#include <lmdb.h>

#include <algorithm>

#include "engine/index/index_records.h"
#include "engine/index/index_store.h"
#include "engine/query/motion_distance.h"
#include "engine/store/catalog.h"
#include "format/keys.h"

namespace motiondb::query {

HotIndex::~HotIndex() {
  if (shapes_) HugePageAllocator<float>().deallocate(shapes_, rows_.size() * kShapeValues);
}

void HotIndex::MakeTables(int n) const {
  if (tables_[n]) return;
  const Node node = static_cast<Node>(n);
  const size_t width = static_cast<size_t>(GlobalTermsWidth(node)), key = static_cast<size_t>(GlobalKeyWidth(node));
  auto table = std::make_unique<HugeVector<float>>(rows_.size() * width);
  auto keys = std::make_unique<HugeVector<float>>(rows_.size() * key);
  const size_t parts_width = static_cast<size_t>(AspectPartsWidth(node));
  auto parts = std::make_unique<HugeVector<float>>(rows_.size() * parts_width);
  features::NodeGlobals scratch;
  for (size_t r = 0; r < rows_.size(); ++r) {
    features::GlobalsOf(rows_[r].summary, node, &scratch);
    float* terms = table->data() + r * width;
    GlobalTerms(scratch, node, terms);
    std::copy(terms, terms + key, keys->data() + r * key);
    AspectParts(rows_[r].summary, node, parts->data() + r * parts_width);
  }
  tables_[n] = std::move(table);
  keys_[n] = std::move(keys);
  parts_[n] = std::move(parts);
}

std::span<const float> HotIndex::GlobalTable(Node node) const {
  const int n = static_cast<int>(node);
  std::lock_guard<std::mutex> lock(tables_mutex_);
  MakeTables(n);
  return *tables_[n];
}

std::span<const float> HotIndex::GlobalKeys(Node node) const {
  const int n = static_cast<int>(node);
  std::lock_guard<std::mutex> lock(tables_mutex_);
  MakeTables(n);
  return *keys_[n];
}

std::span<const float> HotIndex::AspectPartsTable(Node node) const {
  const int n = static_cast<int>(node);
  std::lock_guard<std::mutex> lock(tables_mutex_);
  MakeTables(n);
  return *parts_[n];
}

namespace {

// Every indexed sequence (a segments record) has a summary row and a
// signature record: a query that read only the rows would otherwise miss
// sequences silently.
Status CheckCounts(const store::Txn& txn, size_t rows) {
  MDB_stat segments, signatures;
  MOTIONDB_RETURN_IF_ERROR(txn.TableStat(store::Table::kSegments, &segments));
  MOTIONDB_RETURN_IF_ERROR(txn.TableStat(store::Table::kSignatures, &signatures));
  if (segments.ms_entries == rows && signatures.ms_entries == rows) return Status::OK();
  return Status::Corruption(std::to_string(segments.ms_entries) + " indexed sequences, " +
                            std::to_string(signatures.ms_entries) + " signature records and " + std::to_string(rows) +
                            " summary rows; " + std::string(index::kRebuildIndex));
}

}  // namespace

uint64_t HotIndex::SnapshotId(const store::Txn& txn) { return mdb_txn_id(txn.raw()); }

Status HotIndex::AppendBlock(std::string_view key, std::string_view value, uint64_t after) {
  const size_t first = rows_.size();
  const uint64_t last = rows_.empty() ? 0 : rows_.back().sequence_id;
  MOTIONDB_RETURN_IF_ERROR(index::AppendSummaryRows(key, value, &rows_));
  const auto kept = std::find_if(rows_.begin() + static_cast<std::ptrdiff_t>(first), rows_.end(),
                                 [after](const Row& r) { return r.sequence_id > after; });
  rows_.erase(rows_.begin() + static_cast<std::ptrdiff_t>(first), kept);
  if (first > 0 && rows_.size() > first && rows_[first].sequence_id <= last) {
    const uint64_t id = rows_[first].sequence_id;
    rows_.resize(first);
    return Status::Corruption("summary blocks: sequence " + std::to_string(id) + " out of order");
  }
  return Status::OK();
}

Status HotIndex::Finish(const store::Txn& txn, const HotIndex* previous) {
  MOTIONDB_RETURN_IF_ERROR(CheckCounts(txn, rows_.size()));
  ids_.resize(rows_.size());
  frames_.resize(rows_.size());
  for (size_t i = 0; i < rows_.size(); ++i) ids_[i] = rows_[i].sequence_id, frames_[i] = rows_[i].summary.frames;
  if (rows_.empty()) return Status::OK();
  shapes_ = HugePageAllocator<float>().allocate(rows_.size() * kShapeValues);
  slot_of_ = std::make_unique<std::atomic<uint32_t>[]>(rows_.size());
  if (!previous) return Status::OK();
  queries_.store(previous->queries_.load(std::memory_order_relaxed), std::memory_order_relaxed);
  std::lock_guard<std::mutex> lock(previous->shapes_mutex_);
  for (size_t i = 0; i < previous->size(); ++i) {
    const uint32_t slot = previous->slot_of_[i].load(std::memory_order_relaxed);
    if (slot == 0) continue;
    std::copy_n(previous->shapes_ + (slot - 1) * kShapeValues, kShapeValues, shapes_ + next_slot_ * kShapeValues);
    slot_of_[i].store(++next_slot_, std::memory_order_relaxed);
  }
  return Status::OK();
}

Status HotIndex::ReadShape(const store::Txn& txn, size_t i, uint32_t* slot) const {
  *slot = slot_of_[i].load(std::memory_order_acquire);
  if (*slot != 0) return Status::OK();
  features::SequenceSignature signature;
  MOTIONDB_RETURN_IF_ERROR(index::LoadSignature(txn, rows_[i].sequence_id, &signature));
  std::lock_guard<std::mutex> lock(shapes_mutex_);
  *slot = slot_of_[i].load(std::memory_order_relaxed);
  if (*slot != 0) return Status::OK();  // another thread read it meanwhile
  std::copy_n(signature.shape.data(), kShapeValues, shapes_ + next_slot_ * kShapeValues);
  *slot = ++next_slot_;
  slot_of_[i].store(*slot, std::memory_order_release);
  return Status::OK();
}

Status HotIndex::Shape(const store::Txn& txn, size_t i, const float** out) const {
  uint32_t slot = 0;
  MOTIONDB_RETURN_IF_ERROR(ReadShape(txn, i, &slot));
  *out = shapes_ + (slot - 1) * kShapeValues;
  return Status::OK();
}

bool HotIndex::CountQuery() const {
  if (queries_.fetch_add(1, std::memory_order_relaxed) == 0) return false;
  return !warm_started_.exchange(true, std::memory_order_relaxed);
}

Status HotIndex::ReadShapes(const store::Txn& txn, size_t limit, bool* done) const {
  std::lock_guard<std::mutex> lock(unread_mutex_);
  uint32_t slot = 0;
  for (size_t read = 0; next_unread_ < rows_.size() && read < limit; ++next_unread_) {
    if (slot_of_[next_unread_].load(std::memory_order_relaxed) != 0) continue;
    MOTIONDB_RETURN_IF_ERROR(ReadShape(txn, next_unread_, &slot));
    ++read;
  }
  *done = next_unread_ == rows_.size();
  return Status::OK();
}

Status HotIndex::RowTags(const store::Txn& txn, std::span<const Tags>* out) const {
  std::lock_guard<std::mutex> lock(tags_mutex_);
  if (!tags_) {
    auto tags = std::make_unique<std::vector<Tags>>();
    tags->reserve(rows_.size());
    for (const Row& row : rows_) {
      store::SequenceRow sequence;
      MOTIONDB_RETURN_IF_ERROR(store::LoadSequence(txn, row.sequence_id, &sequence));
      tags->push_back(std::move(sequence.info.tags));
    }
    tags_ = std::move(tags);
  }
  *out = *tags_;
  return Status::OK();
}

Status HotIndex::Load(const store::Txn& txn, uint64_t generation, std::shared_ptr<const HotIndex>* out) {
  auto hot = std::make_shared<HotIndex>();
  hot->txn_id_ = SnapshotId(txn);
  hot->generation_ = generation;
  // Each block decoded where the scan finds it. (No reserve from a table's
  // count: a damaged file could claim any number.) The rows start in a huge
  // page: grown from nothing in ordinary pages, a few hundred page faults
  // were half of a CLI query's at 2,730 captures.
  hot->rows_.reserve(kHugePageBytes / sizeof(Row));
  Status appended;
  MOTIONDB_RETURN_IF_ERROR(txn.Scan(store::Table::kSummaries, "", [&](std::string_view key, std::string_view value) {
    appended = hot->AppendBlock(key, value, 0);
    return appended.ok();
  }));
  MOTIONDB_RETURN_IF_ERROR(appended);
  MOTIONDB_RETURN_IF_ERROR(hot->Finish(txn, nullptr));
  *out = std::move(hot);
  return Status::OK();
}

Status HotIndex::Advance(const store::Txn& txn, uint64_t generation, std::shared_ptr<const HotIndex>* out) const {
  if (generation != generation_) return Load(txn, generation, out);
  auto hot = std::make_shared<HotIndex>();
  hot->txn_id_ = SnapshotId(txn);
  hot->generation_ = generation_;
  hot->rows_ = rows_;
  // Ids only grow: the sequences indexed since are those above the last row,
  // in its block and the blocks after it.
  store::Meta meta;
  MOTIONDB_RETURN_IF_ERROR(store::LoadMeta(txn, &meta));
  const uint64_t last = rows_.empty() ? 0 : rows_.back().sequence_id;
  if (meta.next_sequence_id > last + 1) {
    for (uint64_t b = index::SummaryBlockOf(last + 1); b <= index::SummaryBlockOf(meta.next_sequence_id - 1); ++b) {
      const std::string key = format::IdKey(b);
      std::string_view value;
      Status s = txn.Get(store::Table::kSummaries, key, &value);
      if (s.IsNotFound()) continue;  // no sequence of the block is indexed
      MOTIONDB_RETURN_IF_ERROR(s);
      MOTIONDB_RETURN_IF_ERROR(hot->AppendBlock(key, value, last));
    }
  }
  // Anything else (a removal) shows in the counts: read it all again.
  MDB_stat st;
  MOTIONDB_RETURN_IF_ERROR(txn.TableStat(store::Table::kSegments, &st));
  if (st.ms_entries != hot->rows_.size()) return Load(txn, generation, out);
  MOTIONDB_RETURN_IF_ERROR(hot->Finish(txn, this));
  *out = std::move(hot);
  return Status::OK();
}

namespace {

// A warm-up chunk: about half a millisecond of reads, after which the
// warm-up looks for a request to stop (a closing handle waits at most that).
// A read transaction of the warm-up holds this many chunks (~8 ms): a write
// of this process that must grow the map waits at most that long for it
// (lmdb_env.h, "Growth").
constexpr size_t kWarmChunkShapes = 64;
constexpr int kWarmChunksPerTxn = 16;

}  // namespace

HotIndexCache::~HotIndexCache() {
  std::lock_guard<std::mutex> lock(warm_mutex_);
  warmer_ = std::jthread();  // requests the stop, then joins
}

Status HotIndexCache::BeginQuery(const store::Txn& txn, const std::shared_ptr<const HotIndex>& hot) {
  if (!hot->CountQuery()) return Status::OK();
  if (!env_) {
    bool done = false;
    return hot->ReadShapes(txn, SIZE_MAX, &done);
  }
  std::lock_guard<std::mutex> lock(warm_mutex_);
  warmer_ = std::jthread();  // the last warm-up's index is older than this one
  warmer_ = std::jthread([this, hot](std::stop_token stop) { Warm(stop, hot); });
  return Status::OK();
}

void HotIndexCache::Warm(std::stop_token stop, std::shared_ptr<const HotIndex> hot) {
  try {
    bool done = false;
    while (!done && !stop.stop_requested()) {
      std::unique_ptr<store::ReadTxn> txn;
      if (!env_->BeginRead(&txn).ok()) return;
      index::IndexMeta meta;
      bool exists = false;
      if (!index::LoadIndexMeta(*txn, &meta, &exists).ok() || !exists || meta.generation != hot->generation()) return;
      for (int c = 0; c < kWarmChunksPerTxn && !done && !stop.stop_requested(); ++c)
        if (!hot->ReadShapes(*txn, kWarmChunkShapes, &done).ok()) return;
    }
  } catch (...) {
    // Advisory: a query reads any shape still missing itself.
  }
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
