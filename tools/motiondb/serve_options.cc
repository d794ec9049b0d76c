#include "tools/motiondb/serve_options.h"

#include "tools/motiondb/cli_args.h"

namespace motiondb::cli {

void AddServeOptions(CLI::App& cmd, ServeArgs* args) {
  serve::ServeOptions& o = args->options;
  cmd.add_option("DB", args->db_path, "Database directory")->required();
  cmd.add_option("--port", o.port, "TCP port (0: any free port)")->capture_default_str()->check(WholeIn(0, 65535));
  cmd.add_option("--host", o.host, "Address to listen on; anything but 127.0.0.1 lets other machines read the database")
      ->capture_default_str();
  cmd.add_option("--threads", o.threads, "Requests served at once")->capture_default_str()->check(WholeIn(1, 64));
}

std::vector<std::string> ServeArgv(const ServeArgs& args) {
  const serve::ServeOptions& o = args.options;
  // The database last, after "--", so that a path starting with '-' stays a path.
  return {"--port", std::to_string(o.port), "--host", o.host, "--threads", std::to_string(o.threads), "--",
          args.db_path};
}

}  // namespace motiondb::cli
