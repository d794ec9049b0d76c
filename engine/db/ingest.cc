// Database::Ingest: one write transaction (Database::Remove is in remove.cc).
//
// Ingest does its CPU work (validation, content hash, frame encoding) before it
// opens the write transaction, so the writer lock is held only for the puts.
#include <chrono>
#include <cmath>

#include "engine/store/catalog.h"
#include "engine/body/body_map.h"
#include "engine/db/database_impl.h"
#include "engine/index/analysis.h"
#include "engine/index/index_store.h"
#include "engine/store/frame_store.h"
#include "format/keys.h"
#include "motiondb/database.h"
#include "motiondb/kinematics.h"

namespace motiondb {

namespace {

using format::RecordType;
using store::Table;

// Finds the stored skeleton equal to `skeleton`, or stores it under a new id.
Status InternSkeleton(store::WriteTxn& txn, store::Meta& meta, const Skeleton& skeleton, uint64_t* id) {
  const std::string hash_key = format::IdKey(store::SkeletonHash(skeleton));
  std::string_view value;
  Status s = txn.Get(Table::kSkeletonHashes, hash_key, &value);
  if (s.ok()) return store::DecodeIdRef(RecordType::kSkeletonHashRef, hash_key, value, id);
  if (!s.IsNotFound()) return s;
  *id = meta.next_skeleton_id++;
  const std::string key = format::IdKey(*id);
  MOTIONDB_RETURN_IF_ERROR(txn.Put(Table::kSkeletons, key, store::EncodeSkeleton(*id, skeleton, key)));
  return txn.Put(Table::kSkeletonHashes, hash_key,
                 store::EncodeIdRef(RecordType::kSkeletonHashRef, *id, hash_key));
}

// The index as of now, if there is one (read outside the write transaction so
// the expensive analysis can run before it).
Status PeekIndex(store::Env& env, index::IndexMeta* meta, bool* exists) {
  std::unique_ptr<store::ReadTxn> txn;
  MOTIONDB_RETURN_IF_ERROR(env.BeginRead(&txn));
  return index::LoadIndexMeta(*txn, meta, exists);
}

// Adds the sequence to the index inside the ingest's transaction. `analysis`
// is computed with `analysed_with`; if the index changed parameters since (a
// rebuild raced this ingest), it is recomputed here.
Status IndexInTxn(Database::Impl& impl, store::WriteTxn& txn, uint64_t id, const Motion& motion,
                  const body::BodyMap& map, const index::IndexParams& analysed_with,
                  index::SequenceAnalysis* analysis, bool* analysed) {
  index::IndexMeta meta;
  bool exists = false;
  MOTIONDB_RETURN_IF_ERROR(index::LoadIndexMeta(txn, &meta, &exists));
  if (!exists) return Status::OK();
  MOTIONDB_RETURN_IF_ERROR(index::CheckIndexVersion(meta.params));
  if (!*analysed || index::ParamsToTags(meta.params) != index::ParamsToTags(analysed_with)) {
    MOTIONDB_RETURN_IF_ERROR(index::AnalyzeMotion(motion, map, meta.params, index::AllNodes(), analysis));
    *analysed = true;
  }
  std::lock_guard<std::mutex> lock(impl.writer_mutex);
  if (impl.writer_generation != meta.generation || impl.writer_libraries.size() != kNodeCount) {
    impl.writer_libraries = index::EmptyLibraries();
    for (int n = 0; n < kNodeCount; ++n)
      MOTIONDB_RETURN_IF_ERROR(index::LoadLibrary(txn, static_cast<Node>(n), meta, &impl.writer_libraries[n]));
  }
  impl.writer_generation = 0;  // dirty until the commit succeeds
  MOTIONDB_RETURN_IF_ERROR(index::IndexSequence(txn, meta, impl.writer_libraries, id, map, *analysis));
  ++meta.generation;
  MOTIONDB_RETURN_IF_ERROR(txn.Put(Table::kMeta, format::kIndexMetaKey, index::EncodeIndexMeta(meta)));
  impl.writer_generation = meta.generation;  // provisional: reset below if the commit fails
  return Status::OK();
}

}  // namespace

Status Database::Ingest(const Motion& motion, const IngestOptions& options, IngestResult* result) try {
  if (options.name.empty()) return Status::InvalidArgument("a sequence needs a name");
  if (options.name.size() > 400) return Status::InvalidArgument("sequence name longer than 400 bytes");
  MOTIONDB_RETURN_IF_ERROR(ValidateMotion(motion).WithContext(options.name));

  // A database of human motion: a rig that does not map onto the body is refused.
  body::BodyMap map;
  body::MappingOverride mapping;
  if (!options.body_mapping.empty())
    MOTIONDB_RETURN_IF_ERROR(body::ReadMappingFile(options.body_mapping, "mapping file", &mapping));
  MOTIONDB_RETURN_IF_ERROR(body::MapMotion(motion, options.body_mapping.empty() ? nullptr : &mapping, &map)
                               .WithContext(options.name));
  // With an index, analyse before taking the writer lock.
  index::IndexMeta index_meta;
  bool indexed = false, analysed = false;
  index::SequenceAnalysis analysis;
  MOTIONDB_RETURN_IF_ERROR(store::AsDamage(PeekIndex(*impl_->env, &index_meta, &indexed), impl_->data_file));
  // An index of other features refuses in IndexInTxn: no analysis for it.
  if (indexed && index::CheckIndexVersion(index_meta.params).ok()) {
    MOTIONDB_RETURN_IF_ERROR(
        index::AnalyzeMotion(motion, map, index_meta.params, index::AllNodes(), &analysis).WithContext(options.name));
    analysed = true;
  }

  const uint64_t content_hash = store::ContentHash(motion);
  const uint32_t chunk_frames = impl_->meta.chunk_frames;
  std::vector<std::string> chunks;
  MOTIONDB_RETURN_IF_ERROR(store::EncodeChunks(motion.values, motion.frame_count,
                                               static_cast<uint32_t>(motion.channel_count()), chunk_frames,
                                               &chunks));
  const int64_t now_ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                             std::chrono::system_clock::now().time_since_epoch())
                             .count();

