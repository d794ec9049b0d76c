// motiondb-serve: the web server of `motiondb serve`, which checks the
// command line and runs this program in its place (tools/motiondb/
// serve_options.h says why it is a program of its own). Run by hand it takes
// the same arguments: motiondb-serve DB [--port N] [--host H] [--threads T].
#include <csignal>
#include <cstdio>

#include "tools/motiondb/cli.h"
#include "tools/motiondb/serve_options.h"
#include "tools/serve/server.h"

namespace {

motiondb::serve::WebServer* g_server = nullptr;

void StopOnSignal(int) {
  if (g_server) g_server->Stop();
}

int Serve(const motiondb::cli::ServeArgs& args) {
  using namespace motiondb;
  using cli::Report;
  std::unique_ptr<serve::WebServer> server;
  Status s = serve::WebServer::Create(args.db_path, args.options, &server);
  if (s.ok()) s = server->Bind();
  if (!s.ok()) return Report("serve", s);
  if (!serve::WebServer::HasThree())
    std::fprintf(stderr, "motiondb serve: three.js was not fetched when motiondb was built: the page has no 3D view\n");
  const std::string& host_option = args.options.host;
  const std::string host = host_option.find(':') != std::string::npos ? "[" + host_option + "]" : host_option;
  std::printf("serving %s read-only at http://%s:%d/ (Ctrl-C stops)\n", Printable(args.db_path).c_str(),
              Printable(host).c_str(), server->port());
  std::fflush(stdout);
  g_server = server.get();
  std::signal(SIGINT, StopOnSignal);
  std::signal(SIGTERM, StopOnSignal);
  s = server->Run();
  g_server = nullptr;
  return Report("serve", s);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace motiondb::cli;
  CLI::App app{"motiondb-serve: the web server of `motiondb serve` (runs as motiondb serve)"};
  ServeArgs args;
  AddServeOptions(app, &args);
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return "motiondb serve: " + motiondb::Printable(e.what()) + " (see motiondb serve --help)\n";
  });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitUsage;
  }
  return Serve(args);
}
