// libFuzzer target for every record decoder, the store's
// (engine/store/records.h) and the index's (engine/index/index_records.h):
// bytes as if read from LMDB must give a Status, never a crash, hang or leak.
// Input layout and fixed keys: fuzz/record_cases.h.
//
// When a decoder accepts the bytes, the decoded value is encoded again and
// decoded again, and the two decoded values must agree field for field (doubles
// bit for bit): whatever the store accepts it must also be able to write back.
// Frame chunks are also decoded through the codec (store::DecodeChunk) against
// a fixed sequence row, as a read of the sequence would.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "engine/index/index_records.h"
#include "engine/store/frame_store.h"
#include "engine/store/records.h"
#include "fuzz/record_cases.h"

namespace {

using namespace motiondb;
using fuzz::RecordCase;

// Chunks claiming more channels than this are not codec-decoded: 36 frames of
// this many float32 stay under 1 MiB per run, while the codec's size checks
// (the part that can go wrong) are exercised the same at any width.
constexpr uint32_t kMaxDecodedChannels = 4096;

void Check(bool ok) {
  if (!ok) std::abort();
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <size_t N>
bool SameBits(const std::array<double, N>& a, const std::array<double, N>& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * N) == 0;
}

void CheckSameJoint(const Joint& a, const Joint& b) {
  Check(a.name == b.name && a.parent == b.parent && a.channels == b.channels);
  Check(SameBits(a.offset, b.offset) && SameBits(a.axis, b.axis) && a.axis_order == b.axis_order);
  Check(a.end_site.has_value() == b.end_site.has_value());
  if (a.end_site) Check(SameBits(*a.end_site, *b.end_site));
}

void FuzzMeta(std::string_view value) {
  store::Meta m;
  if (!store::DecodeMeta(value, &m).ok()) return;
  store::Meta back;
  Check(store::DecodeMeta(store::EncodeMeta(m), &back).ok());
  Check(back.format_version == m.format_version && back.library_version == m.library_version);
  Check(back.created_unix_ms == m.created_unix_ms && back.next_sequence_id == m.next_sequence_id);
  Check(back.next_skeleton_id == m.next_skeleton_id && back.chunk_frames == m.chunk_frames);
  Check(back.params == m.params);
}

void FuzzSkeleton(std::string_view key, std::string_view value) {
  uint64_t id = 0;
  Skeleton s;
  if (!store::DecodeSkeleton(key, value, &id, &s).ok()) return;
  uint64_t id2 = 0;
  Skeleton back;
  Check(store::DecodeSkeleton(key, store::EncodeSkeleton(id, s, key), &id2, &back).ok());
  Check(id2 == id && back.name == s.name && back.angles_in_radians == s.angles_in_radians);
  Check(SameBits(back.length_unit, s.length_unit) && back.joints.size() == s.joints.size());
  for (size_t j = 0; j < s.joints.size(); ++j) CheckSameJoint(s.joints[j], back.joints[j]);
}

void CheckSameRow(const store::SequenceRow& a, const store::SequenceRow& b) {
  const SequenceInfo& x = a.info;
  const SequenceInfo& y = b.info;
  Check(x.id == y.id && x.name == y.name && x.skeleton_id == y.skeleton_id && x.source == y.source);
  Check(SameBits(x.frame_time, y.frame_time) && x.frame_count == y.frame_count);
  Check(x.channel_count == y.channel_count && x.content_hash == y.content_hash && x.tags == y.tags);
  Check(x.source_path == y.source_path && x.ingested_unix_ms == y.ingested_unix_ms);
  Check(x.stored_bytes == y.stored_bytes);
  Check(a.chunk_frames == b.chunk_frames && a.chunk_count == b.chunk_count);
}

void FuzzSequence(std::string_view key, std::string_view value) {
  store::SequenceRow row;
  if (!store::DecodeSequence(key, value, &row).ok()) return;
  store::SequenceRow back;
  Check(store::DecodeSequence(key, store::EncodeSequence(row, key), &back).ok());
  CheckSameRow(row, back);
}

// The row of the sequence the fixed chunk key belongs to; the channel count is
// the chunk's own claim so that the codec is reached at any width.
store::SequenceRow FixedRow(uint32_t channels) {
  store::SequenceRow row;
  row.info.id = fuzz::kSequenceId;
  row.info.frame_count = fuzz::kSequenceFrames;
  row.info.channel_count = channels;
  row.info.frame_time = 1.0 / 30;
  row.chunk_frames = fuzz::kChunkFrames;
  row.chunk_count = (fuzz::kSequenceFrames + fuzz::kChunkFrames - 1) / fuzz::kChunkFrames;
  return row;
}

void FuzzFrameChunk(std::string_view key, std::string_view value) {
  std::string scratch;
  store::FrameChunk c;
  if (!store::DecodeFrameChunk(key, value, &scratch, &c).ok()) return;
  std::string scratch2;
  store::FrameChunk back;
  Check(store::DecodeFrameChunk(key, store::EncodeFrameChunk(c, key), &scratch2, &back).ok());
  Check(back.sequence_id == c.sequence_id && back.chunk_index == c.chunk_index);
  Check(back.first_frame == c.first_frame && back.frame_count == c.frame_count);
  Check(back.channel_count == c.channel_count && back.data == c.data);

  if (c.channel_count > kMaxDecodedChannels) return;
  std::vector<float> values;
  Status s = store::DecodeChunk(c, FixedRow(c.channel_count), fuzz::kChunkIndex, &values);
  if (!s.ok()) {
    Check(s.IsCorruption());
    return;
  }
  Check(values.size() == size_t{fuzz::kChunkFrameCount} * c.channel_count);
}

void FuzzIdRef(RecordCase c, std::string_view key, std::string_view value) {
  const format::RecordType type = fuzz::TypeOf(c);
  uint64_t id = 0;
  if (!store::DecodeIdRef(type, key, value, &id).ok()) return;
  uint64_t back = 0;
  Check(store::DecodeIdRef(type, key, store::EncodeIdRef(type, id, key), &back).ok());
  Check(back == id);
}

// ---- index records (engine/index/index_records.h) ----

void FuzzIndexMeta(std::string_view value) {
  index::IndexMeta m;
  if (!index::DecodeIndexMeta(value, &m).ok()) return;
  index::IndexMeta back;
  Check(index::DecodeIndexMeta(index::EncodeIndexMeta(m), &back).ok());
  Check(back.generation == m.generation && back.pattern_count == m.pattern_count);
  Check(index::ParamsToTags(back.params) == index::ParamsToTags(m.params));
}

void FuzzSequenceIndex(std::string_view key, std::string_view value) {
  index::SequenceIndex s;
  if (!index::DecodeSequenceIndex(key, value, &s).ok()) return;
  index::SequenceIndex back;
  Check(index::DecodeSequenceIndex(key, index::EncodeSequenceIndex(s, key), &back).ok());
  Check(back.sequence_id == s.sequence_id && back.landmarks == s.landmarks &&
        back.analysis_frames == s.analysis_frames && back.has_coarse == s.has_coarse);
  const features::SequenceFeatures &c = s.coarse, &bc = back.coarse;
  Check(std::memcmp(&c.fps, &bc.fps, sizeof c.fps) == 0 &&
        std::memcmp(&c.source_fps, &bc.source_fps, sizeof c.source_fps) == 0 && c.frames == bc.frames &&
        c.source_frames == bc.source_frames);
  for (size_t l = 0; l < c.leaf.size(); ++l) {
    Check(c.leaf[l].rows() == bc.leaf[l].rows() && c.leaf[l].cols() == bc.leaf[l].cols());
    // Bit for bit (an empty matrix has no data pointer to compare).
    if (c.leaf[l].size() > 0)
      Check(std::memcmp(c.leaf[l].data(), bc.leaf[l].data(), sizeof(float) * size_t(c.leaf[l].size())) == 0);
  }
}

void FuzzSignature(std::string_view key, std::string_view value) {
  features::SequenceSignature s;
  if (!index::DecodeSignature(key, value, &s).ok()) return;
  features::SequenceSignature back;
  Check(index::DecodeSignature(key, index::EncodeSignature(fuzz::kSequenceId, s, key), &back).ok());
  Check(back.frames == s.frames && back.shape == s.shape && back.leaf_ms == s.leaf_ms);
  Check(std::memcmp(&back.travel, &s.travel, sizeof s.travel) == 0);
}

void FuzzSummaryBlock(std::string_view key, std::string_view value) {
  index::SummaryBlock b;
  if (!index::DecodeSummaryBlock(key, value, &b).ok()) return;
  index::SummaryBlock back;
  Check(index::DecodeSummaryBlock(key, index::EncodeSummaryBlock(b, key), &back).ok());
  Check(back.block == b.block && back.rows.size() == b.rows.size());
  for (size_t i = 0; i < b.rows.size(); ++i) {
    const index::SummaryRow &x = b.rows[i], &y = back.rows[i];
    Check(x.sequence_id == y.sequence_id && x.source_frames == y.source_frames && x.summary.frames == y.summary.frames);
    Check(x.summary.leaf_pyramid == y.summary.leaf_pyramid && x.summary.leaf_ms == y.summary.leaf_ms);
    Check(std::memcmp(&x.summary.travel, &y.summary.travel, sizeof x.summary.travel) == 0);
  }
}

void FuzzPattern(std::string_view key, std::string_view value) {
  index::PatternRow p;
  if (!index::DecodePattern(key, value, &p).ok()) return;
  index::PatternRow back;
  Check(index::DecodePattern(key, index::EncodePattern(p, key), &back).ok());
  Check(back.node == p.node && back.id == p.id && back.count == p.count);
  Check(std::memcmp(&back.radius, &p.radius, sizeof p.radius) == 0);
  Check(back.representative.size() == p.representative.size() &&
        std::memcmp(back.representative.data(), p.representative.data(),
                    sizeof(float) * static_cast<size_t>(p.representative.size())) == 0);
}

void FuzzPatternList(std::string_view key, std::string_view value) {
  index::PatternList l;
  if (!index::DecodePatternList(key, value, &l).ok()) return;
  index::PatternList back;
  Check(index::DecodePatternList(key, index::EncodePatternList(l, key), &back).ok());
  Check(back.sequence_id == l.sequence_id && back.node == l.node && back.patterns == l.patterns);
  Check(back.begins == l.begins && back.ends == l.ends && back.cuts == l.cuts);
}

void FuzzPosting(std::string_view key, std::string_view value) {
  std::vector<index::PostingEntry> entries;
  if (!index::DecodePosting(key, value, &entries).ok()) return;
  std::vector<index::PostingEntry> back;
  Check(index::DecodePosting(key, index::EncodePosting(fuzz::kNode, fuzz::kPatternId, entries, key), &back).ok());
  Check(back == entries);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const RecordCase c = fuzz::CaseOf(data[0]);
  const std::string key = fuzz::KeyOf(c);
  std::string_view rest(reinterpret_cast<const char*>(data) + 1, size - 1);
  std::string sealed;
  if (data[0] & fuzz::kSealFlag) {
    sealed = format::SealRecord(fuzz::TypeOf(c), key, rest);
    rest = sealed;
  }
  switch (c) {
    case RecordCase::kMeta: FuzzMeta(rest); break;
    case RecordCase::kSkeleton: FuzzSkeleton(key, rest); break;
    case RecordCase::kSequence: FuzzSequence(key, rest); break;
    case RecordCase::kFrameChunk: FuzzFrameChunk(key, rest); break;
    case RecordCase::kNameRef:
    case RecordCase::kHashRef:
    case RecordCase::kSkeletonHashRef: FuzzIdRef(c, key, rest); break;
    case RecordCase::kIndexMeta: FuzzIndexMeta(rest); break;
    case RecordCase::kSequenceIndex: FuzzSequenceIndex(key, rest); break;
    case RecordCase::kPattern: FuzzPattern(key, rest); break;
    case RecordCase::kPatternList: FuzzPatternList(key, rest); break;
    case RecordCase::kPosting: FuzzPosting(key, rest); break;
    case RecordCase::kSignature: FuzzSignature(key, rest); break;
    case RecordCase::kSummaryBlock: FuzzSummaryBlock(key, rest); break;
  }
  return 0;
}