  Status s = impl_->env->Write([&](store::WriteTxn& txn) -> Status {
    *result = IngestResult();
    const std::string hash_key = format::IdKey(content_hash);
    std::string_view value;
    Status s = txn.Get(Table::kHashes, hash_key, &value);
    if (s.ok()) {
      // Identical content: report the stored sequence, write nothing.
      uint64_t id = 0;
      MOTIONDB_RETURN_IF_ERROR(store::DecodeIdRef(RecordType::kHashRef, hash_key, value, &id));
      store::SequenceRow existing;
      MOTIONDB_RETURN_IF_ERROR(store::LoadSequence(txn, id, &existing));
      result->id = id;
      result->duplicate = true;
      result->duplicate_name = existing.info.name;
      return Status::OK();
    }
    if (!s.IsNotFound()) return s;
    s = txn.Get(Table::kNames, options.name, &value);
    if (s.ok()) return Status::AlreadyExists(options.name + ": a different capture is stored under this name");
    if (!s.IsNotFound()) return s;

    store::Meta meta;
    MOTIONDB_RETURN_IF_ERROR(store::LoadMeta(txn, &meta));
    store::SequenceRow row;
    SequenceInfo& info = row.info;
    MOTIONDB_RETURN_IF_ERROR(InternSkeleton(txn, meta, motion.skeleton, &info.skeleton_id));
    info.id = meta.next_sequence_id++;
    info.name = options.name;
    info.frame_count = motion.frame_count;
    info.frame_time = motion.frame_time;
    info.joint_count = static_cast<uint32_t>(motion.skeleton.joints.size());
    info.channel_count = static_cast<uint32_t>(motion.channel_count());
    info.source = motion.source;
    info.tags = options.tags;
    info.content_hash = content_hash;
    info.source_path = options.source_path;
    info.ingested_unix_ms = now_ms;
    row.chunk_frames = chunk_frames;
    row.chunk_count = static_cast<uint32_t>(chunks.size());
    row.landmarks.assign(map.landmarks.begin(), map.landmarks.end());

    for (uint32_t c = 0; c < chunks.size(); ++c) {
      store::FrameChunk chunk;
      chunk.sequence_id = info.id;
      chunk.chunk_index = c;
      chunk.first_frame = c * chunk_frames;
      chunk.frame_count = std::min(chunk_frames, motion.frame_count - chunk.first_frame);
      chunk.channel_count = info.channel_count;
      chunk.data = chunks[c];
      const std::string key = format::ChunkKey(info.id, c);
      const std::string sealed = store::EncodeFrameChunk(chunk, key);
      info.stored_bytes += sealed.size();
      MOTIONDB_RETURN_IF_ERROR(txn.Put(Table::kFrames, key, sealed));
    }
    const std::string key = format::IdKey(info.id);
    MOTIONDB_RETURN_IF_ERROR(txn.Put(Table::kSequences, key, store::EncodeSequence(row, key)));
    MOTIONDB_RETURN_IF_ERROR(
        txn.Put(Table::kNames, info.name, store::EncodeIdRef(RecordType::kNameRef, info.id, info.name)));
    MOTIONDB_RETURN_IF_ERROR(
        txn.Put(Table::kHashes, hash_key, store::EncodeIdRef(RecordType::kHashRef, info.id, hash_key)));
    MOTIONDB_RETURN_IF_ERROR(txn.Put(Table::kMeta, format::kMetaKey, store::EncodeMeta(meta)));
    MOTIONDB_RETURN_IF_ERROR(IndexInTxn(*impl_, txn, info.id, motion, map, index_meta.params, &analysis, &analysed));
    result->id = info.id;
    return Status::OK();
  });
  if (!s.ok()) {
    std::lock_guard<std::mutex> lock(impl_->writer_mutex);
    impl_->writer_generation = 0;  // the libraries may hold this failed write's patterns
  }
  return store::AsDamage(s, impl_->data_file);
} catch (...) {
  return CurrentExceptionStatus(impl_->data_file);
}

}  // namespace motiondb
