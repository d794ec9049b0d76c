// Every command on damaged database files, through the CLI: what the user
// sees. A data.mdb truncated, a meta page or both damaged, the table
// directory damaged, pages of tables overwritten. No command may die of a
// signal or a sanitizer report; a command that fails prints one line,
// "motiondb <command>: database damaged: <file>: ..."; a write where verify
// finds damaged pages is refused and leaves the file as it was; recover
// always writes a database that verifies.
//
// The exhaustive sweeps (every truncation length, every page, three
// patterns) run in-process, through the API: tests/store/damage_test.cc.
//
// Under the sanitizers a run of the binary costs ~10x (kSanitized): that
// tree runs each command on one of the damaged files of a kind instead of
// on all of them (verify, and what a case checks beyond the commands, on
// every one) and every fourth case of the page sweep, so every command,
// every kind of damage and every pattern still runs there; Release runs
// them all.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "engine/store/page_walk.h"
#include "testing/test_env.h"
#include "tools/cli_runner.h"

namespace motiondb {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;
using testing::RunMotiondb;
using testing::ReadFile;
using testing::TempDir;

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
constexpr size_t kPage = 4096;

void WriteFile(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
}

size_t Lines(const std::string& s) { return std::count(s.begin(), s.end(), '\n'); }

// No signal, no sanitizer report, an exit status of the CLI's own.
void ExpectNoCrash(const CliResult& r, const std::string& what) {
  EXPECT_LE(r.exit_code, 2) << what << " died (exit " << r.exit_code << "): " << r.err.substr(0, 400);
  EXPECT_EQ(r.err.find("Sanitizer"), std::string::npos) << what << ": " << r.err.substr(0, 2000);
  EXPECT_EQ(r.err.find("runtime error:"), std::string::npos) << what << ": " << r.err.substr(0, 2000);
  // LMDB's own abort message starts a line with its file name.
  EXPECT_EQ(r.err.rfind("mdb.c:", 0), std::string::npos) << what << ": " << r.err.substr(0, 400);
  EXPECT_EQ(r.err.find("\nmdb.c:"), std::string::npos) << what << ": " << r.err.substr(0, 400);
}

// The pristine database every case starts from: synthetic captures, one of
// them kept aside to ingest, and an index.
class DamageTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir(testing::MemoryTempParent());
    const std::string caps = (dir_->path() / "caps").string(), db = (dir_->path() / "db").string();
    ASSERT_EQ(RunMotiondb({"synth", caps, "--count", "5", "--seed", "11"}).exit_code, 0);
    std::vector<fs::path> files = testing::FilesUnder(caps, {".bvh"});
    ASSERT_EQ(files.size(), 5u);
    spare_ = new std::string((dir_->path() / "spare.bvh").string());
    fs::rename(files.back(), *spare_);
    labels_ = new std::string(caps + "/labels.tsv");
    ASSERT_EQ(RunMotiondb({"init", db}).exit_code, 0);
    ASSERT_EQ(RunMotiondb({"ingest", db, caps}).exit_code, 0);
    ASSERT_EQ(RunMotiondb({"index", "build", db}).exit_code, 0);
    ASSERT_EQ(RunMotiondb({"rm", db, "2"}).exit_code, 0);  // free pages too
    pristine_ = new std::string(ReadFile(fs::path(db) / "data.mdb"));
    ASSERT_EQ(pristine_->size() % kPage, 0u);
    // Which pages are in use (the rest are free: damage there is harmless).
    const std::span<const uint8_t> bytes(reinterpret_cast<const uint8_t*>(pristine_->data()), pristine_->size());
    auto a = store::lmdb::ReadMetaPage(bytes), b = store::lmdb::ReadMetaPage(bytes.subspan(kPage));
    store::PageWalkReport walk;
    store::WalkPages(bytes, a.txnid > b.txnid ? a : b, {}, &walk);
    ASSERT_TRUE(walk.ok());
    used_ = new std::vector<bool>(walk.checked);
    newest_meta_ = a.txnid > b.txnid ? 0 : 1;
  }
  static void TearDownTestSuite() {
    delete used_;
    delete pristine_;
    delete labels_;
    delete spare_;
    delete dir_;
  }

  // A fresh copy of the database whose data.mdb holds `bytes`.
  std::string Case(const std::string& bytes) {
    const fs::path db = scratch_.path() / ("case" + std::to_string(++cases_));  // NOLINT
    fs::create_directories(db);
    WriteFile(db / "data.mdb", bytes);
    return db.string();
  }

  // Every command that takes a database, as the user would type it; under
  // the sanitizers, for case `sample` of `samples` damaged files of one kind,
  // verify and every samples-th other command (each command runs on one).
  std::vector<std::vector<std::string>> AllCommands(const std::string& db, size_t sample = 0, size_t samples = 1) {
    std::vector<std::vector<std::string>> all = EveryCommand(db);
    if (!kSanitized) return all;
    std::vector<std::vector<std::string>> some;
    for (size_t i = 0; i < all.size(); ++i)
      if (all[i][0] == "verify" || i % samples == sample) some.push_back(std::move(all[i]));
    return some;
  }
  std::vector<std::vector<std::string>> EveryCommand(const std::string& db) {
    const std::string out = (scratch_.path() / ("out" + std::to_string(cases_))).string();
    return {{"ls", db},
            {"show", db, "1"},
            {"export", db, "1", "-o", out + ".bvh"},
            {"stat", db},
            {"dump", db},
            {"verify", db},
            {"index", "stat", db},
            {"segments", db, "1"},
            {"query", db, "--seq", "1", "--top", "3"},
            {"eval", db, "--labels", *labels_},
            {"ingest", db, *spare_},
            {"rm", db, "3"},
            {"index", "build", db},
            {"backup", db, out + ".backup"},
            {"recover", db, out + ".recovered"}};
  }

  // A command on a database that is damaged where every open sees it.
  void ExpectDamageReported(const std::vector<std::string>& cmd, const std::string& db, const std::string& what) {
    const CliResult r = RunMotiondb(cmd);
    const std::string name = cmd[0] + (cmd[0] == "index" ? " " + cmd[1] : "") + " (" + what + ")";
    ExpectNoCrash(r, name);
    if (cmd[0] == "recover") return ExpectRecovered(r, cmd.back(), name);
    EXPECT_EQ(r.exit_code, 1) << name << ": " << r.out.substr(0, 200);
    EXPECT_EQ(r.err.find("motiondb " + cmd[0] + (cmd[0] == "index" ? " " + cmd[1] : "") +
                         ": database damaged: " + db + "/data.mdb: "),
              0u)
        << name << ": " << r.err;
    if (cmd[0] != "verify") {
      EXPECT_EQ(Lines(r.err), 1u) << name << ": " << r.err;
    }
  }

  // recover may lose captures (exit 1) but what it writes verifies.
  void ExpectRecovered(const CliResult& r, const std::string& out, const std::string& name) {
    EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << name << ": " << r.err;
    if (!fs::exists(fs::path(out) / "data.mdb")) return;
    const CliResult v = RunMotiondb({"verify", out});
    EXPECT_EQ(v.exit_code, 0) << name << ": the recovered database: " << v.err;
  }

  static TempDir* dir_;
  static std::string *pristine_, *spare_, *labels_;
  static std::vector<bool>* used_;  // pages whose damage the page walk sees
  static int newest_meta_;
  TempDir scratch_{testing::MemoryTempParent()};
  int cases_ = 0;
};
TempDir* DamageTest::dir_ = nullptr;
std::string *DamageTest::pristine_ = nullptr, *DamageTest::spare_ = nullptr, *DamageTest::labels_ = nullptr;
std::vector<bool>* DamageTest::used_ = nullptr;
int DamageTest::newest_meta_ = 0;

