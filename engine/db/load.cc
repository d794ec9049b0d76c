// LoadDatabase: a new database from the JSON lines of Database::Dump
// (`motiondb load`). Each store record is rebuilt from its line and sealed
// under its own key again; frames are re-encoded from their values and must
// hash to the sequence's content hash, so a load is exact or fails. The meta
// record is written last: until it is, the output is not a database.
#include <charconv>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "engine/db/api_call.h"
#include "engine/db/dump_json.h"
#include "engine/features/features.h"
#include "engine/index/builder.h"
#include "engine/index/index_store.h"
#include "engine/store/catalog.h"
#include "engine/store/frame_store.h"
#include "format/keys.h"
#include "motiondb/maintenance.h"

namespace motiondb {

namespace {

using format::RecordType;
using json = nlohmann::json;
using store::Table;

// Transactions of a load hold about this many bytes of records: large enough
// that commits (one fsync each) cost little, small enough to keep the dirty
// pages of one transaction in memory.
constexpr size_t kBatchBytes = size_t{32} << 20;

Status BadLine(uint64_t line, const std::string& why) {
  return Status::InvalidArgument("dump line " + std::to_string(line) + ": " + why);
}

std::string FromHex(const std::string& hex) {
  std::string out;
  if (hex.size() % 2) throw std::invalid_argument("odd hex length");
  for (size_t i = 0; i < hex.size(); i += 2) {
    unsigned v = 0;
    auto [p, ec] = std::from_chars(hex.data() + i, hex.data() + i + 2, v, 16);
    if (ec != std::errc() || p != hex.data() + i + 2) throw std::invalid_argument("bad hex '" + hex + "'");
    out.push_back(static_cast<char>(v));
  }
  return out;
}

Channel ParseChannel(const std::string& name) {
  for (int c = 0; c < kChannelKinds; ++c)
    if (ChannelName(static_cast<Channel>(c)) == name) return static_cast<Channel>(c);
  throw std::invalid_argument("unknown channel '" + name + "'");
}

Skeleton SkeletonFromJson(const json& j) {
  Skeleton s;
  s.name = j.at("name").get<std::string>();
  s.angles_in_radians = j.at("angles_in_radians").get<bool>();
  s.length_unit = j.at("length_unit").get<double>();
  for (const json& jj : j.at("joints")) {
    Joint joint;
    joint.name = jj.at("name").get<std::string>();
    joint.parent = jj.at("parent").get<int32_t>();
    joint.offset = jj.at("offset").get<std::array<double, 3>>();
    for (const json& c : jj.at("channels")) joint.channels.push_back(ParseChannel(c.get<std::string>()));
    if (jj.contains("axis")) {
      joint.axis = jj["axis"].at("angles").get<std::array<double, 3>>();
      joint.axis_order = jj["axis"].at("order").get<std::string>();
    }
    if (jj.contains("end_site")) joint.end_site = jj["end_site"].get<std::array<double, 3>>();
    s.joints.push_back(std::move(joint));
  }
  return s;
}

// A sequence whose frames are being gathered from its chunk lines.
struct Pending {
  store::SequenceRow row;
  std::vector<float> values;
  uint32_t next_chunk = 0;
};

class Loader {
 public:
  Loader(store::Env& env, LoadReport* report) : env_(env), report_(report) {}

  Status Line(uint64_t n, const std::string& text) {
    ++report_->records;
    json j;
    try {
      j = json::parse(text);
    } catch (const json::exception& e) {
      return BadLine(n, std::string("not JSON: ") + e.what());
    }
    try {
      return Record(n, j);
    } catch (const json::exception& e) {
      return BadLine(n, e.what());
    } catch (const std::invalid_argument& e) {
      return BadLine(n, e.what());
    }
  }

