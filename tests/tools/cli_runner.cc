#include "tools/cli_runner.h"

#include <fcntl.h>
#include <linux/capability.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "testing/test_env.h"

namespace motiondb::testing {

std::string MotiondbBinary() { return (BinaryDir() / "tools" / "motiondb" / "motiondb").string(); }

namespace {
std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

CliResult RunMotiondb(const std::vector<std::string>& args, const RunOptions& options) {
  TempDir tmp;
  const std::string out_path = (tmp.path() / "out").string(), err_path = (tmp.path() / "err").string();
  const std::string in_path = options.stdin_path.empty() ? (tmp.path() / "in").string() : options.stdin_path;
  if (options.stdin_path.empty()) {
    std::ofstream in(in_path, std::ios::binary);
    in << options.input;
  }
  std::vector<char*> argv;
  std::string bin = MotiondbBinary();
  argv.push_back(bin.data());
  std::vector<std::string> copy = args;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = fork();
  if (pid == 0) {
    int in = open(in_path.c_str(), O_RDONLY);
    if (in < 0) _exit(126);
    int out = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    int err = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(in, 0);
    dup2(out, 1);
    dup2(err, 2);
    if (options.without_permission_override) {
      // Dropped from the bounding set, they are gone from the program exec'd.
      for (int cap : {CAP_DAC_OVERRIDE, CAP_DAC_READ_SEARCH, CAP_FOWNER})
        if (prctl(PR_CAPBSET_DROP, cap, 0, 0, 0) != 0) _exit(126);
    }
    execv(bin.c_str(), argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = Slurp(out_path);
  r.err = Slurp(err_path);
  return r;
}

CliResult RunMotiondb(const std::vector<std::string>& args, const std::string& stdin_path) {
  RunOptions options;
  options.stdin_path = stdin_path;
  return RunMotiondb(args, options);
}

}  // namespace motiondb::testing
