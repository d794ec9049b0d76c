#include "motiondb/ingest.h"

#include <glob.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <system_error>

#include "engine/ingest/pipeline.h"
#include "engine/io/import.h"

namespace motiondb::ingest {

namespace fs = std::filesystem;

namespace {

void PlanDirectory(const fs::path& dir, std::vector<PlannedFile>* out) {
  std::vector<PlannedFile> found;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, fs::directory_options::skip_permission_denied, ec);
       !ec && it != fs::end(it); it.increment(ec)) {
    if (!it->is_regular_file(ec) || !io::IsCaptureFile(it->path())) continue;
    found.push_back({it->path(), it->path().lexically_relative(dir).generic_string()});
  }
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  out->insert(out->end(), found.begin(), found.end());
}

Status PlanGlob(const std::string& pattern, std::vector<PlannedFile>* out) {
  glob_t g{};
  int rc = glob(pattern.c_str(), 0, nullptr, &g);
  if (rc != 0) {
    globfree(&g);
    return Status::NotFound(pattern + ": no such file or directory");
  }
  for (size_t i = 0; i < g.gl_pathc; ++i) {
    fs::path p(g.gl_pathv[i]);
    if (fs::is_directory(p)) PlanDirectory(p, out);
    else if (io::IsCaptureFile(p)) out->push_back({p, p.filename().string()});
  }
  globfree(&g);
  return Status::OK();
}

// The ingest options of a capture imported from `file` under `name`: its
// labels (its own row, else its file's: a file's row labels all its
// captures) and the common tags.
IngestOptions OptionsFor(const PlannedFile& file, const std::string& name, const BulkOptions& options) {
  IngestOptions ingest;
  ingest.name = name;
  ingest.source_path = file.path.string();
  ingest.body_mapping = options.body_mapping;
  if (options.labels) {
    const Tags* t = options.labels->find(name);
    if (t == nullptr) t = options.labels->find(file.name);
    if (t) ingest.tags = *t;
  }
  ingest.tags.insert(ingest.tags.end(), options.tags.begin(), options.tags.end());
  return ingest;
}

// The database itself failed (a full disk, an I/O error, damage): every
// later capture would fail the same way, so the ingest stops at this one.
bool StopsIngest(const Status& s) { return s.IsIOError() || s.IsCorruption(); }

// Ingests `motion`, imported from outcome->file, under outcome->name; sets
// outcome->status, result and frames.
void IngestImported(Database& db, const Motion& motion, const BulkOptions& options, FileOutcome* outcome) {
  const PlannedFile& file = *outcome->file;
  outcome->frames = motion.frame_count;
  // Database::Ingest names the sequence in its errors; name the file too.
  outcome->status = db.Ingest(motion, OptionsFor(file, outcome->name, options), &outcome->result);
  outcome->stops = StopsIngest(outcome->status);
  if (!outcome->status.ok()) outcome->status = outcome->status.WithContext(file.path.string());
}

// Imports file `file` and prepares each of its captures (a worker's job).
void PrepareFile(const Database& db, const PlannedFile& file, const BulkOptions& options,
                 std::vector<PipelineItem>* items) {
  std::error_code ec;
  const uint64_t bytes = fs::file_size(file.path, ec);
  std::vector<io::ImportedCapture> captures;  // one per file, one per animation of a glTF
  io::ImportWarnings warnings;
  io::ImportOptions import = options.import;
  import.warnings = &warnings;
  const Status imported = io::ImportCaptures(file.path, import, &captures);
  if (!imported.ok()) captures.clear();
  items->resize(std::max<size_t>(captures.size(), 1));
  for (size_t c = 0; c < items->size(); ++c) {
    FileOutcome& outcome = (*items)[c].outcome;
    outcome.file = &file;
    outcome.name = file.name + (imported.ok() ? captures[c].suffix : "");
    outcome.bytes = c == 0 ? bytes : 0;  // a file's bytes count once
    if (c == 0) outcome.warnings = std::move(warnings);  // and its warnings are told once
    outcome.status = imported;
    if (!imported.ok()) continue;
    outcome.frames = captures[c].motion.frame_count;
    outcome.status = db.Prepare(std::move(captures[c].motion), OptionsFor(file, outcome.name, options),
                                &(*items)[c].prepared);
    outcome.stops = StopsIngest(outcome.status);
    // Prepare names the sequence in its errors; name the file too.
    if (!outcome.status.ok()) outcome.status = outcome.status.WithContext(file.path.string());
  }
}

