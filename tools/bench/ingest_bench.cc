// Ingest benchmark: ingests a folder of captures (default ../shared/data/bandai)
// into a fresh database, with and without an index, and prints throughput and
// storage ratios. Not a test: numbers depend on the machine.
//
//   ingest_bench [DATA_DIR] [--index]
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "motiondb/ingest.h"
#include "motiondb/database.h"

namespace fs = std::filesystem;
using namespace motiondb;

namespace {

uint64_t DirBytes(const fs::path& dir) {
  uint64_t n = 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename() == "data.mdb") n += e.file_size();
  return n;
}

int Fail(const Status& s) {
  std::fprintf(stderr, "ingest_bench: %s\n", s.ToString().c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  fs::path data = fs::path(MOTIONDB_SOURCE_DIR) / ".." / "shared" / "data" / "bandai";
  bool with_index = false;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--index") with_index = true;
    else data = a;
  }
  const fs::path dir = fs::temp_directory_path() / ("motiondb-ingest-bench-" + std::to_string(getpid()));
  fs::remove_all(dir);
  std::unique_ptr<Database> db;
  OpenOptions open;
  open.create_if_missing = true;
  Status s = Database::Open(dir, open, &db);
  if (!s.ok()) return Fail(s);

  std::vector<ingest::PlannedFile> files;
  s = ingest::PlanPaths({data.string()}, &files);
  if (!s.ok()) return Fail(s);
  ingest::BulkSummary summary;
  ingest::BulkOptions options;
  if (with_index) {
    // Index the first 10% in bulk, then ingest the rest with incremental indexing.
    std::vector<ingest::PlannedFile> head(files.begin(), files.begin() + files.size() / 10);
    s = ingest::IngestFiles(*db, head, options, {}, &summary);
    IndexBuildReport report;
    if (s.ok()) s = db->BuildIndex({}, &report);
    if (!s.ok()) return Fail(s);
    files.erase(files.begin(), files.begin() + files.size() / 10);
  }
  s = ingest::IngestFiles(*db, files, options, {}, &summary);
  if (!s.ok()) return Fail(s);
  DatabaseStats st;
  s = db->Stat(&st);
  if (!s.ok()) return Fail(s);
  const uint64_t file = DirBytes(dir);
  std::printf("ingest of %s%s\n", data.string().c_str(), with_index ? " (incremental indexing)" : "");
  std::printf("%-28s %12s\n", "measure", "value");
  std::printf("%-28s %12zu\n", "captures", summary.ingested);
  std::printf("%-28s %12llu\n", "frames", (unsigned long long)summary.frames);
  std::printf("%-28s %12.1f\n", "BVH MB", summary.bytes / 1e6);
  std::printf("%-28s %12.2f\n", "seconds", summary.seconds);
  std::printf("%-28s %12.0f\n", "frames/s", summary.frames / summary.seconds);
  std::printf("%-28s %12.2f\n", "MB/s of BVH", summary.bytes / 1e6 / summary.seconds);
  std::printf("%-28s %12.2f\n", "frame records MB", st.stored_frame_bytes / 1e6);
  std::printf("%-28s %12.2f\n", "data.mdb MB", file / 1e6);
  std::printf("%-28s %12.2f\n", "BVH / frame records", double(summary.bytes) / st.stored_frame_bytes);
  std::printf("%-28s %12.2f\n", "BVH / data.mdb", double(summary.bytes) / file);
  db.reset();
  fs::remove_all(dir);
  return 0;
}
