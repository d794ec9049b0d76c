// RecoverDatabase (`motiondb recover DB OUT`): the intact captures of a
// possibly damaged database, copied into a new one. The source is read by
// motiondb's own page reader (store/page_walk.h), never by LMDB, so a
// truncated file, a damaged meta page or damaged pages only lose what they
// hold. Every record copied verifies (envelope, checksum, schema) and is
// copied byte for byte under its own key; the name, hash and skeleton-hash
// entries are written anew from the captures kept, so the output is
// consistent whatever the source's were. The output is verified before the
// call returns.
#include <chrono>
#include <filesystem>
#include <map>
#include <set>
#include <tuple>

#include "engine/db/api_call.h"
#include "engine/store/catalog.h"
#include "engine/store/data_file.h"
#include "engine/store/frame_store.h"
#include "engine/store/lmdb_env.h"
#include "format/frame_codec.h"
#include "format/keys.h"
#include "motiondb/maintenance.h"
#include "motiondb/version.h"

namespace motiondb {

namespace {

using format::RecordType;
using store::Table;
using Records = std::vector<std::pair<std::string_view, std::string_view>>;

// Every record the page walk of one snapshot could read, by table.
struct Salvage {
  std::map<std::string, Records, std::less<>> tables;
  store::PageWalkReport walk;
  const Records& operator[](std::string_view table) const {
    static const Records kNone;
    auto it = tables.find(table);
    return it == tables.end() ? kNone : it->second;
  }
};

void Read(const store::DataFile& file, const store::lmdb::MetaPage& meta, Salvage* out) {
  store::PageWalkOptions options;
  options.on_record = [out](std::string_view table, std::string_view k, std::string_view v) {
    out->tables[std::string(table)].emplace_back(k, v);
  };
  store::WalkPages(file.bytes(), meta, options, &out->walk);
}

// The snapshot to salvage: the newest readable meta page's, or the older
// one's when the newer's table directory gave no tables.
Status ReadBest(const store::DataFile& file, Salvage* out, uint64_t* txnid) {
  std::vector<store::DataFile::Meta> metas;
  for (int i = 0; i < 2; ++i)
    if (auto m = file.meta(i); m.readable()) metas.push_back(m);
  if (metas.empty())
    return store::Damaged(file.path(), "neither meta page is readable (meta page 0 " + *file.meta(0).problem +
                                           "; meta page 1 " + *file.meta(1).problem + "): nothing can be salvaged");
  std::sort(metas.begin(), metas.end(), [](const auto& a, const auto& b) { return a.page.txnid > b.page.txnid; });
  for (const auto& m : metas) {
    *out = Salvage();
    Read(file, m.page, out);
    *txnid = m.page.txnid;
    if (!out->walk.tables.empty()) break;
  }
  return Status::OK();
}

struct Kept {
  std::map<uint64_t, std::string_view> skeletons;  // id -> raw record
  std::map<uint64_t, Skeleton> skeleton_values;
  std::vector<store::SequenceRow> rows;
  std::map<uint64_t, std::string_view> sequence_records;
  std::map<std::string, std::string_view> frames;  // chunk key -> raw record
};

class Recoverer {
 public:
  Recoverer(const Salvage& salvage, RecoverReport* report) : s_(salvage), report_(report) {}

  void Run(Kept* kept) {
    for (const auto& [k, v] : s_["meta"])
      if (k == format::kIndexMetaKey) report_->had_index = true;
    for (const auto& [k, v] : s_["skeletons"]) {
      uint64_t id = 0;
      Skeleton sk;
      if (store::DecodeSkeleton(k, v, &id, &sk).ok() && format::ParseIdKey(k) == id)
        kept->skeleton_values[id] = std::move(sk), kept->skeletons[id] = v;
    }
    for (const auto& [k, v] : s_["names"]) {
      uint64_t id = 0;
      if (store::DecodeIdRef(RecordType::kNameRef, k, v, &id).ok()) names_[id] = std::string(k);
    }
    std::map<uint64_t, std::vector<std::pair<std::string_view, std::string_view>>> chunks;
    for (const auto& [k, v] : s_["frames"])
      if (auto parts = format::ParseChunkKey(k)) chunks[parts->sequence_id].emplace_back(k, v);
    std::set<uint64_t> with_record;
    for (const auto& [k, v] : s_["sequences"]) {
      const auto id = format::ParseIdKey(k);
      if (!id) continue;
      with_record.insert(*id);
      store::SequenceRow row;
      if (Status st = store::DecodeSequence(k, v, &row); !st.ok()) {
        Lost(*id, "its sequence record is damaged (" + st.message() + ")");
        continue;
      }
      if (row.info.id != *id) {
        Lost(*id, "its sequence record holds id " + std::to_string(row.info.id));
        continue;
      }
      std::string why = Check(row, chunks[*id], *kept);
      if (!why.empty()) {
        Lost(*id, why, row.info.name);
        continue;
      }
      for (const auto& [ck, cv] : chunks[*id]) kept->frames[std::string(ck)] = cv;
      kept->sequence_records[*id] = v;
      kept->rows.push_back(std::move(row));
    }
    // Captures known only by a name entry or by frames: their record was on a lost page.
    for (const auto& [id, name] : names_)
      if (!with_record.count(id)) Lost(id, "its sequence record is missing (on a damaged page)", name);
    for (const auto& [id, list] : chunks)
      if (!with_record.count(id) && !names_.count(id))
        Lost(id, std::to_string(list.size()) + " frame chunks but no sequence record");
  }

