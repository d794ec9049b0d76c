// The index's stored records <-> C++ values (fbs/index.fbs, FORMAT.md "Index").
// Decoders verify envelope, schema and the record's invariants; errors are
// Corruption naming the record.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "engine/body/body_map.h"
#include "engine/features/features.h"
#include "engine/features/signature.h"
#include "engine/index/params.h"
#include "motiondb/motion.h"
#include "motiondb/status.h"

namespace motiondb::fbs {
struct CoarseFeaturesRecord;
}  // namespace motiondb::fbs

namespace motiondb::index {

struct IndexMeta {
  uint64_t generation = 0;
  IndexParams params;
  std::array<uint32_t, kNodeCount> pattern_count{};
};

struct SequenceIndex {
  uint64_t sequence_id = 0;
  std::array<int, body::kLandmarkCount> landmarks{};
  uint32_t analysis_frames = 0;
  // The sequence's features at the re-ranking rate (features::Coarsen).
  // Indexes written before these were stored lack them: has_coarse = false.
  // The signature of the whole sequence is a record of its own
  // (EncodeSignature).
  bool has_coarse = false;
  features::SequenceFeatures coarse;
};

struct PatternRow {
  uint8_t node = 0;
  uint32_t id = 0;
  uint32_t count = 0;
  float radius = 0;
  Eigen::VectorXf representative;
};

struct PatternList {
  uint64_t sequence_id = 0;
  uint8_t node = 0;
  std::vector<uint32_t> patterns, begins, ends, cuts;
};

// One posting: the sequence and the position of the pattern in its list.
struct PostingEntry {
  uint64_t sequence_id = 0;
  uint32_t position = 0;
  auto operator<=>(const PostingEntry&) const = default;
};

// The end of the message that refuses an index of another version
// (params.h: CheckIndexLayout, CheckIndexVersion; verify reports it once).
inline constexpr std::string_view kRebuildIndex = "rebuild the index (motiondb index build)";

std::string EncodeIndexMeta(const IndexMeta& meta);
Status DecodeIndexMeta(std::string_view value, IndexMeta* out);

std::string EncodeSequenceIndex(const SequenceIndex& s, std::string_view key);
Status DecodeSequenceIndex(std::string_view key, std::string_view value, SequenceIndex* out);

// A segments record's coarse features read a stretch at a time: the record is
// opened and checked once, and only the frames asked for are decoded (a query
// compares a few seconds of a long capture for its window, which may run for
// minutes). Owns a copy of the record's bytes.
class CoarseStretches {
 public:
  // NotSupported when the record predates coarse features.
  Status Open(std::string_view key, std::string_view value);
  // The whole's frame count and rates (its leaf matrices empty).
  const features::SequenceFeatures& whole() const { return whole_; }
  // Coarse frames [begin, end) as features of end - begin frames with the
  // whole's rates: what features::SignatureOf(whole, begin, end) reads, so
  // SignatureOf(stretch, 0, end - begin) gives the same signature.
  // InvalidArgument unless begin < end <= whole().frames.
  Status Stretch(uint32_t begin, uint32_t end, features::SequenceFeatures* out) const;

 private:
  std::string scratch_;
  const fbs::CoarseFeaturesRecord* record_ = nullptr;  // in scratch_
  features::SequenceFeatures whole_;
};
// A sequence's signature (features::SignatureOf its coarse features), stored
// under `key` = IdKey(sequence_id) in `signatures`: what every query reads of
// every sequence.
std::string EncodeSignature(uint64_t sequence_id, const features::SequenceSignature& s, std::string_view key);
Status DecodeSignature(std::string_view key, std::string_view value, features::SequenceSignature* out);

// The summaries (features::SummaryOf their signatures) of the indexed
// sequences whose ids share a block, stored under IdKey(block) in
// `summaries`: what every query reads of every sequence, in a few contiguous
// values rather than one page per sequence (at 2,730 captures the page faults
// of reading one record per sequence were most of a CLI query's time;
// docs/experiments.md). A block is rewritten whole when one of its sequences
// is indexed or removed, so it is kept small: 64 ids make at most ~65 KB.
inline constexpr uint64_t kSummaryBlockIds = 64;
inline uint64_t SummaryBlockOf(uint64_t sequence_id) { return sequence_id / kSummaryBlockIds; }

struct SummaryRow {
  uint64_t sequence_id = 0;
  uint32_t source_frames = 0;  // the capture's frame count
  features::SignatureSummary summary;
};
struct SummaryBlock {
  uint64_t block = 0;
  std::vector<SummaryRow> rows;  // ascending ids, each in the block
};
std::string EncodeSummaryBlock(const SummaryBlock& b, std::string_view key);
Status DecodeSummaryBlock(std::string_view key, std::string_view value, SummaryBlock* out);
// The rows of the block stored under `key`, appended to *rows (left as they
// were when the record is damaged): the hot index decodes into its own rows,
// which live in huge pages. Defined for these two vectors.
template <typename Allocator>
Status AppendSummaryRows(std::string_view key, std::string_view value, std::vector<SummaryRow, Allocator>* rows);

std::string EncodePattern(const PatternRow& p, std::string_view key);
Status DecodePattern(std::string_view key, std::string_view value, PatternRow* out);

std::string EncodePatternList(const PatternList& l, std::string_view key);
Status DecodePatternList(std::string_view key, std::string_view value, PatternList* out);

// A pattern's posting is stored in chunks (FORMAT.md, PostingRecord): each
// holds the entries of whole sequences, sorted by (sequence, position), delta +
// varint coded, under the key of its first sequence id. A chunk is closed once
// it holds this many entries, so an ingest rewrites one chunk per pattern it
// touches, not the pattern's whole posting: ~3 bytes an entry keeps a chunk
// near 1 KB, inline in one LMDB page (values over ~2 KB of a 4 KB page go to
// overflow pages), while a posting of 100,000 sequences still reads as a few
// hundred keys. Only a single sequence's entries can take a chunk past it.
inline constexpr size_t kPostingChunkEntries = 256;

// `entries` (non-empty) form the chunk stored under `key`.
std::string EncodePosting(uint8_t node, uint32_t pattern, const std::vector<PostingEntry>& entries,
                          std::string_view key);
Status DecodePosting(std::string_view key, std::string_view value, std::vector<PostingEntry>* out);

}  // namespace motiondb::index
