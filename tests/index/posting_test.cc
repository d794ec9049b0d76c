// Chunked postings (FORMAT.md, PostingRecord): a posting grown one sequence at
// a time is laid out exactly as a rebuild writes it, reads back whole, shrinks
// chunk by chunk, and every broken chunk layout is refused on read.
#include <gtest/gtest.h>

#include <map>

#include "engine/index/index_records.h"
#include "engine/index/index_store.h"
#include "format/keys.h"
#include "testing/test_env.h"

namespace motiondb::index {
namespace {

using store::Table;
using testing::TempDir;

constexpr Node kNode = Node::kLeftHand;
constexpr uint32_t kPattern = 7;

std::unique_ptr<store::Env> OpenEnv(const TempDir& dir) {
  std::unique_ptr<store::Env> env;
  store::EnvOptions o;
  o.create_if_missing = true;
  EXPECT_TRUE(store::Env::Open(dir.path().string(), o, &env).ok());
  return env;
}

// Sequence s has 1 + s % 3 positions, so chunk boundaries fall inside
// sequences' runs of entries as well as between them.
std::map<uint64_t, std::vector<uint32_t>> Sequences(uint64_t count) {
  std::map<uint64_t, std::vector<uint32_t>> out;
  for (uint64_t s = 1; s <= count; ++s)
    for (uint32_t p = 0; p <= s % 3; ++p) out[s].push_back(3 * p + 1);
  return out;
}

std::vector<PostingEntry> Entries(const std::map<uint64_t, std::vector<uint32_t>>& seqs) {
  std::vector<PostingEntry> out;
  for (const auto& [s, positions] : seqs)
    for (uint32_t p : positions) out.push_back({s, p});
  return out;
}

// The pattern's chunks: key -> entries.
std::map<std::string, std::vector<PostingEntry>> Chunks(store::Env& env) {
  std::map<std::string, std::vector<PostingEntry>> out;
  std::unique_ptr<store::ReadTxn> txn;
  EXPECT_TRUE(env.BeginRead(&txn).ok());
  EXPECT_TRUE(txn->Scan(Table::kPostings, format::PatternKey(static_cast<uint8_t>(kNode), kPattern),
                        [&](std::string_view k, std::string_view v) {
                          Status s = DecodePosting(k, v, &out[std::string(k)]);
                          EXPECT_TRUE(s.ok()) << s.ToString();
                          return true;
                        })
                  .ok());
  return out;
}

std::vector<PostingEntry> Load(store::Env& env) {
  std::unique_ptr<store::ReadTxn> txn;
  EXPECT_TRUE(env.BeginRead(&txn).ok());
  std::vector<PostingEntry> out;
  Status s = LoadPosting(*txn, kNode, kPattern, &out);
  EXPECT_TRUE(s.ok()) << s.ToString();
  return out;
}

TEST(Posting, GrownOneSequenceAtATimeIsLaidOutAsARebuildWritesIt) {
  const auto seqs = Sequences(1000);
  TempDir grown_dir, built_dir;
  auto grown = OpenEnv(grown_dir), built = OpenEnv(built_dir);
  // One transaction (a transaction reads its own writes, so this is what a
  // thousand ingests do), to keep the test fast.
  ASSERT_TRUE(grown->Write([&](store::WriteTxn& txn) {
                     for (const auto& [s, positions] : seqs)
                       MOTIONDB_RETURN_IF_ERROR(AddToPosting(txn, kNode, kPattern, s, positions));
                     return Status::OK();
                   }).ok());
  ASSERT_TRUE(built->Write([&](store::WriteTxn& txn) { return WritePosting(txn, kNode, kPattern, Entries(seqs)); }).ok());

  EXPECT_EQ(Load(*grown), Entries(seqs));
  const auto chunks = Chunks(*grown);
  EXPECT_EQ(chunks, Chunks(*built));
  ASSERT_GT(chunks.size(), 2u);
  for (const auto& [key, entries] : chunks) {
    EXPECT_EQ(format::ParsePostingChunkKey(key)->first_sequence, entries.front().sequence_id);
    // Full, but over the limit by at most one sequence's entries.
    if (&entries != &chunks.rbegin()->second) {
      EXPECT_GE(entries.size(), kPostingChunkEntries);
    }
    EXPECT_LT(entries.size(), kPostingChunkEntries + 3);
  }
}

TEST(Posting, RemovingSequencesRewritesOnlyTheirChunk) {
  auto seqs = Sequences(600);
  TempDir dir;
  auto env = OpenEnv(dir);
  ASSERT_TRUE(env->Write([&](store::WriteTxn& txn) { return WritePosting(txn, kNode, kPattern, Entries(seqs)); }).ok());
  const auto before = Chunks(*env);
  ASSERT_GE(before.size(), 3u);
  auto second = std::next(before.begin());
  // The first sequence of the second chunk (the chunk is re-keyed), one in the
  // middle of the first chunk, and every sequence of the last chunk (deleted).
  std::vector<uint64_t> gone = {second->second.front().sequence_id, 17};
  for (const PostingEntry& e : before.rbegin()->second) gone.push_back(e.sequence_id);
  for (uint64_t s : gone) {
    ASSERT_TRUE(env->Write([&](store::WriteTxn& txn) { return RemoveFromPosting(txn, kNode, kPattern, s); }).ok());
    seqs.erase(s);
  }
  // Removing what is not there changes nothing.
  ASSERT_TRUE(env->Write([&](store::WriteTxn& txn) { return RemoveFromPosting(txn, kNode, kPattern, 17); }).ok());
  EXPECT_EQ(Load(*env), Entries(seqs));
  const auto after = Chunks(*env);
  EXPECT_EQ(after.size(), before.size() - 1);
  EXPECT_EQ(after.count(second->first), 0u);
  for (const auto& [key, entries] : after)
    EXPECT_EQ(format::ParsePostingChunkKey(key)->first_sequence, entries.front().sequence_id);
  // The chunks that lost nothing are untouched.
  for (auto it = std::next(second); it != std::prev(before.end()); ++it) EXPECT_EQ(after.at(it->first), it->second);

  // Then growing again appends after the remaining chunks.
  ASSERT_TRUE(env->Write([&](store::WriteTxn& txn) { return AddToPosting(txn, kNode, kPattern, 700, {2}); }).ok());
  seqs[700] = {2};
  EXPECT_EQ(Load(*env), Entries(seqs));
}

TEST(Posting, BrokenChunkLayoutsAreRefused) {
  const uint8_t n = static_cast<uint8_t>(kNode);
  const std::vector<PostingEntry> entries = {{5, 0}, {5, 2}, {9, 1}};
  // Under a key whose first sequence is not the chunk's.
  std::string key = format::PostingChunkKey(n, kPattern, 4);
  std::vector<PostingEntry> out;
  EXPECT_TRUE(DecodePosting(key, EncodePosting(n, kPattern, entries, key), &out).IsCorruption());
  // Empty.
  key = format::PostingChunkKey(n, kPattern, 5);
  EXPECT_TRUE(DecodePosting(key, EncodePosting(n, kPattern, {}, key), &out).IsCorruption());
  EXPECT_TRUE(DecodePosting(key, EncodePosting(n, kPattern, entries, key), &out).ok());
  EXPECT_EQ(out, entries);
  // A whole posting under its pattern key (layout 1): damage in an index of
  // this layout (the layout version refuses a layout-1 index before any
  // posting is read: params.h, CheckIndexLayout).
  key = format::PatternKey(n, kPattern);
  Status s = DecodePosting(key, EncodePosting(n, kPattern, entries, key), &out);
  EXPECT_TRUE(s.IsCorruption()) << s.ToString();

  // Two chunks whose ranges overlap.
  TempDir dir;
  auto env = OpenEnv(dir);
  ASSERT_TRUE(env->Write([&](store::WriteTxn& txn) {
                   for (uint64_t first : {5, 7}) {
                     const std::string k = format::PostingChunkKey(n, kPattern, first);
                     const std::vector<PostingEntry> chunk = {{first, 0}, {first + 3, 0}};
                     MOTIONDB_RETURN_IF_ERROR(txn.Put(Table::kPostings, k, EncodePosting(n, kPattern, chunk, k)));
                   }
                   return Status::OK();
                 }).ok());
  std::unique_ptr<store::ReadTxn> txn;
  ASSERT_TRUE(env->BeginRead(&txn).ok());
  s = LoadPosting(*txn, kNode, kPattern, &out);
  EXPECT_TRUE(s.IsCorruption()) << s.ToString();
  EXPECT_NE(s.message().find("overlaps"), std::string::npos) << s.message();
}

TEST(Posting, FloorFindsTheGreatestKeyAtOrBelowWithinThePrefix) {
  TempDir dir;
  auto env = OpenEnv(dir);
  ASSERT_TRUE(env->Write([](store::WriteTxn& txn) {
                   for (std::string k : {"a1", "b2", "b5", "c0"}) MOTIONDB_RETURN_IF_ERROR(txn.Put(Table::kNames, k, k));
                   return Status::OK();
                 }).ok());
  std::unique_ptr<store::ReadTxn> txn;
  ASSERT_TRUE(env->BeginRead(&txn).ok());
  std::string_view k, v;
  auto floor = [&](std::string_view prefix, std::string_view key) {
    Status s = txn->Floor(Table::kNames, prefix, key, &k, &v);
    return s.ok() ? std::string(k) : s.IsNotFound() ? std::string("none") : s.ToString();
  };
  EXPECT_EQ(floor("b", "b5"), "b5");  // exact
  EXPECT_EQ(floor("b", "b4"), "b2");  // between
  EXPECT_EQ(floor("b", "b9"), "b5");  // past the prefix's last, before the next prefix
  EXPECT_EQ(floor("b", "b1"), "none");  // below the prefix's first: "a1" is another prefix
  EXPECT_EQ(floor("c", "c9"), "c0");  // past the table's last key
  EXPECT_EQ(floor("d", "d0"), "none");
  EXPECT_EQ(v, "c0");
}

}  // namespace
}  // namespace motiondb::index
