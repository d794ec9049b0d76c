// The evaluation's metric path (EvaluateRanker), which motiondb's own retrieval
// and the DTW baseline share: known rankings give known P@1, P@10, recall@10,
// R-precision and AP; unlabelled and excluded items are ignored; ranker errors
// are returned.
#include "engine/eval/evaluate.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "testing/test_env.h"
#include "tools/synth/synth.h"

namespace motiondb::eval {
namespace {

IngestOptions Named(const std::string& name) {
  IngestOptions o;
  o.name = name;
  return o;
}

// 12 stored sequences in 4 classes of 3 ("a".."d" by index % 4), with a
// "group" column that is unique per sequence except for pairs, and one
// sequence left unlabelled.
class EvaluateRankerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(Database::Open(dir_.path() / "db", {.create_if_missing = true}, &db_).ok());
    synth::SynthOptions so;
    so.count = 13;
    so.min_seconds = so.max_seconds = 0.5;  // only the stored ids matter here
    so.chain_fraction = 0;
    labels_.columns = {"file", "content", "group"};
    for (uint64_t i = 0; i < so.count; ++i) {
      synth::SynthSequence s = synth::Generate(i, so);
      IngestResult r;
      ASSERT_TRUE(db_->Ingest(s.motion, Named(s.name), &r).ok());
      if (i == 12) continue;  // unlabelled
      label_[r.id] = std::string(1, static_cast<char>('a' + i % 4));
      labels_.rows[s.name] = {{"content", label_[r.id]}, {"group", std::to_string(i / 2)}};
      ids_.push_back(r.id);
    }
    std::vector<SequenceInfo> list;
    ASSERT_TRUE(db_->List(&list).ok());
    for (const SequenceInfo& info : list) all_.push_back(info.id);
  }

  // Every stored id (the query and the unlabelled one included), relevant
  // ones first or last.
  Ranker Ordered(bool relevant_first) {
    return [this, relevant_first](uint64_t q, std::vector<uint64_t>* ranked, double* seconds) {
      *ranked = all_;
      std::stable_partition(ranked->begin(), ranked->end(), [&](uint64_t id) {
        const bool relevant = label_.count(id) && label_[id] == label_[q];
        return relevant == relevant_first;
      });
      *seconds = 0.001 * static_cast<double>(q);
      return Status::OK();
    };
  }

  testing::TempDir dir_;
  std::unique_ptr<Database> db_;
  ingest::LabelTable labels_;
  std::map<uint64_t, std::string> label_;
  std::vector<uint64_t> ids_, all_;
};

TEST_F(EvaluateRankerTest, PerfectRanking) {
  EvalReport r;
  ASSERT_TRUE(EvaluateRanker(*db_, labels_, {}, Ordered(true), &r).ok());
  EXPECT_EQ(r.unlabelled, 1u);
  EXPECT_EQ(r.overall.queries, 12u);
  EXPECT_EQ(r.classes.size(), 4u);
  EXPECT_DOUBLE_EQ(r.overall.p_at_1, 1.0);
  EXPECT_DOUBLE_EQ(r.overall.p_at_10, 0.2);  // 2 relevant items per query
  EXPECT_DOUBLE_EQ(r.overall.recall_at_10, 1.0);
  EXPECT_DOUBLE_EQ(r.overall.r_precision, 1.0);
  EXPECT_DOUBLE_EQ(r.overall.map, 1.0);
  EXPECT_GT(r.latency_p99_ms, 0.0);
  for (double p : r.interpolated_precision) EXPECT_DOUBLE_EQ(p, 1.0);
}

