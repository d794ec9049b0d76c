// Database::Dump: every record as one JSON object per line (`motiondb dump`):
// the store's tables, then the index's when there is one (dump_index.cc).
// The first line is a header naming the dump version; a record that fails to
// decode is dumped as {"table", "key_hex", "error"} and the dump goes on.
#include <charconv>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "engine/db/database_impl.h"
#include "engine/db/dump_json.h"
#include "engine/store/catalog.h"
#include "engine/store/frame_store.h"
#include "format/keys.h"
#include "motiondb/database.h"

namespace motiondb {

namespace dump {

double ShortestAsDouble(float v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  *r.ptr = '\0';
  return std::strtod(buf, nullptr);
}

nlohmann::json TagsJson(const Tags& tags) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& [k, v] : tags) out.push_back({k, v});
  return out;
}

std::string JsonText(const nlohmann::json& j, int indent) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace dump

namespace {

using dump::ShortestAsDouble;
using dump::TagsJson;
using format::RecordType;
using json = nlohmann::json;
using store::Table;

json SkeletonJson(uint64_t id, const Skeleton& s) {
  json joints = json::array();
  for (const Joint& j : s.joints) {
    json jj = {{"name", j.name}, {"parent", j.parent}, {"offset", j.offset}};
    json channels = json::array();
    for (Channel c : j.channels) channels.push_back(ChannelName(c));
    jj["channels"] = channels;
    if (j.axis != std::array<double, 3>{}) jj["axis"] = {{"angles", j.axis}, {"order", j.axis_order}};
    if (j.end_site) jj["end_site"] = *j.end_site;
    joints.push_back(jj);
  }
  return {{"table", "skeletons"}, {"id", id}, {"name", s.name}, {"angles_in_radians", s.angles_in_radians},
          {"length_unit", s.length_unit}, {"joints", joints}};
}

json SequenceJson(const store::SequenceRow& r) {
  const SequenceInfo& i = r.info;
  return {{"table", "sequences"}, {"id", i.id}, {"name", i.name}, {"skeleton", i.skeleton_id},
          {"source_format", static_cast<int>(i.source)}, {"frame_time", i.frame_time},
          {"frames", i.frame_count}, {"joints", i.joint_count}, {"channels", i.channel_count}, {"chunk_frames", r.chunk_frames},
          {"chunks", r.chunk_count}, {"content_hash", format::HexBytes(format::IdKey(i.content_hash))},
          {"tags", TagsJson(i.tags)}, {"source_path", i.source_path},
          {"ingested_unix_ms", i.ingested_unix_ms}, {"stored_bytes", i.stored_bytes}, {"landmarks", r.landmarks}};
}

class Dumper {
 public:
  Dumper(const store::Txn& txn, const std::function<void(const std::string&)>& line)
      : txn_(txn), line_(line) {}

  Status Run() {
    store::Meta meta;
    Status s = store::LoadMeta(txn_, &meta);
    Emit(json{{"motiondb_dump", dump::kDumpVersion}, {"format_version", s.ok() ? meta.format_version : 0}});
    if (!s.ok()) return Error(Table::kMeta, format::kMetaKey, s), Status::OK();
    Emit(json{{"table", "meta"}, {"magic", store::kMagic}, {"format_version", meta.format_version},
              {"library_version", meta.library_version}, {"created_unix_ms", meta.created_unix_ms},
              {"next_sequence_id", meta.next_sequence_id}, {"next_skeleton_id", meta.next_skeleton_id},
              {"chunk_frames", meta.chunk_frames}, {"params", TagsJson(meta.params)}});
    MOTIONDB_RETURN_IF_ERROR(Each(Table::kSkeletons, [&](std::string_view k, std::string_view v) {
      uint64_t id;
      Skeleton sk;
      Status st = store::DecodeSkeleton(k, v, &id, &sk);
      return st.ok() ? (Emit(SkeletonJson(id, sk)), st) : st;
    }));
    MOTIONDB_RETURN_IF_ERROR(Refs(Table::kSkeletonHashes, RecordType::kSkeletonHashRef));
    MOTIONDB_RETURN_IF_ERROR(Each(Table::kSequences, [&](std::string_view k, std::string_view v) {
      store::SequenceRow row;
      Status st = store::DecodeSequence(k, v, &row);
      if (st.ok()) {
        Emit(SequenceJson(row));
        sequences_[row.info.id] = row;
      }
      return st;
    }));
    MOTIONDB_RETURN_IF_ERROR(Refs(Table::kNames, RecordType::kNameRef));
    MOTIONDB_RETURN_IF_ERROR(Refs(Table::kHashes, RecordType::kHashRef));
    MOTIONDB_RETURN_IF_ERROR(Each(Table::kFrames, [&](std::string_view k, std::string_view v) { return Chunk(k, v); }));
    return Index();
  }

 private:
  void Emit(const json& record) { line_(dump::JsonText(record)); }

  void Error(Table t, std::string_view key, const Status& s) {
    Emit(json{{"table", store::TableName(t)}, {"key_hex", format::HexBytes(key)}, {"error", s.message()}});
  }

