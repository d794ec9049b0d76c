// motiondb ingest DB PATH... [--labels TSV] [--tag K=V]... [--asf FILE]
#include <cstdio>
#include <iostream>

#include "motiondb/body.h"
#include "motiondb/ingest.h"
#include "tools/motiondb/cli.h"

namespace motiondb::cli {

namespace {

struct IngestArgs {
  std::string db;
  std::vector<std::string> paths;
  std::string labels;
  std::vector<std::string> tags;
  std::string asf;
  std::string map;
  bool quiet = false;
  bool verbose = false;
};

Status ParseTags(const std::vector<std::string>& raw, Tags* out) {
  for (const std::string& t : raw) {
    const size_t eq = t.find('=');
    if (eq == std::string::npos || eq == 0) return Status::InvalidArgument("--tag wants K=V, got '" + t + "'");
    out->emplace_back(t.substr(0, eq), t.substr(eq + 1));
  }
  return Status::OK();
}

int Run(const IngestArgs& args) {
  ingest::BulkOptions options;
  options.import.asf_override = args.asf;
  Status s = ParseTags(args.tags, &options.tags);
  if (!s.ok()) return Report("ingest", s), kExitUsage;
  if (!args.map.empty()) {
    s = ReadTextFile(args.map, &options.body_mapping);
    // A bad mapping file is reported by its own name, before any ingest.
    if (s.ok()) s = body::CheckMappingFile(options.body_mapping, args.map);
    if (!s.ok()) return Report("ingest", s);
  }
  ingest::LabelTable labels;
  if (!args.labels.empty()) {
    s = ingest::ReadLabels(args.labels, &labels);
    if (!s.ok()) return Report("ingest", s);
    options.labels = &labels;
  }
  std::vector<ingest::PlannedFile> files;
  s = ingest::PlanPaths(args.paths, &files);
  if (!s.ok()) return Report("ingest", s);
  std::unique_ptr<Database> db;
  s = OpenDatabase(args.db, false, &db);
  if (!s.ok()) return Report("ingest", s);

  ProgressBar bar("ingest");
  ingest::BulkSummary summary;
  // Every file's outcome is reported below; the returned status is the first
  // of those failures, counted in the summary.
  (void)ingest::IngestFiles(*db, files, options,
                      [&](const ingest::FileOutcome& o, size_t done, size_t total) {
                        if (!o.status.ok()) {
                          bar.Finish();
                          std::cerr << "motiondb ingest: skipped " << o.status.message() << "\n";
                        } else if (args.verbose && !o.result.duplicate) {
                          // Printed after the commit: a line here means the capture is durable.
                          std::printf("ingested %s as %llu\n", o.file->name.c_str(),
                                      (unsigned long long)o.result.id);
                          std::fflush(stdout);
                        } else if (o.result.duplicate && !args.quiet) {
                          bar.Finish();
                          std::cerr << "motiondb ingest: " << o.file->name << " is already stored as '"
                                    << o.result.duplicate_name << "' (id " << o.result.id << ")\n";
                        }
                        bar.Update(done, total, o.file->name);
                      },
                      &summary);
  bar.Finish();
  const double mb = summary.bytes / 1e6;
  std::printf("ingested %zu, duplicates %zu, failed %zu: %llu frames, %.1f MB in %.2f s (%.0f frames/s, %.1f MB/s)\n",
              summary.ingested, summary.duplicates, summary.failed, (unsigned long long)summary.frames, mb,
              summary.seconds, summary.seconds > 0 ? summary.frames / summary.seconds : 0.0,
              summary.seconds > 0 ? mb / summary.seconds : 0.0);
  return summary.failed ? kExitFailed : kExitOk;
}

}  // namespace

void AddIngest(CLI::App& app, Outcome& out) {
  auto* cmd = app.add_subcommand("ingest", "Ingest capture files, directories (recursively) or globs");
  auto args = std::make_shared<IngestArgs>();
  cmd->add_option("DB", args->db, "Database directory")->required();
  cmd->add_option("PATH", args->paths, "BVH/AMC files, directories or glob patterns")->required();
  cmd->add_option("--labels", args->labels, "TSV of labels; first column is the sequence name");
  cmd->add_option("--tag", args->tags, "Tag K=V added to every sequence (repeatable)");
  cmd->add_option("--asf", args->asf, "Skeleton for .amc files (default: the .asf beside each)");
  cmd->add_option("--map", args->map, "Joint mapping file overriding the built-in body mapping");
  cmd->add_flag("-q,--quiet", args->quiet, "Do not report duplicates");
  cmd->add_flag("-v,--verbose", args->verbose, "Print a line for every capture once it is committed");
  cmd->callback([&out, args] { out.exit_code = Run(*args); });
}

}  // namespace motiondb::cli
