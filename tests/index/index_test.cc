// The index inside the store: a full build, incremental indexing on ingest,
// unindexing on remove, consistency with a rebuild, and verify catching a
// corrupted posting.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <thread>
#include <cstdint>

#include "engine/index/index_records.h"
#include "engine/index/index_store.h"
#include "engine/query/motion_distance.h"
#include "engine/store/lmdb_env.h"
#include "format/keys.h"
#include "motiondb/database.h"
#include "testing/test_env.h"
#include "tests/index/indexed_db.h"
#include "tools/synth/synth.h"

namespace motiondb {
namespace {

using testing::ExpectVerifies;
using testing::IngestRange;
using testing::MakeIndexedDatabase;
using testing::Open;
using testing::Small;
using testing::Tamper;
using testing::TempDir;
using testing::VerifyProblems;

// What `verify` reports of an indexed database of 4 synthetic captures after
// `edit` rewrote some of its records below the API.
std::vector<std::string> ProblemsAfter(const std::function<Status(store::WriteTxn&)>& edit) {
  TempDir dir;
  const auto path = dir.path() / "db";
  MakeIndexedDatabase(path, 4);
  Tamper(path, edit);
  return VerifyProblems(path);
}

// Segments of every node of every sequence, by name, with their patterns or
// (AllCuts) without: segmentation does not depend on the rest of the database,
// so a grown and a rebuilt index agree on the cuts.
std::map<std::string, std::vector<std::vector<SegmentInfo>>> AllSegments(const Database& db, bool with_patterns) {
  std::map<std::string, std::vector<std::vector<SegmentInfo>>> out;
  std::vector<SequenceInfo> list;
  EXPECT_TRUE(db.List(&list).ok());
  for (const auto& info : list)
    for (int n = 0; n < kNodeCount; ++n) {
      std::vector<SegmentInfo> segs;
      EXPECT_TRUE(db.Segments(info.id, static_cast<Node>(n), &segs).ok());
      if (!with_patterns)
        for (auto& s : segs) s.pattern = 0;
      out[info.name].push_back(segs);
    }
  return out;
}

std::map<std::string, std::vector<std::vector<SegmentInfo>>> AllCuts(const Database& db) {
  return AllSegments(db, false);
}

TEST(Index, BuildThenGrowIncrementallyStaysConsistent) {
  TempDir dir;
  auto db = Open(dir.path() / "grown");
  IngestRange(*db, 0, 6);
  IndexStats st;
  ASSERT_TRUE(db->IndexStat(&st).ok());
  EXPECT_FALSE(st.exists);
  IndexBuildReport report;
  ASSERT_TRUE(db->BuildIndex({}, &report).ok());
  EXPECT_EQ(report.sequences, 6u);
  EXPECT_GT(report.patterns, 18u);
  ExpectVerifies(*db);

  IngestRange(*db, 6, 12);  // each ingest indexes in its own transaction
  ExpectVerifies(*db);
  ASSERT_TRUE(db->IndexStat(&st).ok());
  EXPECT_EQ(st.sequences, 12u);
  for (const auto& n : st.nodes) {
    EXPECT_GT(n.patterns, 0u) << NodeName(n.node);
    EXPECT_EQ(n.segments, n.postings) << NodeName(n.node);
  }
  ASSERT_TRUE(db->Remove("1").ok());
  ExpectVerifies(*db);

  // A database built from scratch with the same captures: same invariants, same cuts.
  auto rebuilt = Open(dir.path() / "rebuilt");
  IngestRange(*rebuilt, 1, 12);
  ASSERT_TRUE(rebuilt->BuildIndex({}, &report).ok());
  ExpectVerifies(*rebuilt);
  EXPECT_EQ(AllCuts(*db), AllCuts(*rebuilt));
}

// Above qt_exact_limit a build clusters a sample by QT and assigns the rest as
// at ingest: the index keeps every invariant, the limit is kept by a rebuild,
// the result does not change between builds, and a limit above the segment
// count is plain QT over everything.
TEST(Index, BuildAboveTheExactLimitSamplesAndAssigns) {
  TempDir dir;
  auto exact = Open(dir.path() / "exact");
  IngestRange(*exact, 0, 12);
  IndexBuildReport report;
  ASSERT_TRUE(exact->BuildIndex({}, &report).ok());
  EXPECT_EQ(report.exact_segments, report.segments);  // far below the default limit
  const auto exact_segments = AllSegments(*exact, true);
  IndexBuildOptions high;
  high.qt_exact_limit = 1000000;
  ASSERT_TRUE(exact->BuildIndex({}, &report, high).ok());
  EXPECT_EQ(AllSegments(*exact, true), exact_segments);

  auto sampled = Open(dir.path() / "sampled");
  IngestRange(*sampled, 0, 12);
  IndexBuildOptions low;
  low.qt_exact_limit = 20;
  ASSERT_TRUE(sampled->BuildIndex({}, &report, low).ok());
  EXPECT_EQ(report.sequences, 12u);
  EXPECT_GT(report.exact_segments, 0u);
  EXPECT_LE(report.exact_segments, 18u * low.qt_exact_limit);
  EXPECT_LT(report.exact_segments, report.segments);
  ExpectVerifies(*sampled);
  IndexStats st;
  ASSERT_TRUE(sampled->IndexStat(&st).ok());
  for (const auto& n : st.nodes) EXPECT_EQ(n.segments, n.postings) << NodeName(n.node);
  EXPECT_EQ(AllCuts(*sampled), AllCuts(*exact));

  const auto first = AllSegments(*sampled, true);
  ASSERT_TRUE(sampled->BuildIndex({}, &report).ok());  // keeps the stored limit
  EXPECT_LE(report.exact_segments, 18u * low.qt_exact_limit);
  EXPECT_EQ(AllSegments(*sampled, true), first);

  QueryOptions q;
  q.top_k = 3;
  std::vector<QueryHit> hits;
  Status s = sampled->QueryStored(3, 0, UINT32_MAX, q, &hits);
  ASSERT_TRUE(s.ok()) << s.ToString();
  ASSERT_FALSE(hits.empty());
}

TEST(Index, AnIndexBuiltOverNoCapturesIndexesTheFirstOnes) {
  // `init`, `index build`, then `ingest`: the first patterns of every node are
  // founded by ingest, into libraries that were stored empty.
  TempDir dir;
  auto db = Open(dir.path() / "db");
  IndexBuildReport report;
  ASSERT_TRUE(db->BuildIndex({}, &report).ok());
  EXPECT_EQ(report.patterns, 0u);
  IngestRange(*db, 0, 3);
  ExpectVerifies(*db);
  IndexStats st;
  ASSERT_TRUE(db->IndexStat(&st).ok());
  EXPECT_EQ(st.sequences, 3u);
  for (const auto& n : st.nodes) {
    EXPECT_GT(n.patterns, 0u) << NodeName(n.node);
    EXPECT_EQ(n.segments, n.postings) << NodeName(n.node);
  }
  QueryOptions q;
  q.exclude_self = true;
  std::vector<QueryHit> hits;
  Status s = db->QueryStored(1, 0, UINT32_MAX, q, &hits);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_FALSE(hits.empty());
}

// The first posting chunk `wanted` accepts: *key and *entries.
Status FindChunk(const store::Txn& txn, const std::function<bool(const std::vector<index::PostingEntry>&)>& wanted,
                 std::string* key, std::vector<index::PostingEntry>* entries) {
  bool found = false;
  MOTIONDB_RETURN_IF_ERROR(txn.Scan(store::Table::kPostings, "", [&](std::string_view k, std::string_view v) {
    *key = std::string(k);
    found = index::DecodePosting(k, v, entries).ok() && wanted(*entries);
    return !found;
  }));
  return found ? Status::OK() : Status::NotFound("no posting chunk as wanted");
}

TEST(Index, VerifyCatchesACorruptedPosting) {
  // Rewrite one posting chunk with a valid envelope but a missing entry: only
  // the cross-check of postings against pattern lists can see it.
  const std::vector<std::string> problems = ProblemsAfter([](store::WriteTxn& txn) {
    std::string key;
    std::vector<index::PostingEntry> entries;
    // A chunk of two or more entries, so one can go and the chunk stays valid.
    MOTIONDB_RETURN_IF_ERROR(FindChunk(txn, [](const auto& e) { return e.size() >= 2; }, &key, &entries));
    entries.pop_back();
    auto parts = format::ParsePostingChunkKey(key);
    return txn.Put(store::Table::kPostings, key, index::EncodePosting(parts->node, parts->pattern, entries, key));
  });
  ASSERT_FALSE(problems.empty());
  EXPECT_NE(problems[0].find("postings disagree"), std::string::npos) << problems[0];
}

TEST(Index, VerifyCatchesOverlappingPostingChunks) {
  // Copy the last entry of a chunk of two or more sequences into a chunk of
  // its own beside it: the postings' entries are unchanged, but two chunks now
  // claim that sequence.
  const std::vector<std::string> problems = ProblemsAfter([](store::WriteTxn& txn) {
    std::string key;
    std::vector<index::PostingEntry> entries;
    MOTIONDB_RETURN_IF_ERROR(FindChunk(
        txn, [](const auto& e) { return e.front().sequence_id != e.back().sequence_id; }, &key, &entries));
    auto parts = format::ParsePostingChunkKey(key);
    const index::PostingEntry last = entries.back();
    const std::string copy_key = format::PostingChunkKey(parts->node, parts->pattern, last.sequence_id);
    return txn.Put(store::Table::kPostings, copy_key, index::EncodePosting(parts->node, parts->pattern, {last}, copy_key));
  });
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("overlaps the chunk before"), std::string::npos) << problems[0];
}

TEST(Index, AWholePostingInAnIndexOfChunkedPostingsIsDamage) {
  // Two whole postings under the 5-byte pattern keys of layout 1: an index of
  // layout 2 cannot hold one (its layout version says what its records are;
  // Index.AnIndexOfAnOlderLayoutAsksForARebuild), so each is a damaged record.
  const std::vector<std::string> problems = ProblemsAfter([](store::WriteTxn& txn) {
    for (uint32_t pattern : {0u, 1u}) {
      const std::string key = format::PatternKey(0, pattern);
      MOTIONDB_RETURN_IF_ERROR(txn.Put(store::Table::kPostings, key, index::EncodePosting(0, pattern, {{1, 0}}, key)));
    }
    return Status::OK();
  });
  ASSERT_EQ(problems.size(), 2u);
  for (const auto& p : problems) EXPECT_NE(p.find("stored under another key"), std::string::npos) << p;
}

TEST(Index, RemovingASequenceWithACorruptPatternListChangesNothing) {
  TempDir dir;
  const auto path = dir.path() / "db";
  MakeIndexedDatabase(path, 4);
  Tamper(path, [](store::WriteTxn& txn) {
    return txn.Put(store::Table::kPatternLists, format::PatternListKey(2, static_cast<uint8_t>(Node::kLeftHand)),
                   "not a record");
  });
  std::unique_ptr<Database> db;
  ASSERT_TRUE(Database::Open(path, {}, &db).ok());
  // Its postings cannot be found without the list: refusing keeps the index
  // whole (a rebuild repairs the list) instead of leaving them dangling.
  Status s = db->Remove("2");
  EXPECT_TRUE(s.IsCorruption()) << s.ToString();
  std::vector<SequenceInfo> list;
  ASSERT_TRUE(db->List(&list).ok());
  EXPECT_EQ(list.size(), 4u);
  IndexBuildReport report;
  ASSERT_TRUE(db->BuildIndex({}, &report).ok());
  ASSERT_TRUE(db->Remove("2").ok());
  ExpectVerifies(*db);
}

// Rewrites every SequenceIndexRecord through `edit`.
Status EditSequenceIndexes(store::WriteTxn& txn, const std::function<void(index::SequenceIndex*)>& edit) {
  std::vector<std::pair<std::string, std::string>> rewritten;
  MOTIONDB_RETURN_IF_ERROR(txn.Scan(store::Table::kSegments, "", [&](std::string_view k, std::string_view v) {
    index::SequenceIndex si;
    EXPECT_TRUE(index::DecodeSequenceIndex(k, v, &si).ok());
    edit(&si);
    rewritten.emplace_back(std::string(k), index::EncodeSequenceIndex(si, k));
    return true;
  }));
  for (const auto& [k, v] : rewritten) MOTIONDB_RETURN_IF_ERROR(txn.Put(store::Table::kSegments, k, v));
  return Status::OK();
}

// A build and an indexing ingest both store each sequence's features at the
// re-ranking rate exactly as re-ranking would compute them from the frames.
TEST(Index, RecordsKeepTheCoarseFeaturesOfTheirFrames) {
  TempDir dir;
  const auto path = dir.path() / "db";
  {
    auto db = Open(path);
    IngestRange(*db, 0, 3);
    IndexBuildReport report;
    ASSERT_TRUE(db->BuildIndex({}, &report).ok());
    IngestRange(*db, 3, 5);
  }
  std::unique_ptr<store::Env> env;
  ASSERT_TRUE(store::Env::Open(path.string(), {}, &env).ok());
  std::unique_ptr<store::ReadTxn> txn;
  ASSERT_TRUE(env->BeginRead(&txn).ok());
  for (uint64_t id = 1; id <= 5; ++id) {
    index::SequenceIndex si;
    ASSERT_TRUE(index::LoadSequenceIndex(*txn, id, &si).ok());
    ASSERT_TRUE(si.has_coarse) << id;
    features::SequenceFeatures f;
    ASSERT_TRUE(index::ComputeStoredFeatures(*txn, id, index::MapFromLandmarks(si.landmarks), 0, UINT32_MAX, &f).ok());
    const features::SequenceFeatures expected = features::Coarsen(f);
    EXPECT_EQ(si.coarse.frames, expected.frames) << id;
    EXPECT_EQ(si.coarse.source_frames, f.source_frames) << id;
    for (size_t l = 0; l < expected.leaf.size(); ++l) EXPECT_EQ(si.coarse.leaf[l], expected.leaf[l]) << id;
    // The signature record is the coarse features' signature (what a query
    // compares), read back as written.
    features::SequenceSignature stored;
    ASSERT_TRUE(index::LoadSignature(*txn, id, &stored).ok());
    const features::SequenceSignature want = features::SignatureOf(expected, 0, expected.frames);
    EXPECT_EQ(stored.shape, want.shape) << id;
    EXPECT_EQ(stored.leaf_ms, want.leaf_ms) << id;
    EXPECT_EQ(stored.frames, want.frames) << id;
    // A long hit's window is made from the record's stretches: all of them
    // give the stored signature itself (so a window that is the whole hit
    // is compared from the hot index, query_engine.cc), a middle stretch the
    // signature of those frames.
    index::CoarseStretches coarse;
    ASSERT_TRUE(index::LoadCoarseStretches(*txn, id, &coarse).ok());
    ASSERT_EQ(coarse.whole().frames, expected.frames) << id;
    features::SequenceFeatures stretch;
    ASSERT_TRUE(coarse.Stretch(0, expected.frames, &stretch).ok());
    const features::SequenceSignature whole = features::SignatureOf(stretch, 0, stretch.frames);
    EXPECT_EQ(whole.shape, stored.shape) << id;
    EXPECT_EQ(whole.leaf_ms, stored.leaf_ms) << id;
    EXPECT_EQ(whole.travel.turn, stored.travel.turn) << id;
    EXPECT_EQ(whole.travel.moving, stored.travel.moving) << id;
    EXPECT_EQ(whole.frames, stored.frames) << id;
    const uint32_t b = expected.frames / 4, e = expected.frames - expected.frames / 4;
    ASSERT_TRUE(coarse.Stretch(b, e, &stretch).ok());
    for (size_t l = 0; l < expected.leaf.size(); ++l)
      EXPECT_EQ(stretch.leaf[l], expected.leaf[l].middleRows(b, e - b)) << id;
    EXPECT_EQ(features::SignatureOf(stretch, 0, e - b).shape, features::SignatureOf(expected, b, e).shape) << id;
  }
}

// `index build` on a database whose index was refused: it verifies, and a
// query finds capture 1 first for itself.
void ExpectARebuildMendsIt(Database& db) {
  IndexBuildReport report;
  ASSERT_TRUE(db.BuildIndex({}, &report).ok());
  ExpectVerifies(db);
  std::vector<QueryHit> hits;
  ASSERT_TRUE(db.QueryStored(1, 0, UINT32_MAX, QueryOptions(), &hits).ok());
  ASSERT_FALSE(hits.empty());
  EXPECT_EQ(hits[0].id, 1u);
}

// Signature records gone from an index that should have them: verify says
// so once, queries refuse it naming the rebuild, and a rebuild mends it.
TEST(Index, AnIndexWithoutSignaturesAsksForARebuild) {
  TempDir dir;
  const auto path = dir.path() / "db";
  MakeIndexedDatabase(path, 4);
  Tamper(path, [](store::WriteTxn& txn) { return txn.Clear(store::Table::kSignatures); });
  const std::vector<std::string> problems = VerifyProblems(path);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("rebuild the index"), std::string::npos) << problems[0];

