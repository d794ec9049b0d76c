#include "engine/index/index_store.h"

#include <algorithm>
#include <set>

#include "engine/store/catalog.h"
#include "engine/store/flatbuffer_record.h"
#include "engine/store/records.h"
#include "format/keys.h"

namespace motiondb::index {

using store::Table;

namespace {

// The index meta record's bytes; *exists = false (and OK) without one.
Status GetIndexMetaRecord(const store::Txn& txn, std::string_view* value, bool* exists) {
  Status s = txn.Get(Table::kMeta, format::kIndexMetaKey, value);
  *exists = s.ok();
  return s.IsNotFound() ? Status::OK() : s;
}

}  // namespace

Status LoadIndexMeta(const store::Txn& txn, IndexMeta* meta, bool* exists) {
  std::string_view value;
  MOTIONDB_RETURN_IF_ERROR(GetIndexMetaRecord(txn, &value, exists));
  return *exists ? DecodeIndexMeta(value, meta) : Status::OK();
}

Status IndexMetaCache::Load(const store::Txn& txn, IndexMeta* meta, bool* exists) {
  std::string_view value;
  MOTIONDB_RETURN_IF_ERROR(GetIndexMetaRecord(txn, &value, exists));
  if (!*exists) return Status::OK();
  std::lock_guard<std::mutex> lock(mutex_);
  if (!decoded_ || value != record_) {
    IndexMeta decoded;
    MOTIONDB_RETURN_IF_ERROR(DecodeIndexMeta(value, &decoded));
    meta_ = decoded;
    record_.assign(value);
    decoded_ = true;
  }
  *meta = meta_;
  return Status::OK();
}

namespace {

// The segments record of `sequence_id`; Corruption when it is not indexed.
Status GetSegmentsRecord(const store::Txn& txn, uint64_t sequence_id, std::string* key, std::string_view* value) {
  *key = format::IdKey(sequence_id);
  Status s = txn.Get(Table::kSegments, *key, value);
  if (s.IsNotFound()) return Status::Corruption("sequence " + std::to_string(sequence_id) + " is not indexed");
  return s;
}

}  // namespace

Status LoadSequenceIndex(const store::Txn& txn, uint64_t sequence_id, SequenceIndex* out) {
  std::string key;
  std::string_view value;
  MOTIONDB_RETURN_IF_ERROR(GetSegmentsRecord(txn, sequence_id, &key, &value));
  return DecodeSequenceIndex(key, value, out);
}

Status LoadCoarseStretches(const store::Txn& txn, uint64_t sequence_id, CoarseStretches* out) {
  std::string key;
  std::string_view value;
  MOTIONDB_RETURN_IF_ERROR(GetSegmentsRecord(txn, sequence_id, &key, &value));
  return out->Open(key, value);
}

Status LoadSignature(const store::Txn& txn, uint64_t sequence_id, features::SequenceSignature* out) {
  const std::string key = format::IdKey(sequence_id);
  std::string_view value;
  Status s = txn.Get(Table::kSignatures, key, &value);
  if (s.IsNotFound())
    return Status::Corruption("sequence " + std::to_string(sequence_id) + " has no signature record; " +
                              std::string(kRebuildIndex));
  MOTIONDB_RETURN_IF_ERROR(s);
  return DecodeSignature(key, value, out);
}

Status LoadPatternList(const store::Txn& txn, uint64_t sequence_id, Node node, PatternList* out) {
  const std::string key = format::PatternListKey(sequence_id, static_cast<uint8_t>(node));
  std::string_view value;
  Status s = txn.Get(Table::kPatternLists, key, &value);
  if (s.IsNotFound())
    return Status::Corruption("sequence " + std::to_string(sequence_id) + " has no " +
                              std::string(NodeName(node)) + " pattern list");
  MOTIONDB_RETURN_IF_ERROR(s);
  return DecodePatternList(key, value, out);
}

Status LoadPosting(const store::Txn& txn, Node node, uint32_t pattern, std::vector<PostingEntry>* out) {
  out->clear();
  std::vector<PostingEntry> chunk;
  Status inner;
  MOTIONDB_RETURN_IF_ERROR(txn.Scan(Table::kPostings, format::PatternKey(static_cast<uint8_t>(node), pattern),
                                    [&](std::string_view k, std::string_view v) {
                                      inner = DecodePosting(k, v, &chunk);
                                      if (inner.ok())
                                        inner = ChunkFollows(k, chunk, out->empty() ? 0 : out->back().sequence_id);
                                      if (!inner.ok()) return false;
                                      out->insert(out->end(), chunk.begin(), chunk.end());
                                      return true;
                                    }));
  return inner;
}

Status ChunkFollows(std::string_view key, const std::vector<PostingEntry>& chunk, uint64_t previous_last) {
  if (chunk.front().sequence_id > previous_last) return Status::OK();
  return store::BadRecord(format::RecordType::kPosting, format::HexBytes(key) + " overlaps the chunk before");
}

Status WritePosting(store::WriteTxn& txn, Node node, uint32_t pattern, const std::vector<PostingEntry>& entries) {
  const uint8_t n = static_cast<uint8_t>(node);
  for (size_t begin = 0; begin < entries.size();) {
    size_t end = std::min(entries.size(), begin + kPostingChunkEntries);
    while (end < entries.size() && entries[end].sequence_id == entries[end - 1].sequence_id) ++end;
    const std::vector<PostingEntry> chunk(entries.begin() + static_cast<std::ptrdiff_t>(begin),
                                          entries.begin() + static_cast<std::ptrdiff_t>(end));
    const std::string key = format::PostingChunkKey(n, pattern, chunk.front().sequence_id);
    MOTIONDB_RETURN_IF_ERROR(txn.Put(Table::kPostings, key, EncodePosting(n, pattern, chunk, key)));
    begin = end;
  }
  return Status::OK();
}

Status LoadLibrary(const store::Txn& txn, Node node, const IndexMeta& meta, pattern::PatternLibrary* out) {
  const uint8_t n = static_cast<uint8_t>(node);
  std::vector<PatternRow> rows;
  Status inner;
  MOTIONDB_RETURN_IF_ERROR(txn.Scan(Table::kPatterns, std::string(1, static_cast<char>(n)),
                                    [&](std::string_view k, std::string_view v) {
                                      PatternRow row;
                                      inner = DecodePattern(k, v, &row);
                                      if (!inner.ok()) return false;
                                      rows.push_back(std::move(row));
                                      return true;
                                    }));
  MOTIONDB_RETURN_IF_ERROR(inner);
  if (rows.size() != meta.pattern_count[n])
    return Status::Corruption(std::string(NodeName(node)) + ": " + std::to_string(rows.size()) +
                              " pattern records, the index says " + std::to_string(meta.pattern_count[n]));
  // The node's width, not the first row's: an index built over no captures
  // has no rows, and its first ingest must still find the right width.
  const int dim = NodeDescriptorDim(node);
  pattern::PatternLibrary lib(dim);
  std::vector<pattern::Pattern> patterns(rows.size());
  for (uint32_t i = 0; i < rows.size(); ++i) {
    if (rows[i].id != i || rows[i].representative.size() != dim)
      return Status::Corruption(std::string(NodeName(node)) + ": pattern " + std::to_string(i) + " is missing or malformed");
    patterns[i].representative = std::move(rows[i].representative);
    patterns[i].count = rows[i].count;
    patterns[i].radius = rows[i].radius;
  }
  MOTIONDB_RETURN_IF_ERROR(lib.AddAll(std::move(patterns)));
  *out = std::move(lib);
  return Status::OK();
}

std::vector<pattern::PatternLibrary> EmptyLibraries() {
  std::vector<pattern::PatternLibrary> libs;
  libs.reserve(kNodeCount);
  for (int n = 0; n < kNodeCount; ++n) libs.emplace_back(NodeDescriptorDim(static_cast<Node>(n)));
  return libs;
}

static_assert(store::kStoredLandmarkCount == body::kLandmarkCount, "sequence records store every landmark");

body::BodyMap MapFromLandmarks(const std::array<int, body::kLandmarkCount>& landmarks) {
  body::BodyMap map;
  map.landmarks = landmarks;
  map.method = "stored";
  return map;
}

Status StoredBodyMap(const store::SequenceRow& row, const Skeleton& skeleton, body::BodyMap* out) {
  if (row.landmarks.size() != body::kLandmarkCount) return body::MapSkeleton(skeleton, nullptr, out);
  std::array<int, body::kLandmarkCount> landmarks;
  std::copy(row.landmarks.begin(), row.landmarks.end(), landmarks.begin());
  *out = MapFromLandmarks(landmarks);
  return Status::OK();
}

Status LibraryCache::Get(const store::Txn& txn, Node node, const IndexMeta& meta,
                         std::shared_ptr<const pattern::PatternLibrary>* out) {
  const int n = static_cast<int>(node);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (generation_ == meta.generation && libraries_[n]) return *out = libraries_[n], Status::OK();
  }
  auto lib = std::make_shared<pattern::PatternLibrary>(1);
  MOTIONDB_RETURN_IF_ERROR(LoadLibrary(txn, node, meta, lib.get()));
  std::lock_guard<std::mutex> lock(mutex_);
  if (generation_ != meta.generation) {
    // Only the newest generation is kept; older snapshots load their own.
    if (meta.generation < generation_) return *out = lib, Status::OK();
    generation_ = meta.generation;
    libraries_ = {};
  }
  libraries_[n] = lib;
  *out = lib;
  return Status::OK();
}

