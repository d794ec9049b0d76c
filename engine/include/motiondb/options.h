// Options for opening a database, ingesting captures and building the index.
// Plain structs with defaults that suit most users; every field says what it
// changes. Each default is written once, here (or in query.h for queries):
// the engine and the CLI read these constants, never a copy of the number.
//
// Thread safety: plain values.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace motiondb {

struct OpenOptions {
  // Create the directory and an empty database when there is none.
  bool create_if_missing = false;
  // Fail with AlreadyExists when a database is already there.
  bool error_if_exists = false;
  // Open without the right to write (many processes may read at once either way).
  bool read_only = false;
};

using Tags = std::vector<std::pair<std::string, std::string>>;

// Whether `tags` hold every (key, value) pair of `where` (an empty `where`
// matches everything): the rule of QueryOptions::where and `ls --where`.
bool TagsMatch(const Tags& tags, const Tags& where);

struct IngestOptions {
  // The sequence's name: unique within the database (ingest refuses a second
  // capture under a name already taken). Conventionally the file's path relative
  // to the folder that was ingested.
  std::string name;
  // Free key/value labels ("content" = "walk", "style" = "active", ...).
  Tags tags;
  // Where the capture came from (informational).
  std::string source_path;
  // The text of a joint mapping file (engine/body/README.md) that overrides
  // the built-in rules for mapping the skeleton onto the body; empty: none.
  // The landmarks it picks are stored with the sequence and used by the index.
  std::string body_mapping;
};

// The pattern angle of an index built without one: the QT cluster diameter
// as the angle every bone of a part may turn through a whole segment and still
// be the same pattern. 30 degrees puts every member within about 15 degrees
// of its representative, the scale of rest-pose and marker-placement
// differences between studios (engine/pattern/threshold.h says why).
inline constexpr double kDefaultPatternAngleDegrees = 30.0;
// The exact-QT segment limit per node of an index built without one; chosen
// by build time and memory against retrieval (engine/index/params.h,
// docs/experiments.md).
inline constexpr uint32_t kDefaultQtExactLimit = 2048;
// The memory limit of an index build without one, as a fraction of the memory
// this process may use (physical memory, or its cgroup's limit when lower):
// half leaves the other half to the page cache that holds the mapped database
// and to the other processes of the machine.
inline constexpr double kDefaultMemoryLimitFraction = 0.5;

struct IndexBuildOptions {
  // The QT cluster diameter as a per-bone angle in degrees (0: the index's own,
  // or kDefaultPatternAngleDegrees for a first build). Smaller gives more,
  // finer patterns. A rebuild keeps the index's own parameters unless set.
  double pattern_angle_degrees = 0;
  // At most this many segments of a node are clustered by one exact QT run;
  // above it, QT runs on a fair sample of the captures (a prefix of a hash
  // order of their ids), every other segment joins its nearest pattern as at
  // ingest, and those that join none are clustered by QT in rounds of at most
  // this many. 0: the index's own limit, or kDefaultQtExactLimit.
  uint32_t qt_exact_limit = 0;
  // Threads that decode and analyse captures (0: one per core). The index
  // built is the same for every count.
  uint32_t threads = 0;
  // The build estimates its peak memory before it starts
  // (Database::EstimateIndexBuild) and refuses, with ResourceLimit and before
  // it writes anything, when the memory it would allocate is above this many
  // bytes. 0: kDefaultMemoryLimitFraction of the memory this process may use.
  uint64_t memory_limit_bytes = 0;
  // Captures whose index records one write transaction of the build holds
  // (0: the default, 1,024). The index is written beside the old one and
  // published by a last transaction, so readers, and a build that dies
  // midway, see the old index whole whatever the count; it bounds the
  // memory of LMDB's dirty pages. The index built is the same for every count.
  uint32_t write_batch_sequences = 0;
};

}  // namespace motiondb
