// motiondb.Database for Python: open, ingest, read, index, query, export,
// verify (database_binding.h). Every call that touches the store releases
// the GIL; a Database may be used from many Python threads at once, as the
// C++ Database may.
#include "python/database_binding.h"

#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <mutex>
#include <sstream>

#include "motiondb/database.h"
#include "motiondb/gltf.h"
#include "motiondb/import.h"
#include "motiondb/ingest.h"
#include "motiondb/kinematics.h"
#include "python/errors.h"
#include "python/motion_binding.h"

namespace motiondb::python {

namespace py = pybind11;

namespace {

// The handle Python holds. close() drops it; a call in flight keeps its own
// reference, so the Database is destroyed when the last one returns.
class PyDatabase {
 public:
  explicit PyDatabase(std::unique_ptr<Database> db) : db_(std::move(db)) {}

  std::shared_ptr<Database> Get() const {
    std::lock_guard<std::mutex> lock(mu_);
    if (!db_) throw StatusError(Status::InvalidArgument("the database is closed"));
    return db_;
  }
  void Close() {
    std::shared_ptr<Database> last;
    {
      std::lock_guard<std::mutex> lock(mu_);
      last = std::move(db_);
    }
    py::gil_scoped_release release;
    last.reset();
  }
  bool closed() const {
    std::lock_guard<std::mutex> lock(mu_);
    return db_ == nullptr;
  }