 private:
  // Why `row` cannot be copied, or "".
  std::string Check(const store::SequenceRow& row, const Records& chunks, const Kept& kept) {
    auto sk = kept.skeleton_values.find(row.info.skeleton_id);
    if (sk == kept.skeleton_values.end())
      return "its skeleton " + std::to_string(row.info.skeleton_id) + " is damaged or missing";
    if (names_taken_.count(row.info.name)) return "its name is taken by another capture copied";
    if (hashes_taken_.count(row.info.content_hash)) return "its content duplicates another capture copied";
    Motion m;
    m.skeleton = sk->second;
    m.source = row.info.source;
    m.frame_time = row.info.frame_time;
    m.frame_count = row.info.frame_count;
    if (m.skeleton.channel_count() != row.info.channel_count) return "its skeleton has another channel count";
    if (chunks.size() != row.chunk_count)
      return std::to_string(chunks.size()) + " of its " + std::to_string(row.chunk_count) + " frame chunks are readable";
    m.values.reserve(static_cast<size_t>(row.info.frame_count) * row.info.channel_count);
    std::string scratch;
    std::vector<float> values;
    uint64_t stored = 0;
    for (uint32_t c = 0; c < chunks.size(); ++c) {
      const auto& [k, v] = chunks[c];
      store::FrameChunk chunk;
      Status st = k == format::ChunkKey(row.info.id, c) ? store::DecodeFrameChunk(k, v, &scratch, &chunk)
                                                        : Status::Corruption("chunk " + std::to_string(c) + " is missing");
      if (st.ok()) st = store::DecodeChunk(chunk, row, c, &values);
      if (!st.ok()) return "frame chunk " + std::to_string(c) + " is damaged (" + st.message() + ")";
      m.values.insert(m.values.end(), values.begin(), values.end());
      stored += v.size();
    }
    if (stored != row.info.stored_bytes) return "its frame records do not add up to its stored size";
    if (store::ContentHash(m) != row.info.content_hash) return "its frames do not match its content hash";
    names_taken_.insert(row.info.name);
    hashes_taken_.insert(row.info.content_hash);
    return "";
  }

  void Lost(uint64_t id, const std::string& why, std::string name = {}) {
    if (name.empty() && names_.count(id)) name = names_.at(id);
    report_->lost.push_back("sequence " + std::to_string(id) + (name.empty() ? "" : " '" + name + "'") + ": " + why);
  }

