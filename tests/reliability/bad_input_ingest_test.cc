// "Nothing half-written, ever": a database holding a few synthetic captures is
// offered every malformed file of the io corpus (tests/io/malformed/) through
// `motiondb ingest`. Each file io::ImportFile refuses must make the CLI exit
// with status 1 and one line on stderr naming the file, and must leave
// data.mdb byte for byte as it was (compared by content hash). At the end the
// database still verifies clean and lists exactly the captures ingested first.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "engine/io/import.h"
#include "format/checksum.h"
#include "motiondb/database.h"
#include "testing/test_env.h"
#include "tools/cli_runner.h"
#include "tools/synth/synth.h"

namespace motiondb::reliability {
namespace {

namespace fs = std::filesystem;
using testing::RunMotiondb;

uint64_t FileHash(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  format::Hasher h;
  h.Update(s.str());
  return h.Digest();
}

// Three short synthetic captures (different classes), ingested through the API.
constexpr int kCaptures = 3;

void MakeDatabase(const fs::path& db_path) {
  OpenOptions open;
  open.create_if_missing = true;
  std::unique_ptr<Database> db;
  ASSERT_TRUE(Database::Open(db_path, open, &db).ok());
  synth::SynthOptions options;
  options.min_seconds = options.max_seconds = 2;
  for (int i = 0; i < kCaptures; ++i) {
    synth::SynthSequence seq = synth::Generate(static_cast<uint64_t>(i), options);
    IngestOptions ingest;
    ingest.name = seq.name + ".bvh";
    ingest.tags = {{"content", seq.label}};
    IngestResult r;
    Status s = db->Ingest(seq.motion, ingest, &r);
    ASSERT_TRUE(s.ok()) << s.ToString();
  }
}

std::vector<fs::path> MalformedFiles() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(testing::SourceDir() / "tests/io/malformed"))
    if (e.path().filename() != "EXPECTED.tsv") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(BadInputIngest, RefusedFilesLeaveTheDatabaseByteForByteUnchanged) {
  testing::TempDir dir;
  const fs::path db_path = dir.path() / "db";
  MakeDatabase(db_path);
  if (HasFatalFailure()) return;
  const uint64_t before = FileHash(db_path / "data.mdb");

  size_t refused = 0;
  for (const fs::path& file : MalformedFiles()) {
    Motion m;
    if (io::ImportFile(file, io::ImportOptions(), &m).ok()) continue;  // good.asf's captures
    SCOPED_TRACE(file.filename().string());
    ++refused;
    testing::CliResult r = RunMotiondb({"ingest", db_path.string(), file.string()});
    // All of what the CLI said, for a failure to be read from the log alone.
    const std::string said = "exit " + std::to_string(r.exit_code) + ", stdout: " + r.out + ", stderr: " + r.err;
    EXPECT_EQ(r.exit_code, 1) << said;
    EXPECT_NE(r.err.find(file.filename().string()), std::string::npos) << said;
    ASSERT_FALSE(r.err.empty()) << said;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "not one line: " << r.err;
    EXPECT_EQ(FileHash(db_path / "data.mdb"), before);
  }
  EXPECT_GE(refused, 30u);  // the corpus has ~57 bad files; all but none should reach here

  std::unique_ptr<Database> db;
  ASSERT_TRUE(Database::Open(db_path, OpenOptions(), &db).ok());
  VerifyReport report;
  ASSERT_TRUE(db->Verify(&report).ok());
  EXPECT_TRUE(report.ok()) << (report.problems.empty() ? "" : report.problems[0]);
  std::vector<SequenceInfo> list;
  ASSERT_TRUE(db->List(&list).ok());
  EXPECT_EQ(list.size(), static_cast<size_t>(kCaptures));
}

}  // namespace
}  // namespace motiondb::reliability
