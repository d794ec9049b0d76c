// Running the motiondb binary from tests: exit status and captured output.
#pragma once

#include <string>
#include <vector>

namespace motiondb::testing {

struct CliResult {
  int exit_code = -1;
  std::string out, err;
};

struct RunOptions {
  // Run without the capabilities that let root ignore file permissions
  // (CAP_DAC_OVERRIDE, CAP_DAC_READ_SEARCH, CAP_FOWNER), so that permission
  // bits bind it as they bind any user. Needs CAP_SETPCAP (root has it).
  bool without_permission_override = false;
  // Feed this to the command's standard input (default: nothing), or the
  // file `stdin_path` when it is set.
  std::string input;
  std::string stdin_path;
};

// The motiondb binary of this build.
std::string MotiondbBinary();
// Runs it with `args` (no shell), waits, and returns its exit code and output.
CliResult RunMotiondb(const std::vector<std::string>& args, const RunOptions& options = {});
// The same with its standard input read from the file `stdin_path`.
CliResult RunMotiondb(const std::vector<std::string>& args, const std::string& stdin_path);

}  // namespace motiondb::testing
