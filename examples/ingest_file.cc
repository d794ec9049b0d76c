// Example 2: import capture files and store them.
//
//   ingest_file DB FILE.bvh|FILE.amc|FILE.glb [KEY=VALUE]...
//
// motiondb::io::ImportFile reads BVH, ASF/AMC (an .amc finds its .asf
// beside it) and glTF into a Motion: the skeleton and every channel value
// exactly as a BVH or AMC file gives them. Database::Ingest stores it
// losslessly in one transaction; once the database has an index, the same
// transaction indexes it. The tags are free key/value labels that queries
// can filter on (QueryOptions::where).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "motiondb/database.h"
#include "motiondb/import.h"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: ingest_file DB FILE [KEY=VALUE]...\n");
    return 2;
  }
  std::unique_ptr<motiondb::Database> db;
  motiondb::Status s = motiondb::Database::Open(argv[1], {.create_if_missing = true}, &db);
  if (!s.ok()) return std::fprintf(stderr, "ingest_file: %s\n", s.message().c_str()), 1;

  // A bad file is refused with "file:line: reason"; nothing is written.
  motiondb::Motion motion;
  s = motiondb::io::ImportFile(argv[2], {}, &motion);
  if (!s.ok()) return std::fprintf(stderr, "ingest_file: %s\n", s.message().c_str()), 1;
  std::printf("%s: %zu joints, %zu channels, %u frames at %.1f fps\n", argv[2], motion.skeleton.joints.size(),
              motion.channel_count(), motion.frame_count, motion.fps());

  // The name must be unique in the database; the file's name is the custom.
  motiondb::IngestOptions options;
  options.name = std::filesystem::path(argv[2]).filename().string();
  options.source_path = argv[2];
  for (int i = 3; i < argc; ++i) {
    const std::string tag = argv[i];
    const size_t eq = tag.find('=');
    if (eq == std::string::npos) return std::fprintf(stderr, "ingest_file: tag '%s' is not KEY=VALUE\n", argv[i]), 2;
    options.tags.emplace_back(tag.substr(0, eq), tag.substr(eq + 1));
  }
  motiondb::IngestResult result;
  s = db->Ingest(motion, options, &result);
  if (!s.ok()) return std::fprintf(stderr, "ingest_file: %s\n", s.message().c_str()), 1;

  // Identical content (same skeleton, rate and values) is found by its hash
  // and not stored twice.
  if (result.duplicate)
    std::printf("already stored as '%s' (id %llu)\n", result.duplicate_name.c_str(),
                static_cast<unsigned long long>(result.id));
  else
    std::printf("stored as id %llu\n", static_cast<unsigned long long>(result.id));
  return 0;
}
