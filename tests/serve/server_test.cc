// The web server over HTTP: every route, with good and bad input, through a
// real socket (cpp-httplib's client), and captures ingested by another
// process while it serves.
#include <gtest/gtest.h>
#include <httplib.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "testing/test_env.h"
#include "tools/cli_runner.h"
#include "tools/serve/server.h"

namespace motiondb::serve {
namespace {

using nlohmann::json;
using testing::RunMotiondb;

class ServerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir();
    caps_ = (dir_->path() / "caps").string();
    db_ = (dir_->path() / "db").string();
    ASSERT_EQ(RunMotiondb({"synth", caps_, "--count", "9", "--seed", "7"}).exit_code, 0);
    ASSERT_EQ(RunMotiondb({"init", db_}).exit_code, 0);
    // Eight now; the ninth is ingested while the server runs.
    std::vector<std::string> args = {"ingest", db_, "--labels", caps_ + "/labels.tsv"};
    for (const auto& e : std::filesystem::directory_iterator(caps_))
      if (e.path().extension() == ".bvh" && e.path().filename().string().rfind("synth_000008", 0) != 0)
        args.push_back(e.path().string());
    ASSERT_EQ(RunMotiondb(args).exit_code, 0);
    ASSERT_EQ(RunMotiondb({"index", "build", db_}).exit_code, 0);
  }
  static void TearDownTestSuite() { delete dir_; }

  void Start(ServeOptions options = {}, const std::string& db = db_) {
    options.port = 0;
    ASSERT_TRUE(WebServer::Create(db, options, &server_).ok());
    ASSERT_TRUE(server_->Bind().ok());
    thread_ = std::thread([this] { EXPECT_TRUE(server_->Run().ok()); });
    // cpp-httplib 0.11 has no wait_until_ready: wait for is_running.
    for (int i = 0; i < 2000 && !server_->running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    ASSERT_TRUE(server_->running());
    client_ = std::make_unique<httplib::Client>("127.0.0.1", server_->port());
    client_->set_read_timeout(120);
  }
  void TearDown() override {
    if (server_) server_->Stop();
    if (thread_.joinable()) thread_.join();
  }
  // GET path: the status and the body parsed as JSON (null when not JSON).
  std::pair<int, json> Get(const std::string& path) {
    auto res = client_->Get(path.c_str());
    if (!res) return {-1, nullptr};
    return {res->status, json::parse(res->body, nullptr, false)};
  }
  // A refusal: the status, and an {"error"} body of one line.
  void ExpectRefused(const std::string& path, int status) {
    auto [code, body] = Get(path);
    EXPECT_EQ(code, status) << path;
    ASSERT_TRUE(body.is_object() && body.contains("error")) << path;
    EXPECT_EQ(body["error"].get<std::string>().find('\n'), std::string::npos) << path;
  }

  static testing::TempDir* dir_;
  static std::string caps_, db_;
  std::unique_ptr<WebServer> server_;
  std::thread thread_;
  std::unique_ptr<httplib::Client> client_;
};
testing::TempDir* ServerTest::dir_ = nullptr;
std::string ServerTest::caps_, ServerTest::db_;

TEST_F(ServerTest, ServesThePageFromTheBinaryAndNoPath) {
  Start();
  auto res = client_->Get("/");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_NE(res->get_header_value("Content-Type").find("text/html"), std::string::npos);
  EXPECT_NE(res->body.find("/static/app.js"), std::string::npos);
  EXPECT_NE(res->get_header_value("Content-Security-Policy").find("default-src 'self'"), std::string::npos);
  for (const char* f : {"/static/app.js", "/static/figure.js", "/static/style.css"}) {
    res = client_->Get(f);
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 200) << f;
    EXPECT_GT(res->body.size(), 500u) << f;
  }
  res = client_->Get("/static/three/three.module.js");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  if (WebServer::HasThree()) {
    EXPECT_GT(res->body.size(), 10000u);
  }
  ExpectRefused("/static/nope.js", 404);
  ExpectRefused("/static/../CMakeLists.txt", 404);
  ExpectRefused("/static/%2e%2e/%2e%2e/etc/passwd", 404);
  ExpectRefused("/etc/passwd", 404);
}