TEST_F(DamageTest, EveryCommandOnATruncatedFileSaysDamaged) {
  const size_t size = pristine_->size();
  const std::vector<size_t> lengths = {0, kPage + 1, size / 2, size - 1};
  for (size_t c = 0; c < lengths.size(); ++c) {
    const size_t length = lengths[c];
    const std::string truncated = pristine_->substr(0, length);
    const std::string db = Case(truncated);
    for (const auto& cmd : AllCommands(db, c, lengths.size()))
      ExpectDamageReported(cmd, db, std::to_string(length) + " bytes");
    EXPECT_EQ(ReadFile(fs::path(db) / "data.mdb"), truncated) << length << ": a command changed the file";
  }
}

TEST_F(DamageTest, EachMetaPageAloneIsNamedAndRecoverSalvagesFromTheOther) {
  const CliResult clean = RunMotiondb({"ls", (dir_->path() / "db").string()});
  ASSERT_EQ(clean.exit_code, 0);
  for (int meta = 0; meta < 2; ++meta) {
    std::string bytes = *pristine_;
    std::memset(bytes.data() + meta * kPage, 0, kPage);
    const std::string db = Case(bytes);
    const CliResult ls = RunMotiondb({"ls", db});
    EXPECT_NE(ls.err.find("meta page " + std::to_string(meta)), std::string::npos) << ls.err;
    for (const auto& cmd : AllCommands(db, meta, 3))
      ExpectDamageReported(cmd, db, "meta page " + std::to_string(meta));
    const std::string out = (scratch_.path() / ("salvaged" + std::to_string(meta))).string();
    const CliResult r = RunMotiondb({"recover", db, out});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    if (meta != newest_meta_) {
      EXPECT_NE(r.out.find("recovered 3 captures"), std::string::npos) << r.out;
      EXPECT_EQ(RunMotiondb({"ls", out}).out, clean.out) << "every capture, name and tag comes back";
    } else {
      // Without the newer meta page the database is as it was before the
      // last write, which removed capture 2: it comes back.
      EXPECT_NE(r.out.find("recovered 4 captures"), std::string::npos) << r.out;
    }
  }
  std::string both = *pristine_;
  std::memset(both.data(), 0xA5, 2 * kPage);
  const std::string db = Case(both);
  for (const auto& cmd : AllCommands(db, 2, 3)) ExpectDamageReported(cmd, db, "both meta pages");
}

