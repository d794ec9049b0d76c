// Retrieval on captures of another studio than the one the distance was
// measured on: CMU's ../shared/data/cmu (7 takes in three rigs and two frame
// rates: ASF conversions at 30 fps, MotionBuilder and 3ds Max exports at 120
// fps; classes walk, jump and one dance), each take as kPerTake variants
// (tools/synth/variants.h), queried with the variant's own take hidden, the
// default query against the brute-force DTW baseline on the same database;
// and the 7 real takes by themselves.
//
// What these numbers can show, and what not. With the own take hidden, a
// query's relevant items are the variants of the other takes of its class
// (2 x kPerTake: the dance take has no other and is a distractor only), and
// every variant of a take ranks the other takes alike, so the measures are in
// effect those of 6 take-level decisions, each repeated kPerTake times: they
// guard against a regression on another studio's rigs and rates, not a
// precision of a hundredth (docs/experiments.md, "Captures of another
// studio").
//
// Measured when written (Release, deterministic: variants, index build and
// both rankings do not depend on threads or timing), 30 variants per take:
// mAP 0.703 (jump 0.684, walk 0.723; before the uneven-turn term 0.704,
// 0.683, 0.725), P@1 0.667; DTW baseline 0.495, with root motion 0.535. 50
// per take give 0.704, as before the uneven-turn term. The 7
// real takes: mAP 0.763; DTW 0.581, with root motion 0.636. The bounds sit
// below these by about a take's worth of AP (a take's queries are a sixth of
// the mean), so one take falling to its nearest wrong class fails the test.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "engine/eval/dtw_baseline.h"
#include "engine/eval/evaluate.h"
#include "engine/io/import.h"
#include "motiondb/database.h"
#include "motiondb/ingest.h"
#include "ingest_variants.h"
#include "testing/test_env.h"

