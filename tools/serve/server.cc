#include "tools/serve/server.h"

#include <httplib.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>

#include "motiondb/eval.h"
#include "motiondb/import.h"
#include "motiondb/ingest.h"
#include "tools/serve/query_json.h"
#include "tools/view/embedded_file.h"
#include "tools/view/figure.h"
#include "tools/view/pictures.h"

std::span<const motiondb::EmbeddedFile> motiondb_serve_page();
std::span<const motiondb::EmbeddedFile> motiondb_serve_three();

namespace motiondb::serve {

using nlohmann::json;

namespace {

// A request that cannot be answered: the status and the one-line reason.
struct Refusal {
  int status = 400;
  std::string message;
};

int HttpStatus(const Status& s) {
  switch (s.code()) {
    case Status::Code::kInvalidArgument: return 400;
    case Status::Code::kNotFound: return 404;
    case Status::Code::kResourceLimit: return 413;
    default: return 500;
  }
}

void SendJson(httplib::Response& res, const json& j, int status = 200) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(j.dump(-1, ' ', false, json::error_handler_t::replace), "application/json");
}

void SendError(httplib::Response& res, int status, const std::string& message) {
  SendJson(res, {{"error", message}, {"status", status}}, status);
}

// An unsigned decimal of at most 10 digits, or a refusal naming the parameter.
bool ParseUint(const std::string& text, uint32_t* out) {
  if (text.empty() || text.size() > 10) return false;
  uint64_t v = 0;
  auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || p != text.data() + text.size() || v > UINT32_MAX) return false;
  *out = static_cast<uint32_t>(v);
  return true;
}

uint32_t UintParam(const httplib::Request& req, const char* name, uint32_t fallback) {
  if (!req.has_param(name)) return fallback;
  uint32_t v = 0;
  if (!ParseUint(req.get_param_value(name), &v))
    throw Refusal{400, std::string("parameter '") + name + "' wants an unsigned integer, got '" +
                           req.get_param_value(name).substr(0, 40) + "'"};
  return v;
}

std::string StringParam(const httplib::Request& req, const char* name, std::string fallback = {}) {
  if (!req.has_param(name)) return fallback;
  std::string v = req.get_param_value(name);
  if (v.size() > 1024) throw Refusal{400, std::string("parameter '") + name + "' is longer than 1024 bytes"};
  return v;
}

Node NodeParam(const httplib::Request& req) {
  const std::string name = StringParam(req, "node", "body");
  auto n = ParseNode(name);
  if (!n) throw Refusal{400, "unknown node '" + name.substr(0, 40) + "' (body, upper_body, ..., right_foot)"};
  return *n;
}

// "A:B" with either side optional (B left out: UINT32_MAX, to the end);
// *given is false without the parameter.
void FramesParam(const httplib::Request& req, uint32_t* begin, uint32_t* end, bool* given) {
  *begin = 0, *end = UINT32_MAX, *given = req.has_param("frames");
  if (!*given) return;
  const std::string text = StringParam(req, "frames");
  const size_t colon = text.find(':');
  auto side = [](const std::string& s, uint32_t fallback, uint32_t* v) { return s.empty() ? (*v = fallback, true) : ParseUint(s, v); };
  if (colon == std::string::npos || !side(text.substr(0, colon), 0, begin) ||
      !side(text.substr(colon + 1), UINT32_MAX, end) || *begin >= *end)
    throw Refusal{400, "frames wants A:B with 0 <= A < B, got '" + text.substr(0, 40) + "'"};
}

// The one frame rule of the CLI's --frames and the C++ API: frames
// [begin, end) of `info` with begin < end <= its frames (end UINT32_MAX: to
// its end, resolved in *end). A range outside the capture is refused naming
// the range and the capture's frames, never clamped.
void CheckFrames(const SequenceInfo& info, uint32_t begin, uint32_t* end) {
  const uint32_t last = *end == UINT32_MAX ? info.frame_count : *end;
  if (begin >= last || last > info.frame_count)
    throw Refusal{400, "frames " + std::to_string(begin) + ":" + (*end == UINT32_MAX ? "" : std::to_string(*end)) +
                           " are outside " + info.name + ", which has frames 0:" + std::to_string(info.frame_count)};
  *end = last;
}