TEST_F(ServerTest, InfoBodyAndTags) {
  Start();
  auto [code, info] = Get("/api/info");
  ASSERT_EQ(code, 200);
  EXPECT_EQ(info["sequences"], 8);
  EXPECT_EQ(info["index"], true);
  auto [c2, body] = Get("/api/body");
  ASSERT_EQ(c2, 200);
  ASSERT_EQ(body["nodes"].size(), 18u);
  EXPECT_EQ(body["nodes"][0]["name"], "body");
  EXPECT_EQ(body["nodes"][0]["leaves"].size(), 10u);
  EXPECT_EQ(body["nodes"][10]["color"].get<std::string>().size(), 7u);
  auto [c3, tags] = Get("/api/tags");
  ASSERT_EQ(c3, 200);
  EXPECT_TRUE(tags.contains("content"));
}

TEST_F(ServerTest, SequencesListFiltersAndPages) {
  Start();
  auto [code, all] = Get("/api/sequences");
  ASSERT_EQ(code, 200);
  EXPECT_EQ(all["total"], 8);
  ASSERT_EQ(all["sequences"].size(), 8u);
  const json first = all["sequences"][0];
  EXPECT_TRUE(first.contains("id") && first.contains("name") && first.contains("frames") && first.contains("tags"));
  const std::string content = first["tags"]["content"];
  auto [c2, some] = Get("/api/sequences?tag=content%3D" + content);
  ASSERT_EQ(c2, 200);
  EXPECT_GE(some["total"].get<int>(), 1);
  for (const auto& s : some["sequences"]) EXPECT_EQ(s["tags"]["content"], content);
  auto [c3, page] = Get("/api/sequences?offset=2&limit=3");
  ASSERT_EQ(c3, 200);
  ASSERT_EQ(page["sequences"].size(), 3u);
  EXPECT_EQ(page["sequences"][0]["id"], all["sequences"][2]["id"]);
  auto [c4, named] = Get("/api/sequences?name=000003");
  ASSERT_EQ(c4, 200);
  EXPECT_EQ(named["total"], 1);
  ExpectRefused("/api/sequences?limit=abc", 400);
  ExpectRefused("/api/sequences?limit=-1", 400);
  ExpectRefused("/api/sequences?limit=99999999999", 400);
  ExpectRefused("/api/sequences?limit=100000", 413);
  ExpectRefused("/api/sequences?name=" + std::string(2000, 'x'), 400);
  auto [c5, one] = Get("/api/sequences/1");
  ASSERT_EQ(c5, 200);
  EXPECT_EQ(one["id"], 1);
  ExpectRefused("/api/sequences/999", 404);
  ExpectRefused("/api/sequences/abc", 404);
  ExpectRefused("/api/sequences/99999999999999999999", 400);
}

TEST_F(ServerTest, PositionsAreBoundedRangesOfFrames) {
  ServeOptions options;
  options.max_frames = 50;
  Start(options);
  auto [code, p] = Get("/api/sequences/2/positions?from=5&to=25");
  ASSERT_EQ(code, 200);
  EXPECT_EQ(p["first_frame"], 5);
  EXPECT_EQ(p["frame_count"], 20);
  ASSERT_EQ(p["frames"].size(), 20u);
  const size_t points = p["parents"].size();
  EXPECT_EQ(p["nodes"].size(), points);
  EXPECT_EQ(p["names"].size(), points);
  EXPECT_EQ(p["frames"][0].size(), points * 3);
  std::set<std::string> nodes(p["nodes"].begin(), p["nodes"].end());
  EXPECT_TRUE(nodes.count("left_hand") && nodes.count("right_foot") && nodes.count("head"));
  auto [c2, stepped] = Get("/api/sequences/2/positions?from=0&to=100&step=4");
  ASSERT_EQ(c2, 200);
  EXPECT_EQ(stepped["frames"].size(), 25u);
  ExpectRefused("/api/sequences/2/positions?from=0&to=100", 413);  // 100 frames, 50 allowed
  ExpectRefused("/api/sequences/2/positions?from=30&to=10", 400);
  ExpectRefused("/api/sequences/2/positions?from=999999&to=1000000", 400);
  ExpectRefused("/api/sequences/2/positions?from=x", 400);
  ExpectRefused("/api/sequences/424242/positions?from=0&to=10", 404);
}