namespace motiondb::eval {
namespace {

constexpr uint32_t kPerTake = 30;
constexpr size_t kTakes = 7;
constexpr size_t kQueriedTakes = 6;  // the takes of classes with two or more (walk 3, jump 3)

// The CMU folder, or empty (the test then skips; under CI=true it fails).
std::filesystem::path CmuDir() {
  if (testing::DataDir().empty()) return {};
  std::filesystem::path dir = testing::DataDir() / "cmu";
  return std::filesystem::is_directory(dir) ? dir : std::filesystem::path();
}

#define REQUIRE_CMU_DATA()                                                        \
  do {                                                                            \
    MOTIONDB_REQUIRE_DATA();                                                      \
    if (CmuDir().empty()) {                                                       \
      if (testing::InCi()) FAIL() << "../shared/data/cmu is missing (CI=true)";   \
      GTEST_SKIP() << "../shared/data/cmu is missing";                            \
    }                                                                             \
  } while (0)

struct Runs {
  EvalReport ours, dtw, dtw_root;
};

// The default query and both baselines, leave-one-out on `class`, hiding
// items of the query's own `take` when `exclude_take`.
void EvaluateAll(const Database& db, const ingest::LabelTable& labels, bool exclude_take, Runs* out) {
  EvalOptions options;
  options.column = "class";
  if (exclude_take) options.exclude_column = "take";
  Status s = Evaluate(db, labels, options, &out->ours);
  ASSERT_TRUE(s.ok()) << s.ToString();
  BaselineRun run;
  s = EvaluateDtwBaseline(db, labels, options, {}, &out->dtw, &run);
  ASSERT_TRUE(s.ok()) << s.ToString();
  s = EvaluateDtwBaseline(db, labels, options, {.root_motion = true}, &out->dtw_root, &run);
  ASSERT_TRUE(s.ok()) << s.ToString();
}

void Print(const char* what, const Runs& r) {
  std::printf("%s: mAP %.3f (jump %.3f, walk %.3f), P@1 %.3f over %zu queries; DTW %.3f, with root motion %.3f\n",
              what, r.ours.overall.map, r.ours.classes.at("jump").map, r.ours.classes.at("walk").map,
              r.ours.overall.p_at_1, r.ours.overall.queries, r.dtw.overall.map, r.dtw_root.overall.map);
}

TEST(CmuRetrieval, VariantsOfAnotherStudioWithTheirOwnTakeHidden) {
  REQUIRE_CMU_DATA();
  ingest::LabelTable source_labels;
  ASSERT_TRUE(ingest::ReadLabels(CmuDir() / "labels.tsv", &source_labels).ok());
  testing::TempDir dir;
  std::unique_ptr<Database> db;
  ASSERT_TRUE(Database::Open(dir.path() / "db", {.create_if_missing = true}, &db).ok());
  ingest::LabelTable labels;
  labels.columns = source_labels.columns;
  labels.columns.push_back("take");
  size_t takes = 0;
  for (const auto& path : testing::FilesUnder(CmuDir(), {".bvh"})) {
    const std::string take = std::filesystem::relative(path, CmuDir()).generic_string();
    const Tags* tags = source_labels.find(take);
    ASSERT_NE(tags, nullptr) << take;
    Motion source;
    ASSERT_TRUE(io::ImportFile(path, {}, &source).ok()) << path;
    ++takes;
    ASSERT_NO_FATAL_FAILURE(IngestVariants(*db, source, take, *tags, kPerTake, &labels));
  }
  ASSERT_EQ(takes, kTakes);
  IndexBuildReport built;
  ASSERT_TRUE(db->BuildIndex({}, &built).ok());

  Runs runs;
  ASSERT_NO_FATAL_FAILURE(EvaluateAll(*db, labels, /*exclude_take=*/true, &runs));
  Print("CMU variants, own take hidden", runs);
  // The dance take's variants have no relevant item once their take is
  // hidden: they are no query, only candidates.
  ASSERT_EQ(runs.ours.overall.queries, kQueriedTakes * kPerTake);
  ASSERT_EQ(runs.dtw_root.overall.queries, kQueriedTakes * kPerTake);
  EXPECT_GE(runs.ours.overall.map, 0.65);
  EXPECT_GE(runs.ours.overall.p_at_1, 0.6);
  EXPECT_GE(runs.ours.classes["jump"].map, 0.6);
  EXPECT_GE(runs.ours.classes["walk"].map, 0.6);
  EXPECT_GE(runs.ours.overall.map, runs.dtw.overall.map + 0.1);
  EXPECT_GE(runs.ours.overall.map, runs.dtw_root.overall.map + 0.1)
      << "default query " << runs.ours.overall.map << " vs DTW with root motion " << runs.dtw_root.overall.map;
}

TEST(CmuRetrieval, RealTakesOfThreeRigs) {
  REQUIRE_CMU_DATA();
  ingest::LabelTable labels;
  ASSERT_TRUE(ingest::ReadLabels(CmuDir() / "labels.tsv", &labels).ok());
  testing::TempDir dir;
  std::unique_ptr<Database> db;
  ASSERT_TRUE(Database::Open(dir.path() / "db", {.create_if_missing = true}, &db).ok());
  for (const auto& path : testing::FilesUnder(CmuDir(), {".bvh"})) {
    Motion m;
    Status s = io::ImportFile(path, {}, &m);
    IngestOptions o;
    o.name = std::filesystem::relative(path, CmuDir()).generic_string();
    IngestResult r;
    if (s.ok()) s = db->Ingest(m, o, &r);
    ASSERT_TRUE(s.ok()) << path << ": " << s.ToString();
  }
  IndexBuildReport built;
  ASSERT_TRUE(db->BuildIndex({}, &built).ok());
  ASSERT_EQ(built.sequences, kTakes);

  Runs runs;
  ASSERT_NO_FATAL_FAILURE(EvaluateAll(*db, labels, /*exclude_take=*/false, &runs));
  Print("CMU real takes", runs);
  ASSERT_EQ(runs.ours.overall.queries, kQueriedTakes);
  EXPECT_GE(runs.ours.overall.map, 0.7);
  EXPECT_GE(runs.ours.overall.map, runs.dtw_root.overall.map + 0.05);
  EXPECT_GE(runs.ours.overall.map, runs.dtw.overall.map + 0.05);
}

}  // namespace
}  // namespace motiondb::eval