// from=A&to=B of `info` (either may be left out), checked by CheckFrames
// when either is given; without both, every frame (none of an empty capture).
void FromToParams(const httplib::Request& req, const SequenceInfo& info, uint32_t* from, uint32_t* to) {
  *from = UintParam(req, "from", 0);
  *to = UintParam(req, "to", UINT32_MAX);
  if (req.has_param("from") || req.has_param("to")) CheckFrames(info, *from, to);
  else *to = info.frame_count;
}

void Check(const Status& s) {
  if (!s.ok()) throw Refusal{HttpStatus(s), s.message()};
}

json TagsJson(const Tags& tags) {
  json t = json::object();
  for (const auto& [k, v] : tags) t[k] = v;
  return t;
}

json SequenceJson(const SequenceInfo& s) {
  return {{"id", s.id}, {"name", s.name}, {"frames", s.frame_count}, {"fps", s.fps()}, {"tags", TagsJson(s.tags)}};
}

const EmbeddedFile* FindFile(std::span<const EmbeddedFile> files, std::string_view name) {
  for (const EmbeddedFile& f : files)
    if (f.name == name) return &f;
  return nullptr;
}

std::string ContentType(std::string_view name) {
  auto ends = [&](std::string_view ext) { return name.size() >= ext.size() && name.substr(name.size() - ext.size()) == ext; };
  if (ends(".html")) return "text/html; charset=utf-8";
  if (ends(".js")) return "text/javascript; charset=utf-8";
  if (ends(".css")) return "text/css; charset=utf-8";
  if (ends(".svg")) return "image/svg+xml";
  return "text/plain; charset=utf-8";
}

bool IsLoopbackName(const std::string& host) {
  return host == "127.0.0.1" || host == "localhost" || host == "::1" || host == "[::1]";
}

}  // namespace

struct WebServer::Impl {
  ServeOptions options;
  std::filesystem::path db_path;
  std::unique_ptr<Database> db;
  httplib::Server http;
  int port = -1;
  // One evaluation at a time, remembered until the database changes.
  std::mutex eval_mutex;
  std::map<std::string, std::pair<std::string, json>> eval_cache;  // key -> (database state, report)

  void Routes();
  json Sequences(const httplib::Request& req) const;
  json Positions(uint64_t id, const httplib::Request& req) const;
  json Query(const httplib::Request& req) const;
  json Evaluate(const httplib::Request& req);
  uint64_t Id(const std::string& text) const;
};

uint64_t WebServer::Impl::Id(const std::string& text) const {
  uint64_t id = 0;
  auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), id);
  if (ec != std::errc() || p != text.data() + text.size()) throw Refusal{400, "bad sequence id '" + text + "'"};
  return id;
}

json WebServer::Impl::Sequences(const httplib::Request& req) const {
  std::vector<SequenceInfo> list;
  Check(db->List(&list));
  const std::string name = StringParam(req, "name");
  const std::string tag = StringParam(req, "tag");  // key=value, or key alone
  const size_t eq = tag.find('=');
  const std::string key = tag.substr(0, eq), value = eq == std::string::npos ? "" : tag.substr(eq + 1);
  const uint32_t offset = UintParam(req, "offset", 0);
  const uint32_t limit = UintParam(req, "limit", options.max_list);
  if (limit > options.max_list)
    throw Refusal{413, "limit " + std::to_string(limit) + " is above " + std::to_string(options.max_list) + " sequences a page"};
  json out = json::array();
  size_t total = 0;
  for (const SequenceInfo& s : list) {
    if (!name.empty() && s.name.find(name) == std::string::npos) continue;
    if (!tag.empty()) {
      bool match = false;
      for (const auto& [k, v] : s.tags) match |= k == key && (eq == std::string::npos || v == value);
      if (!match) continue;
    }
    if (total++ >= offset && out.size() < limit) out.push_back(SequenceJson(s));
  }
  return {{"total", total}, {"offset", offset}, {"sequences", out}};
}

