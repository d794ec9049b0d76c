#include "engine/db/verify_index.h"

#include <cstring>
#include <set>
#include <tuple>

#include "engine/index/index_records.h"
#include "engine/index/index_store.h"
#include "format/keys.h"

namespace motiondb {

using store::Table;

namespace {

// (node, pattern, sequence, position) of one symbol.
using Symbol = std::tuple<int, uint32_t, uint64_t, uint32_t>;

bool SameSummary(const features::SignatureSummary& a, const features::SignatureSummary& b) {
  return a.leaf_pyramid == b.leaf_pyramid && a.leaf_ms == b.leaf_ms && a.frames == b.frames &&
         std::memcmp(&a.travel, &b.travel, sizeof a.travel) == 0;
}

// The summary blocks: each row that of an indexed sequence's signature (and
// its capture's length), every indexed sequence in one.
Status VerifySummaries(const store::Txn& txn, const std::map<uint64_t, uint32_t>& sequences,
                       const std::set<uint64_t>& indexed, const std::function<void(std::string)>& problem,
                       uint64_t* records) {
  std::set<uint64_t> summarised;
  MOTIONDB_RETURN_IF_ERROR(txn.Scan(Table::kSummaries, "", [&](std::string_view k, std::string_view v) {
    ++*records;
    index::SummaryBlock block;
    Status st = index::DecodeSummaryBlock(k, v, &block);
    if (!st.ok()) return problem(st.message()), true;
    for (const index::SummaryRow& row : block.rows) {
      const std::string what = "summary of sequence " + std::to_string(row.sequence_id);
      summarised.insert(row.sequence_id);
      if (!indexed.count(row.sequence_id)) {
        problem(what + ", which is not indexed");
        continue;
      }
      const auto seq = sequences.find(row.sequence_id);
      if (seq != sequences.end() && row.source_frames != seq->second)
        problem(what + ": " + std::to_string(row.source_frames) + " frames for " + std::to_string(seq->second));
      features::SequenceSignature signature;
      if (!index::LoadSignature(txn, row.sequence_id, &signature).ok()) continue;  // reported with its sequence
      if (!SameSummary(features::SummaryOf(signature), row.summary)) problem(what + ": not that of its signature");
    }
    return true;
  }));
  size_t missing = 0;
  for (uint64_t id : indexed) missing += summarised.count(id) ? 0 : 1;
  if (missing)
    problem(std::to_string(missing) + " indexed sequences have no summary row; " + std::string(index::kRebuildIndex));
  return Status::OK();
}

}  // namespace

Status VerifyIndex(const store::Txn& txn, const std::map<uint64_t, uint32_t>& sequences,
                   const std::function<void(std::string)>& problem, uint64_t* records) {
  index::IndexMeta meta;
  bool exists = false;
  Status s = index::LoadIndexMeta(txn, &meta, &exists);
  if (!s.ok()) return problem("index meta: " + s.message()), Status::OK();
  if (!exists) {
    MDB_stat st;
    MOTIONDB_RETURN_IF_ERROR(txn.TableStat(Table::kPatternLists, &st));
    if (st.ms_entries) problem("pattern lists exist without an index meta record");
    return Status::OK();
  }
  ++*records;
  // An index of another version is one problem (rebuild it): its records are
  // not checked by this motiondb's rules.
  if (Status v = index::CheckIndexVersion(meta.params); !v.ok()) return problem(v.message()), Status::OK();
  for (int n = 0; n < kNodeCount; ++n) {
    pattern::PatternLibrary lib(1);
    Status ls = index::LoadLibrary(txn, static_cast<Node>(n), meta, &lib);
    if (!ls.ok()) problem(ls.message());
    *records += meta.pattern_count[n];
  }
  std::set<Symbol> from_lists, from_postings;
  std::set<uint64_t> indexed;
  size_t without_coarse = 0, without_signature = 0;
  MOTIONDB_RETURN_IF_ERROR(txn.Scan(Table::kSegments, "", [&](std::string_view k, std::string_view v) {
    ++*records;
    index::SequenceIndex si;
    Status st = index::DecodeSequenceIndex(k, v, &si);
    if (!st.ok()) return problem(st.message()), true;
    const auto seq = sequences.find(si.sequence_id);
    const std::string what = "index record of sequence " + std::to_string(si.sequence_id);
    indexed.insert(si.sequence_id);
    if (seq == sequences.end()) return problem(what + ", which is missing"), true;
    if (!si.has_coarse) return ++without_coarse, true;
    if (si.coarse.source_frames != seq->second)
      return problem(what + ": coarse features of " + std::to_string(si.coarse.source_frames) + " frames for " +
                     std::to_string(seq->second)), true;
    std::string_view stored;
    st = txn.Get(Table::kSignatures, k, &stored);
    if (st.IsNotFound()) return ++without_signature, true;
    features::SequenceSignature signature;
    if (st.ok()) st = index::DecodeSignature(k, stored, &signature);
    if (!st.ok()) return problem(st.message()), true;
    if (!(features::SignatureOf(si.coarse, 0, si.coarse.frames).shape == signature.shape))
      problem(what + ": its signature is not that of its coarse features");
    return true;
  }));
  // An index older than stored coarse features, or one whose signatures are
  // gone, is one problem (rebuild it).
  if (without_coarse)
    problem(std::to_string(without_coarse) + " index records predate stored coarse features; " +
            std::string(index::kRebuildIndex));
  if (without_signature)
    problem(std::to_string(without_signature) + " indexed sequences have no signature record; " +
            std::string(index::kRebuildIndex));
  MDB_stat signatures;
  MOTIONDB_RETURN_IF_ERROR(txn.TableStat(Table::kSignatures, &signatures));
  *records += signatures.ms_entries;
  if (signatures.ms_entries + without_signature > indexed.size())
    problem(std::to_string(signatures.ms_entries + without_signature - indexed.size()) +
            " signature records of sequences that are not indexed");
  for (const auto& [id, frames] : sequences)
    if (!indexed.count(id)) problem("sequence " + std::to_string(id) + " is not indexed");
  MOTIONDB_RETURN_IF_ERROR(VerifySummaries(txn, sequences, indexed, problem, records));
  size_t lists = 0;
  MOTIONDB_RETURN_IF_ERROR(txn.Scan(Table::kPatternLists, "", [&](std::string_view k, std::string_view v) {
    ++*records;
    ++lists;
    index::PatternList l;
    Status st = index::DecodePatternList(k, v, &l);
    if (!st.ok()) return problem(st.message()), true;
    auto seq = sequences.find(l.sequence_id);
    const std::string what = "sequence " + std::to_string(l.sequence_id) + " " +
                             std::string(NodeName(static_cast<Node>(l.node))) + " list";
    if (seq == sequences.end()) return problem(what + " without its sequence"), true;
    for (uint32_t i = 0; i < l.patterns.size(); ++i) {
      if (l.patterns[i] >= meta.pattern_count[l.node]) problem(what + " names missing pattern " + std::to_string(l.patterns[i]));
      if (l.ends[i] > seq->second) problem(what + " ends past the sequence");
      from_lists.insert({l.node, l.patterns[i], l.sequence_id, i});
    }
    return true;
  }));
  if (lists != indexed.size() * kNodeCount)
    problem(std::to_string(lists) + " pattern lists for " + std::to_string(indexed.size()) + " indexed sequences");
  std::string previous_pattern;
  uint64_t previous_last = 0;
  MOTIONDB_RETURN_IF_ERROR(txn.Scan(Table::kPostings, "", [&](std::string_view k, std::string_view v) {
    ++*records;
    std::vector<index::PostingEntry> entries;
    Status st = index::DecodePosting(k, v, &entries);
    if (!st.ok()) return problem(st.message()), true;
    auto parts = format::ParsePostingChunkKey(k);
    const std::string pattern_key(k.substr(0, 5));
    st = index::ChunkFollows(k, entries, pattern_key == previous_pattern ? previous_last : 0);
    if (!st.ok()) problem(st.message());
    previous_pattern = pattern_key, previous_last = entries.back().sequence_id;
    for (const auto& e : entries) from_postings.insert({parts->node, parts->pattern, e.sequence_id, e.position});
    return true;
  }));
  if (from_lists != from_postings) {
    size_t missing = 0, extra = 0;
    for (const Symbol& x : from_lists) missing += !from_postings.count(x);
    for (const Symbol& x : from_postings) extra += !from_lists.count(x);
    problem("postings disagree with pattern lists: " + std::to_string(missing) + " symbols unposted, " +
            std::to_string(extra) + " postings without a symbol");
  }
  return Status::OK();
}

}  // namespace motiondb