  auto db = Open(path);
  QueryOptions q;
  std::vector<QueryHit> hits;
  const Status s = db->QueryStored(1, 0, UINT32_MAX, q, &hits);
  EXPECT_TRUE(s.IsCorruption()) << s.ToString();
  EXPECT_NE(s.message().find("motiondb index build"), std::string::npos) << s.message();
  ExpectARebuildMendsIt(*db);
}

// Summary blocks gone from an index that should have them: verify says so
// once, queries refuse it naming the rebuild, and a rebuild mends it.
TEST(Index, AnIndexWithoutSummariesAsksForARebuild) {
  TempDir dir;
  const auto path = dir.path() / "db";
  MakeIndexedDatabase(path, 4);
  Tamper(path, [](store::WriteTxn& txn) { return txn.Clear(store::Table::kSummaries); });
  const std::vector<std::string> problems = VerifyProblems(path);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("4 indexed sequences have no summary row"), std::string::npos) << problems[0];
  EXPECT_NE(problems[0].find("rebuild the index"), std::string::npos) << problems[0];

  auto db = Open(path);
  std::vector<QueryHit> hits;
  const Status s = db->QueryStored(1, 0, UINT32_MAX, QueryOptions(), &hits);
  EXPECT_TRUE(s.IsCorruption()) << s.ToString();
  EXPECT_NE(s.message().find("motiondb index build"), std::string::npos) << s.message();
  ExpectARebuildMendsIt(*db);
}