namespace {

// The chunk of a pattern's posting where `sequence_id`'s entries are or would
// go: the one with the greatest first sequence <= sequence_id. *found = false
// when every chunk starts after it (or there is none).
struct PostingChunk {
  std::string key;
  std::vector<PostingEntry> entries;
};
Status FindPostingChunk(const store::Txn& txn, Node node, uint32_t pattern, uint64_t sequence_id,
                        PostingChunk* chunk, bool* found) {
  const uint8_t n = static_cast<uint8_t>(node);
  std::string_view key, value;
  Status s = txn.Floor(Table::kPostings, format::PatternKey(n, pattern),
                       format::PostingChunkKey(n, pattern, sequence_id), &key, &value);
  *found = s.ok();
  if (s.IsNotFound()) return Status::OK();
  MOTIONDB_RETURN_IF_ERROR(s);
  chunk->key.assign(key);
  return DecodePosting(chunk->key, value, &chunk->entries);
}

// Stores `entries` (sorted, non-empty) as the chunk that was under `old_key`
// (empty: a new chunk): under the key of its first sequence, which changes
// only when that sequence's entries were removed.
Status PutPostingChunk(store::WriteTxn& txn, Node node, uint32_t pattern, const std::string& old_key,
                       const std::vector<PostingEntry>& entries) {
  const uint8_t n = static_cast<uint8_t>(node);
  const std::string key = format::PostingChunkKey(n, pattern, entries.front().sequence_id);
  if (!old_key.empty() && old_key != key) MOTIONDB_RETURN_IF_ERROR(txn.Delete(Table::kPostings, old_key));
  return txn.Put(Table::kPostings, key, EncodePosting(n, pattern, entries, key));
}

}  // namespace

