// The command line of `motiondb serve`, shared by the `motiondb` CLI, which
// checks it and runs the server program, and by that program,
// `motiondb-serve` (tools/serve/serve_main.cc), installed beside it.
//
// Why the server is a program of its own: the web server library
// (cpp-httplib) brings OpenSSL, brotli and zlib, and linking them into
// `motiondb` made every command pay for loading them (~250 page faults, a
// third of a 2,700-capture `motiondb query` process; docs/experiments.md).
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "tools/serve/server.h"

namespace motiondb::cli {

struct ServeArgs {
  std::string db_path;
  serve::ServeOptions options;
};

// Declares serve's arguments and options on `cmd`, read into *args.
void AddServeOptions(CLI::App& cmd, ServeArgs* args);

// The arguments that give `motiondb-serve` the same `args` (its argv after
// the program name).
std::vector<std::string> ServeArgv(const ServeArgs& args);

}  // namespace motiondb::cli
