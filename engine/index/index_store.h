// Reading and writing the index's records inside a transaction, and a cache of
// pattern libraries for readers.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "engine/index/analysis.h"
#include "engine/index/index_records.h"
#include "engine/pattern/pattern_library.h"
#include "engine/store/lmdb_env.h"
#include "engine/store/records.h"

namespace motiondb::index {

// *exists = false (and OK) when the database has no index yet.
Status LoadIndexMeta(const store::Txn& txn, IndexMeta* meta, bool* exists);
// LoadIndexMeta for a reader that asks with every query: the record is
// decoded again only when its bytes differ from the last ones (decoding
// parses the parameters from text, ~160k instructions, a fifth of a
// whole-body query at 210 captures). Thread-safe.
class IndexMetaCache {
 public:
  Status Load(const store::Txn& txn, IndexMeta* meta, bool* exists);

 private:
  std::mutex mutex_;
  bool decoded_ = false;
  std::string record_;  // what meta_ was decoded from
  IndexMeta meta_;
};
Status LoadSequenceIndex(const store::Txn& txn, uint64_t sequence_id, SequenceIndex* out);
// The sequence's segments record, opened for reading stretches of its coarse
// features (CoarseStretches).
Status LoadCoarseStretches(const store::Txn& txn, uint64_t sequence_id, CoarseStretches* out);
// The sequence's signature record (DecodeSignature).
Status LoadSignature(const store::Txn& txn, uint64_t sequence_id, features::SequenceSignature* out);
Status LoadPatternList(const store::Txn& txn, uint64_t sequence_id, Node node, PatternList* out);
// A pattern's whole posting: its chunks, in order, concatenated. An absent
// posting is an empty one; Corruption when two chunks overlap.
Status LoadPosting(const store::Txn& txn, Node node, uint32_t pattern, std::vector<PostingEntry>* out);
// A pattern's chunks come in key order, i.e. by first sequence: chunk (key,
// entries) must start after `previous_last`, the last sequence of the chunk
// before it (0 for the first: ids start at 1). Corruption naming the key when
// it overlaps. LoadPosting and verify both read postings by this rule.
Status ChunkFollows(std::string_view key, const std::vector<PostingEntry>& chunk, uint64_t previous_last);
// Writes a pattern's posting (entries sorted, the pattern without a posting
// yet) as chunks of kPostingChunkEntries, a sequence's entries never split.
Status WritePosting(store::WriteTxn& txn, Node node, uint32_t pattern, const std::vector<PostingEntry>& entries);
// Every pattern of `node`, in id order; Corruption when ids have gaps or the
// count disagrees with the meta record.
Status LoadLibrary(const store::Txn& txn, Node node, const IndexMeta& meta, pattern::PatternLibrary* out);

// One empty library per node (index = Node value), to be filled by LoadLibrary.
std::vector<pattern::PatternLibrary> EmptyLibraries();

// The body map an indexed sequence was analysed with (its landmarks).
body::BodyMap MapFromLandmarks(const std::array<int, body::kLandmarkCount>& landmarks);
// The body map a stored capture is analysed with: the landmarks chosen at
// ingest (perhaps by a mapping file), or, for captures stored before landmarks
// were recorded, the built-in rules applied to its skeleton (their error).
Status StoredBodyMap(const store::SequenceRow& row, const Skeleton& skeleton, body::BodyMap* out);

// The summary block `block` (index_records.h, SummaryBlock); an empty block
// when there is none.
Status LoadSummaryBlock(const store::Txn& txn, uint64_t block, SummaryBlock* out);
// Puts `row` into its block (replacing the row of the same sequence), or
// takes the sequence's row out of its block (deleting a block left empty).
Status PutSummary(store::WriteTxn& txn, const SummaryRow& row);
Status RemoveSummary(store::WriteTxn& txn, uint64_t sequence_id);

// Writes the SequenceIndexRecord of a sequence analysed with `landmarks` into
// `features` (its analysis-rate features; the record keeps their frame count
// and their coarse version, features::Coarsen), its signature record and its
// row of the summary blocks.
Status WriteSequenceIndex(store::WriteTxn& txn, uint64_t sequence_id,
                          const std::array<int, body::kLandmarkCount>& landmarks,
                          const features::SequenceFeatures& features);

// WriteSequenceIndex in two steps: the records encoded, which needs no
// transaction (an index build prepares them on several threads), then put.
struct SequenceIndexRecords {
  std::string key;        // the sequence's id key
  std::string index;      // its SequenceIndexRecord (segments table)
  std::string signature;  // its signature record
  SummaryRow summary;     // its row of the summary blocks
};
Status PrepareSequenceIndex(uint64_t sequence_id, const std::array<int, body::kLandmarkCount>& landmarks,
                            const features::SequenceFeatures& features, SequenceIndexRecords* out);
Status PutSequenceIndex(store::WriteTxn& txn, const SequenceIndexRecords& records);

// The features of frames [begin, end) (clamped) of stored sequence `id`,
// analysed with `map`.
Status ComputeStoredFeatures(const store::Txn& txn, uint64_t id, const body::BodyMap& map,
                             uint32_t begin, uint32_t end, features::SequenceFeatures* out);

// Pattern libraries by (node, index generation), shared by readers. A library
// is immutable once cached; a new generation loads a new one.
class LibraryCache {
 public:
  Status Get(const store::Txn& txn, Node node, const IndexMeta& meta,
             std::shared_ptr<const pattern::PatternLibrary>* out);

 private:
  std::mutex mutex_;
  uint64_t generation_ = 0;
  std::array<std::shared_ptr<const pattern::PatternLibrary>, kNodeCount> libraries_;
};

// Adds `analysis` of sequence `sequence_id` to the index: every segment joins
// its nearest pattern within the node's join distance or founds a new one
// (`libraries` are updated in place), and the sequence's records, pattern
// records and postings are written. meta.pattern_count is updated; the caller
// writes the meta record.
Status IndexSequence(store::WriteTxn& txn, IndexMeta& meta,
                     std::vector<pattern::PatternLibrary>& libraries, uint64_t sequence_id,
                     const body::BodyMap& map, const SequenceAnalysis& analysis);

// Posting maintenance, one chunk read and written per call whatever the
// posting's length (FORMAT.md, PostingRecord). AddToPosting puts a sequence's
// positions into the chunk whose range holds the sequence; ids only grow, so a
// new sequence goes to the last chunk, or starts a new one when that chunk is
// full. RemoveFromPosting takes them out of that chunk (deleting an emptied
// chunk, re-keying one whose first sequence left).
Status AddToPosting(store::WriteTxn& txn, Node node, uint32_t pattern, uint64_t sequence_id,
                    const std::vector<uint32_t>& positions);
Status RemoveFromPosting(store::WriteTxn& txn, Node node, uint32_t pattern, uint64_t sequence_id);

// Removes a sequence's index records and its postings. Patterns stay as they
// are: the library is a vocabulary, and a rebuild recounts it.
Status UnindexSequence(store::WriteTxn& txn, uint64_t sequence_id);

}  // namespace motiondb::index