TEST_F(ServerTest, PositionsBoundTheFramesReadAtAnyStep) {
  ServeOptions options;
  options.max_frames = 5;  // 5 sent, 80 read
  Start(options);
  EXPECT_EQ(Get("/api/sequences/2/positions?from=0&to=80&step=16").first, 200);
  ExpectRefused("/api/sequences/2/positions?from=0&to=100&step=25", 413);
}

TEST_F(ServerTest, SegmentsAndExport) {
  Start();
  auto [code, s] = Get("/api/sequences/3/segments?node=left_arm");
  ASSERT_EQ(code, 200);
  EXPECT_GT(s["segments"].size(), 0u);
  ExpectRefused("/api/sequences/3/segments?node=tail", 400);
  auto res = client_->Get("/api/sequences/3/export.bvh?from=10&to=40");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_EQ(res->body.rfind("HIERARCHY", 0), 0u);
  EXPECT_NE(res->body.find("Frames: 30"), std::string::npos);
  EXPECT_NE(res->get_header_value("Content-Disposition").find("_10-40.bvh"), std::string::npos);
  ExpectRefused("/api/sequences/3/export.bvh?from=40&to=10", 400);
}

TEST_F(ServerTest, QueryAnswersWhatQueryJsonAnswers) {
  Start();
  auto [code, q] = Get("/api/query?seq=4&frames=0:90&node=body&top=3");
  ASSERT_EQ(code, 200);
  ASSERT_GT(q["hits"].size(), 0u);
  EXPECT_LE(q["hits"].size(), 3u);
  const auto cli = RunMotiondb({"query", db_, "--seq", "4", "--frames", "0:90", "--top", "3", "--json"});
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  const json expected = json::parse(cli.out);
  for (const auto& [key, value] : expected.items()) EXPECT_TRUE(q.contains(key)) << key;
  ASSERT_EQ(q["hits"].size(), expected["hits"].size());
  for (size_t i = 0; i < q["hits"].size(); ++i) {
    EXPECT_EQ(q["hits"][i]["id"], expected["hits"][i]["id"]);
    EXPECT_EQ(q["hits"][i]["frames"], expected["hits"][i]["frames"]);
    for (const auto& [key, value] : expected["hits"][i].items()) EXPECT_TRUE(q["hits"][i].contains(key)) << key;
  }
  // By name, and a part.
  const std::string name = Get("/api/sequences/4").second["name"];
  auto [c2, byname] = Get("/api/query?seq=" + httplib::detail::encode_query_param(name) + "&node=left_arm_chain&top=2");
  ASSERT_EQ(c2, 200);
  EXPECT_EQ(byname["node"], "left_arm_chain");
  ExpectRefused("/api/query", 400);
  ExpectRefused("/api/query?seq=nope", 404);
  ExpectRefused("/api/query?seq=4&top=0", 400);
  ExpectRefused("/api/query?seq=4&top=1000", 400);
  ExpectRefused("/api/query?seq=4&node=tail", 400);
  ExpectRefused("/api/query?seq=4&frames=9:3", 400);
  ExpectRefused("/api/query?seq=4&frames=abc", 400);
  ExpectRefused("/api/query?seq=4&frames=100000:", 400);
}

// One frame rule, as the CLI's --frames: frames=A:B (query) and from/to
// (positions, export) select [A, B) with A < B <= the capture's frames; a
// range past the end is refused naming it and the frames, never clamped.
TEST_F(ServerTest, FrameRangesPastTheEndAreRefusedNotClamped) {
  Start();
  const json info = Get("/api/sequences/4").second;
  const uint32_t n = info["frames"];
  const std::string has = "which has frames 0:" + std::to_string(n);
  const std::string a = std::to_string(n - 5), past = std::to_string(n + 5);
  for (const std::string& path : {"/api/query?seq=4&frames=" + a + ":" + past, "/api/query?seq=4&frames=" + std::to_string(n) + ":",
                                  "/api/sequences/4/positions?from=" + a + "&to=" + past,
                                  "/api/sequences/4/positions?to=" + past,
                                  "/api/sequences/4/export.bvh?from=" + a + "&to=" + past}) {
    ExpectRefused(path, 400);
    const std::string error = Get(path).second["error"];
    EXPECT_NE(error.find(" are outside " + info["name"].get<std::string>() + ", " + has), std::string::npos)
        << path << ": " << error;
  }
  EXPECT_NE(Get("/api/query?seq=4&frames=" + a + ":" + past).second["error"].get<std::string>().find(
                "frames " + a + ":" + past),
            std::string::npos);
  ExpectRefused("/api/query?seq=4&frames=5:5", 400);
  // The last frames, to the end, are a range like any other.
  auto [code, q] = Get("/api/query?seq=4&frames=" + std::to_string(n - 40) + ":&top=2");
  ASSERT_EQ(code, 200) << q.dump();
  EXPECT_EQ(q["example"]["frames"], json::array({n - 40, n}));
  auto [c2, p] = Get("/api/sequences/4/positions?from=" + a);
  ASSERT_EQ(c2, 200);
  EXPECT_EQ(p["frames"].size(), 5u);
  auto res = client_->Get("/api/sequences/4/export.bvh?from=" + a + "&to=" + std::to_string(n));
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_NE(res->body.find("Frames: 5"), std::string::npos);
}

