// Injected failures of the calls LMDB makes to write a transaction (pwrite,
// writev, fdatasync, fsync, malloc/calloc) and of operator new: each must
// come back as a clear Status — never an exception, never a crash — and
// leave the database as it was before the failed write, every committed
// capture in it.
//
// This binary interposes those functions (its definitions come first in the
// symbol lookup, so liblmdb's calls reach them too) and forwards to the next
// definition (libc's, or the sanitizer's) unless a failure is armed. LMDB's
// malloc is not interposed under the sanitizers (their allocator must see
// every allocation); operator new is, forwarding to malloc and free.
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <link.h>
#include <sys/uio.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <new>

#include "motiondb/database.h"
#include "motiondb/maintenance.h"
#include "store/test_motion.h"
#include "testing/test_env.h"
#include "tests/index/indexed_db.h"

#if defined(__SANITIZE_ADDRESS__)
#define MOTIONDB_FAULT_MALLOC 0
#else
#define MOTIONDB_FAULT_MALLOC 1
#endif

namespace fault {

enum Kind { kWrite, kSync, kMalloc, kNew, kKinds };

// While `counting`, calls of each kind are counted; a positive countdown
// makes the call it reaches fail (once).
std::atomic<bool> counting{false};
std::atomic<int> calls[kKinds];
std::atomic<int> countdown[kKinds];
int write_errno = EIO;
bool short_write = false;
uintptr_t lmdb_begin = 0, lmdb_end = 0;  // liblmdb's mapping, for malloc's callers

bool Trip(Kind k) {
  if (!counting.load(std::memory_order_relaxed)) return false;
  calls[k].fetch_add(1, std::memory_order_relaxed);
  int c = countdown[k].load(std::memory_order_relaxed);
  return c > 0 && countdown[k].fetch_sub(1) == 1;
}

void Reset() {
  counting = false;
  for (int k = 0; k < kKinds; ++k) calls[k] = 0, countdown[k] = 0;
  write_errno = EIO;
  short_write = false;
}

template <typename F>
F Next(const char* name) {
  return reinterpret_cast<F>(dlsym(RTLD_NEXT, name));
}

}  // namespace fault

extern "C" {

ssize_t pwrite(int fd, const void* buf, size_t n, off_t off) {
  static auto next = fault::Next<ssize_t (*)(int, const void*, size_t, off_t)>("pwrite");
  if (fault::Trip(fault::kWrite)) {
    if (fault::short_write && n > 1) return next(fd, buf, n / 2, off);
    errno = fault::write_errno;
    return -1;
  }
  return next(fd, buf, n, off);
}

ssize_t writev(int fd, const struct iovec* iov, int count) {
  static auto next = fault::Next<ssize_t (*)(int, const struct iovec*, int)>("writev");
  if (fault::Trip(fault::kWrite)) {
    if (fault::short_write && count > 0) {
      struct iovec first = iov[0];
      first.iov_len /= 2;
      return next(fd, &first, 1);
    }
    errno = fault::write_errno;
    return -1;
  }
  return next(fd, iov, count);
}

int fdatasync(int fd) {
  static auto next = fault::Next<int (*)(int)>("fdatasync");
  if (fault::Trip(fault::kSync)) return errno = EIO, -1;
  return next(fd);
}

int fsync(int fd) {
  static auto next = fault::Next<int (*)(int)>("fsync");
  if (fault::Trip(fault::kSync)) return errno = EIO, -1;
  return next(fd);
}

#if MOTIONDB_FAULT_MALLOC
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);

static bool FromLmdb(void* caller) {
  const auto a = reinterpret_cast<uintptr_t>(caller);
  return a >= fault::lmdb_begin && a < fault::lmdb_end;
}

void* malloc(size_t n) {
  if (FromLmdb(__builtin_return_address(0)) && fault::Trip(fault::kMalloc)) return errno = ENOMEM, nullptr;
  return __libc_malloc(n);
}

void* calloc(size_t n, size_t size) {
  if (FromLmdb(__builtin_return_address(0)) && fault::Trip(fault::kMalloc)) return errno = ENOMEM, nullptr;
  return __libc_calloc(n, size);
}
#endif

}  // extern "C"

void* operator new(size_t n) {
  if (fault::Trip(fault::kNew)) throw std::bad_alloc();
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
// Not inlined: g++ would otherwise see free() meet a pointer from operator
// new at every delete and warn (-Wmismatched-new-delete), though this
// operator new allocates with malloc.
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, size_t) noexcept { std::free(p); }
void* operator new[](size_t n) { return operator new(n); }
[[gnu::noinline]] void operator delete[](void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p, size_t) noexcept { std::free(p); }
// The nothrow forms too (std::stable_sort's temporary buffer takes one), so
// that every block the deletes above free came from malloc; ASan's own
// nothrow new would otherwise meet free() (alloc-dealloc-mismatch). They do
// not trip: a null from them is a caller's fallback, not an error path.
void* operator new(size_t n, const std::nothrow_t&) noexcept { return std::malloc(n ? n : 1); }
void* operator new[](size_t n, const std::nothrow_t&) noexcept { return std::malloc(n ? n : 1); }
[[gnu::noinline]] void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

