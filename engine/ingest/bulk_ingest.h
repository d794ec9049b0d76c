// Ingesting files, folders and globs: what `motiondb ingest` does, as a library
// call so tools and embedders share one implementation.
//
// Each capture is its own transaction: a bad file is reported with its reason
// and skipped, the others still ingest, and nothing of the bad one is written.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "engine/ingest/labels.h"
#include "engine/io/import.h"
#include "motiondb/database.h"
#include "motiondb/status.h"

namespace motiondb::ingest {

struct PlannedFile {
  std::filesystem::path path;
  std::string name;  // path relative to the folder given, or the file name
};

// Expands command-line paths: a file is itself (named by its file name), a
// directory is every capture file below it (recursively, named by its path
// relative to the directory, sorted), anything else is a glob pattern. NotFound
// names a path that matches nothing.
Status PlanPaths(const std::vector<std::string>& paths, std::vector<PlannedFile>* out);

struct BulkOptions {
  io::ImportOptions import;
  const LabelTable* labels = nullptr;  // tags by sequence name
  Tags tags;                           // added to every sequence
  std::string body_mapping;            // mapping file text (IngestOptions::body_mapping)
};

struct FileOutcome {
  const PlannedFile* file = nullptr;
  Status status;          // why it was skipped, when not OK
  IngestResult result;
  uint32_t frames = 0;
  uint64_t bytes = 0;     // size of the file read
};

struct BulkSummary {
  size_t ingested = 0, duplicates = 0, failed = 0;
  uint64_t frames = 0, bytes = 0;
  double seconds = 0;
};

using ProgressFn = std::function<void(const FileOutcome& outcome, size_t done, size_t total)>;

// Imports and ingests every file, in order. Returns OK when every file was
// ingested or found already stored; otherwise the first failure (all outcomes
// are reported through `progress` either way).
Status IngestFiles(Database& db, const std::vector<PlannedFile>& files, const BulkOptions& options,
                   const ProgressFn& progress, BulkSummary* summary);

}  // namespace motiondb::ingest