json WebServer::Impl::Positions(uint64_t id, const httplib::Request& req) const {
  SequenceInfo info;
  Check(db->Find(std::to_string(id), &info));
  uint32_t from = 0, to = 0;
  FromToParams(req, info, &from, &to);
  const uint32_t step = std::max<uint32_t>(1, UintParam(req, "step", 1));
  // The frames read are bounded too, not only those sent (a step skips frames it still decodes).
  if (to - from > 16ull * options.max_frames)
    throw Refusal{413, std::to_string(to - from) + " frames asked; at most " + std::to_string(16ull * options.max_frames) +
                           " per request, at any step"};
  if ((to - from + step - 1) / step > options.max_frames)
    throw Refusal{413, std::to_string((to - from + step - 1) / step) + " frames asked; at most " +
                           std::to_string(options.max_frames) + " per request (ask a range, or a step)"};
  JointPositions p;
  Check(db->Positions(id, from, to, &p));
  json frames = json::array();
  for (uint32_t f = 0; f < p.frame_count; f += step) {
    json row = json::array();
    for (size_t j = 0; j < p.points(); ++j)
      for (float v : p.at(f, j)) row.push_back(std::round(v * 1e4) / 1e4);  // 0.1 mm of a metre
    frames.push_back(std::move(row));
  }
  json nodes = json::array();
  for (Node n : p.nodes) nodes.push_back(NodeName(n));
  return {{"id", id}, {"name", info.name}, {"first_frame", p.first_frame}, {"frame_count", p.frame_count},
          {"step", step}, {"fps", p.frame_time > 0 ? 1 / p.frame_time : 0}, {"names", p.names},
          {"parents", p.parents}, {"nodes", nodes}, {"frames", frames}};
}

json WebServer::Impl::Query(const httplib::Request& req) const {
  const std::string seq = StringParam(req, "seq");
  if (seq.empty()) throw Refusal{400, "query wants seq=NAME_OR_ID"};
  QueryOptions options;
  options.node = NodeParam(req);
  options.top_k = UintParam(req, "top", static_cast<uint32_t>(QueryOptions().top_k));
  if (options.top_k < 1 || options.top_k > this->options.max_top)
    throw Refusal{400, "top must be in [1, " + std::to_string(this->options.max_top) + "]"};
  if (req.has_param("exact")) options.exact = StringParam(req, "exact") != "0";
  options.exclude_self = true;
  options.index_scores = true;  // the page shows every node's score
  uint32_t begin, end;
  bool given = false;
  FramesParam(req, &begin, &end, &given);
  SequenceInfo info;
  Check(db->Find(seq, &info));
  if (given) CheckFrames(info, begin, &end);
  else end = info.frame_count;
  if (end > begin && end - begin > this->options.max_example_frames)
    throw Refusal{413, "the example is " + std::to_string(end - begin) + " frames; at most " +
                           std::to_string(this->options.max_example_frames) + " per query"};
  std::vector<QueryHit> hits;
  QueryStats stats;
  Check(db->QueryStored(info.id, begin, end, options, &hits, &stats));
  json j = QueryJson(std::string(NodeName(options.node)), hits, stats);
  j["example"] = {{"id", info.id}, {"name", info.name}, {"frames", {begin, end}}};
  return j;
}