  const Salvage& s_;
  RecoverReport* report_;
  std::map<uint64_t, std::string> names_;  // id -> name, from the name entries that decode
  std::set<std::string> names_taken_;
  std::set<uint64_t> hashes_taken_;
};

// The meta record of the output: the source's when it decodes, else one
// rebuilt from what was kept; the counters always exceed every id kept.
store::Meta OutputMeta(const Salvage& s, const Kept& kept) {
  store::Meta meta;
  bool decoded = false;
  for (const auto& [k, v] : s["meta"])
    if (k == format::kMetaKey) decoded = store::DecodeMeta(v, &meta).ok();
  if (!decoded) {
    meta = store::Meta();
    meta.library_version = MOTIONDB_VERSION_STRING;
    meta.created_unix_ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                               std::chrono::system_clock::now().time_since_epoch())
                               .count();
    meta.chunk_frames = kept.rows.empty() ? format::kDefaultChunkFrames : kept.rows.front().chunk_frames;
  }
  for (const auto& row : kept.rows) meta.next_sequence_id = std::max(meta.next_sequence_id, row.info.id + 1);
  for (const auto& [id, v] : kept.skeletons) meta.next_skeleton_id = std::max(meta.next_skeleton_id, id + 1);
  return meta;
}

// Writes `records` in transactions of about kBatchBytes: large enough that
// commits (an fsync each) cost little, small enough to keep one transaction's
// dirty pages in memory.
Status PutAll(store::Env& env, const std::vector<std::tuple<Table, std::string, std::string_view>>& records) {
  constexpr size_t kBatchBytes = size_t{32} << 20;
  for (size_t first = 0; first < records.size();) {
    size_t last = first, bytes = 0;
    while (last < records.size() && (last == first || bytes < kBatchBytes))
      bytes += std::get<2>(records[last++]).size();
    MOTIONDB_RETURN_IF_ERROR(env.Write([&](store::WriteTxn& txn) {
      for (size_t i = first; i < last; ++i)
        MOTIONDB_RETURN_IF_ERROR(txn.Put(std::get<0>(records[i]), std::get<1>(records[i]), std::get<2>(records[i])));
      return Status::OK();
    }));
    first = last;
  }
  return Status::OK();
}

Status Write(store::Env& env, const Salvage& s, const Kept& kept) {
  std::set<uint64_t> used;
  for (const auto& row : kept.rows) used.insert(row.info.skeleton_id);
  std::vector<std::string> made;  // the entries written anew (their views point here)
  made.reserve(2 * used.size() + 2 * kept.rows.size());
  std::vector<std::tuple<Table, std::string, std::string_view>> records;
  for (uint64_t id : used) {
    records.emplace_back(Table::kSkeletons, format::IdKey(id), kept.skeletons.at(id));
    const std::string hash_key = format::IdKey(store::SkeletonHash(kept.skeleton_values.at(id)));
    made.push_back(store::EncodeIdRef(RecordType::kSkeletonHashRef, id, hash_key));
    records.emplace_back(Table::kSkeletonHashes, hash_key, made.back());
  }
  for (const auto& row : kept.rows) {
    const uint64_t id = row.info.id;
    records.emplace_back(Table::kSequences, format::IdKey(id), kept.sequence_records.at(id));
    made.push_back(store::EncodeIdRef(RecordType::kNameRef, id, row.info.name));
    records.emplace_back(Table::kNames, row.info.name, made.back());
    const std::string hash_key = format::IdKey(row.info.content_hash);
    made.push_back(store::EncodeIdRef(RecordType::kHashRef, id, hash_key));
    records.emplace_back(Table::kHashes, hash_key, made.back());
  }
  for (const auto& [k, v] : kept.frames) records.emplace_back(Table::kFrames, k, v);
  MOTIONDB_RETURN_IF_ERROR(PutAll(env, records));
  // Last: until the meta record is there, the output is not a database.
  return env.Write([&](store::WriteTxn& txn) {
    return txn.Put(Table::kMeta, format::kMetaKey, store::EncodeMeta(OutputMeta(s, kept)));
  });
}

Status Recover(const std::filesystem::path& from, const std::filesystem::path& to, RecoverReport* report) {
  std::unique_ptr<store::DataFile> file;
  Status s = store::DataFile::Open((from / "data.mdb").string(), &file);
  if (s.IsNotFound()) return Status::NotFound(from.string() + ": no database (no data.mdb)");
  MOTIONDB_RETURN_IF_ERROR(s);
  Salvage salvage;
  uint64_t txnid = 0;
  MOTIONDB_RETURN_IF_ERROR(ReadBest(*file, &salvage, &txnid));
  for (const std::string& p : salvage.walk.problems) report->damage.push_back(p);
  if (salvage.walk.problem_count > salvage.walk.problems.size())
    report->damage.push_back(std::to_string(salvage.walk.problem_count - salvage.walk.problems.size()) +
                             " more problems");
  if (salvage["meta"].empty() && salvage["sequences"].empty())
    return Status::NotSupported(from.string() + ": no motiondb records could be read (not a motiondb database?)");
  Kept kept;
  Recoverer(salvage, report).Run(&kept);
  std::unique_ptr<store::Env> env;
  store::EnvOptions options;
  options.create_if_missing = true;
  MOTIONDB_RETURN_IF_ERROR(store::Env::Open(to.string(), options, &env));
  MOTIONDB_RETURN_IF_ERROR(Write(*env, salvage, kept));
  env.reset();
  report->sequences = kept.rows.size();
  std::set<uint64_t> skeletons;
  for (const auto& row : kept.rows) skeletons.insert(row.info.skeleton_id);
  report->skeletons = skeletons.size();
  // What was written must verify: anything else is a bug of recover itself.
  std::unique_ptr<Database> out;
  OpenOptions read_only;
  read_only.read_only = true;
  MOTIONDB_RETURN_IF_ERROR(Database::Open(to, read_only, &out));
  VerifyReport verify;
  MOTIONDB_RETURN_IF_ERROR(out->Verify(&verify));
  if (!verify.ok()) return Status::IOError(to.string() + ": the recovered database fails verify: " + verify.problems[0]);
  return Status::OK();
}

}  // namespace

Status RecoverDatabase(const std::filesystem::path& from, const std::filesystem::path& to, RecoverReport* report) {
  // The source's damage is the report's business: only the output's is an error.
  return ApiCallAt(to, [&] {
    *report = RecoverReport();
    std::error_code ec;
    if (std::filesystem::exists(to, ec))
      return Status::AlreadyExists(to.string() + ": exists (recover writes a new database)");
    RemoveUnlessKept output{to};
    Status s = Recover(from, to, report);
    output.keep = s.ok();
    return s;
  });
}

}  // namespace motiondb
