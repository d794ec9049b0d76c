// WebServer: `motiondb serve`, a local web page over one database and the JSON
// API behind it (tools/serve/README.md lists the routes).
//
// Safe by default: it binds 127.0.0.1 unless told otherwise and answers only
// requests whose Host names that address (so a web page elsewhere cannot
// reach it through DNS rebinding); it opens the database read-only; no route
// takes a path: files come from the binary and sequences by id or name; a bad
// request gets a 4xx with {"error": "..."}; request sizes, frames per
// response, hits per query and concurrent work are bounded (ServeOptions).
// Every request reads in its own snapshot, so captures another process
// ingests appear on the next request.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "motiondb/database.h"
#include "motiondb/status.h"

namespace motiondb::serve {

struct ServeOptions {
  std::string host = "127.0.0.1";
  int port = 8080;          // 0: any free port (see WebServer::port)
  int threads = 4;          // requests served at once; the rest wait in the queue
  // Bounds per request. 20,000 frames is 11 minutes at 30 fps, ~12 MB of JSON
  // for a 30-joint skeleton; a longer sequence is read in ranges or with a step.
  uint32_t max_frames = 20000;
  uint32_t max_top = 50;              // hits of one query
  uint32_t max_example_frames = 20000;
  uint32_t max_list = 5000;           // sequences in one listing page
  // Evaluation: at most this many queries (every k-th labelled sequence above it).
  uint32_t max_eval_queries = 200;
};

class WebServer {
 public:
  // Opens the database at `db_path` read-only and prepares the routes.
  static Status Create(const std::filesystem::path& db_path, const ServeOptions& options,
                       std::unique_ptr<WebServer>* out);
  ~WebServer();

  // Binds host:port; IOError when it cannot (port taken, bad host).
  Status Bind();
  // The bound port (after Bind).
  int port() const;
  // Serves until Stop(); returns when stopped.
  Status Run();
  // Stops a running server from any thread.
  void Stop();
  bool running() const;
  // Whether three.js was compiled in (else the page shows no 3D view).
  static bool HasThree();

  struct Impl;

 private:
  explicit WebServer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace motiondb::serve