Status AddToPosting(store::WriteTxn& txn, Node node, uint32_t pattern, uint64_t sequence_id,
                    const std::vector<uint32_t>& positions) {
  if (positions.empty()) return Status::OK();
  PostingChunk chunk;
  bool found = false;
  MOTIONDB_RETURN_IF_ERROR(FindPostingChunk(txn, node, pattern, sequence_id, &chunk, &found));
  // A full chunk takes no new sequence after its last one; a chunk that already
  // holds the sequence, or whose range it falls inside, must take it.
  if (!found || (chunk.entries.size() >= kPostingChunkEntries && chunk.entries.back().sequence_id < sequence_id))
    chunk = PostingChunk{};
  for (uint32_t pos : positions) chunk.entries.push_back({sequence_id, pos});
  std::sort(chunk.entries.begin(), chunk.entries.end());
  chunk.entries.erase(std::unique(chunk.entries.begin(), chunk.entries.end()), chunk.entries.end());
  return PutPostingChunk(txn, node, pattern, chunk.key, chunk.entries);
}

Status RemoveFromPosting(store::WriteTxn& txn, Node node, uint32_t pattern, uint64_t sequence_id) {
  PostingChunk chunk;
  bool found = false;
  MOTIONDB_RETURN_IF_ERROR(FindPostingChunk(txn, node, pattern, sequence_id, &chunk, &found));
  if (!found) return Status::OK();
  const size_t removed = std::erase_if(chunk.entries, [&](const PostingEntry& e) { return e.sequence_id == sequence_id; });
  if (removed == 0) return Status::OK();
  if (chunk.entries.empty()) return txn.Delete(Table::kPostings, chunk.key);
  return PutPostingChunk(txn, node, pattern, chunk.key, chunk.entries);
}

