// Ingesting many captures: files, folders and globs with tags from label
// tables — what `motiondb ingest` does, as library calls, so tools and
// embedders share one implementation.
//
//   std::vector<motiondb::ingest::PlannedFile> files;
//   motiondb::Status s = motiondb::ingest::PlanPaths({"captures/"}, &files);
//   motiondb::ingest::BulkSummary summary;
//   if (s.ok()) s = motiondb::ingest::IngestFiles(*db, files, {}, nullptr, &summary);
//
// A bad file is reported with its reason and skipped, the others still
// ingest, and nothing of the bad one is written. Files are read, parsed,
// compressed and analysed on every core, and stored in file order by one
// writer, several captures per transaction: each commit stores every capture
// that was ready when the one before it ended, at most kMaxGroupCaptures
// (or kMaxGroupBytes of compressed frames) — one fsync for all of them. A
// group whose transaction fails (a full disk) is stored again one capture
// per transaction, so the ingest stops at the first capture that does not
// fit, not at the first group.
// What a crash (a kill, a power cut) can lose: the captures of the commit in
// flight, at most kMaxGroupCaptures, none of them reported yet. A capture is
// reported through `progress` only once its transaction has committed, so
// every capture reported as ingested survives a crash, and the captures
// stored are always those of a prefix of the files; running the same ingest
// again stores the rest (the stored ones come back as duplicates).
//
// Label tables are TSV files whose header names the columns and whose first
// column is a sequence name (the format of the Bandai Namco dataset's
// labels.tsv):
//
//   file<TAB>content<TAB>style
//   dataset-1/dataset-1_bow_active_001.bvh<TAB>bow<TAB>active
//
// Each row becomes the tags {content: bow, style: active} of the sequence named
// in its first column. Blank lines and lines starting with '#' are skipped.
//
// Thread safety: IngestFiles writes through the Database (which serializes
// writers); a LabelTable is a plain value, safe to read from many threads.
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "motiondb/database.h"
#include "motiondb/import.h"
#include "motiondb/motion.h"
#include "motiondb/options.h"
#include "motiondb/status.h"

namespace motiondb::ingest {

struct LabelTable {
  std::vector<std::string> columns;    // header, first column included
  std::map<std::string, Tags> rows;    // name -> tags of the other columns

  // The tags for `name`, or null when the table has no row for it.
  const Tags* find(std::string_view name) const;
};

// Parses TSV text into *out. InvalidArgument naming `source` and the line for
// a wrong column count, a duplicate name or an empty header.
Status ParseLabels(std::string_view text, std::string_view source, LabelTable* out);
// The same for a file; NotFound / IOError when it cannot be read.
Status ReadLabels(const std::filesystem::path& path, LabelTable* out);

struct PlannedFile {
  std::filesystem::path path;
  std::string name;  // path relative to the folder given, or the file name
};

// Expands command-line paths into *out: a file is itself (named by its file
// name), a directory is every capture file below it (io::IsCaptureFile;
// recursively, named by its path relative to the directory, sorted), anything
// else is a glob pattern. NotFound names a path that matches nothing.
Status PlanPaths(const std::vector<std::string>& paths, std::vector<PlannedFile>* out);

// The most captures, and compressed frame bytes, IngestFiles stores in one
// transaction: groups only form while the writer waits for a commit (its
// fsync took up to ~100 ms on this project's shared disk), and 64 captures
// are minutes of takes, enough to amortise one, while bounding what a crash
// can take back (docs/experiments.md, "Ingest").
inline constexpr size_t kMaxGroupCaptures = 64;
inline constexpr uint64_t kMaxGroupBytes = uint64_t{64} << 20;

struct BulkOptions {
  io::ImportOptions import;
  const LabelTable* labels = nullptr;  // tags by sequence name (not owned; may be null)
  Tags tags;                           // added to every sequence
  std::string body_mapping;            // mapping file text (IngestOptions::body_mapping)
};

// One outcome per capture: a glTF file of several animations gives several
// (named file->name + "#<animation>", docs/gltf.md), every other file one.
struct FileOutcome {
  const PlannedFile* file = nullptr;
  std::string name;       // the sequence's name
  Status status;          // why it was skipped, when not OK
  io::ImportWarnings warnings;  // lines the reader skipped (import.h), also when not OK
  IngestResult result;
  uint32_t frames = 0;
  uint64_t bytes = 0;     // size of the file read
  bool stops = false;     // the database failed (IOError, Corruption): no later file is tried
};

struct BulkSummary {
  size_t ingested = 0, duplicates = 0, failed = 0;
  size_t not_attempted = 0;  // files left when the database failed (FileOutcome::stops)
  uint64_t frames = 0, bytes = 0;
  double seconds = 0;
};

// Called after each file with its outcome and how many of `total` are done.
using ProgressFn = std::function<void(const FileOutcome& outcome, size_t done, size_t total)>;

// Imports and ingests every file, in order (see the top of this file for
// the transactions). Returns OK when every file was ingested or found
// already stored; otherwise the first failure. Every outcome is reported
// through `progress` (which may be empty), on the calling thread, in file
// order, after its commit. A bad file is skipped; a failure of the database
// itself (a full disk, an I/O error, damage: FileOutcome::stops) ends the
// ingest: the captures of the failed transaction are reported with the
// error, later files are not attempted (BulkSummary::not_attempted).
Status IngestFiles(Database& db, const std::vector<PlannedFile>& files, const BulkOptions& options,
                   const ProgressFn& progress, BulkSummary* summary);

// Reads one capture from `stream` (standard input: `ingest DB -`) and ingests
// it as IngestFiles ingests a file: under source.name, with its labels and the
// common tags, in one transaction. source.path names the stream in errors and
// is recorded as the sequence's source ("<stdin>"). The format is `format`, or
// what io::SniffFormat finds (InvalidArgument when it finds none); an AMC
// needs options.import.asf_override. The stream is read to its end, at most
// options.import.limits.max_file_bytes (ResourceLimit beyond). The outcome is
// reported through `progress` as one file; returns its status.
Status IngestStream(Database& db, std::FILE* stream, const PlannedFile& source,
                    std::optional<SourceFormat> format, const BulkOptions& options, const ProgressFn& progress,
                    BulkSummary* summary);

}  // namespace motiondb::ingest