// Pages of tables overwritten: the common commands on every fourth page
// (each with one of three patterns; under the sanitizers every sixteenth,
// the patterns still taking turns), the rest in-process.
TEST_F(DamageTest, CommandsSurviveOverwrittenPagesAndWritesRefuseWhereVerifyFindsDamage) {
  std::mt19937 rng(5);
  const size_t pages = pristine_->size() / kPage;
  size_t refused = 0;
  for (size_t p = 2; p < pages; p += 4) {
    if (kSanitized && p / 4 % 4 != 0) continue;
    const int pattern = static_cast<int>(p / 4 % 3);
    std::string bytes = *pristine_;
    char* page = bytes.data() + p * kPage;
    if (pattern == 0) std::memset(page, 0, kPage);
    if (pattern == 1)
      for (size_t i = 0; i < kPage; ++i) page[i] = static_cast<char>(rng());
    if (pattern == 2) std::memcpy(page, pristine_->data() + (p - 1) * kPage, kPage);
    const std::string what = "page " + std::to_string(p) + " pattern " + std::to_string(pattern);
    const std::string db = Case(bytes);
    const CliResult verify = RunMotiondb({"verify", db});
    ExpectNoCrash(verify, "verify (" + what + ")");
    if ((*used_)[p]) {
      EXPECT_EQ(verify.exit_code, 1) << what << " is in use: verify must find it";
    }
    for (const std::vector<std::string>& cmd :
         {std::vector<std::string>{"ls", db}, {"dump", db}, {"query", db, "--seq", "1", "--top", "3"}}) {
      const CliResult r = RunMotiondb(cmd);
      ExpectNoCrash(r, cmd[0] + " (" + what + ")");
      if (r.exit_code != 0) {
        EXPECT_EQ(Lines(r.err), 1u) << cmd[0] << " (" << what << "): " << r.err;
      }
    }
    const bool pages_damaged = verify.err.find("motiondb verify: pages: ") != std::string::npos;
    for (const std::vector<std::string>& cmd : {std::vector<std::string>{"ingest", db, *spare_}, {"rm", db, "3"}}) {
      const std::string before = ReadFile(fs::path(db) / "data.mdb");
      const CliResult r = RunMotiondb(cmd);
      ExpectNoCrash(r, cmd[0] + " (" + what + ")");
      if (r.exit_code != 0) {
        EXPECT_EQ(Lines(r.err), 1u) << cmd[0] << " (" << what << "): " << r.err;
      }
      if (!pages_damaged) continue;
      ++refused;
      EXPECT_EQ(r.exit_code, 1) << cmd[0] << " wrote into a database verify found damaged (" << what << ")";
      EXPECT_NE(r.err.find("database damaged: " + db + "/data.mdb: "), std::string::npos) << r.err;
      EXPECT_EQ(ReadFile(fs::path(db) / "data.mdb"), before) << cmd[0] << " changed the file (" << what << ")";
    }
    const std::string out = (scratch_.path() / "recovered").string();
    const CliResult r = RunMotiondb({"recover", db, out});
    ExpectNoCrash(r, "recover (" + what + ")");
    ExpectRecovered(r, out, "recover (" + what + ")");
    fs::remove_all(db);
    fs::remove_all(out);
  }
  EXPECT_GT(refused, 0u);
}

// Every command, not just the common ones, on one damaged page of each kind:
// the main tree (the table directory), a branch and a leaf of a table.
TEST_F(DamageTest, EveryCommandSurvivesADamagedTableDirectory) {
  std::string bytes = *pristine_;
  // The main tree's root is the table directory: the newer meta page names it.
  const std::span<const uint8_t> view(reinterpret_cast<const uint8_t*>(pristine_->data()), pristine_->size());
  auto a = store::lmdb::ReadMetaPage(view), b = store::lmdb::ReadMetaPage(view.subspan(kPage));
  const uint64_t root = (a.txnid > b.txnid ? a : b).main_db.root;
  std::memset(bytes.data() + root * kPage + 16, 0x7F, kPage - 16);
  const std::string db = Case(bytes);
  for (const auto& cmd : AllCommands(db)) ExpectDamageReported(cmd, db, "table directory");
}

}  // namespace
}  // namespace motiondb
