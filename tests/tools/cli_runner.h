// Running the motiondb binary from tests: exit status and captured output.
#pragma once

#include <string>
#include <vector>

namespace motiondb::testing {

struct CliResult {
  int exit_code = -1;
  std::string out, err;
};

// The motiondb binary of this build.
std::string MotiondbBinary();
// Runs it with `args` (no shell), its standard input read from the file
// `stdin_path` (default: /dev/null), waits, and returns its exit code and output.
CliResult RunMotiondb(const std::vector<std::string>& args, const std::string& stdin_path = "/dev/null");

}  // namespace motiondb::testing