  Status Each(Table t, const std::function<Status(std::string_view, std::string_view)>& fn) {
    return txn_.Scan(t, "", [&](std::string_view k, std::string_view v) {
      Status s = fn(k, v);
      if (!s.ok()) Error(t, k, s);
      return true;
    });
  }

  Status Refs(Table t, RecordType type) {
    return Each(t, [&](std::string_view k, std::string_view v) {
      uint64_t id;
      Status s = store::DecodeIdRef(type, k, v, &id);
      if (s.ok()) {
        json j = {{"table", store::TableName(t)}, {"id", id}};
        if (t == Table::kNames) j["name"] = std::string(k); else j["key_hex"] = format::HexBytes(k);
        Emit(j);
      }
      return s;
    });
  }

  // The index's records, when the database has an index.
  Status Index() {
    std::string_view value;
    Status s = txn_.Get(Table::kMeta, format::kIndexMetaKey, &value);
    if (s.IsNotFound()) return Status::OK();
    MOTIONDB_RETURN_IF_ERROR(s);
    index::IndexMeta meta;
    s = index::DecodeIndexMeta(value, &meta);
    if (s.ok()) {
      Emit(dump::IndexMetaJson(meta));
      // Records of another layout are not read by today's rules: one line
      // says which layout, and the records wait for a rebuild.
      if (Status layout = index::CheckIndexLayout(meta.params); !layout.ok())
        return Error(Table::kMeta, format::kIndexMetaKey, layout), Status::OK();
    } else {
      Error(Table::kMeta, format::kIndexMetaKey, s);
    }
    MOTIONDB_RETURN_IF_ERROR(Each(Table::kSegments, [&](std::string_view k, std::string_view v) {
      index::SequenceIndex si;
      Status st = index::DecodeSequenceIndex(k, v, &si);
      return st.ok() ? (Emit(dump::SequenceIndexJson(si)), st) : st;
    }));
    MOTIONDB_RETURN_IF_ERROR(Each(Table::kSignatures, [&](std::string_view k, std::string_view v) {
      features::SequenceSignature signature;
      Status st = index::DecodeSignature(k, v, &signature);
      return st.ok() ? (Emit(dump::SignatureJson(*format::ParseIdKey(k), signature)), st) : st;
    }));
    MOTIONDB_RETURN_IF_ERROR(Each(Table::kSummaries, [&](std::string_view k, std::string_view v) {
      index::SummaryBlock block;
      Status st = index::DecodeSummaryBlock(k, v, &block);
      return st.ok() ? (Emit(dump::SummaryBlockJson(block)), st) : st;
    }));
    MOTIONDB_RETURN_IF_ERROR(Each(Table::kPatterns, [&](std::string_view k, std::string_view v) {
      index::PatternRow p;
      Status st = index::DecodePattern(k, v, &p);
      return st.ok() ? (Emit(dump::PatternJson(p)), st) : st;
    }));
    MOTIONDB_RETURN_IF_ERROR(Each(Table::kPatternLists, [&](std::string_view k, std::string_view v) {
      index::PatternList l;
      Status st = index::DecodePatternList(k, v, &l);
      return st.ok() ? (Emit(dump::PatternListJson(l)), st) : st;
    }));
    return Each(Table::kPostings, [&](std::string_view k, std::string_view v) {
      std::vector<index::PostingEntry> entries;
      Status st = index::DecodePosting(k, v, &entries);
      const auto key = format::ParsePostingChunkKey(k);
      if (st.ok() && !key) st = Status::Corruption("posting chunk key of " + std::to_string(k.size()) + " bytes");
      return st.ok() ? (Emit(dump::PostingJson(*key, entries)), st) : st;
    });
  }

  Status Chunk(std::string_view k, std::string_view v) {
    store::FrameChunk chunk;
    MOTIONDB_RETURN_IF_ERROR(store::DecodeFrameChunk(k, v, &scratch_, &chunk));
    auto it = sequences_.find(chunk.sequence_id);
    if (it == sequences_.end()) return Status::Corruption("frame chunk of a missing sequence");
    std::vector<float> values;
    MOTIONDB_RETURN_IF_ERROR(store::DecodeChunk(chunk, it->second, chunk.chunk_index, &values));
    json frames = json::array();
    for (uint32_t f = 0; f < chunk.frame_count; ++f) {
      json row = json::array();
      for (uint32_t c = 0; c < chunk.channel_count; ++c)
        row.push_back(ShortestAsDouble(values[static_cast<size_t>(f) * chunk.channel_count + c]));
      frames.push_back(std::move(row));
    }
    Emit(json{{"table", "frames"}, {"sequence", chunk.sequence_id}, {"chunk", chunk.chunk_index},
              {"first_frame", chunk.first_frame}, {"values", frames}});
    return Status::OK();
  }

  const store::Txn& txn_;
  const std::function<void(const std::string&)>& line_;
  std::map<uint64_t, store::SequenceRow> sequences_;
  std::string scratch_;
};

}  // namespace

Status Database::Dump(const std::function<void(const std::string&)>& line) const {
  return impl_->Call([&] {
    std::unique_ptr<store::ReadTxn> txn;
    MOTIONDB_RETURN_IF_ERROR(impl_->env->BeginRead(&txn));
    return Dumper(*txn, line).Run();
  });
}

}  // namespace motiondb
