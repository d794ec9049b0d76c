#include "engine/store/records.h"

#include <flatbuffers/flatbuffers.h>

#include <cmath>
#include <cstring>

#include "format/checksum.h"
#include "format/keys.h"
#include "engine/store/flatbuffer_record.h"
#include "engine/store/tags_record.h"
#include "records_generated.h"

namespace motiondb::store {

namespace fb = motiondb::fbs;
using format::RecordType;

namespace {

std::string Str(const flatbuffers::String* s) { return s ? s->str() : std::string(); }

}  // namespace

// ---- meta ----

std::string EncodeMeta(const Meta& m) {
  flatbuffers::FlatBufferBuilder b;
  auto magic = b.CreateString(kMagic.data(), kMagic.size());
  auto lib = b.CreateString(m.library_version);
  auto params = BuildTags(b, m.params);
  auto root = fb::CreateMetaRecord(b, magic, m.format_version, lib, m.created_unix_ms,
                                   m.next_sequence_id, m.next_skeleton_id, m.chunk_frames, params);
  b.Finish(root);
  return SealBuilder(b, RecordType::kMeta, format::kMetaKey);
}

Status DecodeMeta(std::string_view value, Meta* out) {
  std::string scratch;
  const fb::MetaRecord* r = nullptr;
  MOTIONDB_RETURN_IF_ERROR(OpenTable(RecordType::kMeta, format::kMetaKey, value, &scratch, &r));
  if (Str(r->magic()) != kMagic) return Status::NotSupported("not a motiondb database (bad magic)");
  out->format_version = r->format_version();
  out->library_version = Str(r->library_version());
  out->created_unix_ms = r->created_unix_ms();
  out->next_sequence_id = r->next_sequence_id();
  out->next_skeleton_id = r->next_skeleton_id();
  out->chunk_frames = r->chunk_frames();
  out->params = ReadTags(r->params());
  if (out->chunk_frames == 0) return BadRecord(RecordType::kMeta, "chunk_frames is 0");
  return Status::OK();
}

// ---- skeletons ----

uint64_t SkeletonHash(const Skeleton& s) {
  format::Hasher h;
  h.Update(s.name);
  h.UpdatePod(s.angles_in_radians);
  h.UpdatePod(s.length_unit);
  for (const Joint& j : s.joints) {
    h.UpdatePod(static_cast<uint64_t>(j.name.size()));
    h.Update(j.name);
    h.UpdatePod(j.parent);
    h.Update(j.offset.data(), sizeof j.offset);
    h.UpdatePod(static_cast<uint64_t>(j.channels.size()));
    h.Update(j.channels.data(), j.channels.size());
    h.Update(j.axis.data(), sizeof j.axis);
    h.Update(j.axis_order);
    bool has_end = j.end_site.has_value();
    h.UpdatePod(has_end);
    if (has_end) h.Update(j.end_site->data(), sizeof *j.end_site);
  }
  return h.Digest();
}

std::string EncodeSkeleton(uint64_t id, const Skeleton& s, std::string_view key) {
  flatbuffers::FlatBufferBuilder b;
  // FlatBuffers leaves out scalars equal to their default, and -0.0 == 0.0:
  // write every field so a -0.0 length unit reads back with its sign (and the
  // content hash still matches).
  b.ForceDefaults(true);
  std::vector<flatbuffers::Offset<fb::JointRecord>> joints;
  for (const Joint& j : s.joints) {
    auto name = b.CreateString(j.name);
    auto offset = b.CreateVector(j.offset.data(), 3);
    auto channels = b.CreateVector(reinterpret_cast<const uint8_t*>(j.channels.data()), j.channels.size());
    auto axis = b.CreateVector(j.axis.data(), 3);
    auto order = b.CreateString(j.axis_order);
    flatbuffers::Offset<flatbuffers::Vector<double>> end;
    if (j.end_site) end = b.CreateVector(j.end_site->data(), 3);
    joints.push_back(fb::CreateJointRecord(b, name, j.parent, offset, channels, axis, order,
                                           j.end_site.has_value(), end));
  }
  auto name = b.CreateString(s.name);
  auto jv = b.CreateVector(joints);
  b.Finish(fb::CreateSkeletonRecord(b, id, name, jv, s.angles_in_radians, s.length_unit, SkeletonHash(s)));
  return SealBuilder(b, RecordType::kSkeleton, key);
}

Status DecodeSkeleton(std::string_view key, std::string_view value, uint64_t* id, Skeleton* out) {
  std::string scratch;
  const fb::SkeletonRecord* r = nullptr;
  MOTIONDB_RETURN_IF_ERROR(OpenTable(RecordType::kSkeleton, key, value, &scratch, &r));
  Skeleton s;
  s.name = Str(r->name());
  s.angles_in_radians = r->angles_in_radians();
  s.length_unit = r->length_unit();
  if (!r->joints() || r->joints()->size() == 0) return BadRecord(RecordType::kSkeleton, "no joints");
  for (const fb::JointRecord* jr : *r->joints()) {
    Joint j;
    j.name = Str(jr->name());
    j.parent = jr->parent();
    const int32_t index = static_cast<int32_t>(s.joints.size());
    if (j.parent < -1 || j.parent >= index || (index > 0 && j.parent < 0) || (index == 0 && j.parent != -1))
      return BadRecord(RecordType::kSkeleton, "joint " + std::to_string(index) + " has a bad parent");
    if (!ReadArray(jr->offset(), &j.offset) || !ReadArray(jr->axis(), &j.axis))
      return BadRecord(RecordType::kSkeleton,
                       "joint " + std::to_string(index) + ": offset or axis missing, not 3 values or misaligned");
    if (jr->channels()) {
      for (uint8_t c : *jr->channels()) {
        if (c >= kChannelKinds) return BadRecord(RecordType::kSkeleton, "unknown channel " + std::to_string(c));
        j.channels.push_back(static_cast<Channel>(c));
      }
    }
    j.axis_order = Str(jr->axis_order());
    if (jr->has_end_site()) {
      std::array<double, 3> e;
      if (!ReadArray(jr->end_site(), &e))
        return BadRecord(RecordType::kSkeleton, "joint " + std::to_string(index) + ": bad end site");
      j.end_site = e;
    }
    s.joints.push_back(std::move(j));
  }
  if (SkeletonHash(s) != r->hash()) return BadRecord(RecordType::kSkeleton, "content hash mismatch");
  *id = r->id();
  *out = std::move(s);
  return Status::OK();
}

// ---- sequences ----

std::string EncodeSequence(const SequenceRow& row, std::string_view key) {
  const SequenceInfo& i = row.info;
  flatbuffers::FlatBufferBuilder b;
  auto name = b.CreateString(i.name);
  auto tags = BuildTags(b, i.tags);
  auto path = b.CreateString(i.source_path);
  auto landmarks = b.CreateVector(row.landmarks);
  b.Finish(fb::CreateSequenceRecord(b, i.id, name, i.skeleton_id, static_cast<uint8_t>(i.source),
                                    i.frame_time, i.frame_count, i.channel_count, row.chunk_frames,
                                    row.chunk_count, i.content_hash, tags, path, i.ingested_unix_ms,
                                    i.stored_bytes, landmarks, i.joint_count));
  return SealBuilder(b, RecordType::kSequence, key);
}

Status DecodeSequence(std::string_view key, std::string_view value, SequenceRow* out) {
  std::string scratch;
  const fb::SequenceRecord* r = nullptr;
  MOTIONDB_RETURN_IF_ERROR(OpenTable(RecordType::kSequence, key, value, &scratch, &r));
  SequenceRow row;
  SequenceInfo& i = row.info;
  i.id = r->id();
  i.name = Str(r->name());
  i.skeleton_id = r->skeleton_id();
  if (r->source_format() > static_cast<uint8_t>(kLastSourceFormat))
    return BadRecord(RecordType::kSequence, "unknown source format");
  i.source = static_cast<SourceFormat>(r->source_format());
  i.frame_time = r->frame_time();
  i.frame_count = r->frame_count();
  i.channel_count = r->channel_count();
  i.content_hash = r->content_hash();
  i.tags = ReadTags(r->tags());
  i.source_path = Str(r->source_path());
  i.ingested_unix_ms = r->ingested_unix_ms();
  i.stored_bytes = r->stored_bytes();
  row.chunk_frames = r->chunk_frames();
  row.chunk_count = r->chunk_count();
  if (r->landmarks()) row.landmarks.assign(r->landmarks()->begin(), r->landmarks()->end());
  i.joint_count = r->joint_count();
  if (!row.landmarks.empty() && row.landmarks.size() != kStoredLandmarkCount)
    return BadRecord(RecordType::kSequence, "landmark count");
  for (int32_t j : row.landmarks)
    if (j < -1 || j >= static_cast<int32_t>(i.joint_count)) return BadRecord(RecordType::kSequence, "landmark joint out of range");
  if (!(i.frame_time > 0) || !std::isfinite(i.frame_time)) return BadRecord(RecordType::kSequence, "bad frame time");
  if (row.chunk_frames == 0) return BadRecord(RecordType::kSequence, "chunk_frames is 0");
  const uint64_t want_chunks = (uint64_t{i.frame_count} + row.chunk_frames - 1) / row.chunk_frames;
  if (want_chunks != row.chunk_count) return BadRecord(RecordType::kSequence, "chunk count disagrees with frames");
  *out = std::move(row);
  return Status::OK();
}

// ---- frame chunks ----

std::string EncodeFrameChunk(const FrameChunk& c, std::string_view key) {
  flatbuffers::FlatBufferBuilder b(c.data.size() + 128);
  auto data = b.CreateVector(reinterpret_cast<const uint8_t*>(c.data.data()), c.data.size());
  b.Finish(fb::CreateFrameChunkRecord(b, c.sequence_id, c.chunk_index, c.first_frame, c.frame_count,
                                      c.channel_count, data));
  return SealBuilder(b, RecordType::kFrameChunk, key);
}

Status DecodeFrameChunk(std::string_view key, std::string_view value, std::string* scratch,
                        FrameChunk* out) {
  const fb::FrameChunkRecord* r = nullptr;
  MOTIONDB_RETURN_IF_ERROR(OpenTable(RecordType::kFrameChunk, key, value, scratch, &r));
  out->sequence_id = r->sequence_id();
  out->chunk_index = r->chunk_index();
  out->first_frame = r->first_frame();
  out->frame_count = r->frame_count();
  out->channel_count = r->channel_count();
  if (!r->data()) return BadRecord(RecordType::kFrameChunk, "no data");
  out->data = std::string_view(reinterpret_cast<const char*>(r->data()->data()), r->data()->size());
  return Status::OK();
}

// ---- id references ----

std::string EncodeIdRef(RecordType type, uint64_t id, std::string_view key) {
  flatbuffers::FlatBufferBuilder b(64);
  b.Finish(fb::CreateIdRecord(b, id));
  return SealBuilder(b, type, key);
}

Status DecodeIdRef(RecordType type, std::string_view key, std::string_view value, uint64_t* id) {
  std::string scratch;
  const fb::IdRecord* r = nullptr;
  MOTIONDB_RETURN_IF_ERROR(OpenTable(type, key, value, &scratch, &r));
  *id = r->id();
  return Status::OK();
}

}  // namespace motiondb::store
