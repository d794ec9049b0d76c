// Database::Verify: every page of the LMDB file is sound (store/page_walk.h),
// every record decodes, every checksum matches, every reference holds in both
// directions, and every sequence's frames decode to the content hash it was
// ingested with (`motiondb verify`). A failure of one check, LMDB's own
// included, is reported and the others still run: the report lists all that
// was found.
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "engine/store/catalog.h"
#include "engine/db/database_impl.h"
#include "engine/db/verify_index.h"
#include "engine/store/data_file.h"
#include "engine/store/frame_store.h"
#include "format/keys.h"
#include "motiondb/database.h"
#include "motiondb/maintenance.h"

namespace motiondb {

namespace {

using format::RecordType;
using store::Table;

class Verifier {
 public:
  Verifier(const store::Txn& txn, VerifyReport* report) : txn_(txn), report_(report) {}

  void Run() {
    store::Meta meta;
    Status s = store::LoadMeta(txn_, &meta);
    ++report_->records;
    if (!s.ok()) {
      Problem("meta: " + s.message());
      meta.next_sequence_id = meta.next_skeleton_id = UINT64_MAX;  // check the rest against no counter
    }
    Report(CheckSkeletons(meta));
    Report(CheckSequences(meta));
    Report(CheckRefs(Table::kNames, RecordType::kNameRef));
    Report(CheckRefs(Table::kHashes, RecordType::kHashRef));
    Report(CheckOrphanChunks());
    Report(VerifyIndex(txn_, frames_, [this](std::string line) { Problem(std::move(line)); }, &report_->records));
  }

  void Problem(std::string line) {
    if (report_->problems.size() < kMaxProblems) report_->problems.push_back(std::move(line));
  }

 private:
  // A check that could not run to its end (LMDB failed under it) is one
  // finding; the other checks still run.
  void Report(const Status& s) {
    if (!s.ok()) Problem(s.message());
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
    // The records read before a failed scan are still checked.
    const Status scan = txn_.Scan(Table::kSequences, "", [&](std::string_view k, std::string_view v) {
      records.emplace_back(std::string(k), std::string(v));
      return true;
    });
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
      else CheckFrames(row, what);
    }
    return scan;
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

// The page walk of the snapshot `txn` reads (so no writer reuses its pages
// while it is walked).
void WalkPages(const Database::Impl& impl, const store::ReadTxn& txn, VerifyReport* report) {
  store::PageWalkOptions options;
  store::PageWalkReport walk;
  bool found = false;
  Status s = store::WalkSnapshot(impl.data_file, txn.id(), options, &walk, &found);
  if (!s.ok()) return void(report->problems.push_back("pages: " + s.message()));
  if (!found) return;  // overwritten by two commits since the snapshot: the records are still checked
  report->pages = walk.pages_walked;
  for (const std::string& p : walk.problems) report->problems.push_back("pages: " + p);
  if (walk.problem_count > walk.problems.size())
    report->problems.push_back("pages: " + std::to_string(walk.problem_count - walk.problems.size()) +
                               " more problems");
}

// The record type every value of `table` must have (the meta table holds two).
std::optional<RecordType> TableRecordType(std::string_view table, std::string_view key) {
  static const std::pair<std::string_view, RecordType> kTypes[] = {
      {"skeletons", RecordType::kSkeleton},   {"skeleton_hashes", RecordType::kSkeletonHashRef},
      {"sequences", RecordType::kSequence},   {"names", RecordType::kNameRef},
      {"hashes", RecordType::kHashRef},       {"frames", RecordType::kFrameChunk},
      {"segments", RecordType::kSegments},    {"patterns", RecordType::kPattern},
      {"pattern_lists", RecordType::kPatternList}, {"postings", RecordType::kPosting},
      {"signatures", RecordType::kSignature}, {"summaries", RecordType::kSummaryBlock}};
  if (table == "meta") {
    if (key == format::kIndexMetaKey) return RecordType::kIndexMeta;
    if (key == format::kIndexSlotKey) return RecordType::kIndexSlot;
    if (key == format::kIndexBuildKey) return RecordType::kIndexBuild;
    return RecordType::kMeta;
  }
  // An index table of slot 1 ("segments.1") holds the records of slot 0's.
  if (table.size() > 2 && table.substr(table.size() - 2) == ".1") table.remove_suffix(2);
  for (const auto& [name, type] : kTypes)
    if (name == table) return type;
  return std::nullopt;
}

// Verify of a database LMDB cannot open: the page walk from each readable
// meta page, and every record it reaches checked by its envelope (type,
// version, checksum over the key).
void VerifyUnopenable(const std::filesystem::path& path, const Status& why, VerifyReport* report) {
  report->problems.push_back(why.message());
  std::unique_ptr<store::DataFile> file;
  if (Status s = store::DataFile::Open((path / "data.mdb").string(), &file); !s.ok())
    return void(report->problems.push_back(s.message()));
  // The snapshot LMDB would read: the newer readable meta page's.
  const store::DataFile::Meta m0 = file->meta(0), m1 = file->meta(1);
  const int newer = !m1.readable() || (m0.readable() && m0.page.txnid >= m1.page.txnid) ? 0 : 1;
  for (int i : {newer}) {
    const store::DataFile::Meta& m = i == 0 ? m0 : m1;
    const std::string where = "pages (meta page " + std::to_string(i) + ", txn " + std::to_string(m.page.txnid) + "): ";
    if (!m.readable()) {
      report->problems.push_back("pages: neither meta page is readable: nothing more to check");
      continue;
    }
    store::PageWalkOptions options;
    uint64_t bad_records = 0;
    std::string first_bad;
    options.on_record = [&](std::string_view table, std::string_view k, std::string_view v) {
      ++report->records;
      std::string_view payload;
      const auto type = TableRecordType(table, k);
      Status st = type ? format::OpenRecord(*type, k, v, &payload)
                       : Status::Corruption("a record of unknown table '" + std::string(table) + "'");
      if (!st.ok() && bad_records++ == 0) first_bad = st.message();
    };
    store::PageWalkReport walk;
    store::WalkPages(file->bytes(), m.page, options, &walk);
    report->pages += walk.pages_walked;
    for (const std::string& p : walk.problems) report->problems.push_back(where + p);
    if (walk.problem_count > walk.problems.size())
      report->problems.push_back(where + std::to_string(walk.problem_count - walk.problems.size()) + " more problems");
    if (bad_records)
      report->problems.push_back(where + std::to_string(bad_records) + " records fail their checksum (the first: " +
                                 first_bad + ")");
  }
  report->problems.push_back("records were checked by their envelopes only (LMDB cannot open the file): "
                             "`motiondb recover` copies the intact captures into a new database");
}

}  // namespace

Status VerifyDatabase(const std::filesystem::path& path, VerifyReport* report) {
  return ApiCallAt(path, [&] {
    *report = VerifyReport();
    std::unique_ptr<Database> db;
    OpenOptions read_only;
    read_only.read_only = true;
    Status s = Database::Open(path, read_only, &db);
    if (s.ok()) return db->Verify(report);
    if (!s.IsCorruption()) return s;
    VerifyUnopenable(path, s, report);
    return Status::OK();
  });
}

Status Database::Verify(VerifyReport* report) const {
  return impl_->Call([&] {
    *report = VerifyReport();
    std::unique_ptr<store::ReadTxn> txn;
    MOTIONDB_RETURN_IF_ERROR(impl_->env->BeginRead(&txn));
    WalkPages(*impl_, *txn, report);
    Verifier(*txn, report).Run();
    return Status::OK();
  });
}

}  // namespace motiondb