json WebServer::Impl::Evaluate(const httplib::Request& req) {
  eval::EvalOptions options;
  options.column = StringParam(req, "column", "content");
  options.exclude_column = StringParam(req, "exclude");
  options.query.node = NodeParam(req);
  std::vector<SequenceInfo> list;
  Check(db->List(&list));
  IndexStats index;
  Check(db->IndexStat(&index));
  if (!index.exists) throw Refusal{404, "the database has no index (run `motiondb index build`)"};
  // The labels are the sequences' own tags (ingest --labels stores them).
  ingest::LabelTable labels;
  size_t labelled = 0;
  for (const SequenceInfo& s : list) {
    labels.rows[s.name] = s.tags;
    labelled += !s.tag(options.column).empty();
  }
  if (labelled == 0) throw Refusal{404, "no sequence has a '" + options.column.substr(0, 40) + "' tag"};
  options.every = static_cast<uint32_t>((labelled + this->options.max_eval_queries - 1) / this->options.max_eval_queries);
  // Each query scores at most as many candidates as a plain query does.
  options.max_candidates = QueryOptions().max_candidates;
  const std::string key = options.column + "\n" + options.exclude_column + "\n" + std::string(NodeName(options.query.node));
  const std::string state = std::to_string(list.size()) + ":" + std::to_string(list.empty() ? 0 : list.back().id) + ":" +
                            std::to_string(index.generation);
  std::lock_guard<std::mutex> lock(eval_mutex);
  auto cached = eval_cache.find(key);
  if (cached != eval_cache.end() && cached->second.first == state) return cached->second.second;
  eval::EvalReport r;
  Check(eval::Evaluate(*db, labels, options, &r));
  json classes = json::object();
  auto measures = [](const eval::Measures& m) {
    return json{{"queries", m.queries}, {"p_at_1", m.p_at_1}, {"p_at_10", m.p_at_10}, {"recall_at_10", m.recall_at_10},
                {"r_precision", m.r_precision}, {"map", m.map}};
  };
  for (const auto& [label, m] : r.classes) classes[label] = measures(m);
  json j = {{"column", options.column}, {"exclude_column", options.exclude_column},
            {"node", NodeName(options.query.node)}, {"every", options.every}, {"classes", classes},
            {"overall", measures(r.overall)}, {"interpolated_precision", r.interpolated_precision},
            {"latency_ms", {{"median", r.latency_median_ms}, {"p99", r.latency_p99_ms}}}};
  if (eval_cache.size() > 64) eval_cache.clear();
  eval_cache[key] = {state, j};
  return j;
}

