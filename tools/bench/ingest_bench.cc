// Ingest benchmark: ingests a folder of captures (default ../shared/data/bandai)
// into a fresh database, with and without an index, and prints throughput and
// storage ratios. Not a test: numbers depend on the machine.
//
//   ingest_bench [DATA_DIR] [--index]
//   ingest_bench DATA_DIR --into DB [--into DB ...] [--rounds N] [--batches B]
//
// --into: ingests DATA_DIR into a copy of each indexed database DB (the
// originals are never written), N rounds alternating the databases, and
// prints one row per (database, round): how fast an ingest indexes as the
// database grows, and how long the writable open took. --batches B ingests
// the folder into each copy as B consecutive ingests, a row each, so one run
// shows the cost as the copy grows. The copies are made outside the timed
// part and removed.
#include <fcntl.h>
#include <sys/resource.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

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

double CpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + (u.ru_utime.tv_usec + u.ru_stime.tv_usec) / 1e6;
}

double LoadAverage() {
  double load = 0;
  std::ifstream("/proc/loadavg") >> load;
  return load;
}

// Writes `path`'s dirty pages to the disk (fsync).
Status SyncFile(const fs::path& path) {
  const int fd = open(path.c_str(), O_RDONLY);
  if (fd < 0) return Status::IOError(path.string() + ": cannot open: " + std::strerror(errno));
  const int rc = fsync(fd);
  const int err = errno;
  close(fd);
  return rc == 0 ? Status::OK() : Status::IOError(path.string() + ": fsync: " + std::strerror(err));
}

// Rows of --into: DATA_DIR ingested into a fresh copy of `source`, in
// `batches` consecutive slices, each its own open and ingest (as that many
// ingest commands would be), one row per slice.
Status IngestInto(const fs::path& source, const std::vector<ingest::PlannedFile>& files, size_t batches,
                  const fs::path& copy) {
  fs::remove_all(copy);
  std::error_code ec;
  fs::copy(source, copy, fs::copy_options::recursive, ec);
  if (ec) return Status::IOError(source.string() + ": cannot copy: " + ec.message());
  // The copy's pages are still dirty in the page cache: without this, the
  // first commit's fdatasync writes the whole copy back (5.9 s of a 2.9 GB
  // copy at 100,050 captures), and a big database looked slow to ingest into.
  MOTIONDB_RETURN_IF_ERROR(SyncFile(copy / "data.mdb"));
  for (size_t b = 0; b < batches; ++b) {
    const std::vector<ingest::PlannedFile> slice(files.begin() + files.size() * b / batches,
                                                 files.begin() + files.size() * (b + 1) / batches);
    // A writable open walks every page once (store::Env::CheckAllPages): the
    // part of an ingest command that grows with the file.
    const auto opening = std::chrono::steady_clock::now();
    std::unique_ptr<Database> db;
    MOTIONDB_RETURN_IF_ERROR(Database::Open(copy, {}, &db));
    const double open_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - opening).count();
    std::vector<SequenceInfo> before;
    MOTIONDB_RETURN_IF_ERROR(db->List(&before));
    const double load = LoadAverage(), cpu = CpuSeconds();
    ingest::BulkSummary summary;
    MOTIONDB_RETURN_IF_ERROR(ingest::IngestFiles(*db, slice, {}, {}, &summary));
    const double spent = CpuSeconds() - cpu;
    if (summary.ingested != slice.size())
      return Status::InvalidArgument(source.string() + ": " + std::to_string(slice.size() - summary.ingested) +
                                     " captures not ingested (names or content already stored?)");
    std::printf("%-28s %9zu %7.2f %9zu %9llu %8.2f %9.0f %8.2f %9.1f %6.1f\n", source.filename().string().c_str(),
                before.size(), open_seconds, summary.ingested, (unsigned long long)summary.frames, summary.seconds,
                summary.frames / summary.seconds, spent, 1e3 * spent / summary.ingested, load);
    std::fflush(stdout);
  }
  fs::remove_all(copy);
  return Status::OK();
}

int IntoDatabases(const fs::path& data, const std::vector<fs::path>& sources, int rounds, size_t batches) {
  std::vector<ingest::PlannedFile> files;
  Status s = ingest::PlanPaths({data.string()}, &files);
  if (!s.ok()) return Fail(s);
  batches = std::clamp<size_t>(batches, 1, std::max<size_t>(files.size(), 1));
  const fs::path copy = fs::temp_directory_path() / ("motiondb-ingest-into-" + std::to_string(getpid()));
  std::printf("ingest of %s into copies of indexed databases (%d rounds, alternating; %zu batches each)\n",
              data.string().c_str(), rounds, batches);
  std::printf("%-28s %9s %7s %9s %9s %8s %9s %8s %9s %6s\n", "database", "stored", "open s", "ingested", "frames",
              "seconds", "frames/s", "CPU s", "CPU ms/c", "load");
  for (int r = 0; r < rounds; ++r)
    for (const fs::path& source : sources)
      if (s = IngestInto(source, files, batches, copy); !s.ok()) return fs::remove_all(copy), Fail(s);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  fs::path data = fs::path(MOTIONDB_SOURCE_DIR) / ".." / "shared" / "data" / "bandai";
  bool with_index = false;
  std::vector<fs::path> into;
  int rounds = 1;
  size_t batches = 1;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--index") with_index = true;
    else if (a == "--into" && i + 1 < argc) into.push_back(argv[++i]);
    else if (a == "--rounds" && i + 1 < argc) rounds = std::max(1, std::atoi(argv[++i]));
    else if (a == "--batches" && i + 1 < argc) batches = static_cast<size_t>(std::max(1, std::atoi(argv[++i])));
    else data = a;
  }
  if (!into.empty()) return IntoDatabases(data, into, rounds, batches);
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
