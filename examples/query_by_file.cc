// Example 3: find the stored motions most like a capture file.
//
//   query_by_file DB FILE [NODE]
//
// Queries need the index (segments, patterns and postings per body node).
// This program builds it when the database has none; after that every ingest
// keeps it up to date in the same transaction. NODE restricts the match to a
// body part ("left_arm_chain" for a wave of the left hand; default: body).
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <vector>

#include "motiondb/database.h"
#include "motiondb/import.h"

int main(int argc, char** argv) {
  if (argc < 3 || argc > 4) {
    std::fprintf(stderr, "usage: query_by_file DB FILE [NODE]\n");
    return 2;
  }
  std::unique_ptr<motiondb::Database> db;
  motiondb::Status s = motiondb::Database::Open(argv[1], {}, &db);
  if (!s.ok()) return std::fprintf(stderr, "query_by_file: %s\n", s.message().c_str()), 1;

  motiondb::IndexStats index;
  s = db->IndexStat(&index);
  if (s.ok() && !index.exists) {
    // One transaction; `progress` may be empty. Captures that cannot be
    // analysed (a rig that is not a human body) are skipped and listed.
    motiondb::IndexBuildReport report;
    s = db->BuildIndex({}, &report);
    if (s.ok())
      std::printf("indexed %llu sequences into %llu patterns\n", static_cast<unsigned long long>(report.sequences),
                  static_cast<unsigned long long>(report.patterns));
  }
  if (!s.ok()) return std::fprintf(stderr, "query_by_file: %s\n", s.message().c_str()), 1;

  // The example: a file read into a Motion. It could as well be a Motion made
  // in memory, or frames of a stored sequence (Database::QueryStored).
  motiondb::Motion example;
  s = motiondb::io::ImportFile(argv[2], {}, &example);
  if (!s.ok()) return std::fprintf(stderr, "query_by_file: %s\n", s.message().c_str()), 1;

  motiondb::QueryOptions options;  // the defaults: the whole body, the best 10
  if (argc == 4) {
    std::optional<motiondb::Node> node = motiondb::ParseNode(argv[3]);
    if (!node) return std::fprintf(stderr, "query_by_file: unknown node '%s'\n", argv[3]), 2;
    options.node = *node;
  }
  std::vector<motiondb::QueryHit> hits;
  motiondb::QueryStats stats;
  s = db->Query(example, options, &hits, &stats);
  if (!s.ok()) return std::fprintf(stderr, "query_by_file: %s\n", s.message().c_str()), 1;

  // Each hit names a stored sequence, how alike it is (1 / (1 + distance))
  // and the frames [begin, end) of it that were compared.
  std::printf("%zu candidates, %zu compared exactly, %.1f ms\n", stats.index.passed, stats.exact.considered,
              stats.seconds * 1e3);
  for (size_t i = 0; i < hits.size(); ++i)
    std::printf("%2zu. %-40s score %.3f  frames [%u, %u)\n", i + 1, hits[i].name.c_str(), hits[i].score,
                hits[i].begin, hits[i].end);
  return 0;
}
