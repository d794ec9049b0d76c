// motiondb: the command-line tool. Each subcommand is a thin layer over library
// calls (see tools/motiondb/cmd_*.cc); this file only wires them up.
#include <iostream>

#include "motiondb/version.h"
#include "tools/motiondb/cli.h"

int main(int argc, char** argv) {
  using namespace motiondb::cli;
  CLI::App app{"motiondb: an embedded database of human motion capture"};
  app.set_version_flag("-V,--version", MOTIONDB_VERSION_STRING);
  app.require_subcommand(1);
  Outcome outcome;
  AddInit(app, outcome);
  AddIngest(app, outcome);
  AddList(app, outcome);
  AddShow(app, outcome);
  AddExport(app, outcome);
  AddRemove(app, outcome);
  AddStat(app, outcome);
  AddDump(app, outcome);
  AddVerify(app, outcome);
  AddSynth(app, outcome);
  AddVariants(app, outcome);
  AddSkeleton(app, outcome);
  AddIndex(app, outcome);
  AddSegments(app, outcome);
  AddQuery(app, outcome);
  AddEval(app, outcome);
  AddRender(app, outcome);
  AddServe(app, outcome);
  AddBackup(app, outcome);
  AddRecover(app, outcome);
  AddLoad(app, outcome);
  // A usage error is one line, like every other error: the command, CLI11's
  // reason (which option, which range), and where to read more.
  app.failure_message([](const CLI::App* top, const CLI::Error& e) {
    std::string command = "motiondb";
    for (const CLI::App* at = top; at != nullptr;) {
      const std::vector<CLI::App*> chosen = at->get_subcommands();
      at = chosen.empty() ? nullptr : chosen.front();
      if (at != nullptr) command += " " + at->get_name();
    }
    return command + ": " + motiondb::Printable(e.what()) + " (see " + command + " --help)\n";
  });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" with exit code 0.
    int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitUsage;
  }
  return outcome.exit_code;
}