  Status Finish(uint64_t n) {
    if (!header_) return BadLine(n, "the dump is empty (no header line)");
    if (!meta_) return BadLine(n, "the dump holds no meta record");
    while (!pending_.empty()) {  // the last sequence read, and those without frames
      const Pending& p = pending_.begin()->second;
      if (p.next_chunk != p.row.chunk_count)
        return BadLine(n, "sequence " + std::to_string(p.row.info.id) + " has " + std::to_string(p.next_chunk) +
                              " of its " + std::to_string(p.row.chunk_count) + " frame chunks");
      current_ = p.row.info.id;
      MOTIONDB_RETURN_IF_ERROR(FinishSequence(n));
    }
    if (names_ != report_->sequences || hashes_ != report_->sequences)
      return BadLine(n, std::to_string(names_) + " name and " + std::to_string(hashes_) + " hash entries for " +
                            std::to_string(report_->sequences) + " sequences");
    MOTIONDB_RETURN_IF_ERROR(Flush());
    MOTIONDB_RETURN_IF_ERROR(env_.Write([&](store::WriteTxn& txn) {
      return txn.Put(Table::kMeta, format::kMetaKey, store::EncodeMeta(*meta_));
    }));
    if (index_) MOTIONDB_RETURN_IF_ERROR(RebuildIndex());
    return Status::OK();
  }

 private:
  Status Record(uint64_t n, const json& j) {
    if (!header_) {
      if (!j.contains("motiondb_dump")) return BadLine(n, "not a motiondb dump (no header)");
      const int version = j["motiondb_dump"].get<int>();
      if (version != 2)
        return BadLine(n, "dump version " + std::to_string(version) + " (this motiondb loads version 2; dump " +
                              "the database again with this motiondb)");
      const uint32_t format = j.at("format_version").get<uint32_t>();
      if (format < 1 || format > store::kFormatVersion)
        return BadLine(n, "database format version " + std::to_string(format) + " (this motiondb reads 1.." +
                              std::to_string(store::kFormatVersion) + ")");
      header_ = true;
      return Status::OK();
    }
    if (j.contains("error"))
      return BadLine(n, "the dumped database had a damaged record (" + j["error"].get<std::string>() +
                            "): `motiondb recover` salvages such a database");
    const std::string table = j.at("table").get<std::string>();
    if (table == "meta") return j.contains("key") ? IndexMeta(n, j) : Meta(n, j);
    if (!meta_) return BadLine(n, "a " + table + " record before the meta record");
    if (table == "skeletons") return Skeletons(n, j);
    if (table == "skeleton_hashes") return SkeletonHash(n, j);
    if (table == "sequences") return Sequence(n, j);
    if (table == "names") return Name(n, j);
    if (table == "hashes") return Hash(n, j);
    if (table == "frames") return Frames(n, j);
    if (table == "segments" || table == "signatures" || table == "summaries" || table == "patterns" ||
        table == "pattern_lists" || table == "postings")
      return Status::OK();  // derived from the captures: the index is rebuilt (Finish)
    return BadLine(n, "unknown table '" + table + "'");
  }

  static Tags TagsFromJson(const json& j) {
    Tags tags;
    for (const json& kv : j) tags.emplace_back(kv.at(0).get<std::string>(), kv.at(1).get<std::string>());
    return tags;
  }

  Status Meta(uint64_t n, const json& j) {
    if (meta_) return BadLine(n, "a second meta record");
    if (j.at("magic").get<std::string>() != store::kMagic) return BadLine(n, "bad magic");
    store::Meta m;
    m.format_version = j.at("format_version").get<uint32_t>();
    m.library_version = j.at("library_version").get<std::string>();
    m.created_unix_ms = j.at("created_unix_ms").get<int64_t>();
    m.next_sequence_id = j.at("next_sequence_id").get<uint64_t>();
    m.next_skeleton_id = j.at("next_skeleton_id").get<uint64_t>();
    m.chunk_frames = j.at("chunk_frames").get<uint32_t>();
    m.params = TagsFromJson(j.at("params"));
    if (m.chunk_frames == 0) return BadLine(n, "chunk_frames is 0");
    meta_ = m;
    return Status::OK();
  }

