// Retrieval quality on real captures: a slice of bandai dataset-2 (every take of
// three contents that only differ in one arm's action or in the path walked),
// indexed, then evaluated leave-one-out on the content labels with the default
// query (the exact stage's distance, engine/query/motion_distance.h), against
// the brute-force DTW baseline with root motion on the same database. The
// slice holds the two confusions that dominated before the aspects were
// normalised: raising a hand vs waving it, and a walk that turns vs other
// walking; the style of a take (elderly, tired, ...) must not outweigh what
// the take does.
//
// Measured when written (Release, deterministic: the index build and both
// rankings do not depend on threads or timing): mAP 0.958, P@10 0.970;
// baseline 0.783 / 0.765; the re-ranker the exact stage replaced 0.905, and
// before its normalisation 0.792. The bounds sit about halfway, so they catch
// a regression to the old behaviour, not noise.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>

#include "engine/eval/dtw_baseline.h"
#include "engine/eval/evaluate.h"
#include "motiondb/ingest.h"
#include "engine/io/import.h"
#include "motiondb/database.h"
#include "ingest_variants.h"
#include "testing/test_env.h"

namespace motiondb::eval {
namespace {

constexpr const char* kContents[] = {"raise-up-left-hand", "wave-left-hand", "walk-turn-left"};

bool InSlice(const std::string& file_name) {
  for (const char* c : kContents) {
    if (file_name.starts_with(std::string("dataset-2_") + c + "_")) return true;
  }
  return false;
}

// What one arm does in a dataset-2 content: "wave" or "raise" when the
// content waves or raises that hand (or both), "still" when the other hand
// acts, else the content itself (walk, walk-turn-*, run: the arm swings).
// tools/bandai_labels.sh makes the same labels for the CLI.
std::string ArmAction(const std::string& content, const std::string& side) {
  const std::string other = side == "left" ? "right" : "left";
  if (content == "wave-" + side + "-hand" || content == "wave-both-hands") return "wave";
  if (content == "raise-up-" + side + "-hand" || content == "raise-up-both-hands") return "raise";
  if (content.ends_with(other + "-hand")) return "still";
  return content.starts_with("walk") ? "walk" : content;
}

// `labels` with two more columns, left_arm and right_arm (ArmAction of each
// row's content), for part queries on the arm's own action.
ingest::LabelTable WithArmActions(const ingest::LabelTable& labels) {
  ingest::LabelTable out = labels;
  out.columns.push_back("left_arm");
  out.columns.push_back("right_arm");
  for (auto& [name, tags] : out.rows) {
    std::string content;
    for (const auto& [key, value] : tags)
      if (key == "content") content = value;
    tags.emplace_back("left_arm", ArmAction(content, "left"));
    tags.emplace_back("right_arm", ArmAction(content, "right"));
  }
  return out;
}

// mAP of part queries at each arm chain on that arm's own action.
struct ArmMaps {
  double left = 0, right = 0;
};
ArmMaps EvaluateArms(const Database& db, const ingest::LabelTable& labels, EvalOptions options) {
  ArmMaps maps;
  const ingest::LabelTable arms = WithArmActions(labels);
  for (const bool left : {true, false}) {
    options.column = left ? "left_arm" : "right_arm";
    options.query.node = left ? Node::kLeftArmChain : Node::kRightArmChain;
    EvalReport report;
    const Status s = Evaluate(db, arms, options, &report);
    EXPECT_TRUE(s.ok()) << s.ToString();
    (left ? maps.left : maps.right) = report.overall.map;
  }
  return maps;
}

// Ingests the dataset-2 takes that `keep` accepts (by file name) into a new
// database at `dir`, named as labels.tsv names them, and builds the index.
// Returns the number stored (0 and a test failure on any error).
int IngestAndIndex(const std::filesystem::path& dir, const std::function<bool(const std::string&)>& keep,
                   std::unique_ptr<Database>* db) {
  if (!Database::Open(dir / "db", {.create_if_missing = true}, db).ok()) return 0;
  int stored = 0;
  for (const auto& path : testing::FilesUnder(testing::DataDir() / "bandai" / "dataset-2", {".bvh"})) {
    if (!keep(path.filename().string())) continue;
    Motion m;
    Status s = io::ImportFile(path, {}, &m);
    IngestOptions o;
    o.name = "dataset-2/" + path.filename().string();
    IngestResult r;
    if (s.ok()) s = (*db)->Ingest(m, o, &r);
    EXPECT_TRUE(s.ok()) << path << ": " << s.ToString();
    if (!s.ok()) return 0;
    ++stored;
  }
  IndexBuildReport built;
  const Status s = (*db)->BuildIndex({}, &built);
  EXPECT_TRUE(s.ok()) << s.ToString();
  return s.ok() ? stored : 0;
}

TEST(BandaiRetrieval, DefaultQueryBeatsBruteForceDtwAcrossStyles) {
  MOTIONDB_REQUIRE_DATA();
  ingest::LabelTable labels;
  ASSERT_TRUE(ingest::ReadLabels(testing::DataDir() / "bandai" / "labels.tsv", &labels).ok());
  testing::TempDir dir;
  std::unique_ptr<Database> db;
  // 3 contents x 7 styles x 3 takes.
  ASSERT_EQ(IngestAndIndex(dir.path(), InSlice, &db), 63);

  EvalOptions options;
  EvalReport ours;
  const Status s = Evaluate(*db, labels, options, &ours);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EvalReport baseline;
  BaselineRun run;
  const Status b = EvaluateDtwBaseline(*db, labels, options, {.root_motion = true}, &baseline, &run);
  ASSERT_TRUE(b.ok()) << b.ToString();

  std::printf("slice of 63: mAP %.3f, P@10 %.3f; DTW baseline with root motion mAP %.3f, P@10 %.3f\n",
              ours.overall.map, ours.overall.p_at_10, baseline.overall.map, baseline.overall.p_at_10);
  ASSERT_EQ(ours.overall.queries, 63u);
  ASSERT_EQ(baseline.overall.queries, 63u);
  EXPECT_GE(ours.overall.map, 0.93);
  EXPECT_GE(ours.overall.map, baseline.overall.map + 0.12)
      << "default query " << ours.overall.map << " vs DTW baseline " << baseline.overall.map;
  EXPECT_GE(ours.overall.p_at_10, baseline.overall.p_at_10 + 0.06);
  for (const char* c : kContents) EXPECT_GE(ours.classes[c].map, 0.75) << c;
}

// The whole of dataset-2 (10 contents x 7 styles x 3 takes), indexed with the
// defaults: the figures the README reports, and the paper's precision of
// 87-93 % (its Table 2). Measured with the one distance of the exact stage:
// P@1 1.000, P@10 0.970, R-precision 0.907, mAP 0.951; cross-style P@10
// 0.988, mAP 0.968. With the re-ranker it replaced (DTW of the index's best
// 100 plus tempo, travel and movement-share terms): P@10 0.959, mAP 0.906,
// cross-style 0.971 / 0.925; before the uneven-turn term 0.941, cross-style
// 0.958. The bounds sit about halfway to each, so they catch a regression
// to either, not noise.
TEST(BandaiRetrieval, WholeDataset2AcrossStyles) {
  MOTIONDB_REQUIRE_DATA();
  ingest::LabelTable labels;
  ASSERT_TRUE(ingest::ReadLabels(testing::DataDir() / "bandai" / "labels.tsv", &labels).ok());
  testing::TempDir dir;
  std::unique_ptr<Database> db;
  ASSERT_EQ(IngestAndIndex(dir.path(), [](const std::string&) { return true; }, &db), 210);

  EvalOptions options;
  EvalReport all;
  ASSERT_TRUE(Evaluate(*db, labels, options, &all).ok());
  std::printf("dataset-2: mAP %.3f, P@10 %.3f\n", all.overall.map, all.overall.p_at_10);
  ASSERT_EQ(all.overall.queries, 210u);
  EXPECT_GE(all.overall.p_at_10, 0.955);
  EXPECT_GE(all.overall.map, 0.946);
  for (const auto& [content, m] : all.classes) EXPECT_GE(m.map, 0.75) << content;

  options.exclude_column = "style";
  EvalReport cross;
  ASSERT_TRUE(Evaluate(*db, labels, options, &cross).ok());
  std::printf("cross-style: mAP %.3f, P@10 %.3f\n", cross.overall.map, cross.overall.p_at_10);
  EXPECT_GE(cross.overall.p_at_10, 0.975);
  EXPECT_GE(cross.overall.map, 0.963);

  // Part queries on the arm's own action: left 0.953, right 0.950 when
  // written; with the body's moving and gait at the body's share of the
  // fusion (PartTravelWeight) 0.936 / 0.932, without the uneven-turn term
  // 0.931 / 0.926, with the index's fusion weight (2/3) and no amplitude
  // term 0.905 / 0.898, the arm's distance alone 0.803 / 0.786. The bounds
  // sit about halfway to the step before.
  const ArmMaps arms = EvaluateArms(*db, labels, {});
  std::printf("part queries: left arm mAP %.3f, right arm %.3f\n", arms.left, arms.right);
  EXPECT_GE(arms.left, 0.944);
  EXPECT_GE(arms.right, 0.941);

  // The index's own ranking (`--index-only`: pattern evidence both ways and
  // the pattern pyramids, fused over the tree), the ranking that candidates
  // would be cut from: mAP 0.597, P@10 0.630 when written; KMP and the soft
  // alignment one way, without the pyramids, gave 0.528 / 0.524. The bounds
  // sit about halfway.
  EvalOptions index_only;
  index_only.query.exact = false;
  EvalReport own;
  ASSERT_TRUE(Evaluate(*db, labels, index_only, &own).ok());
  std::printf("the index's own ranking: mAP %.3f, P@10 %.3f\n", own.overall.map, own.overall.p_at_10);
  EXPECT_GE(own.overall.map, 0.565);
  EXPECT_GE(own.overall.p_at_10, 0.58);
  // Its best 100 (of 209) held 0.998 of the default query's top 10 when
  // written.
  ASSERT_EQ(own.index_cuts.size(), std::size(kIndexCuts));
  EXPECT_EQ(own.index_cuts[0].candidates, 100u);
  EXPECT_GE(own.index_cuts[0].recall_top, 0.98);
}

// Every dataset-2 take as kPerTake variants (tools/synth/variants.h: tempo
// 0.8-1.25x, bone lengths, heading, position, noise, trims), the takes
// themselves left out, queried with a variant's own take hidden
// (`--exclude-column take`): each query has ~100 relevant captures, where a
// ranking that is good only near the top loses its mAP (the index's ranking
// the re-ranker could not reach past its best 100 gave 0.52 on the 2,730
// variants of 13 per take, and the default query gives 0.926 there).
// Measured when written (1,050 captures, every 5th queried, Release, 48 s of
// CPU): mAP 0.927, P@10 0.999 (before the uneven-turn term 0.905, 0.997);
// the mAP bounds sit about halfway between each old behaviour and it, so
// they catch a regression to either, not noise. The same queries at each
// arm chain, on the arm's own action, guard the part queries.
TEST(BandaiRetrieval, VariantsOfDataset2WithTheirOwnTakeHidden) {
  MOTIONDB_REQUIRE_DATA();
  constexpr uint32_t kPerTake = 5;
  ingest::LabelTable source_labels;
  ASSERT_TRUE(ingest::ReadLabels(testing::DataDir() / "bandai" / "labels.tsv", &source_labels).ok());
  testing::TempDir dir;
  std::unique_ptr<Database> db;
  ASSERT_TRUE(Database::Open(dir.path() / "db", {.create_if_missing = true}, &db).ok());
  ingest::LabelTable labels;
  labels.columns = {"file", "content", "style", "take"};
  for (const auto& path : testing::FilesUnder(testing::DataDir() / "bandai" / "dataset-2", {".bvh"})) {
    const std::string take = "dataset-2/" + path.filename().string();
    const Tags* tags = source_labels.find(take);
    ASSERT_NE(tags, nullptr) << take;
    Motion source;
    ASSERT_TRUE(io::ImportFile(path, {}, &source).ok()) << path;
    ASSERT_NO_FATAL_FAILURE(IngestVariants(*db, source, take, *tags, kPerTake, &labels));
  }
  IndexBuildReport built;
  ASSERT_TRUE(db->BuildIndex({}, &built).ok());

  EvalOptions options;
  options.exclude_column = "take";
  options.every = 5;
  EvalReport report;
  ASSERT_TRUE(Evaluate(*db, labels, options, &report).ok());
  std::printf("%u variants per take of dataset-2, own take hidden: mAP %.3f, P@10 %.3f over %zu queries\n",
              kPerTake, report.overall.map, report.overall.p_at_10, report.overall.queries);
  ASSERT_EQ(report.overall.queries, 210u * kPerTake / 5);
  EXPECT_GE(report.overall.p_at_10, 0.98);
  EXPECT_GE(report.overall.map, 0.75);
  EXPECT_GE(report.overall.map, 0.916);
  for (const auto& [content, m] : report.classes) EXPECT_GE(m.map, 0.6) << content;

  // Part queries on the arm's own action, the same queries: left 0.918,
  // right 0.915 when written, 0.901 / 0.898 with the body's moving and gait
  // at the body's share of the fusion, 0.889 / 0.885 before the uneven-turn
  // term (on 2,730 variants with every 10th queried the distance before its
  // part fusion of 1/2 and amplitude term gave 0.863 / 0.854, then 0.889 /
  // 0.882, 0.901 / 0.895, and now 0.916 / 0.911); the bounds sit about
  // halfway.
  const ArmMaps arms = EvaluateArms(*db, labels, options);
  std::printf("part queries, own take hidden: left arm mAP %.3f, right arm %.3f\n", arms.left, arms.right);
  EXPECT_GE(arms.left, 0.909);
  EXPECT_GE(arms.right, 0.906);
}

}  // namespace
}  // namespace motiondb::eval
