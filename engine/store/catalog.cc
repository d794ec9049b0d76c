#include "engine/store/catalog.h"

#include <charconv>
#include <cstring>

#include "engine/store/frame_store.h"
#include "format/checksum.h"
#include "format/keys.h"

namespace motiondb::store {

Status LoadMeta(const Txn& txn, Meta* out) {
  std::string_view value;
  Status s = txn.Get(Table::kMeta, format::kMetaKey, &value);
  if (s.IsNotFound()) return Status::NotSupported("not a motiondb database (no metadata record)");
  MOTIONDB_RETURN_IF_ERROR(s);
  return DecodeMeta(value, out);
}

Status LoadSequence(const Txn& txn, uint64_t id, SequenceRow* out) {
  const std::string key = format::IdKey(id);
  std::string_view value;
  Status s = txn.Get(Table::kSequences, key, &value);
  if (s.IsNotFound()) return Status::NotFound("no sequence " + std::to_string(id));
  MOTIONDB_RETURN_IF_ERROR(s);
  MOTIONDB_RETURN_IF_ERROR(DecodeSequence(key, value, out));
  if (out->info.id != id) return Status::Corruption("sequence record " + std::to_string(id) + " holds id " +
                                                    std::to_string(out->info.id));
  return Status::OK();
}

Status FindSequence(const Txn& txn, std::string_view id_or_name, SequenceRow* out) {
  uint64_t id = 0;
  auto [end, ec] = std::from_chars(id_or_name.data(), id_or_name.data() + id_or_name.size(), id);
  if (ec == std::errc() && end == id_or_name.data() + id_or_name.size()) {
    Status s = LoadSequence(txn, id, out);
    if (!s.IsNotFound()) return s;
  }
  std::string_view value;
  Status s = txn.Get(Table::kNames, id_or_name, &value);
  if (s.IsNotFound()) return Status::NotFound("no sequence with id or name '" + std::string(id_or_name) + "'");
  MOTIONDB_RETURN_IF_ERROR(s);
  MOTIONDB_RETURN_IF_ERROR(DecodeIdRef(format::RecordType::kNameRef, id_or_name, value, &id));
  s = LoadSequence(txn, id, out);
  if (s.IsNotFound()) return Status::Corruption("name '" + std::string(id_or_name) + "' points to missing sequence " +
                                                std::to_string(id));
  return s;
}

Status ListSequences(const Txn& txn, std::vector<SequenceRow>* out) {
  out->clear();
  Status inner;
  MOTIONDB_RETURN_IF_ERROR(txn.Scan(Table::kSequences, "", [&](std::string_view k, std::string_view v) {
    SequenceRow row;
    inner = DecodeSequence(k, v, &row);
    if (!inner.ok()) return false;
    out->push_back(std::move(row));
    return true;
  }));
  return inner;
}

Status LoadSkeleton(const Txn& txn, uint64_t id, Skeleton* out) {
  const std::string key = format::IdKey(id);
  std::string_view value;
  Status s = txn.Get(Table::kSkeletons, key, &value);
  if (s.IsNotFound()) return Status::Corruption("skeleton " + std::to_string(id) + " is missing");
  MOTIONDB_RETURN_IF_ERROR(s);
  uint64_t stored_id = 0;
  MOTIONDB_RETURN_IF_ERROR(DecodeSkeleton(key, value, &stored_id, out));
  if (stored_id != id) return Status::Corruption("skeleton record " + std::to_string(id) + " holds another id");
  return Status::OK();
}

Status ReadFrames(const Txn& txn, const SequenceRow& row, uint32_t begin, uint32_t end,
                  std::vector<float>* out) {
  const uint32_t channels = row.info.channel_count;
  out->assign(static_cast<size_t>(end - begin) * channels, 0.0f);
  if (begin >= end) return Status::OK();
  const uint32_t first_chunk = begin / row.chunk_frames;
  const uint32_t last_chunk = (end - 1) / row.chunk_frames;
  std::string scratch;
  std::vector<float> chunk_values;
  for (uint32_t c = first_chunk; c <= last_chunk; ++c) {
    const std::string key = format::ChunkKey(row.info.id, c);
    std::string_view value;
    Status s = txn.Get(Table::kFrames, key, &value);
    if (s.IsNotFound())
      return Status::Corruption("sequence " + std::to_string(row.info.id) + ": frame chunk " +
                                std::to_string(c) + " is missing");
    MOTIONDB_RETURN_IF_ERROR(s);
    FrameChunk chunk;
    MOTIONDB_RETURN_IF_ERROR(DecodeFrameChunk(key, value, &scratch, &chunk));
    MOTIONDB_RETURN_IF_ERROR(DecodeChunk(chunk, row, c, &chunk_values));
    const uint32_t lo = std::max(begin, chunk.first_frame);
    const uint32_t hi = std::min(end, chunk.first_frame + chunk.frame_count);
    std::memcpy(out->data() + static_cast<size_t>(lo - begin) * channels,
                chunk_values.data() + static_cast<size_t>(lo - chunk.first_frame) * channels,
                static_cast<size_t>(hi - lo) * channels * sizeof(float));
  }
  return Status::OK();
}

Status LoadMotion(const Txn& txn, const SequenceRow& row, uint32_t begin, uint32_t end, Motion* out) {
  Motion m;
  MOTIONDB_RETURN_IF_ERROR(LoadSkeleton(txn, row.info.skeleton_id, &m.skeleton));
  if (m.skeleton.channel_count() != row.info.channel_count)
    return Status::Corruption("sequence " + std::to_string(row.info.id) +
                              ": channel count disagrees with its skeleton");
  m.source = row.info.source;
  m.frame_time = row.info.frame_time;
  m.frame_count = end - begin;
  MOTIONDB_RETURN_IF_ERROR(ReadFrames(txn, row, begin, end, &m.values));
  *out = std::move(m);
  return Status::OK();
}

uint64_t ContentHash(const Motion& motion) {
  format::Hasher h;
  const uint64_t skeleton = SkeletonHash(motion.skeleton);
  h.UpdatePod(skeleton);
  h.UpdatePod(static_cast<uint8_t>(motion.source));
  h.UpdatePod(motion.frame_time);
  h.UpdatePod(motion.frame_count);
  h.Update(motion.values.data(), motion.values.size() * sizeof(float));
  return h.Digest();
}

}  // namespace motiondb::store