void WebServer::Impl::Routes() {
  // Every handler answers JSON errors for refusals; an unexpected exception is a 500.
  auto guard = [](auto&& handler) {
    return [handler](const httplib::Request& req, httplib::Response& res) {
      try {
        handler(req, res);
      } catch (const Refusal& r) {
        SendError(res, r.status, r.message);
      } catch (const std::exception& e) {
        SendError(res, 500, std::string("internal error: ") + e.what());
      }
    };
  };
  auto page_file = [](httplib::Response& res, const EmbeddedFile* f) {
    if (!f) throw Refusal{404, "no such file"};
    res.set_header("Cache-Control", "no-cache");
    res.set_content(std::string(f->bytes), ContentType(f->name));
  };
  http.Get("/", guard([page_file](const httplib::Request&, httplib::Response& res) {
             page_file(res, FindFile(motiondb_serve_page(), "index.html"));
           }));
  // Files by name from the tables compiled into the binary; no path reaches the file system.
  http.Get(R"(/static/([A-Za-z0-9_./-]{1,100}))", guard([page_file](const httplib::Request& req, httplib::Response& res) {
             const std::string name = req.matches[1];
             const EmbeddedFile* f = FindFile(motiondb_serve_page(), name);
             if (!f) f = FindFile(motiondb_serve_three(), name);
             page_file(res, f);
           }));
  http.Get("/api/info", guard([this](const httplib::Request&, httplib::Response& res) {
             std::vector<SequenceInfo> list;
             Check(db->List(&list));
             IndexStats index;
             Check(db->IndexStat(&index));
             SendJson(res, {{"database", db_path.filename().string()}, {"sequences", list.size()},
                            {"index", index.exists}, {"three", WebServer::HasThree()},
                            {"limits", {{"max_frames", options.max_frames}, {"max_top", options.max_top},
                                        {"max_list", options.max_list}, {"max_eval_queries", options.max_eval_queries}}}});
           }));
  http.Get("/api/body", guard([](const httplib::Request&, httplib::Response& res) {
             json nodes = json::array();
             for (int n = 0; n < kNodeCount; ++n) {
               const Node node = static_cast<Node>(n);
               json leaves = json::array();
               for (Node l : NodeLeaves(node)) leaves.push_back(NodeName(l));
               nodes.push_back({{"name", NodeName(node)}, {"parent", NodeName(NodeParent(node))},
                                {"leaf", IsLeaf(node)}, {"leaves", leaves},
                                {"color", view::HexColor(view::NodeColor(node))}});
             }
             SendJson(res, {{"nodes", nodes}});
           }));
  http.Get("/api/tags", guard([this](const httplib::Request&, httplib::Response& res) {
             std::vector<SequenceInfo> list;
             Check(db->List(&list));
             std::map<std::string, std::set<std::string>> tags;
             for (const SequenceInfo& s : list)
               for (const auto& [k, v] : s.tags)
                 if (tags[k].size() < 1000) tags[k].insert(v);
             json j = json::object();
             for (const auto& [k, values] : tags) j[k] = values;
             SendJson(res, j);
           }));
  http.Get("/api/sequences", guard([this](const httplib::Request& req, httplib::Response& res) {
             SendJson(res, Sequences(req));
           }));
  http.Get(R"(/api/sequences/([0-9]{1,20}))", guard([this](const httplib::Request& req, httplib::Response& res) {
             SequenceInfo info;
             Check(db->Find(std::to_string(Id(req.matches[1])), &info));
             json j = SequenceJson(info);
             j["source_path"] = info.source_path;
             SendJson(res, j);
           }));
  http.Get(R"(/api/sequences/([0-9]{1,20})/positions)", guard([this](const httplib::Request& req, httplib::Response& res) {
             SendJson(res, Positions(Id(req.matches[1]), req));
           }));
  http.Get(R"(/api/sequences/([0-9]{1,20})/segments)", guard([this](const httplib::Request& req, httplib::Response& res) {
             const Node node = NodeParam(req);
             std::vector<SegmentInfo> segs;
             Check(db->Segments(Id(req.matches[1]), node, &segs));
             json arr = json::array();
             for (const auto& g : segs) arr.push_back({{"begin", g.begin}, {"end", g.end}, {"pattern", g.pattern}});
             SendJson(res, {{"node", NodeName(node)}, {"segments", arr}});
           }));
  http.Get(R"(/api/sequences/([0-9]{1,20})/export\.bvh)", guard([this](const httplib::Request& req, httplib::Response& res) {
             SequenceInfo info;
             Check(db->Find(std::to_string(Id(req.matches[1])), &info));
             uint32_t from = 0, to = 0;
             FromToParams(req, info, &from, &to);
             if (to > from && to - from > options.max_frames * 4)
               throw Refusal{413, "at most " + std::to_string(options.max_frames * 4) + " frames per download"};
             Motion motion;
             Check(db->ReadMotion(info.id, from, to, &motion));
             // The download's name: the sequence's, reduced to safe characters.
             std::string file = std::filesystem::path(info.name).stem().string();
             for (char& c : file)
               if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') c = '_';
             res.set_header("Content-Disposition", "attachment; filename=\"" + file.substr(0, 100) + "_" +
                                                       std::to_string(from) + "-" + std::to_string(to) + ".bvh\"");
             res.set_content(io::WriteBvh(motion, 0, motion.frame_count), "text/plain; charset=utf-8");
           }));
  http.Get("/api/query", guard([this](const httplib::Request& req, httplib::Response& res) { SendJson(res, Query(req)); }));
  http.Get("/api/eval", guard([this](const httplib::Request& req, httplib::Response& res) { SendJson(res, Evaluate(req)); }));
  http.Get("/api/eval/plot.svg", guard([this](const httplib::Request& req, httplib::Response& res) {
             const json j = Evaluate(req);
             view::RetrievalSummary summary;
             summary.title = db_path.filename().string() + "  ·  '" + j["column"].get<std::string>() + "'  ·  node " +
                             j["node"].get<std::string>() +
                             (j["every"].get<uint32_t>() > 1 ? "  ·  every " + std::to_string(j["every"].get<uint32_t>()) + "th query" : "");
             for (const auto& [label, m] : j["classes"].items()) summary.class_ap.emplace_back(label, m["map"].get<double>());
             summary.map = j["overall"]["map"];
             summary.interpolated_precision = j["interpolated_precision"].get<std::vector<double>>();
             std::string svg;
             Check(view::PlotRetrieval(summary, view::ImageFormat::kSvg, &svg));
             res.set_header("Cache-Control", "no-store");
             res.set_content(svg, "image/svg+xml");
           }));
  // Unknown routes and other methods: JSON errors too.
  http.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    SendError(res, res.status, res.status == 404 ? "no route " + req.path.substr(0, 100) : "request refused");
  });
  http.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    if (req.method != "GET" && req.method != "HEAD") {
      SendError(res, 405, "only GET: the server never writes");
      return httplib::Server::HandlerResponse::Handled;
    }
    // Only a Host this server is known by, so no other site's page can reach it by DNS rebinding.
    std::string host = req.get_header_value("Host");
    if (host.size() && host.front() == '[') host = host.substr(0, host.find(']') + 1);
    else host = host.substr(0, host.find(':'));
    const bool any = options.host == "0.0.0.0" || options.host == "::";
    const bool known = host == options.host || (IsLoopbackName(options.host) && IsLoopbackName(host));
    if (!any && !known) {
      SendError(res, 403, "Host '" + host.substr(0, 100) + "' is not this server's");
      return httplib::Server::HandlerResponse::Handled;
    }
    res.set_header("X-Content-Type-Options", "nosniff");
    res.set_header("Content-Security-Policy",
                   "default-src 'self'; img-src 'self' data:; style-src 'self'; script-src 'self'; connect-src 'self'");
    return httplib::Server::HandlerResponse::Unhandled;
  });
  http.set_payload_max_length(64 * 1024);
  http.set_read_timeout(10);
  http.set_write_timeout(30);
  const int threads = std::clamp(options.threads, 1, 64);
  http.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
}