// Adds one outcome to the summary; keeps the first failure.
void Count(const FileOutcome& outcome, BulkSummary* summary, Status* first_failure) {
  if (!outcome.status.ok()) {
    ++summary->failed;
    if (first_failure->ok()) *first_failure = outcome.status;
  } else if (outcome.result.duplicate) {
    ++summary->duplicates;
  } else {
    ++summary->ingested;
    summary->frames += outcome.frames;
    summary->bytes += outcome.bytes;
  }
}

}  // namespace

Status PlanPaths(const std::vector<std::string>& paths, std::vector<PlannedFile>* out) {
  out->clear();
  for (const std::string& arg : paths) {
    std::error_code ec;
    fs::path p(arg);
    if (fs::is_directory(p, ec)) PlanDirectory(p, out);
    else if (fs::is_regular_file(p, ec)) out->push_back({p, p.filename().string()});
    else MOTIONDB_RETURN_IF_ERROR(PlanGlob(arg, out));
  }
  return Status::OK();
}

Status IngestFiles(Database& db, const std::vector<PlannedFile>& files, const BulkOptions& options,
                   const ProgressFn& progress, BulkSummary* summary) {
  *summary = BulkSummary();
  const auto start = std::chrono::steady_clock::now();
  Status first_failure;
  size_t reported_files = 0;
  bool stopped = false;
  // The capture that stops the run (a failed transaction's first) is
  // reported and counted with its error, so first_failure has it already.
  const Status written = RunIngestPipeline(
      db, files.size(),
      [&](size_t f, std::vector<PipelineItem>* items) { PrepareFile(db, files[f], options, items); },
      [&](const PipelineItem& item, size_t f) {
        Count(item.outcome, summary, &first_failure);
        reported_files = f + 1;
        stopped = stopped || item.outcome.stops;
        if (progress) progress(item.outcome, f + 1, files.size());
      });
  if (stopped) summary->not_attempted = files.size() - reported_files;
  summary->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return first_failure.ok() ? written : first_failure;
}

Status IngestStream(Database& db, std::FILE* stream, const PlannedFile& source,
                    std::optional<SourceFormat> format, const BulkOptions& options, const ProgressFn& progress,
                    BulkSummary* summary) {
  *summary = BulkSummary();
  const auto start = std::chrono::steady_clock::now();
  const std::string where = source.path.string();
  FileOutcome outcome;
  outcome.file = &source;
  outcome.name = source.name;
  std::string text;
  Motion motion;
  outcome.status = io::ReadStream(stream, where, options.import.limits, &text);
  outcome.bytes = text.size();
  if (outcome.status.ok() && !format) {
    format = io::SniffFormat(text);
    if (!format)
      outcome.status = Status::InvalidArgument(
          where + ": not a BVH, AMC or glTF capture (BVH begins with HIERARCHY; AMC with :FULLY-SPECIFIED, "
                  ":DEGREES or a frame number; glTF with a GLB header or '{'); name its format");
  }
  io::ImportOptions import = options.import;
  import.warnings = &outcome.warnings;
  if (outcome.status.ok()) outcome.status = io::ImportText(text, *format, where, import, &motion);
  text = std::string();  // the motion holds what is needed: free the text before the write
  if (outcome.status.ok()) IngestImported(db, motion, options, &outcome);
  Status failure;
  Count(outcome, summary, &failure);
  if (progress) progress(outcome, 1, 1);
  summary->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return failure;
}

}  // namespace motiondb::ingest