// A summary row that is not its signature's, or of another length than its
// capture, is named by verify.
TEST(Index, VerifyCatchesASummaryThatIsNotItsSignatures) {
  auto problems = ProblemsAfter([](store::WriteTxn& txn) {
    index::SummaryBlock block;
    MOTIONDB_RETURN_IF_ERROR(index::LoadSummaryBlock(txn, index::SummaryBlockOf(2), &block));
    for (index::SummaryRow& row : block.rows) {
      if (row.sequence_id == 2) row.summary.leaf_pyramid[5] += 0.5f;
      if (row.sequence_id == 3) row.source_frames += 1;
      MOTIONDB_RETURN_IF_ERROR(index::PutSummary(txn, row));
    }
    return Status::OK();
  });
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_NE(problems[0].find("summary of sequence 2: not that of its signature"), std::string::npos) << problems[0];
  EXPECT_NE(problems[1].find("summary of sequence 3: "), std::string::npos) << problems[1];
}

// An index of an older layout (one version number, params.h's
// kIndexLayoutVersion): verify says so once, queries refuse, rm still
// removes the capture, and a rebuild mends it.
TEST(Index, AnIndexOfAnOlderLayoutAsksForARebuild) {
  TempDir dir;
  const auto path = dir.path() / "db";
  MakeIndexedDatabase(path, 4);
  Tamper(path, [](store::WriteTxn& txn) {
    index::IndexMeta meta;
    bool exists = false;
    MOTIONDB_RETURN_IF_ERROR(index::LoadIndexMeta(txn, &meta, &exists));
    meta.params.layout_version = 1;
    return txn.Put(store::Table::kMeta, format::kIndexMetaKey, index::EncodeIndexMeta(meta));
  });
  const std::vector<std::string> problems = VerifyProblems(path);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("written in layout 1"), std::string::npos) << problems[0];
  EXPECT_NE(problems[0].find("rebuild the index"), std::string::npos) << problems[0];

  auto db = Open(path);
  QueryOptions q;
  std::vector<QueryHit> hits;
  const Status s = db->QueryStored(1, 0, UINT32_MAX, q, &hits);
  EXPECT_TRUE(s.IsNotSupported()) << s.ToString();
  EXPECT_NE(s.message().find("motiondb index build"), std::string::npos) << s.message();
  EXPECT_TRUE(db->Remove("4").ok());
  ExpectARebuildMendsIt(*db);
}

