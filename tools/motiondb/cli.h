// Shared pieces of the `motiondb` subcommands: exit statuses, error output,
// opening a database, a progress bar, JSON output (argument checks:
// cli_args.h).
//
// Exit status: 0 success, 1 a failed operation, 2 bad usage. Errors go to
// stderr as one line "motiondb <command>: <message>", usage errors included;
// warnings as lines "motiondb <command>: warning: <message>".
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "motiondb/database.h"
#include "motiondb/printable.h"
#include "motiondb/status.h"
#include "tools/motiondb/cli_args.h"

namespace motiondb::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;
inline constexpr int kExitUsage = 2;

// What every subcommand's callback sets.
struct Outcome {
  int exit_code = kExitOk;
};

// Prints "motiondb <command>: <status message>" to stderr, the message made
// Printable (so a name in it cannot act on the terminal or break the line);
// returns the exit code (2 for InvalidArgument raised by the command line
// itself is the caller's call).
int Report(std::string_view command, const Status& status);
// Prints "motiondb <command>: warning: <message>" to stderr, Printable.
void Warn(std::string_view command, std::string_view message);

// Opens an existing database (read-only when `read_only`).
Status OpenDatabase(const std::string& path, bool read_only, std::unique_ptr<Database>* db);

// Parses --where KEY=VALUE arguments (each needs a non-empty key and a '=').
Status ParseWhere(const std::vector<std::string>& args, Tags* out);

// A one-line progress bar on stderr, drawn only when stderr is a terminal;
// `detail` (a file name) is shown Printable.
class ProgressBar {
 public:
  explicit ProgressBar(std::string label);
  ~ProgressBar();
  void Update(size_t done, size_t total, std::string_view detail = {});
  void Finish();

 private:
  std::string label_;
  bool enabled_;
  bool drawn_ = false;
  int64_t last_draw_ms_ = 0;
};

// Registration of each subcommand (one file each).
void AddInit(CLI::App& app, Outcome& out);
void AddIngest(CLI::App& app, Outcome& out);
void AddList(CLI::App& app, Outcome& out);
void AddShow(CLI::App& app, Outcome& out);
void AddExport(CLI::App& app, Outcome& out);
void AddRemove(CLI::App& app, Outcome& out);
void AddStat(CLI::App& app, Outcome& out);
void AddDump(CLI::App& app, Outcome& out);
void AddVerify(CLI::App& app, Outcome& out);
void AddSynth(CLI::App& app, Outcome& out);
void AddVariants(CLI::App& app, Outcome& out);
void AddSkeleton(CLI::App& app, Outcome& out);
void AddIndex(CLI::App& app, Outcome& out);
void AddSegments(CLI::App& app, Outcome& out);
void AddQuery(CLI::App& app, Outcome& out);
void AddEval(CLI::App& app, Outcome& out);
void AddRender(CLI::App& app, Outcome& out);
void AddServe(CLI::App& app, Outcome& out);
void AddBackup(CLI::App& app, Outcome& out);
void AddRecover(CLI::App& app, Outcome& out);
void AddLoad(CLI::App& app, Outcome& out);

// Reads a whole (small) file, such as a mapping file; IOError naming it.
Status ReadTextFile(const std::string& path, std::string* out);

// Writes `j` to stdout, indented, and a newline. Names and tags are stored as
// the bytes the capture gave, but JSON text must be UTF-8: bytes that are not
// are shown as U+FFFD (as `dump` does); the stored bytes are unchanged.
void PrintJson(const nlohmann::json& j);

// JSON of a sequence, shared by ls/show.
nlohmann::json SequenceJson(const SequenceInfo& info);

}  // namespace motiondb::cli