  Status IndexMeta(uint64_t n, const json& j) {
    if (j["key"].get<std::string>() != format::kIndexMetaKey) return BadLine(n, "unknown meta key");
    index::IndexParams params;
    const Status s = index::ParamsFromTags(TagsFromJson(j.at("params")), &params);
    if (!s.ok()) return BadLine(n, s.message());
    index_ = params;
    index_generation_ = j.at("generation").get<uint64_t>();
    return Status::OK();
  }

  Status Skeletons(uint64_t n, const json& j) {
    const uint64_t id = j.at("id").get<uint64_t>();
    if (id == 0 || id >= meta_->next_skeleton_id) return BadLine(n, "skeleton id " + std::to_string(id) + " is beyond the counter");
    Loaded& loaded = skeletons_[id];
    loaded.skeleton = SkeletonFromJson(j);
    loaded.hash = store::SkeletonHash(loaded.skeleton);
    const std::string key = format::IdKey(id);
    return Put(Table::kSkeletons, key, store::EncodeSkeleton(id, loaded.skeleton, key));
  }

  Status SkeletonHash(uint64_t n, const json& j) {
    const uint64_t id = j.at("id").get<uint64_t>();
    const std::string key = FromHex(j.at("key_hex").get<std::string>());
    auto it = skeletons_.find(id);
    if (it == skeletons_.end() || key != format::IdKey(it->second.hash))
      return BadLine(n, "skeleton hash entry for skeleton " + std::to_string(id) + " does not match its skeleton");
    return Put(Table::kSkeletonHashes, key, store::EncodeIdRef(RecordType::kSkeletonHashRef, id, key));
  }

  Status Sequence(uint64_t n, const json& j) {
    Pending p;
    SequenceInfo& i = p.row.info;
    i.id = j.at("id").get<uint64_t>();
    i.name = j.at("name").get<std::string>();
    i.skeleton_id = j.at("skeleton").get<uint64_t>();
    const int source = j.at("source_format").get<int>();
    if (source != 0 && source != 1) return BadLine(n, "unknown source format " + std::to_string(source));
    i.source = static_cast<SourceFormat>(source);
    i.frame_time = j.at("frame_time").get<double>();
    i.frame_count = j.at("frames").get<uint32_t>();
    i.joint_count = j.at("joints").get<uint32_t>();
    i.channel_count = j.at("channels").get<uint32_t>();
    p.row.chunk_frames = j.at("chunk_frames").get<uint32_t>();
    p.row.chunk_count = j.at("chunks").get<uint32_t>();
    i.content_hash = format::GetBigEndian(FromHex(j.at("content_hash").get<std::string>()), 0, 8);
    i.tags = TagsFromJson(j.at("tags"));
    i.source_path = j.at("source_path").get<std::string>();
    i.ingested_unix_ms = j.at("ingested_unix_ms").get<int64_t>();
    p.row.landmarks = j.at("landmarks").get<std::vector<int32_t>>();
    if (i.id == 0 || i.id >= meta_->next_sequence_id) return BadLine(n, "sequence id " + std::to_string(i.id) + " is beyond the counter");
    auto sk = skeletons_.find(i.skeleton_id);
    if (sk == skeletons_.end()) return BadLine(n, "sequence " + std::to_string(i.id) + " names a missing skeleton");
    if (sk->second.skeleton.channel_count() != i.channel_count || sk->second.skeleton.joints.size() != i.joint_count) return BadLine(n, "sequence " + std::to_string(i.id) + " disagrees with its skeleton");
    if (p.row.chunk_frames != meta_->chunk_frames) return BadLine(n, "a chunk size other than the database's");
    const uint64_t chunks = (uint64_t{i.frame_count} + p.row.chunk_frames - 1) / p.row.chunk_frames;
    if (p.row.chunk_count != chunks) return BadLine(n, "chunk count disagrees with the frame count");
    // Frames arrive as chunk lines; their memory grows with the values read.
    if (!pending_.emplace(i.id, std::move(p)).second) return BadLine(n, "sequence " + std::to_string(i.id) + " twice");
    ++report_->sequences;
    return Status::OK();
  }