 private:
  mutable std::mutex mu_;
  std::shared_ptr<Database> db_;
};

// A sequence named by id (int), name (str) or a Sequence.
std::string IdOrName(const py::handle& seq) {
  if (py::isinstance<SequenceInfo>(seq)) return std::to_string(seq.cast<const SequenceInfo&>().id);
  if (py::isinstance<py::int_>(seq)) return std::to_string(seq.cast<long long>());
  if (py::isinstance<py::str>(seq)) return seq.cast<std::string>();
  throw StatusError(Status::InvalidArgument("a sequence is an id (int), a name (str) or a Sequence"));
}

// Runs `fn` without the GIL and raises its Status.
template <typename Fn>
void Unlocked(Fn&& fn) {
  Status s;
  {
    py::gil_scoped_release release;
    s = fn();
  }
  ThrowIfError(s);
}

std::string Fspath(const py::handle& path) {
  return py::module_::import("os").attr("fspath")(path).cast<std::string>();
}

std::vector<std::string> Paths(const py::object& paths) {
  if (py::isinstance<py::str>(paths) || py::hasattr(paths, "__fspath__")) return {Fspath(paths)};
  std::vector<std::string> out;
  for (py::handle p : paths) out.push_back(Fspath(p));
  return out;
}

Tags ToTags(const std::optional<py::dict>& tags) {
  Tags out;
  if (!tags) return out;
  for (auto [k, v] : *tags) out.emplace_back(py::str(k).cast<std::string>(), py::str(v).cast<std::string>());
  return out;
}

Status ReadText(const std::string& path, std::string* out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::NotFound(path + ": cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  *out = text.str();
  return Status::OK();
}

py::dict ToDict(const IndexBuildReport& r) {
  py::dict d;
  d["sequences"] = r.sequences;
  d["segments"] = r.segments;
  d["patterns"] = r.patterns;
  d["exact_segments"] = r.exact_segments;
  d["joined_segments"] = r.joined_segments;
  d["analysis_seconds"] = r.analysis_seconds;
  d["clustering_seconds"] = r.clustering_seconds;
  d["assign_seconds"] = r.assign_seconds;
  d["write_seconds"] = r.write_seconds;
  d["seconds"] = r.seconds;
  d["cpu_seconds"] = r.cpu_seconds;
  d["caught_up"] = r.caught_up;
  // CPU seconds per stage, as `index build --verbose` prints them.
  py::dict stages;
  stages["decode"] = r.decode_cpu_seconds;
  stages["features"] = r.features_cpu_seconds;
  stages["neighbour_graph"] = r.neighbour_graph_cpu_seconds;
  stages["geodesics"] = r.geodesics_cpu_seconds;
  stages["eigen_solve"] = r.eigen_solve_cpu_seconds;
  stages["cut_rule"] = r.cut_rule_cpu_seconds;
  stages["descriptors"] = r.descriptors_cpu_seconds;
  stages["clustering"] = r.clustering_cpu_seconds;
  stages["assign"] = r.assign_cpu_seconds;
  stages["catch_up"] = r.catch_up_cpu_seconds;
  stages["write"] = r.write_cpu_seconds;
  d["stage_cpu_seconds"] = stages;
  d["skipped"] = r.skipped;
  d["estimated_peak_bytes"] = r.estimate.peak_bytes();
  d["estimated_allocated_bytes"] = r.estimate.heap_bytes;
  d["memory_limit_bytes"] = r.estimate.limit_bytes;
  return d;
}

py::dict ToDict(const DatabaseStats& s) {
  py::dict d, tables;
  d["format_version"] = s.format_version;
  d["sequences"] = s.sequences;
  d["skeletons"] = s.skeletons;
  d["frames"] = s.frames;
  d["raw_frame_bytes"] = s.raw_frame_bytes;
  d["stored_frame_bytes"] = s.stored_frame_bytes;
  d["file_bytes"] = s.file_bytes;
  d["map_bytes"] = s.map_bytes;
  for (const TableStats& t : s.tables) {
    py::dict row;
    row["entries"] = t.entries;
    row["bytes"] = t.bytes;
    tables[py::str(t.name)] = row;
  }
  d["tables"] = tables;
  return d;
}

py::dict ToDict(const IndexStats& s) {
  py::dict d, nodes;
  d["exists"] = s.exists;
  d["generation"] = s.generation;
  d["sequences"] = s.sequences;
  for (const NodeIndexStats& n : s.nodes) {
    py::dict row;
    row["patterns"] = n.patterns;
    row["segments"] = n.segments;
    row["postings"] = n.postings;
    row["posting_bytes"] = n.posting_bytes;
    row["posting_chunks"] = n.posting_chunks;
    nodes[py::str(std::string(NodeName(n.node)))] = row;
  }
  d["nodes"] = nodes;
  return d;
}

Node ParseNodeOrThrow(const std::string& name) {
  std::optional<Node> node = ParseNode(name);
  if (!node) throw StatusError(Status::InvalidArgument("unknown node '" + name + "' (motiondb.NODES lists them)"));
  return *node;
}

// The new sequences of an ingest, and what failed.
py::list Ingest(PyDatabase& self, const py::object& paths, const std::optional<py::dict>& tags,
                const std::optional<py::object>& labels, const std::optional<py::object>& map,
                std::optional<double> gltf_fps) {
  std::shared_ptr<Database> db = self.Get();
  ingest::BulkOptions options;
  options.tags = ToTags(tags);
  if (gltf_fps) options.import.gltf_frames_per_second = *gltf_fps;
  ingest::LabelTable table;
  const std::vector<std::string> files = Paths(paths);
  const std::optional<std::string> labels_path = labels ? std::optional(Fspath(*labels)) : std::nullopt;
  const std::optional<std::string> map_path = map ? std::optional(Fspath(*map)) : std::nullopt;
  std::vector<uint64_t> added;
  std::vector<std::pair<std::string, Status>> failed;
  Status first;
  {
    py::gil_scoped_release release;
    Status s;
    if (labels_path) s = ingest::ReadLabels(*labels_path, &table);
    if (s.ok() && map_path) s = ReadText(*map_path, &options.body_mapping);
    std::vector<ingest::PlannedFile> planned;
    if (s.ok()) s = ingest::PlanPaths(files, &planned);
    if (s.ok()) {
      if (labels_path) options.labels = &table;
      ingest::BulkSummary summary;
      first = ingest::IngestFiles(*db, planned, options, [&](const ingest::FileOutcome& o, size_t, size_t) {
        if (!o.status.ok()) failed.emplace_back(o.name, o.status);
        else if (!o.result.duplicate) added.push_back(o.result.id);
      }, &summary);
    } else {
      first = s;
    }
  }
  py::list ids;
  for (uint64_t id : added) ids.append(id);
  if (first.ok()) return ids;
  py::object error = ErrorFor(first);
  py::list failures;
  for (const auto& [name, status] : failed) failures.append(py::make_tuple(name, status.message()));
  error.attr("ingested") = ids;
  error.attr("failures") = failures;
  PyErr_SetObject(error.get_type().ptr(), error.ptr());
  throw py::error_already_set();
}

py::dict BuildIndex(PyDatabase& self, const std::optional<py::function>& progress,
                    std::optional<double> pattern_angle, std::optional<uint32_t> exact_limit,
                    std::optional<uint64_t> memory_limit) {
  std::shared_ptr<Database> db = self.Get();
  IndexBuildOptions options;
  if (pattern_angle) options.pattern_angle_degrees = *pattern_angle;
  if (exact_limit) options.qt_exact_limit = *exact_limit;
  if (memory_limit) options.memory_limit_bytes = *memory_limit;
  // The callback runs with the GIL; an exception it raises stops the calls
  // and is raised once the build returns (the build itself runs to its end).
  std::optional<py::error_already_set> raised;
  std::function<void(size_t, size_t, const char*)> report;
  if (progress)
    report = [&](size_t done, size_t total, const char* stage) {
      py::gil_scoped_acquire acquire;
      if (raised) return;
      try {
        (*progress)(done, total, stage);
      } catch (py::error_already_set& e) {
        raised.emplace(std::move(e));
      }
    };
  IndexBuildReport result;
  Unlocked([&] { return db->BuildIndex(report, &result, options); });
  if (raised) throw std::move(*raised);
  return ToDict(result);
}

std::vector<QueryHit> Query(PyDatabase& self, const py::object& seq, const std::optional<py::tuple>& frames,
                            const py::object& file, const py::object& motion, const std::string& node, size_t top,
                            bool exact, bool index_scores, const std::optional<py::dict>& where,
                            std::optional<bool> exclude_self, std::optional<float> alpha,
                            std::optional<size_t> max_candidates) {
  std::shared_ptr<Database> db = self.Get();
  const int given = !seq.is_none() + !file.is_none() + !motion.is_none();
  if (given != 1) throw StatusError(Status::InvalidArgument("query takes one of seq=, file= or motion="));
  QueryOptions options;
  options.node = ParseNodeOrThrow(node);
  options.top_k = top;
  options.exact = exact;
  options.index_scores = index_scores;
  if (where)
    for (const auto& [key, value] : *where) options.where.emplace_back(py::str(key), py::str(value));
  if (alpha) options.alpha = *alpha;
  if (max_candidates) options.max_candidates = *max_candidates;
  options.exclude_self = exclude_self.value_or(!seq.is_none());
  std::vector<QueryHit> hits;
  if (!seq.is_none()) {
    const std::string id = IdOrName(seq);
    const FramesArg range = ParseFrames(frames);
    Unlocked([&] {
      SequenceInfo info;
      uint32_t begin = 0, end = 0;
      MOTIONDB_RETURN_IF_ERROR(db->Find(id, &info));
      MOTIONDB_RETURN_IF_ERROR(ResolveFrames(range, info.frame_count, &begin, &end));
      return db->QueryStored(info.id, begin, end, options, &hits);
    });
    return hits;
  }
  Motion example;
  if (!file.is_none()) {
    const std::string path = Fspath(file);
    Unlocked([&] { return io::ImportFile(path, io::ImportOptions(), &example); });
  } else {
    example = motion.cast<const Motion&>();
  }
  if (frames) {
    auto [begin, end] = FrameRange(frames, example.frame_count);
    example.values.assign(example.values.begin() + static_cast<ptrdiff_t>(size_t{begin} * example.channel_count()),
                          example.values.begin() + static_cast<ptrdiff_t>(size_t{end} * example.channel_count()));
    example.frame_count = end - begin;
  }
  Unlocked([&] {
    MOTIONDB_RETURN_IF_ERROR(ValidateMotion(example));
    return db->Query(example, options, &hits);
  });
  return hits;
}

std::shared_ptr<Motion> ReadStored(PyDatabase& self, const py::handle& seq, const std::optional<py::tuple>& frames,
                                   SequenceInfo* info_out = nullptr) {
  std::shared_ptr<Database> db = self.Get();
  const std::string id = IdOrName(seq);
  const FramesArg range = ParseFrames(frames);
  auto motion = std::make_shared<Motion>();
  Unlocked([&] {
    std::unique_ptr<Snapshot> snapshot;
    MOTIONDB_RETURN_IF_ERROR(db->BeginSnapshot(&snapshot));
    SequenceInfo info;
    uint32_t begin = 0, end = 0;
    MOTIONDB_RETURN_IF_ERROR(snapshot->Find(id, &info));
    MOTIONDB_RETURN_IF_ERROR(ResolveFrames(range, info.frame_count, &begin, &end));
    MOTIONDB_RETURN_IF_ERROR(snapshot->ReadMotion(info.id, begin, end, motion.get()));
    if (info_out) *info_out = std::move(info);
    return Status::OK();
  });
  return motion;
}

}  // namespace

void WriteMotionFile(const Motion& motion, const std::string& path, const std::optional<py::tuple>& frames,
                     std::optional<std::string> format, std::optional<double> scale, const std::string& name) {
  auto [begin, end] = FrameRange(frames, motion.frame_count);
  if (!format) {
    std::string ext = path.substr(path.find_last_of('.') == std::string::npos ? path.size() : path.find_last_of('.'));
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    format = ext == ".glb" ? "glb" : ext == ".gltf" ? "gltf" : ext == ".bvh" ? "bvh" : "";
    if (format->empty())
      throw StatusError(Status::InvalidArgument(path + ": write .bvh, .glb or .gltf, or say format="));
  }
  if (*format != "bvh" && *format != "glb" && *format != "gltf")
    throw StatusError(Status::InvalidArgument("format must be 'bvh', 'glb' or 'gltf'"));
  Unlocked([&] {
    MOTIONDB_RETURN_IF_ERROR(ValidateMotion(motion));
    std::string bytes;
    if (*format == "bvh") {
      bytes = io::WriteBvh(motion, begin, end);
    } else {
      io::GltfWriteOptions options;
      options.binary = *format == "glb";
      options.scale = scale.value_or(0);
      options.animation_name = name;
      MOTIONDB_RETURN_IF_ERROR(io::WriteGltf(motion, begin, end, options, &bytes));
    }
    std::ofstream out(path, std::ios::binary);
    out << bytes;
    out.close();
    return out ? Status::OK() : Status::IOError(path + ": cannot write");
  });
}

void RegisterDatabase(py::module_& m) {
  py::class_<SequenceInfo>(m, "Sequence", "A stored sequence, as Database.sequences() lists them.")
      .def_readonly("id", &SequenceInfo::id)
      .def_readonly("name", &SequenceInfo::name)
      .def_readonly("frames", &SequenceInfo::frame_count)
      .def_property_readonly("fps", &SequenceInfo::fps)
      .def_readonly("frame_time", &SequenceInfo::frame_time)
      .def_property_readonly("tags",
                             [](const SequenceInfo& i) {
                               py::dict d;
                               for (const auto& [k, v] : i.tags) d[py::str(k)] = v;
                               return d;
                             })
      .def_readonly("joints", &SequenceInfo::joint_count)
      .def_readonly("channels", &SequenceInfo::channel_count)
      .def_property_readonly("source", [](const SequenceInfo& i) { return std::string(SourceFormatName(i.source)); })
      .def_readonly("source_path", &SequenceInfo::source_path)
      .def_readonly("skeleton_id", &SequenceInfo::skeleton_id)
      .def_readonly("stored_bytes", &SequenceInfo::stored_bytes)
      .def_readonly("ingested_unix_ms", &SequenceInfo::ingested_unix_ms)
      .def("__repr__", [](const SequenceInfo& i) {
        return "<motiondb.Sequence " + std::to_string(i.id) + " '" + i.name + "' " + std::to_string(i.frame_count) +
               " frames>";
      });

  py::class_<QueryHit>(m, "Hit", "One result of a query.")
      .def_readonly("id", &QueryHit::id)
      .def_readonly("name", &QueryHit::name)
      .def_readonly("score", &QueryHit::score, "How alike: 1 / (1 + distance), or the index score without the exact stage.")
      .def_property_readonly(
          "distance",
          [](const QueryHit& h) { return std::isnan(h.distance) ? py::object(py::none()) : py::object(py::float_(h.distance)); },
          "The exact stage's distance (None when the query ran without it).")
      .def_property_readonly(
          "index_score",
          [](const QueryHit& h) {
            return std::isnan(h.index_score) ? py::object(py::none()) : py::object(py::float_(h.index_score));
          },
          "The index's fused score of the query node (None unless the query asked for index_scores).")
      .def_property_readonly("frames", [](const QueryHit& h) { return py::make_tuple(h.begin, h.end); },
                             "The frames (begin, end) of the hit compared with the example.")
      .def_property_readonly(
          "node_scores",
          [](const QueryHit& h) {
            py::dict d;
            for (int n = 0; n < kNodeCount; ++n) {
              const float s = h.node_scores[static_cast<size_t>(n)];
              d[py::str(std::string(NodeName(static_cast<Node>(n))))] =
                  std::isnan(s) ? py::object(py::none()) : py::object(py::float_(s));
            }
            return d;
          },
          "The index's raw score of every node the fusion reads (None for the others).")
      .def("__repr__", [](const QueryHit& h) {
        return "<motiondb.Hit '" + h.name + "' score=" + std::to_string(h.score) + " frames=" + std::to_string(h.begin) +
               ":" + std::to_string(h.end) + ">";
      });

  py::class_<VerifyReport>(m, "VerifyReport")
      .def_readonly("records", &VerifyReport::records)
      .def_readonly("problems", &VerifyReport::problems)
      .def_property_readonly("ok", &VerifyReport::ok)
      .def("__bool__", &VerifyReport::ok)
      .def("__repr__", [](const VerifyReport& r) {
        return "<motiondb.VerifyReport " + std::to_string(r.records) + " records, " +
               std::to_string(r.problems.size()) + " problems>";
      });

  py::class_<PyDatabase>(m, "Database", "An open motiondb database (motiondb.open).")
      .def("close", &PyDatabase::Close, "Closes the database; calls in flight finish first.")
      .def_property_readonly("closed", &PyDatabase::closed)
      .def_property_readonly("path", [](const PyDatabase& self) { return self.Get()->path().string(); })
      .def("__enter__", [](py::object self) { return self; })
      .def("__exit__", [](PyDatabase& self, py::args) { self.Close(); })
      .def("ingest", &Ingest, py::arg("paths"), py::kw_only(), py::arg("tags") = py::none(),
           py::arg("labels") = py::none(), py::arg("map") = py::none(), py::arg("gltf_fps") = py::none(),
           "Ingests files, folders (recursively) and globs; returns the ids of the new sequences. Each "
           "capture is its own transaction; when any fails, the rest still ingest and the first failure "
           "is raised with .ingested (the new ids) and .failures ([(name, message)]).")
      .def(
          "sequences",
          [](PyDatabase& self, const std::optional<py::dict>& where) {
            std::shared_ptr<Database> db = self.Get();
            std::vector<SequenceInfo> list;
            Unlocked([&] { return db->List(&list); });
            if (!where) return list;
            const Tags wanted = ToTags(where);
            std::vector<SequenceInfo> kept;
            for (SequenceInfo& i : list)
              if (std::all_of(wanted.begin(), wanted.end(), [&](const auto& kv) { return i.tag(kv.first) == kv.second; }))
                kept.push_back(std::move(i));
            return kept;
          },
          py::arg("where") = py::none(), "Every sequence in id order (where={key: value}: those with these tags).")
      .def(
          "sequence",
          [](PyDatabase& self, const py::handle& seq) {
            std::shared_ptr<Database> db = self.Get();
            const std::string id = IdOrName(seq);
            SequenceInfo info;
            Unlocked([&] { return db->Find(id, &info); });
            return info;
          },
          py::arg("seq"))
      .def(
          "motion",
          [](PyDatabase& self, const py::handle& seq, const std::optional<py::tuple>& frames) {
            return ReadStored(self, seq, frames);
          },
          py::arg("seq"), py::arg("frames") = py::none(),
           "The stored motion (all frames, or frames=(begin, end)) as a Motion.")
      .def(
          "positions",
          [](PyDatabase& self, const py::handle& seq, const std::optional<py::tuple>& frames) {
            std::shared_ptr<Motion> motion = ReadStored(self, seq, frames);
            return Positions(*motion, 0, motion->frame_count);
          },
          py::arg("seq"), py::arg("frames") = py::none(),
          "World positions of every joint: float32 (frames, joints, 3), in the capture's length units.")
      .def(
          "remove",
          [](PyDatabase& self, const py::handle& seq) {
            std::shared_ptr<Database> db = self.Get();
            const std::string id = IdOrName(seq);
            Unlocked([&] { return db->Remove(id); });
          },
          py::arg("seq"))
      .def("build_index", &BuildIndex, py::arg("progress") = py::none(), py::kw_only(),
           py::arg("pattern_angle") = py::none(), py::arg("exact_limit") = py::none(),
           py::arg("memory_limit") = py::none(),
           "Builds (or rebuilds) the index; progress(done, total, stage) is called as it goes. "
           "memory_limit (bytes; default half of this machine's memory): the build is refused, "
           "writing nothing, when its estimated peak is above it.")
      .def("query", &Query, py::arg("seq") = py::none(), py::arg("frames") = py::none(), py::kw_only(),
           py::arg("file") = py::none(), py::arg("motion") = py::none(), py::arg("node") = "body",
           py::arg("top") = QueryOptions().top_k, py::arg("exact") = QueryOptions().exact,
           py::arg("index_scores") = QueryOptions().index_scores, py::arg("where") = py::none(),
           py::arg("exclude_self") = py::none(), py::arg("alpha") = py::none(),
           py::arg("max_candidates") = py::none(),
           "Finds the stored sequences most like an example: a stored sequence (seq=, frames=), a "
           "capture file (file=) or a Motion (motion=), among those whose tags hold every key: value of "
           "where=. Returns Hits, best first; index_scores=True also gives each its index scores.")
      .def(
          "export",
          [](PyDatabase& self, const py::handle& seq, const py::object& path, const std::optional<py::tuple>& frames,
             std::optional<std::string> format, std::optional<double> scale) {
            SequenceInfo info;
            std::shared_ptr<Motion> motion = ReadStored(self, seq, frames, &info);
            WriteMotionFile(*motion, Fspath(path), std::nullopt, format, scale, info.name);
          },
          py::arg("seq"), py::arg("path"), py::arg("frames") = py::none(), py::kw_only(),
          py::arg("format") = py::none(), py::arg("scale") = py::none(),
          "Writes a sequence (or frames=(begin, end) of it) as .bvh, .glb or .gltf (format= or the extension).")
      .def(
          "verify",
          [](PyDatabase& self) {
            std::shared_ptr<Database> db = self.Get();
            VerifyReport report;
            Unlocked([&] { return db->Verify(&report); });
            return report;
          },
          "Checks every record; the report's .problems is empty when all is well.")
      .def(
          "stat",
          [](PyDatabase& self) {
            std::shared_ptr<Database> db = self.Get();
            DatabaseStats stats;
            Unlocked([&] { return db->Stat(&stats); });
            return ToDict(stats);
          },
          "Counts and sizes per table.")
      .def(
          "preload",
          [](PyDatabase& self) {
            std::shared_ptr<Database> db = self.Get();
            Unlocked([&] { return db->Preload(); });
          },
          "Reads what queries keep in memory (every indexed sequence's summary and shape) now, so that "
          "the queries after it do not: for a process about to answer many. NotFound without an index.")
      .def(
          "index_stat",
          [](PyDatabase& self) {
            std::shared_ptr<Database> db = self.Get();
            IndexStats stats;
            Unlocked([&] { return db->IndexStat(&stats); });
            return ToDict(stats);
          })
      .def(
          "segments",
          [](PyDatabase& self, const py::handle& seq, const std::string& node) {
            std::shared_ptr<Database> db = self.Get();
            const std::string id = IdOrName(seq);
            const Node n = ParseNodeOrThrow(node);
            std::vector<SegmentInfo> segments;
            Unlocked([&] {
              SequenceInfo info;
              MOTIONDB_RETURN_IF_ERROR(db->Find(id, &info));
              return db->Segments(info.id, n, &segments);
            });
            py::list out;
            for (const SegmentInfo& s : segments) out.append(py::make_tuple(s.begin, s.end, s.pattern));
            return out;
          },
          py::arg("seq"), py::arg("node") = "body", "The sequence's pattern list for a node: [(begin, end, pattern)].");

  m.def(
      "open",
      [](const py::object& path, bool create, bool read_only) {
        OpenOptions options;
        options.create_if_missing = create;
        options.read_only = read_only;
        const std::string p = Fspath(path);
        std::unique_ptr<Database> db;
        Unlocked([&] { return Database::Open(p, options, &db); });
        return std::make_unique<PyDatabase>(std::move(db));
      },
      py::arg("path"), py::kw_only(), py::arg("create") = false, py::arg("read_only") = false,
      "Opens the database in directory `path` (create=True makes it when missing). A context manager.");
}

}  // namespace motiondb::python
