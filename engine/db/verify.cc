// Database::Verify: every record decodes, every checksum matches, every
// reference holds in both directions, and every sequence's frames decode to the
// content hash it was ingested with (`motiondb verify`).
#include <map>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "engine/store/catalog.h"
#include "engine/db/database_impl.h"
#include "engine/db/verify_index.h"
#include "engine/store/frame_store.h"
#include "format/keys.h"
#include "motiondb/database.h"

namespace motiondb {

namespace {

using format::RecordType;
using store::Table;

class Verifier {
 public:
  Verifier(const store::Txn& txn, VerifyReport* report) : txn_(txn), report_(report) {}

  Status Run() {
    store::Meta meta;
    Status s = store::LoadMeta(txn_, &meta);
    ++report_->records;
    if (!s.ok()) {
      Problem("meta: " + s.message());
      return Status::OK();
    }
    MOTIONDB_RETURN_IF_ERROR(CheckSkeletons(meta));
    MOTIONDB_RETURN_IF_ERROR(CheckSequences(meta));
    MOTIONDB_RETURN_IF_ERROR(CheckRefs(Table::kNames, RecordType::kNameRef));
    MOTIONDB_RETURN_IF_ERROR(CheckRefs(Table::kHashes, RecordType::kHashRef));
    MOTIONDB_RETURN_IF_ERROR(CheckOrphanChunks());
    return VerifyIndex(txn_, frames_, [this](std::string line) { Problem(std::move(line)); }, &report_->records);
  }

 private:
  void Problem(std::string line) {
    if (report_->problems.size() < kMaxProblems) report_->problems.push_back(std::move(line));
  }

  Status CheckSkeletons(const store::Meta& meta) {
    MOTIONDB_RETURN_IF_ERROR(txn_.Scan(Table::kSkeletons, "", [&](std::string_view k, std::string_view v) {
      ++report_->records;
      uint64_t id = 0;
      Skeleton s;
      Status st = store::DecodeSkeleton(k, v, &id, &s);
      if (!st.ok()) return Problem(st.message()), true;
      if (format::ParseIdKey(k) != id) Problem("skeleton " + std::to_string(id) + " is stored under another key");
      if (id >= meta.next_skeleton_id) Problem("skeleton " + std::to_string(id) + " is beyond the id counter");
      skeletons_[id] = store::SkeletonHash(s);
      skeleton_channels_[id] = s.channel_count();
      return true;
    }));
    return txn_.Scan(Table::kSkeletonHashes, "", [&](std::string_view k, std::string_view v) {
      ++report_->records;
      uint64_t id = 0;
      Status st = store::DecodeIdRef(RecordType::kSkeletonHashRef, k, v, &id);
      if (!st.ok()) return Problem(st.message()), true;
      auto it = skeletons_.find(id);
      if (it == skeletons_.end() || format::ParseIdKey(k) != it->second)
        Problem("skeleton hash entry points to a missing or different skeleton " + std::to_string(id));
      return true;
    });
  }

  Status CheckSequences(const store::Meta& meta) {
    std::vector<std::pair<std::string, std::string>> records;
    MOTIONDB_RETURN_IF_ERROR(txn_.Scan(Table::kSequences, "", [&](std::string_view k, std::string_view v) {
      records.emplace_back(std::string(k), std::string(v));
      return true;
    }));
    for (const auto& [k, v] : records) {
      ++report_->records;
      store::SequenceRow row;
      Status st = store::DecodeSequence(k, v, &row);
      if (!st.ok()) {
        Problem(st.message());
        continue;
      }
      const std::string what = "sequence " + std::to_string(row.info.id) + " '" + row.info.name + "'";
      if (format::ParseIdKey(k) != row.info.id) Problem(what + " is stored under another key");
      if (row.info.id >= meta.next_sequence_id) Problem(what + " is beyond the id counter");
      if (row.chunk_frames != meta.chunk_frames) Problem(what + " has a chunk size other than the database's");
      names_[row.info.name] = row.info.id;
      hashes_[row.info.content_hash] = row.info.id;
      sequence_ids_.insert(row.info.id);
      frames_[row.info.id] = row.info.frame_count;
      auto sk = skeleton_channels_.find(row.info.skeleton_id);
      if (sk == skeleton_channels_.end()) {
        Problem(what + " refers to missing skeleton " + std::to_string(row.info.skeleton_id));
        continue;
      }
      if (sk->second != row.info.channel_count) Problem(what + " disagrees with its skeleton's channel count");
      CheckFrames(row, what);
    }
    return Status::OK();
  }