  Status Name(uint64_t n, const json& j) {
    const uint64_t id = j.at("id").get<uint64_t>();
    const std::string name = j.at("name").get<std::string>();
    auto it = pending_.find(id);
    if (it == pending_.end() || it->second.row.info.name != name)
      return BadLine(n, "name '" + name + "' does not match sequence " + std::to_string(id));
    ++names_;
    return Put(Table::kNames, name, store::EncodeIdRef(RecordType::kNameRef, id, name));
  }

  Status Hash(uint64_t n, const json& j) {
    const uint64_t id = j.at("id").get<uint64_t>();
    const std::string key = FromHex(j.at("key_hex").get<std::string>());
    auto it = pending_.find(id);
    if (it == pending_.end() || key != format::IdKey(it->second.row.info.content_hash))
      return BadLine(n, "hash entry does not match sequence " + std::to_string(id));
    ++hashes_;
    return Put(Table::kHashes, key, store::EncodeIdRef(RecordType::kHashRef, id, key));
  }

  Status Frames(uint64_t n, const json& j) {
    const uint64_t id = j.at("sequence").get<uint64_t>();
    if (current_ != id) {
      MOTIONDB_RETURN_IF_ERROR(FinishSequence(n));
      current_ = id;
    }
    auto it = pending_.find(id);
    if (it == pending_.end()) return BadLine(n, "frames of sequence " + std::to_string(id) + ", which the dump lacks");
    Pending& p = it->second;
    const uint32_t chunk = j.at("chunk").get<uint32_t>();
    const uint32_t first = j.at("first_frame").get<uint32_t>();
    if (chunk != p.next_chunk || chunk >= p.row.chunk_count || uint64_t{chunk} * p.row.chunk_frames != first)
      return BadLine(n, "frame chunk " + std::to_string(chunk) + " of sequence " + std::to_string(id) + " is out of order");
    const uint32_t frames = std::min(p.row.chunk_frames, p.row.info.frame_count - first);
    const json& rows = j.at("values");
    if (rows.size() != frames) return BadLine(n, "frame chunk holds " + std::to_string(rows.size()) + " frames, expected " + std::to_string(frames));
    for (const json& row : rows) {
      if (row.size() != p.row.info.channel_count) return BadLine(n, "a frame of " + std::to_string(row.size()) + " values");
      for (const json& v : row) p.values.push_back(static_cast<float>(v.get<double>()));
    }
    ++p.next_chunk;
    return Status::OK();
  }

  // Encodes the frames of the sequence whose chunks just ended, checks them
  // against its content hash and queues its records.
  Status FinishSequence(uint64_t n) {
    auto it = pending_.find(current_);
    if (it == pending_.end()) return Status::OK();
    Pending& p = it->second;
    if (p.next_chunk != p.row.chunk_count) return Status::OK();  // Finish reports the missing chunks
    store::SequenceRow& row = p.row;
    Motion m;
    m.skeleton = skeletons_.at(row.info.skeleton_id).skeleton;
    m.source = row.info.source;
    m.frame_time = row.info.frame_time;
    m.frame_count = row.info.frame_count;
    m.values = std::move(p.values);
    if (store::ContentHash(m) != row.info.content_hash)
      return BadLine(n, "the frames of sequence " + std::to_string(row.info.id) + " do not match its content hash");
    std::vector<std::string> chunks;
    MOTIONDB_RETURN_IF_ERROR(store::EncodeChunks(m.values, m.frame_count, row.info.channel_count, row.chunk_frames, &chunks));
    row.info.stored_bytes = 0;
    for (uint32_t c = 0; c < chunks.size(); ++c) {
      store::FrameChunk chunk;
      chunk.sequence_id = row.info.id;
      chunk.chunk_index = c;
      chunk.first_frame = c * row.chunk_frames;
      chunk.frame_count = std::min(row.chunk_frames, row.info.frame_count - chunk.first_frame);
      chunk.channel_count = row.info.channel_count;
      chunk.data = chunks[c];
      const std::string key = format::ChunkKey(row.info.id, c);
      std::string sealed = store::EncodeFrameChunk(chunk, key);
      row.info.stored_bytes += sealed.size();
      MOTIONDB_RETURN_IF_ERROR(Put(Table::kFrames, key, std::move(sealed)));
    }
    const std::string key = format::IdKey(row.info.id);
    MOTIONDB_RETURN_IF_ERROR(Put(Table::kSequences, key, store::EncodeSequence(row, key)));
    pending_.erase(it);
    return Status::OK();
  }

