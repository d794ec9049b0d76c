// Database::Prepare, IngestPrepared and Ingest (Database::Remove is in remove.cc).
//
// An ingest does its CPU work (validation, body map, content hash, frame
// encoding, the index's analysis) in Prepare, outside any transaction, so the
// writer lock is held only for lookups and puts, and bulk ingest can prepare
// captures on every core while one thread writes. IngestPrepared stores
// several prepared captures in one transaction: one commit (one fsync) for
// all of them.
#include <chrono>
#include <cmath>

#include "engine/store/catalog.h"
#include "engine/body/body_map.h"
#include "engine/db/api_call.h"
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

}  // namespace

// What Prepare computes for one capture: everything an ingest needs that is
// CPU work, so the write transaction only looks up and puts.
struct PreparedCapture::Impl {
  Motion motion;
  std::string name, source_path;
  Tags tags;
  body::BodyMap map;
  uint64_t content_hash = 0;
  // Empty when Prepare found the content stored already (the commit then
  // reports the duplicate; should it have been removed meanwhile, the commit
  // encodes and analyses the capture itself).
  std::vector<std::string> chunks;
  uint32_t chunk_frames = 0;
  bool encoded = false;
  // With an index: the analysis, for the parameters `analysed_with`.
  index::SequenceAnalysis analysis;
  index::IndexParams analysed_with;
  bool analysed = false;
};

PreparedCapture::PreparedCapture() = default;
PreparedCapture::~PreparedCapture() = default;
PreparedCapture::PreparedCapture(PreparedCapture&&) noexcept = default;
PreparedCapture& PreparedCapture::operator=(PreparedCapture&&) noexcept = default;

const std::string& PreparedCapture::name() const {
  static const std::string kNone;
  return impl_ ? impl_->name : kNone;
}
uint32_t PreparedCapture::frames() const { return impl_ ? impl_->motion.frame_count : 0; }
uint64_t PreparedCapture::encoded_bytes() const {
  uint64_t n = 0;
  if (impl_)
    for (const std::string& c : impl_->chunks) n += c.size();
  return n;
}