namespace {

Status WritePattern(store::WriteTxn& txn, Node node, uint32_t id, const pattern::Pattern& p) {
  PatternRow row;
  row.node = static_cast<uint8_t>(node);
  row.id = id;
  row.count = p.count;
  row.radius = p.radius;
  row.representative = p.representative;
  const std::string key = format::PatternKey(row.node, id);
  return txn.Put(Table::kPatterns, key, EncodePattern(row, key));
}

// Adds a sequence's positions in its `node` list to each pattern's posting.
Status AppendPostings(store::WriteTxn& txn, Node node, uint64_t sequence_id,
                      const std::vector<uint32_t>& patterns) {
  std::map<uint32_t, std::vector<uint32_t>> positions;
  for (uint32_t i = 0; i < patterns.size(); ++i) positions[patterns[i]].push_back(i);
  for (const auto& [pattern, where] : positions)
    MOTIONDB_RETURN_IF_ERROR(AddToPosting(txn, node, pattern, sequence_id, where));
  return Status::OK();
}

}  // namespace

Status PrepareSequenceIndex(uint64_t sequence_id, const std::array<int, body::kLandmarkCount>& landmarks,
                            const features::SequenceFeatures& features, SequenceIndexRecords* out) {
  SequenceIndex si;
  si.sequence_id = sequence_id;
  si.landmarks = landmarks;
  si.analysis_frames = features.frames;
  si.has_coarse = true;
  si.coarse = features::Coarsen(features);
  if (si.coarse.frames == 0)
    return Status::InvalidArgument("sequence " + std::to_string(sequence_id) + " has no frames to index");
  out->key = format::IdKey(sequence_id);
  out->index = EncodeSequenceIndex(si, out->key);
  const features::SequenceSignature signature = features::SignatureOf(si.coarse, 0, si.coarse.frames);
  out->signature = EncodeSignature(sequence_id, signature, out->key);
  out->summary = {sequence_id, si.coarse.source_frames, features::SummaryOf(signature)};
  return Status::OK();
}

Status PutSequenceIndex(store::WriteTxn& txn, const SequenceIndexRecords& records) {
  MOTIONDB_RETURN_IF_ERROR(txn.Put(Table::kSegments, records.key, records.index));
  MOTIONDB_RETURN_IF_ERROR(txn.Put(Table::kSignatures, records.key, records.signature));
  return PutSummary(txn, records.summary);
}

Status WriteSequenceIndex(store::WriteTxn& txn, uint64_t sequence_id,
                          const std::array<int, body::kLandmarkCount>& landmarks,
                          const features::SequenceFeatures& features) {
  SequenceIndexRecords records;
  MOTIONDB_RETURN_IF_ERROR(PrepareSequenceIndex(sequence_id, landmarks, features, &records));
  return PutSequenceIndex(txn, records);
}

Status LoadSummaryBlock(const store::Txn& txn, uint64_t block, SummaryBlock* out) {
  const std::string key = format::IdKey(block);
  std::string_view value;
  Status s = txn.Get(Table::kSummaries, key, &value);
  if (s.IsNotFound()) {
    *out = SummaryBlock{block, {}};
    return Status::OK();
  }
  MOTIONDB_RETURN_IF_ERROR(s);
  return DecodeSummaryBlock(key, value, out);
}

namespace {

// The block of `block` rewritten with `rows`, or deleted when they are none.
Status StoreSummaryBlock(store::WriteTxn& txn, const SummaryBlock& block) {
  const std::string key = format::IdKey(block.block);
  if (!block.rows.empty()) return txn.Put(Table::kSummaries, key, EncodeSummaryBlock(block, key));
  Status s = txn.Delete(Table::kSummaries, key);
  return s.IsNotFound() ? Status::OK() : s;
}

}  // namespace

Status PutSummary(store::WriteTxn& txn, const SummaryRow& row) {
  SummaryBlock block;
  MOTIONDB_RETURN_IF_ERROR(LoadSummaryBlock(txn, SummaryBlockOf(row.sequence_id), &block));
  auto at = std::lower_bound(block.rows.begin(), block.rows.end(), row.sequence_id,
                             [](const SummaryRow& r, uint64_t id) { return r.sequence_id < id; });
  if (at != block.rows.end() && at->sequence_id == row.sequence_id) *at = row;
  else block.rows.insert(at, row);
  return StoreSummaryBlock(txn, block);
}