  Status Put(Table t, std::string key, std::string value) {
    batch_bytes_ += key.size() + value.size();
    batch_.push_back({t, std::move(key), std::move(value)});
    return batch_bytes_ >= kBatchBytes ? Flush() : Status::OK();
  }

  Status Flush() {
    if (batch_.empty()) return Status::OK();
    MOTIONDB_RETURN_IF_ERROR(env_.Write([&](store::WriteTxn& txn) {
      for (const auto& r : batch_) MOTIONDB_RETURN_IF_ERROR(txn.Put(r.table, r.key, r.value));
      return Status::OK();
    }));
    batch_.clear();
    batch_bytes_ = 0;
    return Status::OK();
  }

  // The index from the loaded captures, with the dump's parameters (and its
  // generation, so an index that BuildIndex made dumps the same again).
  Status RebuildIndex() {
    index::IndexParams params = *index_;
    params.features_version = features::kFeaturesVersion;  // the build computes them anew
    params.layout_version = index::kIndexLayoutVersion;
    index::BuildReport build;
    MOTIONDB_RETURN_IF_ERROR(index::BuildIndex(env_, params, {}, &build));
    MOTIONDB_RETURN_IF_ERROR(env_.Write([&](store::WriteTxn& txn) {
      index::IndexMeta meta;
      bool exists = false;
      MOTIONDB_RETURN_IF_ERROR(index::LoadIndexMeta(txn, &meta, &exists));
      meta.generation = index_generation_;
      return txn.Put(Table::kMeta, format::kIndexMetaKey, index::EncodeIndexMeta(meta));
    }));
    report_->index = true;
    return Status::OK();
  }

  struct Queued {
    Table table;
    std::string key, value;
  };

  store::Env& env_;
  LoadReport* report_;
  bool header_ = false;
  std::optional<store::Meta> meta_;
  std::optional<index::IndexParams> index_;
  uint64_t index_generation_ = 0;
  struct Loaded {
    Skeleton skeleton;
    uint64_t hash = 0;
  };
  std::map<uint64_t, Loaded> skeletons_;
  std::map<uint64_t, Pending> pending_;             // sequences whose frames are not all read
  uint64_t current_ = 0;                            // the sequence of the last chunk line
  uint64_t names_ = 0, hashes_ = 0;
  std::vector<Queued> batch_;
  size_t batch_bytes_ = 0;
};

Status Load(const std::filesystem::path& to, const std::function<bool(std::string*)>& next_line,
            LoadReport* report) {
  std::unique_ptr<store::Env> env;
  store::EnvOptions options;
  options.create_if_missing = true;
  MOTIONDB_RETURN_IF_ERROR(store::Env::Open(to.string(), options, &env));
  Loader loader(*env, report);
  std::string line;
  uint64_t n = 0;
  while (next_line(&line)) {
    ++n;
    if (line.empty()) continue;
    MOTIONDB_RETURN_IF_ERROR(loader.Line(n, line));
  }
  return loader.Finish(n);
}

}  // namespace

Status LoadDatabase(const std::filesystem::path& to, const std::function<bool(std::string*)>& next_line,
                    LoadReport* report) {
  return ApiCallAt(to, [&] {
    *report = LoadReport();
    std::error_code ec;
    if (std::filesystem::exists(to, ec))
      return Status::AlreadyExists(to.string() + ": exists (load writes a new database)");
    RemoveUnlessKept output{to};
    Status s = Load(to, next_line, report);
    output.keep = s.ok();
    return s;
  });
}

}  // namespace motiondb