TEST(Index, AnIndexFromAnotherFeatureDefinitionAsksForARebuild) {
  // An index computed before the last change to the features: comparing its
  // patterns with features computed now would be stale, so queries and
  // indexing ingests refuse (changing nothing) until `index build`.
  TempDir dir;
  const auto path = dir.path() / "db";
  MakeIndexedDatabase(path, 4);
  Tamper(path, [](store::WriteTxn& txn) {
    index::IndexMeta meta;
    bool exists = false;
    MOTIONDB_RETURN_IF_ERROR(index::LoadIndexMeta(txn, &meta, &exists));
    meta.params.features_version = 1;
    return txn.Put(store::Table::kMeta, format::kIndexMetaKey, index::EncodeIndexMeta(meta));
  });
  const std::vector<std::string> problems = VerifyProblems(path);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("features of version 1"), std::string::npos) << problems[0];

  auto db = Open(path);
  QueryOptions q;
  std::vector<QueryHit> hits;
  Status s = db->QueryStored(1, 0, UINT32_MAX, q, &hits);
  EXPECT_TRUE(s.IsNotSupported()) << s.ToString();
  EXPECT_NE(s.message().find("motiondb index build"), std::string::npos) << s.message();
  const synth::SynthSequence extra = synth::Generate(4, Small());
  IngestOptions io;
  io.name = extra.name;
  IngestResult r;
  s = db->Ingest(extra.motion, io, &r);
  EXPECT_TRUE(s.IsNotSupported()) << s.ToString();
  std::vector<SequenceInfo> list;
  ASSERT_TRUE(db->List(&list).ok());
  EXPECT_EQ(list.size(), 4u);

  IndexBuildReport report;
  ASSERT_TRUE(db->BuildIndex({}, &report).ok());
  ExpectVerifies(*db);
  ASSERT_TRUE(db->Ingest(extra.motion, io, &r).ok());
  ASSERT_TRUE(db->QueryStored(1, 0, UINT32_MAX, q, &hits).ok());
  ASSERT_FALSE(hits.empty());
  EXPECT_EQ(hits[0].id, 1u);
}

