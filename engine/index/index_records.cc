#include "engine/index/index_records.h"

#include <flatbuffers/flatbuffers.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <memory>

#include "format/keys.h"
#include "format/record.h"
#include "format/varint.h"
#include "engine/core/halves.h"
#include "engine/core/huge_pages.h"
#include "engine/store/flatbuffer_record.h"
#include "engine/store/tags_record.h"
#include "index_generated.h"

namespace motiondb::index {

namespace fb = motiondb::fbs;
using format::RecordType;

namespace {

template <typename T>
std::vector<T> ToVector(const flatbuffers::Vector<T>* v) {
  return v ? std::vector<T>(v->begin(), v->end()) : std::vector<T>();
}

}  // namespace

// ---- index meta ----

std::string EncodeIndexMeta(const IndexMeta& m) {
  flatbuffers::FlatBufferBuilder b;
  auto pv = store::BuildTags(b, ParamsToTags(m.params));
  auto md = b.CreateVector(m.params.max_diameter.data(), kNodeCount);
  auto jd = b.CreateVector(m.params.join_distance.data(), kNodeCount);
  auto pc = b.CreateVector(m.pattern_count.data(), kNodeCount);
  b.Finish(fb::CreateIndexMetaRecord(b, m.generation, m.params.segment.fps, pv, md, jd, pc));
  return store::SealBuilder(b, RecordType::kIndexMeta, format::kIndexMetaKey);
}

Status DecodeIndexMeta(std::string_view value, IndexMeta* out) {
  std::string scratch;
  const fb::IndexMetaRecord* r = nullptr;
  MOTIONDB_RETURN_IF_ERROR(store::OpenTable(RecordType::kIndexMeta, format::kIndexMetaKey, value, &scratch, &r));
  IndexMeta m;
  m.generation = r->generation();
  Status s = ParamsFromTags(store::ReadTags(r->params()), &m.params);
  if (!s.ok()) return store::BadRecord(RecordType::kIndexMeta, s.message());
  if (!r->pattern_count() || r->pattern_count()->size() != kNodeCount)
    return store::BadRecord(RecordType::kIndexMeta, "pattern counts for " + std::to_string(kNodeCount) + " nodes expected");
  for (int n = 0; n < kNodeCount; ++n) m.pattern_count[n] = r->pattern_count()->Get(n);
  *out = std::move(m);
  return Status::OK();
}

// ---- per-sequence index record ----

namespace {

// Columns of all leaves side by side, kLeafDims order: the body node's width.
size_t CoarseWidth() { return static_cast<size_t>(features::NodeDim(Node::kBody)); }

flatbuffers::Offset<fb::CoarseFeaturesRecord> BuildCoarse(flatbuffers::FlatBufferBuilder& b,
                                                          const features::SequenceFeatures& c) {
  std::vector<float> frames;
  frames.reserve(size_t{c.frames} * CoarseWidth());
  for (uint32_t i = 0; i < c.frames; ++i)
    for (const Eigen::MatrixXf& leaf : c.leaf)
      for (Eigen::Index j = 0; j < leaf.cols(); ++j) frames.push_back(leaf(i, j));
  std::vector<uint16_t> values(frames.size());
  FloatsToHalves(frames.data(), frames.size(), values.data());
  auto v = b.CreateVector(values);
  return fb::CreateCoarseFeaturesRecord(b, c.fps, c.frames, c.source_fps, c.source_frames, v);
}

// A flatbuffer vector of half bits as floats (core/halves.h: converted in
// runs, the hot index's load converts every sequence's signature).
void HalvesOf(const flatbuffers::Vector<uint16_t>& v, float* out) {
#if FLATBUFFERS_LITTLEENDIAN
  HalvesToFloats(v.data(), v.size(), out);
#else
  for (flatbuffers::uoffset_t i = 0; i < v.size(); ++i) out[i] = HalfToFloat(v.Get(i));
#endif
}

// Whether every half of a flatbuffer vector is finite (its exponent bits
// not all set). The largest magnitude is a reduction the compiler vectorises
// (a `bool &=` per value it did not; nor this loop when inlined into its
// caller, hence noinline). (Eigen's allFinite of the floats computes x - x
// twice: a tenth of a 10,000-capture query benchmark's instructions went
// there, reading signatures.)
[[gnu::noinline]] bool AllHalvesFinite(const uint16_t* bits, size_t n) {
  uint16_t largest = 0;  // magnitude bits: a half is finite below infinity's 0x7C00
  for (size_t i = 0; i < n; ++i) largest = std::max<uint16_t>(largest, bits[i] & 0x7FFFu);
  return largest < 0x7C00u;
}
bool AllHalvesFinite(const flatbuffers::Vector<uint16_t>& v) {
#if FLATBUFFERS_LITTLEENDIAN
  return AllHalvesFinite(v.data(), v.size());
#else
  std::vector<uint16_t> bits(v.begin(), v.end());
  return AllHalvesFinite(bits.data(), bits.size());
#endif
}

// The coarse features' frame count and rates (the leaf matrices empty),
// every count checked against the record.
Status ReadCoarseHeader(const fb::CoarseFeaturesRecord& r, uint32_t analysis_frames,
                        features::SequenceFeatures* out) {
  auto bad = [](const std::string& what) { return store::BadRecord(RecordType::kSegments, "coarse features: " + what); };
  // Written at this rate from the analysis frames (features::Coarsen).
  if (r.fps() != features::kCoarseFps) return bad("rate " + std::to_string(r.fps()) + " fps");
  const uint64_t frames = (uint64_t{analysis_frames} + features::kCoarseStep - 1) / features::kCoarseStep;
  if (r.frames() != frames) return bad(std::to_string(r.frames()) + " frames for " +
                                       std::to_string(analysis_frames) + " analysis frames");
  if (!std::isfinite(r.source_fps()) || !(r.source_fps() > 0)) return bad("source rate");
  if (!r.values() || r.values()->size() != frames * CoarseWidth()) return bad("value count");
  features::SequenceFeatures c;
  c.frames = r.frames();
  c.fps = r.fps();
  c.source_fps = r.source_fps();
  c.source_frames = r.source_frames();
  *out = std::move(c);
  return Status::OK();
}

// Frames [begin, end) of coarse features whose header is `whole` into *out:
// features of end - begin frames with the whole's rates. REQUIRES: begin <
// end <= whole.frames, the record checked by ReadCoarseHeader.
Status ReadCoarseFrames(const fb::CoarseFeaturesRecord& r, const features::SequenceFeatures& whole, uint32_t begin,
                        uint32_t end, features::SequenceFeatures* out) {
  const size_t width = CoarseWidth(), count = size_t{end - begin} * width;
  auto values = std::make_unique_for_overwrite<float[]>(count);
#if FLATBUFFERS_LITTLEENDIAN
  const uint16_t* halves = r.values()->data() + size_t{begin} * width;
#else
  std::vector<uint16_t> copied(count);
  for (size_t k = 0; k < count; ++k)
    copied[k] = r.values()->Get(static_cast<flatbuffers::uoffset_t>(size_t{begin} * width + k));
  const uint16_t* halves = copied.data();
#endif
  // Checked as halves in one pass, then converted and copied leaf by leaf
  // as strided blocks: a long hit's window reads these with every query that
  // opens it (a value at a time, this was a third of such a query).
  if (!AllHalvesFinite(halves, count)) return store::BadRecord(RecordType::kSegments, "coarse features: non-finite value");
  HalvesToFloats(halves, count, values.get());
  features::SequenceFeatures c = whole;
  c.frames = end - begin;
  using Frames = Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>, 0,
                            Eigen::OuterStride<>>;
  Eigen::Index column = 0;
  for (size_t l = 0; l < c.leaf.size(); ++l) {
    const Eigen::Index dims = features::kLeafDims[l];
    c.leaf[l] = Frames(values.get() + column, c.frames, dims, Eigen::OuterStride<>(static_cast<Eigen::Index>(width)));
    column += dims;
  }
  *out = std::move(c);
  return Status::OK();
}

Status ReadCoarse(const fb::CoarseFeaturesRecord& r, uint32_t analysis_frames, features::SequenceFeatures* out) {
  features::SequenceFeatures header;
  MOTIONDB_RETURN_IF_ERROR(ReadCoarseHeader(r, analysis_frames, &header));
  if (header.frames == 0) {
    for (size_t l = 0; l < header.leaf.size(); ++l) header.leaf[l].resize(0, features::kLeafDims[l]);
    *out = std::move(header);
    return Status::OK();
  }
  return ReadCoarseFrames(r, header, 0, header.frames, out);
}

flatbuffers::Offset<fb::SignatureRecord> BuildSignature(flatbuffers::FlatBufferBuilder& b,
                                                        const features::SequenceSignature& s) {
  std::vector<uint16_t> shape(static_cast<size_t>(s.shape.size()));
  FloatsToHalves(s.shape.data(), shape.size(), shape.data());
  const features::TravelSignature& t = s.travel;
  const std::vector<float> travel = {t.gait, t.stepping, t.moving, t.forward, t.left, t.turn};
  return fb::CreateSignatureRecord(b, s.frames, b.CreateVector(shape), b.CreateVector(s.leaf_ms.data(), s.leaf_ms.size()),
                                   b.CreateVector(travel));
}

Status ReadSignature(const fb::SignatureRecord& r, features::SequenceSignature* out) {
  auto bad = [](const std::string& what) { return store::BadRecord(RecordType::kSignature, what); };
  constexpr size_t kShape = size_t{features::kSignatureFrames} * features::kSignatureDims;
  if (r.frames() == 0) return bad("no frames");
  if (!r.shape() || r.shape()->size() != kShape) return bad("shape value count");
  if (!r.leaf_ms() || r.leaf_ms()->size() != kLeafCount) return bad("leaf count");
  if (!r.travel() || r.travel()->size() != 6) return bad("travel value count");
  features::SequenceSignature s;
  s.frames = r.frames();
  s.shape.resize(features::kSignatureFrames, features::kSignatureDims);
  if (!AllHalvesFinite(*r.shape())) return bad("non-finite shape value");
  HalvesOf(*r.shape(), s.shape.data());
  for (int l = 0; l < kLeafCount; ++l) {
    const float ms = r.leaf_ms()->Get(static_cast<flatbuffers::uoffset_t>(l));
    if (!(ms >= 0) || !std::isfinite(ms)) return bad("leaf movement not a finite value >= 0");
    s.leaf_ms[static_cast<size_t>(l)] = ms;
  }
  float t[6];
  for (int k = 0; k < 6; ++k) {
    t[k] = r.travel()->Get(static_cast<flatbuffers::uoffset_t>(k));
    if (!std::isfinite(t[k])) return bad("non-finite travel value");
  }
  s.travel = {t[0], t[1], t[2], t[3], t[4], t[5]};
  *out = std::move(s);
  return Status::OK();
}

}  // namespace

std::string EncodeSequenceIndex(const SequenceIndex& s, std::string_view key) {
  flatbuffers::FlatBufferBuilder b;
  auto coarse = s.has_coarse ? BuildCoarse(b, s.coarse) : flatbuffers::Offset<fb::CoarseFeaturesRecord>();
  auto lm = b.CreateVector(s.landmarks.data(), s.landmarks.size());
  b.Finish(fb::CreateSequenceIndexRecord(b, s.sequence_id, lm, s.analysis_frames, coarse));
  return store::SealBuilder(b, RecordType::kSegments, key);
}

Status DecodeSequenceIndex(std::string_view key, std::string_view value, SequenceIndex* out) {
  std::string scratch;
  const fb::SequenceIndexRecord* r = nullptr;
  MOTIONDB_RETURN_IF_ERROR(store::OpenTable(RecordType::kSegments, key, value, &scratch, &r));
  if (!r->landmarks() || r->landmarks()->size() != body::kLandmarkCount)
    return store::BadRecord(RecordType::kSegments, "landmark count");
  SequenceIndex s;
  s.sequence_id = r->sequence_id();
  for (int i = 0; i < body::kLandmarkCount; ++i) s.landmarks[i] = r->landmarks()->Get(i);
  s.analysis_frames = r->analysis_frames();
  if (format::ParseIdKey(key) != s.sequence_id) return store::BadRecord(RecordType::kSegments, "stored under another key");
  if (r->coarse()) {
    MOTIONDB_RETURN_IF_ERROR(ReadCoarse(*r->coarse(), s.analysis_frames, &s.coarse));
    s.has_coarse = true;
  }
  *out = std::move(s);
  return Status::OK();
}

Status CoarseStretches::Open(std::string_view key, std::string_view value) {
  const fb::SequenceIndexRecord* r = nullptr;
  MOTIONDB_RETURN_IF_ERROR(store::OpenTable(RecordType::kSegments, key, value, &scratch_, &r));
  if (format::ParseIdKey(key) != r->sequence_id()) return store::BadRecord(RecordType::kSegments, "stored under another key");
  if (!r->coarse()) return Status::NotSupported("the index predates signatures; " + std::string(kRebuildIndex));
  record_ = r->coarse();
  return ReadCoarseHeader(*record_, r->analysis_frames(), &whole_);
}

Status CoarseStretches::Stretch(uint32_t begin, uint32_t end, features::SequenceFeatures* out) const {
  if (!(begin < end && end <= whole_.frames))
    return Status::InvalidArgument("coarse frames [" + std::to_string(begin) + ", " + std::to_string(end) +
                                   ") of " + std::to_string(whole_.frames));
  return ReadCoarseFrames(*record_, whole_, begin, end, out);
}

std::string EncodeSignature(uint64_t sequence_id, const features::SequenceSignature& s, std::string_view key) {
  flatbuffers::FlatBufferBuilder b;
  auto signature = BuildSignature(b, s);
  b.Finish(fb::CreateSequenceSignatureRecord(b, sequence_id, signature));
  return store::SealBuilder(b, RecordType::kSignature, key);
}

Status DecodeSignature(std::string_view key, std::string_view value, features::SequenceSignature* out) {
  std::string scratch;
  const fb::SequenceSignatureRecord* r = nullptr;
  MOTIONDB_RETURN_IF_ERROR(store::OpenTable(RecordType::kSignature, key, value, &scratch, &r));
  if (format::ParseIdKey(key) != r->sequence_id()) return store::BadRecord(RecordType::kSignature, "stored under another key");
  if (!r->signature()) return store::BadRecord(RecordType::kSignature, "no signature");
  return ReadSignature(*r->signature(), out);
}

// ---- summary blocks ----

namespace {

constexpr size_t kPyramidValues = features::kPyramidParts * size_t{features::kSignatureDims};
constexpr size_t kTravelValues = 6;

}  // namespace

std::string EncodeSummaryBlock(const SummaryBlock& block, std::string_view key) {
  std::vector<uint64_t> ids;
  std::vector<uint32_t> source_frames, frames;
  std::vector<float> pyramid, leaf_ms, travel;
  for (const SummaryRow& row : block.rows) {
    const features::SignatureSummary& s = row.summary;
    ids.push_back(row.sequence_id);
    source_frames.push_back(row.source_frames);
    frames.push_back(s.frames);
    pyramid.insert(pyramid.end(), s.leaf_pyramid.begin(), s.leaf_pyramid.end());
    leaf_ms.insert(leaf_ms.end(), s.leaf_ms.begin(), s.leaf_ms.end());
    const features::TravelSignature& t = s.travel;
    travel.insert(travel.end(), {t.gait, t.stepping, t.moving, t.forward, t.left, t.turn});
  }
  flatbuffers::FlatBufferBuilder b;
  b.Finish(fb::CreateSummaryBlockRecord(b, block.block, b.CreateVector(ids), b.CreateVector(source_frames),
                                        b.CreateVector(frames), b.CreateVector(pyramid), b.CreateVector(leaf_ms),
                                        b.CreateVector(travel)));
  return store::SealBuilder(b, RecordType::kSummaryBlock, key);
}

namespace {

// Copies a flatbuffer vector's n floats from `at` into `out`; false when one
// is not finite. One copy and one vectorised pass over the bits (exponent all
// ones: not finite): decoding the summaries value by value was a fifth of a
// CLI query's instructions at 2,730 captures.
bool CopyFiniteFloats(const flatbuffers::Vector<float>& v, size_t at, size_t n, float* out) {
#if FLATBUFFERS_LITTLEENDIAN
  std::memcpy(out, v.data() + at, n * sizeof(float));
#else
  for (size_t i = 0; i < n; ++i) out[i] = v.Get(static_cast<flatbuffers::uoffset_t>(at + i));
#endif
  uint32_t infinite = 0;  // as AllHalvesFinite's
  for (size_t i = 0; i < n; ++i) infinite |= uint32_t{(std::bit_cast<uint32_t>(out[i]) & 0x7F800000u) == 0x7F800000u};
  return infinite == 0;
}

}  // namespace

template <typename Allocator>
Status AppendSummaryRows(std::string_view key, std::string_view value, std::vector<SummaryRow, Allocator>* rows) {
  auto bad = [](const std::string& what) { return store::BadRecord(RecordType::kSummaryBlock, what); };
  std::string scratch;
  const fb::SummaryBlockRecord* r = nullptr;
  MOTIONDB_RETURN_IF_ERROR(store::OpenTable(RecordType::kSummaryBlock, key, value, &scratch, &r));
  if (format::ParseIdKey(key) != r->block()) return bad("stored under another key");
  if (!r->ids() || r->ids()->size() == 0) return bad("no rows");
  if (!store::ElementsAligned(r->ids())) return bad("misaligned sequence ids");
  const size_t n = r->ids()->size();
  auto sized = [n](const auto* v, size_t width) { return v && v->size() == n * width; };
  if (!sized(r->source_frames(), 1) || !sized(r->frames(), 1) || !sized(r->leaf_pyramid(), kPyramidValues) ||
      !sized(r->leaf_ms(), kLeafCount) || !sized(r->travel(), kTravelValues))
    return bad("value count");
  const size_t first = rows->size();
  rows->resize(first + n);
  auto fail = [&](const std::string& what) {
    rows->resize(first);
    return bad(what);
  };
  for (size_t i = 0; i < n; ++i) {
    const auto k = static_cast<flatbuffers::uoffset_t>(i);
    SummaryRow& row = (*rows)[first + i];
    row.sequence_id = r->ids()->Get(k);
    if (SummaryBlockOf(row.sequence_id) != r->block()) return fail("a sequence id outside the block");
    if (i > 0 && row.sequence_id <= (*rows)[first + i - 1].sequence_id) return fail("sequence ids not ascending");
    row.source_frames = r->source_frames()->Get(k);
    features::SignatureSummary& s = row.summary;
    s.frames = r->frames()->Get(k);
    if (s.frames == 0) return fail("no frames");
    if (!CopyFiniteFloats(*r->leaf_pyramid(), i * kPyramidValues, kPyramidValues, s.leaf_pyramid.data()))
      return fail("non-finite shape mean");
    if (!CopyFiniteFloats(*r->leaf_ms(), i * kLeafCount, kLeafCount, s.leaf_ms.data()))
      return fail("leaf movement not a finite value >= 0");
    for (float ms : s.leaf_ms)
      if (!(ms >= 0)) return fail("leaf movement not a finite value >= 0");
    float t[kTravelValues];
    if (!CopyFiniteFloats(*r->travel(), i * kTravelValues, kTravelValues, t)) return fail("non-finite travel value");
    s.travel = {t[0], t[1], t[2], t[3], t[4], t[5]};
  }
  return Status::OK();
}

template Status AppendSummaryRows(std::string_view, std::string_view, std::vector<SummaryRow>*);
template Status AppendSummaryRows(std::string_view, std::string_view,
                                  std::vector<SummaryRow, HugePageAllocator<SummaryRow>>*);

Status DecodeSummaryBlock(std::string_view key, std::string_view value, SummaryBlock* out) {
  SummaryBlock block;
  MOTIONDB_RETURN_IF_ERROR(AppendSummaryRows(key, value, &block.rows));
  block.block = SummaryBlockOf(block.rows.front().sequence_id);  // the key's (checked there)
  *out = std::move(block);
  return Status::OK();
}

// ---- patterns ----

std::string EncodePattern(const PatternRow& p, std::string_view key) {
  flatbuffers::FlatBufferBuilder b;
  auto rep = b.CreateVector(p.representative.data(), static_cast<size_t>(p.representative.size()));
  b.Finish(fb::CreatePatternRecord(b, p.node, p.id, p.count, p.radius, rep));
  return store::SealBuilder(b, RecordType::kPattern, key);
}

Status DecodePattern(std::string_view key, std::string_view value, PatternRow* out) {
  std::string scratch;
  const fb::PatternRecord* r = nullptr;
  MOTIONDB_RETURN_IF_ERROR(store::OpenTable(RecordType::kPattern, key, value, &scratch, &r));
  PatternRow p;
  p.node = r->node();
  p.id = r->id();
  p.count = r->count();
  p.radius = r->radius();
  auto parts = format::ParsePatternKey(key);
  if (!parts || parts->node != p.node || parts->pattern != p.id || p.node >= kNodeCount)
    return store::BadRecord(RecordType::kPattern, "stored under another key");
  if (!r->representative() || r->representative()->size() == 0) return store::BadRecord(RecordType::kPattern, "no representative");
  p.representative.resize(r->representative()->size());
  for (uint32_t i = 0; i < r->representative()->size(); ++i) {
    p.representative[i] = r->representative()->Get(i);
    if (!std::isfinite(p.representative[i])) return store::BadRecord(RecordType::kPattern, "non-finite representative");
  }
  if (!std::isfinite(p.radius) || p.radius < 0) return store::BadRecord(RecordType::kPattern, "bad radius");
  // A radius of -0 reads as 0: FlatBuffers leaves out a field equal to its
  // default, and -0 == 0, so a rewrite would not keep the sign (record_fuzz's
  // round trip found it).
  if (p.radius == 0) p.radius = 0;
  *out = std::move(p);
  return Status::OK();
}

// ---- pattern lists ----

std::string EncodePatternList(const PatternList& l, std::string_view key) {
  flatbuffers::FlatBufferBuilder b;
  auto p = b.CreateVector(l.patterns), be = b.CreateVector(l.begins), en = b.CreateVector(l.ends),
       cu = b.CreateVector(l.cuts);
  b.Finish(fb::CreatePatternListRecord(b, l.sequence_id, l.node, p, be, en, cu));
  return store::SealBuilder(b, RecordType::kPatternList, key);
}

Status DecodePatternList(std::string_view key, std::string_view value, PatternList* out) {
  std::string scratch;
  const fb::PatternListRecord* r = nullptr;
  MOTIONDB_RETURN_IF_ERROR(store::OpenTable(RecordType::kPatternList, key, value, &scratch, &r));
  PatternList l;
  l.sequence_id = r->sequence_id();
  l.node = r->node();
  l.patterns = ToVector(r->patterns());
  l.begins = ToVector(r->begins());
  l.ends = ToVector(r->ends());
  l.cuts = ToVector(r->cuts());
  if (key != format::PatternListKey(l.sequence_id, l.node) || l.node >= kNodeCount)
    return store::BadRecord(RecordType::kPatternList, "stored under another key");
  const size_t n = l.patterns.size();
  if (l.begins.size() != n || l.ends.size() != n || (n ? l.cuts.size() != n + 1 : l.cuts.size() > 1))
    return store::BadRecord(RecordType::kPatternList, "field lengths disagree");
  for (size_t i = 0; i < n; ++i)
    if (l.begins[i] > l.ends[i] || (i && l.begins[i] < l.begins[i - 1]) || l.cuts[i] >= l.cuts[i + 1])
      return store::BadRecord(RecordType::kPatternList, "frame ranges out of order");
  *out = std::move(l);
  return Status::OK();
}

// ---- postings ----

std::string EncodePosting(uint8_t node, uint32_t pattern, const std::vector<PostingEntry>& entries,
                          std::string_view key) {
  std::string data;
  uint64_t prev = 0;
  for (const PostingEntry& e : entries) {
    format::PutVarint64(&data, e.sequence_id - prev);
    format::PutVarint64(&data, e.position);
    prev = e.sequence_id;
  }
  flatbuffers::FlatBufferBuilder b(data.size() + 64);
  auto dv = b.CreateVector(reinterpret_cast<const uint8_t*>(data.data()), data.size());
  b.Finish(fb::CreatePostingRecord(b, node, pattern, static_cast<uint32_t>(entries.size()), dv));
  return store::SealBuilder(b, RecordType::kPosting, key);
}

Status DecodePosting(std::string_view key, std::string_view value, std::vector<PostingEntry>* out) {
  std::string scratch;
  const fb::PostingRecord* r = nullptr;
  MOTIONDB_RETURN_IF_ERROR(store::OpenTable(RecordType::kPosting, key, value, &scratch, &r));
  auto parts = format::ParsePostingChunkKey(key);
  if (!parts || parts->node != r->node() || parts->pattern != r->pattern())
    return store::BadRecord(RecordType::kPosting, "stored under another key");
  if (r->entries() == 0) return store::BadRecord(RecordType::kPosting, "empty chunk");
  std::string_view data;
  if (r->data()) data = std::string_view(reinterpret_cast<const char*>(r->data()->data()), r->data()->size());
  // Each entry takes at least 2 bytes: bound the allocation by the input.
  if (uint64_t{r->entries()} * 2 > data.size()) return store::BadRecord(RecordType::kPosting, "entry count exceeds data");
  out->clear();
  out->reserve(r->entries());
  uint64_t seq = 0;
  for (uint32_t i = 0; i < r->entries(); ++i) {
    uint64_t delta = 0, pos = 0;
    if (!format::GetVarint64(&data, &delta) || !format::GetVarint64(&data, &pos) || pos > UINT32_MAX)
      return store::BadRecord(RecordType::kPosting, "truncated entries");
    if (i > 0 && delta == 0 && pos <= out->back().position) return store::BadRecord(RecordType::kPosting, "entries out of order");
    seq += delta;
    out->push_back({seq, static_cast<uint32_t>(pos)});
  }
  if (!data.empty()) return store::BadRecord(RecordType::kPosting, "trailing bytes");
  if (out->front().sequence_id != parts->first_sequence)
    return store::BadRecord(RecordType::kPosting, "first entry is not the key's sequence");
  return Status::OK();
}

}  // namespace motiondb::index
