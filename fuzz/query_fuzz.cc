// libFuzzer target: the query path on a small fixed database. At start-up it
// builds, in a temporary directory, a database of a few short synthetic
// captures (tools/synth) through the public API (Ingest, BuildIndex) and opens
// it once. Every input is then decoded (layout in fuzz/query_input.h) into
// QueryOptions plus either a stored frame range (Database::QueryStored) or
// BVH query text (Database::Query).
//
// Whatever the values, the answer must be a Status error or a sane result:
// at most top_k hits, distinct stored ids with their names, scores finite in
// [0, 1], node scores in [0, 1] or NaN, frame ranges inside the hit's sequence,
// the query's own sequence absent under exclude_self, hits ranked best first.
// Anything else calls abort(), so wrong answers are findings like crashes.
// Corruption or IOError from a clean, fixed database is a finding too.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "engine/io/import.h"
#include "fuzz/query_input.h"
#include "motiondb/database.h"
#include "tools/synth/synth.h"

namespace {

using namespace motiondb;

// Captures in the fixed database: one per synth class, so every node's pattern
// library has several patterns and candidates compete. More only slows each
// execution (a query scores every candidate).
constexpr uint32_t kCaptures = 8;
// Their length: 2 s covers at least two cycles of the slowest periodic class
// at the default rate, enough for segmentation to cut (synth.h: the default
// minimum is 4 s for three cycles; two suffice for a fixture).
constexpr double kCaptureSeconds = 2;

struct Fixture {
  std::filesystem::path dir;
  std::unique_ptr<Database> db;
  std::vector<SequenceInfo> sequences;  // in id order
  std::map<uint64_t, SequenceInfo> by_id;
};

Fixture* g_fixture = nullptr;

[[noreturn]] void Fail(const char* what, const Status& s) {
  std::fprintf(stderr, "query_fuzz: %s: %s\n", what, s.ToString().c_str());
  std::abort();
}

void RemoveFixture() {
  if (!g_fixture) return;
  g_fixture->db.reset();
  std::error_code ec;
  std::filesystem::remove_all(g_fixture->dir, ec);
}

void BuildFixture() {
  g_fixture = new Fixture;
  std::string tmpl = (std::filesystem::temp_directory_path() / "query_fuzz.XXXXXX").string();
  if (!mkdtemp(tmpl.data())) Fail("mkdtemp", Status::IOError(tmpl));
  g_fixture->dir = tmpl;
  std::atexit(RemoveFixture);
  OpenOptions open;
  open.create_if_missing = true;
  Status s = Database::Open(g_fixture->dir / "db", open, &g_fixture->db);
  if (!s.ok()) Fail("open", s);
  synth::SynthOptions options;
  options.seed = 7;
  options.min_seconds = options.max_seconds = kCaptureSeconds;
  options.chain_fraction = 0;
  for (uint32_t i = 0; i < kCaptures; ++i) {
    synth::SynthSequence seq = synth::Generate(i, options);
    IngestResult r;
    s = g_fixture->db->Ingest(seq.motion, {.name = seq.name + ".bvh", .tags = {{"content", seq.label}}}, &r);
    if (!s.ok()) Fail("ingest", s);
  }
  IndexBuildReport report;
  s = g_fixture->db->BuildIndex({}, &report);
  if (!s.ok()) Fail("index build", s);
  s = g_fixture->db->List(&g_fixture->sequences);
  if (!s.ok()) Fail("list", s);
  for (const SequenceInfo& info : g_fixture->sequences) g_fixture->by_id[info.id] = info;
  // Warm the pattern library cache so no execution's allocations outlive it
  // (libFuzzer's leak check counts allocations per input).
  for (int n = 0; n < kNodeCount; ++n) {
    std::vector<QueryHit> hits;
    QueryOptions q;
    q.node = static_cast<Node>(n);
    s = g_fixture->db->QueryStored(g_fixture->sequences[0].id, 0, UINT32_MAX, q, &hits);
    if (!s.ok()) Fail("warm-up query", s);
  }
}

bool InUnit(float x) { return std::isfinite(x) && x >= 0 && x <= 1; }

void CheckHits(const QueryOptions& q, const std::vector<QueryHit>& hits, uint64_t self) {
  if (hits.size() > q.top_k) std::abort();
  std::set<uint64_t> seen;
  for (size_t i = 0; i < hits.size(); ++i) {
    const QueryHit& h = hits[i];
    auto it = g_fixture->by_id.find(h.id);
    if (it == g_fixture->by_id.end() || !seen.insert(h.id).second) std::abort();
    if (h.name != it->second.name) std::abort();
    if (q.exclude_self && h.id == self) std::abort();
    if (!InUnit(h.score)) std::abort();
    for (float s : h.node_scores)
      if (!std::isnan(s) && !InUnit(s)) std::abort();
    if (h.begin > h.end || h.end > it->second.frame_count) std::abort();
    // Index scores are there exactly when asked for (always without the exact stage).
    if ((!q.exact || q.index_scores) ? !InUnit(h.index_score) : !std::isnan(h.index_score)) std::abort();
    if (q.exact != (h.distance >= 0 && std::isfinite(h.distance))) std::abort();
    if (q.exact && std::abs(h.score - 1.0f / (1.0f + h.distance)) > 1e-6f) std::abort();
    if (!q.exact && i > 0 && hits[i - 1].score < h.score) std::abort();
    if (q.exact && i > 0 && hits[i - 1].distance > h.distance) std::abort();
    if (!TagsMatch(it->second.tags, q.where)) std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  BuildFixture();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const fuzz::QueryInput in =
      fuzz::DecodeQueryInput(std::string_view(reinterpret_cast<const char*>(data), size));
  QueryOptions q = in.options();
  if (in.filter == 1) q.where = {{"take", "none has it"}};
  if (in.filter == 2) q.where = {{"content", "walk"}, {"content", "run"}};
  if (in.filter > 2) q.where = {{"content", synth::ClassNames()[in.filter % synth::ClassNames().size()]}};
  std::vector<QueryHit> hits;
  Status s;
  uint64_t self = 0;
  if (in.stored()) {
    self = in.sequence < g_fixture->sequences.size() ? g_fixture->sequences[in.sequence].id : in.sequence;
    s = g_fixture->db->QueryStored(self, in.begin, in.end, q, &hits);
  } else {
    // Small limits keep one execution fast: the readers' bounds are fuzzed by
    // bvh_fuzz; here what matters is what a parsed query does.
    io::ImportLimits limits;
    limits.max_joints = 256;
    limits.max_depth = 64;
    limits.max_values = 1 << 16;
    Motion m;
    if (!io::ReadBvh(in.bvh, "query.bvh", limits, &m).ok()) return 0;
    // The query's duration in source time: frame times are any positive
    // number, so this is what bounds its analysis frames (query_input.h).
    if (!(m.frame_count * m.frame_time <= fuzz::kMaxQuerySeconds)) return 0;
    s = g_fixture->db->Query(m, q, &hits);
  }
  if (s.IsCorruption() || s.IsIOError()) Fail("query", s);
  if (s.ok()) CheckHits(q, hits, self);
  return 0;
}