TEST(Index, VerifyCatchesCoarseFeaturesOfAnotherLength) {
  const std::vector<std::string> problems = ProblemsAfter([](store::WriteTxn& txn) {
    return EditSequenceIndexes(txn, [](index::SequenceIndex* si) {
      if (si->sequence_id == 2) ++si->coarse.source_frames;
    });
  });
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("sequence 2: coarse features of"), std::string::npos) << problems[0];
}

TEST(Query, FindsItselfAndItsClassAndPartsFindTheirAction) {
  TempDir dir;
  auto db = Open(dir.path() / "db");
  synth::SynthOptions o = Small();
  o.count = 24;
  o.chain_fraction = 0;
  for (uint64_t i = 0; i < o.count; ++i) {
    synth::SynthSequence s = synth::Generate(i, o);
    IngestOptions io;
    io.name = s.name;
    io.tags = {{"content", s.label}};
    IngestResult r;
    ASSERT_TRUE(db->Ingest(s.motion, io, &r).ok());
  }
  IndexBuildReport report;
  ASSERT_TRUE(db->BuildIndex({}, &report).ok());
  std::vector<SequenceInfo> list;
  ASSERT_TRUE(db->List(&list).ok());

  // A stored sequence queried by itself is its own best hit, by the index's
  // ranking alone (KMP and soft alignment) and by the exact stage.
  QueryOptions q;
  q.exact = false;
  q.top_k = 3;
  std::vector<QueryHit> hits;
  QueryStats stats;
  ASSERT_TRUE(db->QueryStored(list[0].id, 0, UINT32_MAX, q, &hits, &stats).ok());
  ASSERT_FALSE(hits.empty());
  EXPECT_EQ(hits[0].id, list[0].id);
  EXPECT_TRUE(std::isnan(hits[0].distance));
  EXPECT_EQ(hits[0].score, hits[0].index_score);
  q = QueryOptions();
  q.top_k = 3;
  ASSERT_TRUE(db->QueryStored(list[1].id, 0, UINT32_MAX, q, &hits, &stats).ok());
  ASSERT_FALSE(hits.empty());
  EXPECT_EQ(hits[0].id, list[1].id);
  EXPECT_NEAR(hits[0].distance, 0.0f, 1e-4f);
  EXPECT_NEAR(hits[0].score, 1.0f, 1e-4f);

  EXPECT_TRUE(std::isnan(hits[0].index_score)) << "index scores not asked for";
  EXPECT_TRUE(std::isnan(hits[0].node_scores[static_cast<int>(Node::kBody)]));

  // A left-hand wave, matched on the left arm chain, ranks left waves above right waves.
  for (const auto& info : list) {
    if (info.tag("content") != "wave_left") continue;
    q.node = Node::kLeftArmChain;
    q.exclude_self = true;
    q.index_scores = true;
    q.top_k = 6;
    ASSERT_TRUE(db->QueryStored(info.id, 0, UINT32_MAX, q, &hits, &stats).ok());
    ASSERT_FALSE(hits.empty());
    SequenceInfo best;
    ASSERT_TRUE(db->Find(std::to_string(hits[0].id), &best).ok());
    EXPECT_EQ(best.tag("content"), "wave_left") << info.name << " -> " << best.name;
    EXPECT_LT(hits[0].begin, hits[0].end);
    EXPECT_FALSE(std::isnan(hits[0].node_scores[static_cast<int>(Node::kLeftArmChain)]));
    EXPECT_TRUE(std::isnan(hits[0].node_scores[static_cast<int>(Node::kRightArmChain)]));
    break;
  }

  // The best k are exactly the first k of the whole ranking: the bounds only
  // skip what cannot enter them. Sorted by distance, score = 1 / (1 + distance),
  // frames inside the hit, index scores of the nodes the fusion reads (asked
  // for by the top-5 query only: they do not change the hits).
  for (Node node : {Node::kBody, Node::kRightArmChain, Node::kLeftFoot}) {
    q = QueryOptions();
    q.node = node;
    q.exclude_self = true;
    q.top_k = list.size();
    std::vector<QueryHit> all;
    ASSERT_TRUE(db->QueryStored(list[2].id, 0, UINT32_MAX, q, &all, &stats).ok());
    ASSERT_EQ(all.size(), list.size() - 1);
    q.top_k = 5;
    q.index_scores = true;
    ASSERT_TRUE(db->QueryStored(list[2].id, 0, UINT32_MAX, q, &hits, &stats).ok());
    ASSERT_EQ(hits.size(), 5u);
    EXPECT_LT(stats.exact.considered, all.size()) << "the bounds skipped nothing";
    for (size_t i = 0; i < hits.size(); ++i) {
      EXPECT_EQ(hits[i].id, all[i].id) << NodeName(node) << " " << i;
      EXPECT_EQ(hits[i].distance, all[i].distance) << i;
      if (i > 0) {
        EXPECT_LE(hits[i - 1].distance, hits[i].distance);
      }
      EXPECT_FLOAT_EQ(hits[i].score, 1.0f / (1.0f + hits[i].distance));
      SequenceInfo info;
      ASSERT_TRUE(db->Find(std::to_string(hits[i].id), &info).ok());
      EXPECT_LT(hits[i].begin, hits[i].end);
      EXPECT_LE(hits[i].end, info.frame_count);
      EXPECT_FALSE(std::isnan(hits[i].node_scores[static_cast<int>(node)]));
      EXPECT_GE(hits[i].index_score, 0.0f);
    }
  }
}