WebServer::WebServer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
WebServer::~WebServer() { Stop(); }

Status WebServer::Create(const std::filesystem::path& db_path, const ServeOptions& options,
                         std::unique_ptr<WebServer>* out) {
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  impl->db_path = db_path;
  OpenOptions open;
  open.read_only = true;
  MOTIONDB_RETURN_IF_ERROR(Database::Open(db_path, open, &impl->db));
  if (options.port < 0 || options.port > 65535) return Status::InvalidArgument("port must be in [0, 65535]");
  impl->Routes();
  out->reset(new WebServer(std::move(impl)));
  return Status::OK();
}

Status WebServer::Bind() {
  if (impl_->options.port == 0) impl_->port = impl_->http.bind_to_any_port(impl_->options.host);
  else if (impl_->http.bind_to_port(impl_->options.host, impl_->options.port)) impl_->port = impl_->options.port;
  if (impl_->port <= 0)
    return Status::IOError("cannot listen on " + impl_->options.host + ":" + std::to_string(impl_->options.port) +
                           " (taken, or not an address of this machine)");
  return Status::OK();
}

int WebServer::port() const { return impl_->port; }

Status WebServer::Run() {
  if (impl_->port <= 0) MOTIONDB_RETURN_IF_ERROR(Bind());
  if (!impl_->http.listen_after_bind()) return Status::IOError("the server stopped on an error");
  return Status::OK();
}

void WebServer::Stop() { impl_->http.stop(); }
bool WebServer::running() const { return impl_->http.is_running(); }

bool WebServer::HasThree() {
  const EmbeddedFile* f = FindFile(motiondb_serve_three(), "three/three.module.js");
  return f && f->bytes.size() > 10000;
}

}  // namespace motiondb::serve