TEST_F(EvaluateRankerTest, WorstRanking) {
  EvalReport r;
  ASSERT_TRUE(EvaluateRanker(*db_, labels_, {}, Ordered(false), &r).ok());
  // Of the 11 labelled others the 2 relevant ones come 10th and 11th (the
  // query and the unlabelled item do not count as ranks).
  EXPECT_DOUBLE_EQ(r.overall.p_at_1, 0.0);
  EXPECT_DOUBLE_EQ(r.overall.p_at_10, 0.1);
  EXPECT_DOUBLE_EQ(r.overall.recall_at_10, 0.5);
  EXPECT_DOUBLE_EQ(r.overall.r_precision, 0.0);
  EXPECT_NEAR(r.overall.map, (1.0 / 10 + 2.0 / 11) / 2, 1e-12);
  // Recall 0.5 at rank 10 (precision 0.1), 1 at rank 11 (2/11): the best
  // precision at or beyond each recall.
  for (int i = 0; i < kRecallPoints; ++i) EXPECT_NEAR(r.interpolated_precision[i], 2.0 / 11, 1e-12) << i;
}

TEST_F(EvaluateRankerTest, ExcludedGroupAndMissingItems) {
  EvalOptions o;
  o.exclude_column = "group";  // sequences 2k and 2k+1 share a group
  // A ranking of nothing: every relevant item counts as ranked last.
  auto empty = [](uint64_t, std::vector<uint64_t>*, double*) { return Status::OK(); };
  EvalReport r;
  ASSERT_TRUE(EvaluateRanker(*db_, labels_, o, empty, &r).ok());
  EXPECT_EQ(r.overall.queries, 12u);
  EXPECT_DOUBLE_EQ(r.overall.map, 0.0);
  for (double p : r.interpolated_precision) EXPECT_DOUBLE_EQ(p, 0.0);
  // Relevant items of another group only: perfect again.
  ASSERT_TRUE(EvaluateRanker(*db_, labels_, o, Ordered(true), &r).ok());
  EXPECT_DOUBLE_EQ(r.overall.map, 1.0);
}

TEST_F(EvaluateRankerTest, EveryKthLabelledSequenceIsAQuery) {
  EvalOptions o;
  o.every = 5;  // labelled sequences 0, 5 and 10 of the 12
  EvalReport r;
  ASSERT_TRUE(EvaluateRanker(*db_, labels_, o, Ordered(true), &r).ok());
  EXPECT_EQ(r.overall.queries, 3u);
  EXPECT_DOUBLE_EQ(r.overall.map, 1.0);  // every labelled item still counts as relevant
  o.every = 0;
  EXPECT_TRUE(EvaluateRanker(*db_, labels_, o, Ordered(true), &r).IsInvalidArgument());
}

TEST_F(EvaluateRankerTest, RankerErrorsAreReturned) {
  auto failing = [](uint64_t, std::vector<uint64_t>*, double*) { return Status::IOError("disk gone"); };
  EvalReport r;
  const Status s = EvaluateRanker(*db_, labels_, {}, failing, &r);
  EXPECT_TRUE(s.IsIOError());
}

// The index's own ranking is cut at kIndexCuts against the default query's
// hits: with 11 candidates a query, every cut holds all of them, so it keeps
// every hit and every relevant item; the exact ranking reports no cuts.
TEST_F(EvaluateRankerTest, TheIndexRankingReportsWhatItsCutsKeep) {
  IndexBuildReport built;
  ASSERT_TRUE(db_->BuildIndex({}, &built).ok());
  EvalOptions o;
  o.query.exact = false;
  EvalReport r;
  ASSERT_TRUE(Evaluate(*db_, labels_, o, &r).ok());
  ASSERT_EQ(r.index_cuts.size(), std::size(kIndexCuts));
  for (size_t i = 0; i < r.index_cuts.size(); ++i) {
    EXPECT_EQ(r.index_cuts[i].candidates, kIndexCuts[i]);
    EXPECT_DOUBLE_EQ(r.index_cuts[i].recall_top, 1.0);
    EXPECT_DOUBLE_EQ(r.index_cuts[i].recall_relevant, 1.0);
  }
  o.query.exact = true;
  ASSERT_TRUE(Evaluate(*db_, labels_, o, &r).ok());
  EXPECT_TRUE(r.index_cuts.empty());
}

}  // namespace
}  // namespace motiondb::eval