// Tag filters apply before anything is scored: only matching sequences come
// back, as many as asked for when enough match.
TEST(Query, WhereFiltersTheCandidates) {
  TempDir dir;
  auto db = Open(dir.path() / "db");
  synth::SynthOptions o = Small();
  o.count = 12;
  o.chain_fraction = 0;
  for (uint64_t i = 0; i < o.count; ++i) {
    synth::SynthSequence s = synth::Generate(i, o);
    IngestOptions io;
    io.name = s.name;
    io.tags = {{"content", s.label}, {"half", i % 2 ? "odd" : "even"}};
    IngestResult r;
    ASSERT_TRUE(db->Ingest(s.motion, io, &r).ok());
  }
  IndexBuildReport report;
  ASSERT_TRUE(db->BuildIndex({}, &report).ok());
  QueryOptions q;
  q.where = {{"half", "odd"}};
  q.top_k = 4;
  std::vector<QueryHit> hits;
  QueryStats stats;
  ASSERT_TRUE(db->QueryStored(1, 0, UINT32_MAX, q, &hits, &stats).ok());
  ASSERT_EQ(hits.size(), 4u);
  for (const QueryHit& h : hits) EXPECT_EQ(h.id % 2, 0u) << h.id;  // ids from 1: odd indices have even ids
  EXPECT_EQ(stats.index.passed, 6u);
  EXPECT_EQ(stats.postings_read, 0u) << "under the cap, every admitted sequence passes without the postings";

  // Over the cap the postings choose which candidates pass, and the hits are
  // the exact best of those.
  q.max_candidates = 3;
  q.top_k = 2;
  q.trace = true;
  ASSERT_TRUE(db->QueryStored(1, 0, UINT32_MAX, q, &hits, &stats).ok());
  EXPECT_GT(stats.postings_read, 0u);
  ASSERT_EQ(stats.index_ids.size(), 3u);
  for (uint64_t id : stats.index_ids) EXPECT_EQ(id % 2, 0u) << id;
  ASSERT_EQ(hits.size(), 2u);
  for (const QueryHit& h : hits)
    EXPECT_NE(std::find(stats.index_ids.begin(), stats.index_ids.end(), h.id), stats.index_ids.end()) << h.id;

  q = QueryOptions();
  q.where = {{"half", "odd"}, {"half", "even"}};
  ASSERT_TRUE(db->QueryStored(1, 0, UINT32_MAX, q, &hits, &stats).ok());
  EXPECT_TRUE(hits.empty());
}