  void CheckFrames(const store::SequenceRow& row, const std::string& what) {
    report_->records += row.chunk_count;
    uint64_t stored = 0;
    Status st = txn_.Scan(Table::kFrames, format::IdKey(row.info.id), [&](std::string_view, std::string_view v) {
      stored += v.size();
      return true;
    });
    if (!st.ok()) return Problem(what + ": " + st.message());
    if (stored != row.info.stored_bytes) Problem(what + ": frame records hold " + std::to_string(stored) +
                                                 " bytes, the sequence says " + std::to_string(row.info.stored_bytes));
    Motion m;
    st = store::LoadMotion(txn_, row, 0, row.info.frame_count, &m);
    if (!st.ok()) return Problem(what + ": " + st.message());
    if (store::ContentHash(m) != row.info.content_hash) Problem(what + ": frames do not match the content hash");
  }

  // names/ and hashes/ must hold exactly one entry per sequence, pointing at it.
  Status CheckRefs(Table table, RecordType type) {
    size_t entries = 0;
    MOTIONDB_RETURN_IF_ERROR(txn_.Scan(table, "", [&](std::string_view k, std::string_view v) {
      ++report_->records;
      ++entries;
      uint64_t id = 0;
      Status st = store::DecodeIdRef(type, k, v, &id);
      if (!st.ok()) return Problem(st.message()), true;
      if (!RefHolds(table, k, id))
        Problem(std::string(format::RecordTypeName(type)) + " entry points to missing sequence " +
                std::to_string(id));
      return true;
    }));
    if (entries != sequence_ids_.size())
      Problem(std::string(store::TableName(table)) + ": " + std::to_string(entries) + " entries for " +
              std::to_string(sequence_ids_.size()) + " sequences");
    return Status::OK();
  }

  bool RefHolds(Table table, std::string_view key, uint64_t id) const {
    if (table == Table::kNames) {
      auto it = names_.find(std::string(key));
      return it != names_.end() && it->second == id;
    }
    auto hash = format::ParseIdKey(key);
    auto it = hash ? hashes_.find(*hash) : hashes_.end();
    return it != hashes_.end() && it->second == id;
  }

  Status CheckOrphanChunks() {
    return txn_.Scan(Table::kFrames, "", [&](std::string_view k, std::string_view) {
      auto parts = format::ParseChunkKey(k);
      if (!parts || !sequence_ids_.count(parts->sequence_id))
        Problem("frame chunk without a sequence" +
                (parts ? " (sequence " + std::to_string(parts->sequence_id) + ")" : std::string()));
      return true;
    });
  }

  static constexpr size_t kMaxProblems = 1000;
  const store::Txn& txn_;
  VerifyReport* report_;
  std::unordered_map<uint64_t, uint64_t> skeletons_;          // id -> content hash
  std::unordered_map<uint64_t, size_t> skeleton_channels_;    // id -> channel count
  std::unordered_map<std::string, uint64_t> names_;
  std::unordered_map<uint64_t, uint64_t> hashes_;
  std::unordered_set<uint64_t> sequence_ids_;
  std::map<uint64_t, uint32_t> frames_;  // sequence id -> frame count
};

}  // namespace

Status Database::Verify(VerifyReport* report) const {
  *report = VerifyReport();
  std::unique_ptr<store::ReadTxn> txn;
  MOTIONDB_RETURN_IF_ERROR(impl_->env->BeginRead(&txn));
  return Verifier(*txn, report).Run();
}

}  // namespace motiondb
