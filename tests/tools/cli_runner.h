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
// Runs it with `args` (no shell), waits, and returns its exit code and output.
CliResult RunMotiondb(const std::vector<std::string>& args);

}  // namespace motiondb::testing
