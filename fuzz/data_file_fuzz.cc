// libFuzzer target: a database's data.mdb, any bytes. Each input is written
// as the data.mdb of a fresh database directory (in memory, /dev/shm when it
// exists), which is then checked, verified, opened and read through the
// public API, written to (a remove), salvaged (RecoverDatabase) and, where it
// opens, backed up. Seeds are small real databases (make_seeds.cc), so the
// mutations are damaged pages, truncations and bent meta pages.
//
// Whatever the bytes, every call must return a Status: no signal, no LMDB
// assertion, no sanitizer report. And two promises of the damage design
// (engine/store/lmdb_env.h) are checked, calling abort() when broken:
// - a Corruption always reads "database damaged: <dir>/data.mdb: ...";
// - when verify reports damaged pages, a writable open is refused and the
//   file keeps its bytes.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "motiondb/database.h"
#include "motiondb/maintenance.h"

namespace {

namespace fs = std::filesystem;
using namespace motiondb;

fs::path* g_dir = nullptr;

void RemoveDir() {
  std::error_code ec;
  if (g_dir) fs::remove_all(*g_dir, ec);
}

void Setup() {
  std::error_code ec;
  const fs::path base = fs::is_directory("/dev/shm", ec) ? fs::path("/dev/shm") : fs::temp_directory_path();
  std::string tmpl = (base / "data_file_fuzz.XXXXXX").string();
  if (!mkdtemp(tmpl.data())) std::abort();
  g_dir = new fs::path(tmpl);
  std::atexit(RemoveDir);
}

void Check(const Status& s, const fs::path& db) {
  if (!s.IsCorruption()) return;
  const std::string prefix = "database damaged: " + (db / "data.mdb").string() + ": ";
  if (s.message().rfind(prefix, 0) != 0) {
    std::fprintf(stderr, "data_file_fuzz: a Corruption that does not name the file: %s\n", s.message().c_str());
    std::abort();
  }
}

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void Reads(Database& db, const fs::path& dir) {
  std::vector<SequenceInfo> list;
  Check(db.List(&list), dir);
  for (uint64_t id = 1; id <= 3; ++id) {
    Motion m;
    Check(db.ReadMotion(id, 0, UINT32_MAX, &m), dir);
    std::vector<QueryHit> hits;
    QueryOptions q;
    q.top_k = 2;
    Check(db.QueryStored(id, 0, UINT32_MAX, q, &hits), dir);
  }
  Check(db.Dump([](const std::string&) {}), dir);
  IndexStats is;
  Check(db.IndexStat(&is), dir);
  DatabaseStats ds;
  Check(db.Stat(&ds), dir);
  std::error_code ec;
  fs::remove_all(*g_dir / "backup", ec);
  Check(db.Backup(*g_dir / "backup"), dir);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  Setup();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const fs::path db = *g_dir / "db";
  std::error_code ec;
  fs::remove_all(db, ec);
  fs::create_directories(db, ec);
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  {
    std::ofstream out(db / "data.mdb", std::ios::binary);
    out << bytes;
  }
  VerifyReport report;
  Check(VerifyDatabase(db, &report), db);
  bool pages_damaged = false;
  for (const auto& p : report.problems) pages_damaged |= p.rfind("pages", 0) == 0 || p.rfind("database damaged", 0) == 0;
  {
    std::unique_ptr<Database> reader;
    OpenOptions read_only;
    read_only.read_only = true;
    Status s = Database::Open(db, read_only, &reader);
    Check(s, db);
    if (s.ok()) Reads(*reader, db);
  }
  {
    std::unique_ptr<Database> writer;
    Status s = Database::Open(db, {}, &writer);
    Check(s, db);
    if (pages_damaged && s.ok()) {
      std::fprintf(stderr, "data_file_fuzz: a writable open of a database verify found damaged\n");
      std::abort();
    }
    if (s.ok()) Check(writer->Remove("1"), db);
  }
  if (pages_damaged && ReadFile(db / "data.mdb") != bytes) {
    std::fprintf(stderr, "data_file_fuzz: a database verify found damaged was written\n");
    std::abort();
  }
  fs::remove_all(*g_dir / "recovered", ec);
  RecoverReport recovered;
  Status s = RecoverDatabase(db, *g_dir / "recovered", &recovered);
  if (s.ok()) {
    // What recover writes verifies (it checks so itself; a failure would be a
    // non-OK status): open it, to be sure it is a database.
    std::unique_ptr<Database> out;
    OpenOptions read_only;
    read_only.read_only = true;
    if (!Database::Open(*g_dir / "recovered", read_only, &out).ok()) std::abort();
  }
  return 0;
}