// A handle's queries see what was ingested and removed since its last query,
// exactly: the same hits and distances as a handle opened afterwards, also
// from two threads at once on a handle that has read nothing yet (its hot
// index reads shapes on first use).
TEST(Query, QueriesSeeIngestsAndRemovalsSinceTheLastQuery) {
  TempDir dir;
  const auto path = dir.path() / "db";
  QueryOptions q;
  q.top_k = 100;  // every indexed sequence is a hit
  auto ranking = [&](const Database& db) {
    std::vector<QueryHit> hits;
    const Status s = db.QueryStored(1, 0, UINT32_MAX, q, &hits);
    EXPECT_TRUE(s.ok()) << s.ToString();
    std::vector<std::pair<uint64_t, float>> out;
    for (const QueryHit& h : hits) out.push_back({h.id, h.distance});
    return out;
  };
  std::vector<std::pair<uint64_t, float>> seen;
  {
    auto db = Open(path);
    IngestRange(*db, 0, 6);
    IndexBuildReport report;
    ASSERT_TRUE(db->BuildIndex({}, &report).ok());
    EXPECT_EQ(ranking(*db).size(), 6u);
    IngestRange(*db, 6, 9);  // indexed on ingest
    EXPECT_EQ(ranking(*db).size(), 9u);
    ASSERT_TRUE(db->Remove("4").ok());
    IngestRange(*db, 9, 10);
    seen = ranking(*db);
    ASSERT_EQ(seen.size(), 9u);
    for (const auto& [id, distance] : seen) EXPECT_NE(id, 4u);
    EXPECT_NE(std::find_if(seen.begin(), seen.end(), [](const auto& h) { return h.first == 10; }), seen.end());
  }
  auto fresh = Open(path);
  std::vector<std::pair<uint64_t, float>> a, b;
  std::thread other([&] { a = ranking(*fresh); });
  b = ranking(*fresh);
  other.join();
  EXPECT_EQ(a, seen);
  EXPECT_EQ(b, seen);
}

// The best five hits of a default query by stored sequence `id`, (id, distance) each.
std::vector<std::pair<uint64_t, float>> TopFive(const Database& db, uint64_t id) {
  QueryOptions q;
  q.top_k = 5;
  std::vector<QueryHit> hits;
  const Status s = db.QueryStored(id, 0, UINT32_MAX, q, &hits);
  EXPECT_TRUE(s.ok()) << s.ToString();
  std::vector<std::pair<uint64_t, float>> out;
  for (const QueryHit& h : hits) out.push_back({h.id, h.distance});
  return out;
}

// From a handle's second query on, the shapes its queries have not read are
// read on a thread of the handle's own; queries racing it, and a handle
// closed while it runs, see exactly what a handle that never warms sees.
TEST(Query, ABackgroundWarmUpChangesNoHit) {
  TempDir dir;
  const auto path = dir.path() / "db";
  MakeIndexedDatabase(path, 24);
  std::vector<std::vector<std::pair<uint64_t, float>>> cold;  // each query a handle's first
  for (uint64_t id = 1; id <= 24; ++id) cold.push_back(TopFive(*Open(path), id));
  auto warm = Open(path);
  std::vector<std::pair<uint64_t, float>> racing;
  for (uint64_t id = 1; id <= 24; ++id) {
    if (id == 3) {
      std::thread other([&] { racing = TopFive(*warm, 24); });
      EXPECT_EQ(TopFive(*warm, id), cold[id - 1]) << id;
      other.join();
      EXPECT_EQ(racing, cold[23]);
      continue;
    }
    EXPECT_EQ(TopFive(*warm, id), cold[id - 1]) << id;
  }
  // Closed right after the query that starts the warm-up.
  for (int round = 0; round < 5; ++round) {
    auto db = Open(path);
    EXPECT_EQ(TopFive(*db, 1), cold[0]);
    EXPECT_EQ(TopFive(*db, 2), cold[1]);
  }
}

