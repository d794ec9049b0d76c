// Options for opening a database and ingesting captures. Plain structs with
// defaults that suit most users; every field says what it changes.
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

}  // namespace motiondb
