// Example 1: open a database, creating it if it is not there, and look at it.
//
//   open_database DB
//
// A motiondb database is a directory holding one LMDB environment. Every call
// returns a motiondb::Status; nothing throws. This program prints what the
// database holds, the way `motiondb stat` and `motiondb ls` do.
#include <cstdio>
#include <memory>
#include <vector>

#include "motiondb/database.h"
#include "motiondb/version.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: open_database DB\n");
    return 2;
  }
  std::printf("motiondb %s\n", MOTIONDB_VERSION_STRING);

  // Open, or create an empty database. Without create_if_missing a missing
  // database is NotFound; read_only opens without the right to write.
  motiondb::OpenOptions options;
  options.create_if_missing = true;
  std::unique_ptr<motiondb::Database> db;
  motiondb::Status s = motiondb::Database::Open(argv[1], options, &db);
  if (!s.ok()) {
    // Messages are one line and name what failed: "db: not a motiondb database".
    std::fprintf(stderr, "open_database: %s\n", s.ToString().c_str());
    return 1;
  }

  // Counts and sizes, in one read transaction.
  motiondb::DatabaseStats stats;
  s = db->Stat(&stats);
  if (!s.ok()) return std::fprintf(stderr, "open_database: %s\n", s.ToString().c_str()), 1;
  std::printf("%s: format %u, %llu sequences, %llu frames\n", db->path().c_str(), stats.format_version,
              static_cast<unsigned long long>(stats.sequences), static_cast<unsigned long long>(stats.frames));

  // Reads that must agree with each other go through one Snapshot: a
  // consistent view that writes committing meanwhile do not change. It ends
  // (RAII) when the unique_ptr goes, and must go before the Database.
  std::unique_ptr<motiondb::Snapshot> snapshot;
  std::vector<motiondb::SequenceInfo> sequences;
  s = db->BeginSnapshot(&snapshot);
  if (s.ok()) s = snapshot->List(&sequences);
  if (!s.ok()) return std::fprintf(stderr, "open_database: %s\n", s.ToString().c_str()), 1;
  for (const motiondb::SequenceInfo& info : sequences)
    std::printf("%6llu  %-40s %6u frames at %.1f fps\n", static_cast<unsigned long long>(info.id),
                info.name.c_str(), info.frame_count, info.fps());
  return 0;
}