namespace {

Status EncodeFrames(PreparedCapture::Impl& p) {
  p.chunks.clear();
  MOTIONDB_RETURN_IF_ERROR(store::EncodeChunks(p.motion.values, p.motion.frame_count,
                                               static_cast<uint32_t>(p.motion.channel_count()), p.chunk_frames,
                                               &p.chunks));
  p.encoded = true;
  return Status::OK();
}

// Index work of one capture that must come before any of its puts, so that
// a refusal leaves nothing of it in a transaction shared with other
// captures: whether the index `meta` takes this capture, and the analysis
// again when a rebuild changed the parameters since Prepare.
Status CheckIndexFor(const index::IndexMeta& meta, PreparedCapture::Impl& p) {
  MOTIONDB_RETURN_IF_ERROR(index::CheckIndexVersion(meta.params));
  if (!p.analysed || index::ParamsToTags(meta.params) != index::ParamsToTags(p.analysed_with)) {
    MOTIONDB_RETURN_IF_ERROR(
        index::AnalyzeMotion(p.motion, p.map, meta.params, index::AllNodes(), &p.analysis).WithContext(p.name));
    p.analysed_with = meta.params;
    p.analysed = true;
  }
  return Status::OK();
}

// Adds the stored sequence `id` to the index, in the ingest's transaction.
Status IndexInTxn(Database::Impl& impl, store::WriteTxn& txn, uint64_t id, index::IndexMeta meta,
                  const PreparedCapture::Impl& p) {
  std::lock_guard<std::mutex> lock(impl.writer_mutex);
  if (impl.writer_generation != meta.generation || impl.writer_libraries.size() != kNodeCount) {
    impl.writer_libraries = index::EmptyLibraries();
    for (int n = 0; n < kNodeCount; ++n)
      MOTIONDB_RETURN_IF_ERROR(index::LoadLibrary(txn, static_cast<Node>(n), meta, &impl.writer_libraries[n]));
  }
  impl.writer_generation = 0;  // dirty until the commit succeeds
  MOTIONDB_RETURN_IF_ERROR(index::IndexSequence(txn, meta, impl.writer_libraries, id, p.map, p.analysis));
  ++meta.generation;
  MOTIONDB_RETURN_IF_ERROR(txn.Put(Table::kMeta, format::kIndexMetaKey, index::EncodeIndexMeta(meta)));
  impl.writer_generation = meta.generation;  // provisional: reset by the caller if the commit fails
  return Status::OK();
}

// Stores one prepared capture in `txn`. A refusal of this capture alone (its
// name taken by other content, the index refusing it) goes to *refused before
// anything of it is written; an error return fails the whole transaction.
Status StoreInTxn(Database::Impl& impl, store::WriteTxn& txn, PreparedCapture::Impl& p, int64_t now_ms,
                  IngestResult* result, Status* refused) {
  *result = IngestResult();
  *refused = Status::OK();
  const std::string hash_key = format::IdKey(p.content_hash);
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
  s = txn.Get(Table::kNames, p.name, &value);
  if (s.ok()) {
    *refused = Status::AlreadyExists(p.name + ": a different capture is stored under this name");
    return Status::OK();
  }
  if (!s.IsNotFound()) return s;
  index::IndexMeta index_meta;
  bool indexed = false;
  // The index's metadata failing to read fails the transaction; the index
  // refusing this capture refuses it alone.
  MOTIONDB_RETURN_IF_ERROR(index::LoadIndexMeta(txn, &index_meta, &indexed));
  if (indexed) *refused = CheckIndexFor(index_meta, p);
  if (!refused->ok()) return Status::OK();
  if (!p.encoded) MOTIONDB_RETURN_IF_ERROR(EncodeFrames(p));

  store::Meta meta;
  MOTIONDB_RETURN_IF_ERROR(store::LoadMeta(txn, &meta));
  store::SequenceRow row;
  SequenceInfo& info = row.info;
  MOTIONDB_RETURN_IF_ERROR(InternSkeleton(txn, meta, p.motion.skeleton, &info.skeleton_id));
  info.id = meta.next_sequence_id++;
  info.name = p.name;
  info.frame_count = p.motion.frame_count;
  info.frame_time = p.motion.frame_time;
  info.joint_count = static_cast<uint32_t>(p.motion.skeleton.joints.size());
  info.channel_count = static_cast<uint32_t>(p.motion.channel_count());
  info.source = p.motion.source;
  info.tags = p.tags;
  info.content_hash = p.content_hash;
  info.source_path = p.source_path;
  info.ingested_unix_ms = now_ms;
  row.chunk_frames = p.chunk_frames;
  row.chunk_count = static_cast<uint32_t>(p.chunks.size());
  row.landmarks.assign(p.map.landmarks.begin(), p.map.landmarks.end());

  for (uint32_t c = 0; c < p.chunks.size(); ++c) {
    store::FrameChunk chunk;
    chunk.sequence_id = info.id;
    chunk.chunk_index = c;
    chunk.first_frame = c * p.chunk_frames;
    chunk.frame_count = std::min(p.chunk_frames, p.motion.frame_count - chunk.first_frame);
    chunk.channel_count = info.channel_count;
    chunk.data = p.chunks[c];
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
  if (indexed) MOTIONDB_RETURN_IF_ERROR(IndexInTxn(impl, txn, info.id, index_meta, p));
  result->id = info.id;
  return Status::OK();
}

}  // namespace

Status Database::Prepare(Motion motion, const IngestOptions& options, PreparedCapture* out) const try {
  *out = PreparedCapture();
  if (options.name.empty()) return Status::InvalidArgument("a sequence needs a name");
  if (options.name.size() > 400) return Status::InvalidArgument("sequence name longer than 400 bytes");
  MOTIONDB_RETURN_IF_ERROR(ValidateMotion(motion).WithContext(options.name));
  auto p = std::make_unique<PreparedCapture::Impl>();
  // A database of human motion: a rig that does not map onto the body is refused.
  body::MappingOverride mapping;
  if (!options.body_mapping.empty())
    MOTIONDB_RETURN_IF_ERROR(body::ReadMappingFile(options.body_mapping, "mapping file", &mapping));
  MOTIONDB_RETURN_IF_ERROR(body::MapMotion(motion, options.body_mapping.empty() ? nullptr : &mapping, &p->map)
                               .WithContext(options.name));
  p->content_hash = store::ContentHash(motion);
  p->chunk_frames = impl_->meta.chunk_frames;
  p->name = options.name;
  p->source_path = options.source_path;
  p->tags = options.tags;
  p->motion = std::move(motion);
  // The index as of now, and whether this content is stored already (read
  // outside any write transaction, so the expensive part runs before it; the
  // commit checks both again).
  index::IndexMeta index_meta;
  bool indexed = false, stored = false;
  const Status peeked = [&]() -> Status {
    std::unique_ptr<store::ReadTxn> txn;
    MOTIONDB_RETURN_IF_ERROR(impl_->env->BeginRead(&txn));
    MOTIONDB_RETURN_IF_ERROR(index::LoadIndexMeta(*txn, &index_meta, &indexed));
    std::string_view value;
    Status s = txn->Get(Table::kHashes, format::IdKey(p->content_hash), &value);
    if (!s.ok() && !s.IsNotFound()) return s;
    stored = s.ok();
    return Status::OK();
  }();
  MOTIONDB_RETURN_IF_ERROR(store::AsDamage(peeked, impl_->data_file));
  if (!stored) {
    // An index of other features refuses at commit: no analysis for it.
    if (indexed && index::CheckIndexVersion(index_meta.params).ok()) {
      MOTIONDB_RETURN_IF_ERROR(index::AnalyzeMotion(p->motion, p->map, index_meta.params, index::AllNodes(),
                                                    &p->analysis)
                                   .WithContext(options.name));
      p->analysed_with = index_meta.params;
      p->analysed = true;
    }
    MOTIONDB_RETURN_IF_ERROR(EncodeFrames(*p));
  }
  out->impl_ = std::move(p);
  return Status::OK();
} catch (...) {
  return CurrentExceptionStatus(impl_->data_file);
}

Status Database::IngestPrepared(std::vector<PreparedCapture>& captures, std::vector<IngestResult>* results,
                                std::vector<Status>* statuses) try {
  results->assign(captures.size(), IngestResult());
  statuses->assign(captures.size(), Status::OK());
  for (size_t i = 0; i < captures.size(); ++i)
    if (!captures[i].impl_) (*statuses)[i] = Status::InvalidArgument("IngestPrepared: an empty PreparedCapture");
  const int64_t now_ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                             std::chrono::system_clock::now().time_since_epoch())
                             .count();
  Status s = impl_->env->Write([&](store::WriteTxn& txn) -> Status {
    // Env::Write may run this again from the start (a map resize): every
    // outcome is decided anew each time.
    for (size_t i = 0; i < captures.size(); ++i) {
      if (!captures[i].impl_) continue;
      MOTIONDB_RETURN_IF_ERROR(
          StoreInTxn(*impl_, txn, *captures[i].impl_, now_ms, &(*results)[i], &(*statuses)[i]));
    }
    return Status::OK();
  });
  if (!s.ok()) {
    s = store::AsDamage(s, impl_->data_file);
    std::lock_guard<std::mutex> lock(impl_->writer_mutex);
    impl_->writer_generation = 0;  // the libraries may hold this failed write's patterns
    results->assign(captures.size(), IngestResult());
    statuses->assign(captures.size(), s);
  }
  return s;
} catch (...) {
  // Nothing of the group is stored: the transaction did not commit.
  const Status s = CurrentExceptionStatus(impl_->data_file);
  {
    std::lock_guard<std::mutex> lock(impl_->writer_mutex);
    impl_->writer_generation = 0;
  }
  results->assign(captures.size(), IngestResult());
  statuses->assign(captures.size(), s);
  return s;
}

Status Database::Ingest(const Motion& motion, const IngestOptions& options, IngestResult* result) try {
  *result = IngestResult();
  std::vector<PreparedCapture> one(1);
  MOTIONDB_RETURN_IF_ERROR(Prepare(motion, options, &one[0]));
  std::vector<IngestResult> results;
  std::vector<Status> statuses;
  MOTIONDB_RETURN_IF_ERROR(IngestPrepared(one, &results, &statuses));
  *result = results[0];
  return statuses[0];
} catch (...) {
  return CurrentExceptionStatus(impl_->data_file);
}

}  // namespace motiondb