TEST_F(ServerTest, EvaluationAndItsPlot) {
  Start();
  auto [code, e] = Get("/api/eval?column=style");
  ASSERT_EQ(code, 200) << e.dump();
  EXPECT_EQ(e["interpolated_precision"].size(), 11u);
  EXPECT_TRUE(e["overall"].contains("map"));
  auto res = client_->Get("/api/eval/plot.svg?column=style");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_EQ(res->body.rfind("<svg", 0), 0u);
  EXPECT_EQ(res->get_header_value("Content-Type"), "image/svg+xml");
  ExpectRefused("/api/eval?column=no_such_tag", 404);
  ExpectRefused("/api/eval?node=tail", 400);
}

TEST_F(ServerTest, RefusesWritesForeignHostsAndUnknownRoutes) {
  Start();
  auto res = client_->Post("/api/query", "x", "text/plain");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 405);
  EXPECT_TRUE(json::parse(res->body, nullptr, false).contains("error"));
  res = client_->Delete("/api/sequences/1");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 405);
  res = client_->Get("/api/info", {{"Host", "evil.example:8080"}});
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 403);
  res = client_->Get("/api/info", {{"Host", "localhost:1234"}});
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  ExpectRefused("/api/nope", 404);
}

TEST_F(ServerTest, KeepsServingWhileAnotherProcessIngests) {
  // On a copy: the other tests keep their eight captures.
  const std::string db = (dir_->path() / "growing").string();
  std::filesystem::copy(db_, db, std::filesystem::copy_options::recursive);
  Start({}, db);
  EXPECT_EQ(Get("/api/sequences").second["total"], 8);
  std::string ninth;
  for (const auto& e : std::filesystem::directory_iterator(caps_))
    if (e.path().filename().string().rfind("synth_000008", 0) == 0) ninth = e.path().string();
  ASSERT_FALSE(ninth.empty());
  // Another process writes (an indexing ingest) while this one serves reads.
  std::thread reader([&] {
    for (int i = 0; i < 20; ++i) EXPECT_EQ(Get("/api/info").first, 200);
  });
  const auto r = RunMotiondb({"ingest", db, ninth});
  reader.join();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto [code, list] = Get("/api/sequences");
  ASSERT_EQ(code, 200);
  EXPECT_EQ(list["total"], 9);
  EXPECT_EQ(Get("/api/query?seq=9&top=2").first, 200);  // indexed at ingest, so queryable at once
}

TEST(WebServer, RefusesWhatItCannotServe) {
  std::unique_ptr<WebServer> server;
  testing::TempDir dir;
  EXPECT_TRUE(WebServer::Create(dir.path() / "none", {}, &server).IsNotFound());
  ServeOptions bad;
  bad.port = 70000;
  ASSERT_EQ(RunMotiondb({"init", (dir.path() / "db").string()}).exit_code, 0);
  EXPECT_TRUE(WebServer::Create(dir.path() / "db", bad, &server).IsInvalidArgument());
  ServeOptions odd;
  odd.host = "203.0.113.9";  // not an address of this machine
  odd.port = 0;
  ASSERT_TRUE(WebServer::Create(dir.path() / "db", odd, &server).ok());
  EXPECT_TRUE(server->Bind().IsIOError());
}

}  // namespace
}  // namespace motiondb::serve