// Preload reads every summary and shape before the first query; the queries
// after it see what a handle that never read ahead sees, and it is NotFound
// without an index.
TEST(Query, APreloadChangesNoHit) {
  TempDir dir;
  const auto path = dir.path() / "db";
  MakeIndexedDatabase(path, 12);
  auto preloaded = Open(path);
  const Status s = preloaded->Preload();
  ASSERT_TRUE(s.ok()) << s.ToString();
  for (uint64_t id = 1; id <= 12; ++id) EXPECT_EQ(TopFive(*preloaded, id), TopFive(*Open(path), id)) << id;
  TempDir other;
  auto unindexed = Open(other.path() / "db");
  IngestRange(*unindexed, 0, 2);
  EXPECT_TRUE(unindexed->Preload().IsNotFound());
}

// A hit more than 4x the query's length is compared on a window as long as
// the query, but pays the tempo term of a hit 4x the query's length
// (query_engine.cc): being longer never makes a hit cheaper. Half a second of a
// 3-5 s capture finds every capture, its own too, at that cost or more.
TEST(Query, AHitComparedOnAWindowPaysTheTempoOfTheLongestComparedWhole) {
  TempDir dir;
  auto db = Open(dir.path() / "db");
  IngestRange(*db, 0, 6);
  IndexBuildReport report;
  ASSERT_TRUE(db->BuildIndex({}, &report).ok());
  std::vector<SequenceInfo> list;
  ASSERT_TRUE(db->List(&list).ok());
  ASSERT_EQ(list.size(), 6u);
  QueryOptions q;
  q.top_k = 6;
  q.exclude_self = false;
  std::vector<QueryHit> hits;
  QueryStats stats;
  const uint32_t source_frames = 15;  // 0.5 s at 30 fps
  ASSERT_NEAR(list[0].fps(), 30.0, 1e-6);
  ASSERT_TRUE(db->QueryStored(list[0].id, 0, source_frames, q, &hits, &stats).ok());
  ASSERT_FALSE(hits.empty());
  bool found_self = false;
  for (const QueryHit& h : hits) {
    SequenceInfo info;
    ASSERT_TRUE(db->Find(std::to_string(h.id), &info).ok());
    ASSERT_GT(info.frame_count, 4 * source_frames);
    EXPECT_GE(h.distance, query::kDistanceWeights.tempo * std::pow(std::log(4.0f), 2.0f) - 1e-6f) << info.name;
    found_self |= h.id == list[0].id;
  }
  EXPECT_TRUE(found_self);
}

// Found by fuzz/query_fuzz: a node byte past the last node indexed the
// query's node arrays out of bounds; it must be refused like any bad option.
TEST(Query, RefusesOutOfRangeOptions) {
  TempDir dir;
  auto db = Open(dir.path() / "db");
  IngestRange(*db, 0, 4);
  IndexBuildReport report;
  ASSERT_TRUE(db->BuildIndex({}, &report).ok());
  std::vector<SequenceInfo> list;
  ASSERT_TRUE(db->List(&list).ok());
  std::vector<QueryHit> hits;
  for (int node : {kNodeCount, 255}) {
    std::vector<SegmentInfo> segments;
    EXPECT_TRUE(db->Segments(list[0].id, static_cast<Node>(node), &segments).IsInvalidArgument()) << node;
    QueryOptions q;
    q.node = static_cast<Node>(node);
    EXPECT_TRUE(db->QueryStored(list[0].id, 0, UINT32_MAX, q, &hits).IsInvalidArgument()) << node;
    synth::SynthSequence s = synth::Generate(0, Small());
    EXPECT_TRUE(db->Query(s.motion, q, &hits).IsInvalidArgument()) << node;
  }
  QueryOptions q;
  q.alpha = std::nanf("");
  EXPECT_TRUE(db->QueryStored(list[0].id, 0, UINT32_MAX, q, &hits).IsInvalidArgument());
  q = QueryOptions();
  q.top_k = 0;
  EXPECT_TRUE(db->QueryStored(list[0].id, 0, UINT32_MAX, q, &hits).IsInvalidArgument());
  // The largest sizes are limits, not allocations.
  q = QueryOptions();
  q.top_k = q.max_candidates = SIZE_MAX;
  ASSERT_TRUE(db->QueryStored(list[0].id, 0, UINT32_MAX, q, &hits).ok());
  EXPECT_LE(hits.size(), list.size());
  // A frame range past the end of the example is an error, not 0 hits.
  q = QueryOptions();
  EXPECT_TRUE(db->QueryStored(list[0].id, 0, list[0].frame_count + 1, q, &hits).IsInvalidArgument());
  EXPECT_TRUE(db->QueryStored(list[0].id, list[0].frame_count, UINT32_MAX, q, &hits).IsInvalidArgument());
  EXPECT_TRUE(db->QueryStored(list[0].id, 0, list[0].frame_count, q, &hits).ok());
}

}  // namespace
}  // namespace motiondb