namespace motiondb {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

void FindLmdb() {
  dl_iterate_phdr(
      [](dl_phdr_info* info, size_t, void*) {
        if (!info->dlpi_name || !std::strstr(info->dlpi_name, "liblmdb")) return 0;
        for (int i = 0; i < info->dlpi_phnum; ++i) {
          const auto& ph = info->dlpi_phdr[i];
          if (ph.p_type == PT_LOAD && (ph.p_flags & PF_X)) {
            fault::lmdb_begin = info->dlpi_addr + ph.p_vaddr;
            fault::lmdb_end = fault::lmdb_begin + ph.p_memsz;
          }
        }
        return 1;
      },
      nullptr);
}

class Faults : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    FindLmdb();
    base_ = new TempDir(testing::MemoryTempParent());
    testing::MakeIndexedDatabase(base_->path() / "db", 2);  // ingests then index them in the same transaction
  }
  static void TearDownTestSuite() { delete base_; }
  void TearDown() override { fault::Reset(); }

  // A fresh copy of the base database.
  fs::path Copy() {
    const fs::path to = scratch_.path() / "db";
    fs::remove_all(to);
    fs::create_directories(to);
    fs::copy_file(base_->path() / "db" / "data.mdb", to / "data.mdb");
    return to;
  }

  // The database at `path` verifies and holds the base's captures, and the
  // new one exactly when `with_new`.
  static void ExpectIntact(const fs::path& path, bool with_new, const std::string& what) {
    fault::Reset();
    VerifyReport report;
    ASSERT_TRUE(VerifyDatabase(path, &report).ok()) << what;
    EXPECT_TRUE(report.ok()) << what << ": " << report.problems.front();
    std::unique_ptr<Database> db;
    ASSERT_TRUE(Database::Open(path, testing::ReadOnly(), &db).ok()) << what;
    std::vector<SequenceInfo> list;
    ASSERT_TRUE(db->List(&list).ok()) << what;
    EXPECT_EQ(list.size(), with_new ? 3u : 2u) << what;
  }

  // Counts the calls of `kind` that ingesting the new capture makes.
  int CallsOfIngest(fault::Kind kind) {
    const fs::path path = Copy();
    std::unique_ptr<Database> db;
    EXPECT_TRUE(Database::Open(path, {}, &db).ok());
    fault::counting = true;
    IngestResult r;
    EXPECT_TRUE(db->Ingest(capture_, testing::Named("new.bvh"), &r).ok());
    const int n = fault::calls[kind];
    fault::Reset();
    return n;
  }

  // Fails call `n` of `kind` during the ingest: a clear error (`expect`
  // returns whether it is the right one), and the database as it was.
  void FailIngestAt(fault::Kind kind, int n, const std::function<bool(const Status&)>& expect) {
    const fs::path path = Copy();
    const std::string what = "call " + std::to_string(n);
    std::unique_ptr<Database> db;
    ASSERT_TRUE(Database::Open(path, {}, &db).ok());
    fault::countdown[kind] = n;
    fault::counting = true;
    IngestResult r;
    Status s = db->Ingest(capture_, testing::Named("new.bvh"), &r);
    fault::Reset();
    EXPECT_FALSE(s.ok()) << what;
    EXPECT_TRUE(expect(s)) << what << ": " << s.ToString();
    // The handle either goes on or says to reopen it; never a half-done write.
    Status again = db->Ingest(capture_, testing::Named("new.bvh"), &r);
    EXPECT_TRUE(again.ok() || again.message().find("reopen") != std::string::npos) << what << ": " << again.ToString();
    db.reset();
    ExpectIntact(path, again.ok(), what);
  }

  static TempDir* base_;
  TempDir scratch_{testing::MemoryTempParent()};
  const Motion capture_ = testing::MakeTestMotion(120, 42);
};
TempDir* Faults::base_ = nullptr;

TEST_F(Faults, EveryFailedWriteOfAnIngestIsAClearErrorAndCommitsNothing) {
  const int writes = CallsOfIngest(fault::kWrite);
  ASSERT_GE(writes, 2);  // the pages, then the meta page
  for (int n = 1; n <= writes; ++n) {
    FailIngestAt(fault::kWrite, n, [](const Status& s) {
      return s.IsIOError() && s.message().find("I/O error (DB ") == 0;
    });
  }
}

TEST_F(Faults, AFullDiskDuringAWriteSaysSo) {
  const int writes = CallsOfIngest(fault::kWrite);
  for (int n = 1; n <= writes; ++n) {
    fault::write_errno = ENOSPC;
    FailIngestAt(fault::kWrite, n, [](const Status& s) {
      return s.IsIOError() && s.message().find("no space left on device (DB ") == 0;
    });
  }
}

