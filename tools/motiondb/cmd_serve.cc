// motiondb serve DB [--port N] [--host H] [--threads T]: a local web page
// over the database (tools/serve/server.h says what it serves and how it
// stays safe). The server is the program motiondb-serve beside this one
// (serve_options.h says why): this subcommand checks the command line, so
// that `motiondb serve --help` and its errors are those of every other
// subcommand, then runs it in this process's place.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "tools/motiondb/cli.h"
#include "tools/motiondb/serve_options.h"

namespace motiondb::cli {

namespace {

// The server program: motiondb-serve in this executable's directory.
Status ServerProgram(std::filesystem::path* out) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return Status::IOError("cannot find this program's directory: " + ec.message());
  *out = self.parent_path() / "motiondb-serve";
  return Status::OK();
}

// Replaces this process with the server; returns only when that fails.
Status RunServer(const ServeArgs& args) {
  std::filesystem::path program;
  MOTIONDB_RETURN_IF_ERROR(ServerProgram(&program));
  std::vector<std::string> argv_strings = ServeArgv(args);
  argv_strings.insert(argv_strings.begin(), "motiondb-serve");
  std::vector<char*> argv;
  for (std::string& a : argv_strings) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(nullptr);
  execv(program.c_str(), argv.data());
  return Status::IOError("cannot run " + program.string() + ": " + std::strerror(errno) +
                         " (motiondb serve runs the motiondb-serve installed beside motiondb)");
}

}  // namespace

void AddServe(CLI::App& app, Outcome& out) {
  auto* cmd = app.add_subcommand("serve", "Serve a local web page to browse, play and query the database");
  auto args = std::make_shared<ServeArgs>();
  AddServeOptions(*cmd, args.get());
  cmd->callback([&out, args] { out.exit_code = Report("serve", RunServer(*args)); });
}

}  // namespace motiondb::cli