Status RemoveSummary(store::WriteTxn& txn, uint64_t sequence_id) {
  SummaryBlock block;
  MOTIONDB_RETURN_IF_ERROR(LoadSummaryBlock(txn, SummaryBlockOf(sequence_id), &block));
  const size_t before = block.rows.size();
  std::erase_if(block.rows, [&](const SummaryRow& r) { return r.sequence_id == sequence_id; });
  return block.rows.size() == before ? Status::OK() : StoreSummaryBlock(txn, block);
}

Status ComputeStoredFeatures(const store::Txn& txn, uint64_t id, const body::BodyMap& map,
                             uint32_t begin, uint32_t end, features::SequenceFeatures* out) {
  store::SequenceRow row;
  MOTIONDB_RETURN_IF_ERROR(store::LoadSequence(txn, id, &row));
  end = std::min(end, row.info.frame_count);
  begin = std::min(begin, end);
  Motion motion;
  MOTIONDB_RETURN_IF_ERROR(store::LoadMotion(txn, row, begin, end, &motion));
  return features::ComputeFeatures(motion, map, out);
}

Status IndexSequence(store::WriteTxn& txn, IndexMeta& meta,
                     std::vector<pattern::PatternLibrary>& libraries, uint64_t sequence_id,
                     const body::BodyMap& map, const SequenceAnalysis& analysis) {
  MOTIONDB_RETURN_IF_ERROR(WriteSequenceIndex(txn, sequence_id, map.landmarks, analysis.features));
  for (int n = 0; n < kNodeCount; ++n) {
    const Node node = static_cast<Node>(n);
    const NodeSegments& segs = analysis.nodes[n];
    PatternList list;
    list.sequence_id = sequence_id;
    list.node = static_cast<uint8_t>(n);
    list.begins = segs.begins;
    list.ends = segs.ends;
    list.cuts = segs.cuts;
    std::set<uint32_t> touched;
    for (Eigen::Index i = 0; i < segs.descriptors.rows(); ++i) {
      uint32_t id = 0;
      bool founded = false;
      MOTIONDB_RETURN_IF_ERROR(libraries[n].Assign(segs.descriptors.row(i).transpose(),
                                                   meta.params.join_distance[n], &id, &founded));
      list.patterns.push_back(id);
      touched.insert(id);
    }
    for (uint32_t id : touched) MOTIONDB_RETURN_IF_ERROR(WritePattern(txn, node, id, libraries[n].pattern(id)));
    meta.pattern_count[n] = libraries[n].size();
    const std::string list_key = format::PatternListKey(sequence_id, list.node);
    MOTIONDB_RETURN_IF_ERROR(txn.Put(Table::kPatternLists, list_key, EncodePatternList(list, list_key)));
    MOTIONDB_RETURN_IF_ERROR(AppendPostings(txn, node, sequence_id, list.patterns));
  }
  return Status::OK();
}

Status UnindexSequence(store::WriteTxn& txn, uint64_t sequence_id) {
  for (int n = 0; n < kNodeCount; ++n) {
    const Node node = static_cast<Node>(n);
    // No list: not indexed (e.g. ingested before the index existed). A list that
    // does not decode is an error: its postings could not be found, and
    // removing the sequence without them would leave them dangling (a rebuild
    // of the index, from the frames, repairs it).
    const std::string list_key = format::PatternListKey(sequence_id, static_cast<uint8_t>(n));
    std::string_view stored;
    Status s = txn.Get(Table::kPatternLists, list_key, &stored);
    if (s.IsNotFound()) continue;
    MOTIONDB_RETURN_IF_ERROR(s);
    PatternList list;
    MOTIONDB_RETURN_IF_ERROR(DecodePatternList(list_key, stored, &list));
    std::set<uint32_t> patterns(list.patterns.begin(), list.patterns.end());
    for (uint32_t p : patterns) MOTIONDB_RETURN_IF_ERROR(RemoveFromPosting(txn, node, p, sequence_id));
    MOTIONDB_RETURN_IF_ERROR(txn.Delete(Table::kPatternLists, list_key));
  }
  for (Table t : {Table::kSegments, Table::kSignatures}) {
    Status s = txn.Delete(t, format::IdKey(sequence_id));
    if (!s.ok() && !s.IsNotFound()) return s;
  }
  return RemoveSummary(txn, sequence_id);
}

}  // namespace motiondb::index