TEST_F(Faults, AShortWriteIsAnErrorToo) {
  const int writes = CallsOfIngest(fault::kWrite);
  for (int n = 1; n <= writes; ++n) {
    const fs::path path = Copy();
    std::unique_ptr<Database> db;
    ASSERT_TRUE(Database::Open(path, {}, &db).ok());
    fault::short_write = true;
    fault::countdown[fault::kWrite] = n;
    fault::counting = true;
    IngestResult r;
    Status s = db->Ingest(capture_, testing::Named("new.bvh"), &r);
    fault::Reset();
    EXPECT_TRUE(s.IsIOError()) << n << ": " << s.ToString();
    db.reset();
    ExpectIntact(path, false, "short write " + std::to_string(n));
  }
}

TEST_F(Faults, EveryFailedSyncIsAClearErrorAndCommitsNothing) {
  const int syncs = CallsOfIngest(fault::kSync);
  ASSERT_GE(syncs, 1);
  for (int n = 1; n <= syncs; ++n) {
    FailIngestAt(fault::kSync, n, [](const Status& s) { return s.IsIOError() && s.message().find("I/O error (DB ") == 0; });
  }
}

TEST_F(Faults, AFailedAllocationInLmdbIsOutOfMemory) {
#if !MOTIONDB_FAULT_MALLOC
  GTEST_SKIP() << "LMDB's malloc is not interposed under the sanitizers";
#else
  ASSERT_NE(fault::lmdb_begin, 0u) << "liblmdb not found among the loaded objects";
  const int mallocs = CallsOfIngest(fault::kMalloc);
  ASSERT_GE(mallocs, 1);
  // LMDB allocates a page at a time: a dozen of them, spread over the
  // transaction, the first and the last included.
  const int step = std::max(1, (mallocs - 1) / 11);
  for (int n = 1; n <= mallocs; n = n == mallocs ? n + 1 : std::min(mallocs, n + step)) {
    FailIngestAt(fault::kMalloc, n, [](const Status& s) {
      return s.IsResourceLimit() && s.message().find("out of memory (DB ") == 0;
    });
  }
#endif
}

// std::bad_alloc from any allocation of a call comes back as ResourceLimit;
// a sample of the allocations of each kind of call. (Not Dump: a failed
// allocation inside nlohmann::json's destructor, which frees nested values
// from a heap stack, ends the process whatever the caller does.)
TEST_F(Faults, NoBadAllocCrossesTheApi) {
  const fs::path path = Copy();
  struct Call {
    const char* name;
    std::function<Status()> run;
  };
  std::unique_ptr<Database> db;
  ASSERT_TRUE(Database::Open(path, {}, &db).ok());
  const fs::path other_path = scratch_.path() / "other";  // made before any failure is armed
  const std::vector<Call> calls = {
      {"open",
       [&] {
         std::unique_ptr<Database> other;
         return Database::Open(other_path, testing::Creating(), &other);
       }},
      {"ingest",
       [&] {
         IngestResult r;
         return db->Ingest(capture_, testing::Named("new.bvh"), &r);
       }},
      {"list",
       [&] {
         std::vector<SequenceInfo> list;
         return db->List(&list);
       }},
      {"read",
       [&] {
         Motion m;
         return db->ReadMotion(1, 0, UINT32_MAX, &m);
       }},
      {"query",
       [&] {
         std::vector<QueryHit> hits;
         return db->QueryStored(1, 0, UINT32_MAX, {}, &hits);
       }},
      {"verify",
       [&] {
         VerifyReport report;
         return db->Verify(&report);
       }},
      {"remove", [&] { return db->Remove("new.bvh"); }},
  };
  for (const Call& call : calls) {
    fault::counting = true;
    Status first = call.run();
    const int allocations = fault::calls[fault::kNew];
    fault::Reset();
    ASSERT_TRUE(first.ok() || std::string(call.name) == "remove") << call.name << ": " << first.ToString();
    // About 24 allocations spread over the call, the first and last included.
    const int step = std::max(1, allocations / 24);
    for (int n = 1; n <= allocations; n += step) {
      fault::countdown[fault::kNew] = n;
      fault::counting = true;
      Status s;
      try {
        s = call.run();
      } catch (...) {
        fault::Reset();
        ADD_FAILURE() << call.name << ": an exception crossed the API at allocation " << n;
        continue;
      }
      const bool tripped = fault::countdown[fault::kNew] == 0;
      fault::Reset();
      if (tripped && !s.ok()) {
        EXPECT_TRUE(s.IsResourceLimit()) << call.name << " at allocation " << n << ": " << s.ToString();
      }
      fs::remove_all(other_path);
    }
  }
  db.reset();
  VerifyReport report;
  ASSERT_TRUE(VerifyDatabase(path, &report).ok());
  EXPECT_TRUE(report.ok()) << report.problems.front();
}

}  // namespace
}  // namespace motiondb
