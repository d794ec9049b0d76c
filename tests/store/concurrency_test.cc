// Readers run concurrently with a writer — threads of this process and another
// process — and always see whole, committed captures.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <thread>

#include "motiondb/database.h"
#include "store/test_motion.h"
#include "testing/test_env.h"

namespace motiondb {
namespace {

using testing::MakeTestMotion;
using testing::TempDir;

constexpr int kWrites = 40;

// Sequence "s<k>" holds MakeTestMotion(frames_of(k), k).
uint32_t FramesOf(int k) { return 20 + 37 * (k % 5); }

Status IngestNumbered(Database& db, int k) {
  IngestResult r;
  // Built by insert, not "s" + to_string(k): g++ 12 warns falsely (-Wrestrict) on that.
  std::string name = std::to_string(k);
  name.insert(0, 1, 's');
  return db.Ingest(MakeTestMotion(FramesOf(k), k), testing::Named(name), &r);
}

// Reads everything visible in one snapshot and checks each sequence is whole.
bool SnapshotIsConsistent(const Database& db, size_t* seen) {
  std::unique_ptr<Snapshot> snap;
  if (!db.BeginSnapshot(&snap).ok()) return false;
  std::vector<SequenceInfo> list;
  if (!snap->List(&list).ok()) return false;
  for (const auto& info : list) {
    const int k = std::stoi(info.name.substr(1));
    Motion m;
    if (!snap->ReadMotion(info.id, 0, UINT32_MAX, &m).ok()) return false;
    if (m.values != MakeTestMotion(FramesOf(k), k).values) return false;
  }
  *seen = list.size();
  return true;
}

TEST(Concurrency, ReaderThreadsAndAWriter) {
  TempDir dir;
  std::unique_ptr<Database> db;
  ASSERT_TRUE(Database::Open(dir.path() / "db", testing::Creating(), &db).ok());
  std::atomic<bool> done{false};
  std::atomic<int> bad{0}, snapshots{0};
  std::vector<std::thread> readers;
  for (int t = 0; t < 4; ++t)
    readers.emplace_back([&] {
      size_t last = 0;
      while (!done.load()) {
        size_t seen = 0;
        if (!SnapshotIsConsistent(*db, &seen) || seen < last) ++bad;
        last = seen;
        ++snapshots;
      }
    });
  for (int k = 0; k < kWrites; ++k) ASSERT_TRUE(IngestNumbered(*db, k).ok());
  done = true;
  for (auto& r : readers) r.join();
  EXPECT_EQ(bad.load(), 0);
  EXPECT_GT(snapshots.load(), 4);
  size_t seen = 0;
  ASSERT_TRUE(SnapshotIsConsistent(*db, &seen));
  EXPECT_EQ(seen, static_cast<size_t>(kWrites));
}

TEST(Concurrency, AReaderProcessAndAWriterProcess) {
  TempDir dir;
  const auto path = dir.path() / "db";
  {
    std::unique_ptr<Database> db;
    ASSERT_TRUE(Database::Open(path, testing::Creating(), &db).ok());
  }
  pid_t writer = fork();
  if (writer == 0) {
    std::unique_ptr<Database> db;
    bool ok = Database::Open(path, {}, &db).ok();
    for (int k = 0; ok && k < kWrites; ++k) ok = IngestNumbered(*db, k).ok();
    _exit(ok ? 0 : 1);
  }
  std::unique_ptr<Database> db;
  ASSERT_TRUE(Database::Open(path, testing::ReadOnly(), &db).ok());
  int bad = 0;
  size_t seen = 0, last = 0;
  int status = 0;
  while (waitpid(writer, &status, WNOHANG) == 0) {
    if (!SnapshotIsConsistent(*db, &seen) || seen < last) ++bad;
    last = seen;
  }
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_EQ(bad, 0);
  ASSERT_TRUE(SnapshotIsConsistent(*db, &seen));
  EXPECT_EQ(seen, static_cast<size_t>(kWrites));
}

}  // namespace
}  // namespace motiondb
