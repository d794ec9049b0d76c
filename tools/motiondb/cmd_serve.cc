// motiondb serve DB [--port N] [--host H]: a local web page over the database
// (tools/serve/server.h says what it serves and how it stays safe).
#include <csignal>
#include <cstdio>
#include <thread>

#include "tools/motiondb/cli.h"
#include "tools/serve/server.h"

namespace motiondb::cli {

namespace {

serve::WebServer* g_server = nullptr;

void StopOnSignal(int) {
  if (g_server) g_server->Stop();
}

}  // namespace

void AddServe(CLI::App& app, Outcome& out) {
  auto* cmd = app.add_subcommand("serve", "Serve a local web page to browse, play and query the database");
  auto db_path = std::make_shared<std::string>();
  auto options = std::make_shared<serve::ServeOptions>();
  cmd->add_option("DB", *db_path, "Database directory")->required();
  cmd->add_option("--port", options->port, "TCP port (0: any free port)")->capture_default_str()->check(WholeIn(0, 65535));
  cmd->add_option("--host", options->host,
                  "Address to listen on; anything but 127.0.0.1 lets other machines read the database")
      ->capture_default_str();
  cmd->add_option("--threads", options->threads, "Requests served at once")->capture_default_str()->check(WholeIn(1, 64));
  cmd->callback([&out, db_path, options] {
    std::unique_ptr<serve::WebServer> server;
    Status s = serve::WebServer::Create(*db_path, *options, &server);
    if (s.ok()) s = server->Bind();
    if (!s.ok()) return void(out.exit_code = Report("serve", s));
    if (!serve::WebServer::HasThree())
      std::fprintf(stderr, "motiondb serve: three.js was not fetched when motiondb was built: the page has no 3D view\n");
    const std::string host = options->host.find(':') != std::string::npos ? "[" + options->host + "]" : options->host;
    std::printf("serving %s read-only at http://%s:%d/ (Ctrl-C stops)\n", Printable(*db_path).c_str(),
                Printable(host).c_str(), server->port());
    std::fflush(stdout);
    g_server = server.get();
    std::signal(SIGINT, StopOnSignal);
    std::signal(SIGTERM, StopOnSignal);
    s = server->Run();
    g_server = nullptr;
    if (!s.ok()) return void(out.exit_code = Report("serve", s));
  });
}

}  // namespace motiondb::cli
