#include "tests/index/indexed_db.h"

#include <gtest/gtest.h>

namespace motiondb::testing {

synth::SynthOptions Small() {
  synth::SynthOptions o;
  o.count = 12;
  o.seed = 5;
  o.min_seconds = 3;
  o.max_seconds = 5;
  return o;
}

std::unique_ptr<Database> Open(const std::filesystem::path& path) {
  OpenOptions o;
  o.create_if_missing = true;
  std::unique_ptr<Database> db;
  EXPECT_TRUE(Database::Open(path, o, &db).ok());
  return db;
}

void IngestRange(Database& db, uint64_t first, uint64_t last) {
  for (uint64_t i = first; i < last; ++i) {
    synth::SynthSequence s = synth::Generate(i, Small());
    IngestOptions o;
    o.name = s.name;
    o.tags = {{"content", s.label}};
    IngestResult r;
    Status st = db.Ingest(s.motion, o, &r);
    ASSERT_TRUE(st.ok()) << st.ToString();
  }
}

void ExpectVerifies(const Database& db) {
  VerifyReport report;
  ASSERT_TRUE(db.Verify(&report).ok());
  EXPECT_TRUE(report.ok()) << report.problems.front();
}

void MakeIndexedDatabase(const std::filesystem::path& path, uint64_t count) {
  auto db = Open(path);
  IngestRange(*db, 0, count);
  IndexBuildReport report;
  ASSERT_TRUE(db->BuildIndex({}, &report).ok());
  ExpectVerifies(*db);
}

void Tamper(const std::filesystem::path& path, const std::function<Status(store::WriteTxn&)>& edit) {
  std::unique_ptr<store::Env> env;
  ASSERT_TRUE(store::Env::Open(path.string(), {}, &env).ok());
  Status s = env->Write(edit);
  ASSERT_TRUE(s.ok()) << s.ToString();
}

std::vector<std::string> VerifyProblems(const std::filesystem::path& path) {
  std::unique_ptr<Database> db;
  OpenOptions ro;
  ro.read_only = true;
  EXPECT_TRUE(Database::Open(path, ro, &db).ok());
  VerifyReport report;
  EXPECT_TRUE(db->Verify(&report).ok());
  return report.problems;
}

}  // namespace motiondb::testing
