// motiondb ingest DB PATH... [--labels TSV] [--tag K=V]... [--asf FILE] [--map FILE]
// motiondb ingest DB - --name NAME [--format bvh|asf-amc]: one capture from stdin
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <optional>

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
  std::string name;    // with "-": the sequence's name
  std::string format;  // with "-": bvh, asf-amc or gltf (default: sniffed)
  double gltf_fps = 0;
  bool quiet = false;
  bool verbose = false;
};

Status ParseTags(const std::vector<std::string>& raw, Tags* out) {
  for (const std::string& t : raw) {
    const size_t eq = t.find('=');
    if (eq == std::string::npos || eq == 0)
      return Status::InvalidArgument("--tag wants K=V, got '" + Printable(t) + "'");
    out->emplace_back(t.substr(0, eq), t.substr(eq + 1));
  }
  return Status::OK();
}

// "-" reads standard input; it must come alone, with --name. Sets *from_stdin.
Status CheckStdinArgs(const IngestArgs& args, bool* from_stdin, std::optional<SourceFormat>* format) {
  *from_stdin = std::find(args.paths.begin(), args.paths.end(), "-") != args.paths.end();
  if (!*from_stdin) {
    if (!args.name.empty() || !args.format.empty())
      return Status::InvalidArgument("--name and --format apply to '-' (standard input) only");
    return Status::OK();
  }
  if (args.paths.size() != 1) return Status::InvalidArgument("'-' (standard input) must be the only PATH");
  if (args.name.empty()) return Status::InvalidArgument("'-' (standard input) needs --name NAME");
  if (args.format == "bvh") *format = SourceFormat::kBvh;
  else if (args.format == "asf-amc") *format = SourceFormat::kAsfAmc;
  else if (args.format == "gltf") *format = SourceFormat::kGltf;
  else if (!args.format.empty())
    return Status::InvalidArgument("--format wants bvh, asf-amc or gltf, got '" + Printable(args.format) + "'");
  return Status::OK();
}

int Run(const IngestArgs& args) {
  bool from_stdin = false;
  std::optional<SourceFormat> format;
  Status s = CheckStdinArgs(args, &from_stdin, &format);
  if (!s.ok()) return Report("ingest", s), kExitUsage;
  ingest::BulkOptions options;
  options.import.asf_override = args.asf;
  options.import.gltf_frames_per_second = args.gltf_fps;
  s = ParseTags(args.tags, &options.tags);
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
  if (!from_stdin) s = ingest::PlanPaths(args.paths, &files);
  if (!s.ok()) return Report("ingest", s);
  std::unique_ptr<Database> db;
  s = OpenDatabase(args.db, false, &db);
  if (!s.ok()) return Report("ingest", s);

  ProgressBar bar("ingest");
  ingest::BulkSummary summary;
  // Every name is Printable: a file or sequence name cannot act on the terminal.
  const ingest::ProgressFn report = [&](const ingest::FileOutcome& o, size_t done, size_t total) {
    if (!o.warnings.empty()) bar.Finish();
    for (const std::string& w : o.warnings) Warn("ingest", w);
    if (!o.status.ok() && o.stops) {
      bar.Finish();
      std::cerr << "motiondb ingest: stopped: " << Printable(o.status.message()) << " (" << total - done
                << " files not ingested)\n";
    } else if (!o.status.ok()) {
      bar.Finish();
      std::cerr << "motiondb ingest: skipped " << Printable(o.status.message()) << "\n";
    } else if (args.verbose && !o.result.duplicate) {
      // Printed after the commit: a line here means the capture is durable.
      std::printf("ingested %s as %llu\n", Printable(o.name).c_str(), (unsigned long long)o.result.id);
      std::fflush(stdout);
    } else if (o.result.duplicate && !args.quiet) {
      bar.Finish();
      std::cerr << "motiondb ingest: " << Printable(o.name) << " is already stored as '"
                << Printable(o.result.duplicate_name) << "' (id " << o.result.id << ")\n";
    }
    bar.Update(done, total, o.name);
  };

  // The outcome of every capture is reported above; the returned status is
  // the first of those failures, counted in the summary below.
  if (from_stdin) {
    const ingest::PlannedFile source{"<stdin>", args.name};
    (void)ingest::IngestStream(*db, stdin, source, format, options, report, &summary);
  } else {
    (void)ingest::IngestFiles(*db, files, options, report, &summary);
  }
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
  cmd->footer(
      "Files are parsed, compressed and (with an index) analysed on every core and stored in file order, "
      "several captures per transaction (every capture ready when the previous commit ended, at most " +
      std::to_string(ingest::kMaxGroupCaptures) +
      "). A crash or kill loses at most the captures of the transaction in flight, none of which -v has "
      "printed: every capture printed as ingested is stored, the stored ones are always the first files, and "
      "running the same ingest again stores the rest (the stored ones are reported as duplicates). A failed "
      "write (a full disk) stops the ingest.");
  auto args = std::make_shared<IngestArgs>();
  cmd->add_option("DB", args->db, "Database directory")->required();
  cmd->add_option("PATH", args->paths, "BVH/AMC/glTF files, directories or glob patterns; - for one capture on stdin")
      ->required();
  cmd->add_option("--labels", args->labels, "TSV of labels; first column is the sequence name");
  cmd->add_option("--tag", args->tags, "Tag K=V added to every sequence (repeatable)");
  cmd->add_option("--asf", args->asf, "Skeleton for .amc files (default: the .asf beside each) and for AMC on stdin");
  cmd->add_option("--map", args->map, "Joint mapping file overriding the built-in body mapping");
  cmd->add_option("--gltf-fps", args->gltf_fps,
                  "Rate glTF animations with uneven keys are resampled at (default 30; even keys are kept)")
      ->check(RealIn(0.001, 10000));
  cmd->add_option("--name", args->name, "With -: the name of the capture read from stdin");
  cmd->add_option("--format", args->format, "With -: bvh, asf-amc or gltf (default: told from the bytes)");
  cmd->add_flag("-q,--quiet", args->quiet, "Do not report duplicates");
  cmd->add_flag("-v,--verbose", args->verbose, "Print a line for every capture once it is committed");
  cmd->callback([&out, args] { out.exit_code = Run(*args); });
}

}  // namespace motiondb::cli
