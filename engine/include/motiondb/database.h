// Database: one motiondb database — a directory holding one LMDB environment.
//
//   std::unique_ptr<motiondb::Database> db;
//   motiondb::OpenOptions open;  open.create_if_missing = true;
//   motiondb::Status s = motiondb::Database::Open("captures.mdb", open, &db);
//   motiondb::Motion m;
//   s = motiondb::io::ImportFile("walk_01.bvh", {}, &m);      // motiondb/import.h
//   motiondb::IngestResult r;
//   if (s.ok()) s = db->Ingest(m, {.name = "walk_01.bvh"}, &r);
//
// Every write (ingest, remove) is one LMDB transaction: it commits whole or not
// at all, even if the process is killed mid-way. The map grows by itself.
//
// Errors: every call returns a Status (status.h) and leaves its outputs
// unspecified when it is not OK, unless it says otherwise; a failed write
// changes nothing. IOError means the operating system or LMDB failed;
// Corruption that stored bytes failed verification (the message names the
// record).
//
// Ownership: Open hands the caller the Database; snapshots it begins must be
// destroyed before it.
//
// Thread safety: a Database may be shared by any number of threads; reads run
// in parallel, writes are serialized (also across processes: many processes may
// open the same database, one writes at a time).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "motiondb/motion.h"
#include "motiondb/options.h"
#include "motiondb/positions.h"
#include "motiondb/query.h"
#include "motiondb/status.h"
#include "motiondb/transaction.h"

namespace motiondb {

namespace internal { struct Access; }  // engine code's way in (engine/db/database_impl.h)

struct IngestResult {
  uint64_t id = 0;            // the new sequence, or the one it duplicates
  bool duplicate = false;     // identical content was already stored: nothing written
  std::string duplicate_name; // the stored sequence's name when duplicate
};

struct TableStats {
  std::string name;
  uint64_t entries = 0;
  uint64_t bytes = 0;  // pages in use * page size
};

struct DatabaseStats {
  uint32_t format_version = 0;
  uint64_t sequences = 0;
  uint64_t skeletons = 0;
  uint64_t frames = 0;
  uint64_t raw_frame_bytes = 0;     // frames as float32
  uint64_t stored_frame_bytes = 0;  // their frame chunk records
  uint64_t file_bytes = 0;          // data.mdb on disk
  uint64_t map_bytes = 0;           // current LMDB map size
  std::vector<TableStats> tables;
};

struct VerifyReport {
  uint64_t records = 0;
  uint64_t pages = 0;                 // LMDB pages walked (branch, leaf, overflow)
  std::vector<std::string> problems;  // one line each; empty when clean
  bool ok() const { return problems.empty(); }
};

// What an index build expects its peak memory to be, estimated before it
// starts from the stored frame counts, the descriptor widths, the exact-QT
// sample and the database file (engine/index/builder_memory.h says how; each
// part is an upper bound, docs/experiments.md compares it with measured RSS).
struct IndexBuildEstimate {
  uint64_t segments = 0;            // at most, over all nodes (clips of min_clip_seconds)
  uint64_t qt_sample_segments = 0;  // the largest exact-QT run (one node's sample)
  uint64_t qt_graph_bytes = 0;      // its threshold graph, every pair within the diameter
  uint64_t analysis_bytes = 0;      // a batch of captures decoded and analysed, their descriptors
  uint64_t clustering_bytes = 0;    // the exact samples' descriptors and the largest QT run
  uint64_t plan_bytes = 0;          // cuts, ranges and patterns of every segment, held to the write
  uint64_t write_bytes = 0;         // postings and the write transaction's dirty pages
  uint64_t heap_bytes = 0;          // allocated at the peak: held to the limit
  uint64_t mapped_bytes = 0;        // database file pages read (page cache the kernel may reclaim)
  uint64_t resident_bytes = 0;      // the process's resident set before the build
  uint64_t limit_bytes = 0;         // the memory limit in force
  // The peak resident set size, as /usr/bin/time -v reports it.
  uint64_t peak_bytes() const { return resident_bytes + heap_bytes + mapped_bytes; }
};

// The hierarchical motion index (docs/design.md#index-build).
struct IndexBuildReport {
  uint64_t sequences = 0;
  uint64_t segments = 0;           // over all nodes
  uint64_t patterns = 0;           // over all nodes
  uint64_t exact_segments = 0;     // clustered by exact QT over the sample (all, within the limit)
  uint64_t joined_segments = 0;    // outside it, joined a pattern as at ingest (the rest: QT rounds)
  double analysis_seconds = 0;     // features + segmentation
  double clustering_seconds = 0;   // QT + merge (beside the analysis: the stages overlap)
  double assign_seconds = 0;       // segments outside the exact sets (beside the analysis too)
  double write_seconds = 0;
  double seconds = 0;              // the whole build
  // Captures ingested while the build ran, indexed by catching up on a later
  // snapshot (or, for the last few, inside the write transaction).
  uint64_t caught_up = 0;
  double catch_up_seconds = 0;
  // Where the time went (`index build --verbose`): CPU seconds per stage,
  // summed over the threads that ran it, so they add up to the build's CPU
  // time and stay meaningful on a busy machine. The analysis stages:
  double decode_cpu_seconds = 0;           // reading and decoding the stored frames
  double features_cpu_seconds = 0;         // joint-angle features of every node
  double neighbour_graph_cpu_seconds = 0;  // ISOMAP's k-NN graphs
  double geodesics_cpu_seconds = 0;        // their shortest paths
  double eigen_solve_cpu_seconds = 0;      // MDS
  double cut_rule_cpu_seconds = 0;         // curve analysis and cuts
  double descriptors_cpu_seconds = 0;      // segment descriptors
  // and of each phase (their wall times are above): the analysis's is the sum
  // of its steps; clustering's and assignment's, which run beside it, the CPU
  // of the thread that runs them.
  double analysis_cpu_seconds = 0;
  double clustering_cpu_seconds = 0;
  double assign_cpu_seconds = 0;  // joins and QT rounds of the leftovers
  double catch_up_cpu_seconds = 0;
  double write_cpu_seconds = 0;
  double cpu_seconds = 0;         // the whole build
  std::vector<std::string> skipped;  // "name: why" for captures that could not be analysed
  IndexBuildEstimate estimate;       // made before the build started
};

struct NodeIndexStats {
  Node node = Node::kBody;
  uint32_t patterns = 0;
  uint64_t segments = 0;         // symbols over all pattern lists
  uint64_t postings = 0;         // (sequence, position) entries
  uint64_t posting_bytes = 0;    // stored posting records
  uint64_t posting_chunks = 0;   // posting records (chunks of <= ~256 entries)
};

struct IndexStats {
  bool exists = false;
  uint64_t generation = 0;
  uint64_t sequences = 0;        // indexed sequences
  std::vector<NodeIndexStats> nodes;  // 18, in Node order
};

// One symbol of a pattern list: segment [begin, end) in source frames.
struct SegmentInfo {
  uint32_t begin = 0, end = 0;
  uint32_t pattern = 0;
  friend bool operator==(const SegmentInfo&, const SegmentInfo&) = default;
};

// A capture made ready to store: checked, mapped onto the body, hashed, its
// frames compressed and, when the database has an index, analysed — the CPU
// work of an ingest, done by Database::Prepare outside any transaction.
// Movable, not copyable; stored (in groups) by Database::IngestPrepared.
class PreparedCapture {
 public:
  PreparedCapture();
  ~PreparedCapture();
  PreparedCapture(PreparedCapture&&) noexcept;
  PreparedCapture& operator=(PreparedCapture&&) noexcept;

  const std::string& name() const;  // the sequence name it will be stored under
  uint32_t frames() const;
  uint64_t encoded_bytes() const;   // of its compressed frames

  // Opaque: defined inside the engine.
  struct Impl;

 private:
  friend class Database;
  std::unique_ptr<Impl> impl_;
};

class Database {
 public:
  // Opens the database in directory `path`. NotFound when there is none (and
  // !create_if_missing); NotSupported for a newer format or a directory that is
  // not a motiondb database; Corruption when its metadata fails verification.
  static Status Open(const std::filesystem::path& path, const OpenOptions& options,
                     std::unique_ptr<Database>* out);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  // Begins a read transaction (transaction.h) and sets *out to it.
  Status BeginSnapshot(std::unique_ptr<Snapshot>* out) const;

  // Stores `motion` under options.name in one transaction. When an identical
  // capture (same skeleton, frame time and values) is already stored, writes
  // nothing and reports it in *result. AlreadyExists when the name is taken by
  // different content; InvalidArgument for an inconsistent Motion or a
  // skeleton that does not map onto the body (the message names the
  // sequence); NotSupported when the database's index must be rebuilt first.
  Status Ingest(const Motion& motion, const IngestOptions& options, IngestResult* result);

  // Ingest in two steps, for many captures at once. Prepare does all of
  // Ingest's CPU work for one capture, with no transaction held: call it
  // from several threads at once (it returns the errors Ingest returns for
  // the capture itself). IngestPrepared then stores captures[0], [1], ... in
  // that order in one transaction, so one commit (one fsync) serves them
  // all: (*statuses)[i] is captures[i]'s outcome (AlreadyExists when its
  // name is taken by other content: nothing of it is written, the others
  // still are) and (*results)[i] its sequence, or the stored one it
  // duplicates. A non-OK return is a failed transaction (a full disk, an
  // I/O error): then none of the group is stored and every status is that
  // error. The group is atomic on a crash: all of it is stored or none.
  Status Prepare(Motion motion, const IngestOptions& options, PreparedCapture* out) const;
  Status IngestPrepared(std::vector<PreparedCapture>& captures, std::vector<IngestResult>* results,
                        std::vector<Status>* statuses);

  // Deletes a sequence (by decimal id or name) and everything derived from it
  // (frames, index records, postings) in one transaction. NotFound when no
  // sequence has that id or name.
  Status Remove(std::string_view id_or_name);

  // Snapshot's List, Find and ReadMotion, each in a snapshot of its own (so
  // two calls may see different states; use one Snapshot for reads that must
  // agree).
  Status List(std::vector<SequenceInfo>* out) const;
  Status Find(std::string_view id_or_name, SequenceInfo* out) const;
  Status ReadMotion(uint64_t id, uint32_t begin, uint32_t end, Motion* out) const;

  // Counts and sizes of the whole database (`motiondb stat`).
  Status Stat(DatabaseStats* out) const;
  // Checks every page of the LMDB file (headers, bounds, B-tree order, the
  // free list) and every record: envelopes, checksums, schemas, references and
  // counts (`motiondb verify`). Returns OK when it could run; findings are in
  // *report, all of them, also after a check failed (VerifyDatabase, in
  // maintenance.h, verifies a database too damaged to open).
  Status Verify(VerifyReport* report) const;
  // Calls `line` with every record as one JSON object per line (`motiondb dump`):
  // a header {"motiondb_dump": 1, "format_version"}, then the store's records
  // (meta, skeletons, sequences, their name and hash references, frame chunks)
  // and, when the database has an index, the index's (its metadata, segments,
  // patterns, pattern lists, posting chunks). Each object's "table" names its
  // sub-database. A record that fails to decode becomes {"table", "key_hex",
  // "error"} and the dump goes on; a failed read of the store is the error.
  Status Dump(const std::function<void(const std::string&)>& line) const;

  // Builds (or rebuilds) the whole index: written beside the old one in
  // transactions of options.write_batch_sequences captures, then published
  // by one last transaction, so readers see the old index whole until then
  // and a build that dies midway leaves it as it was (the next build reclaims
  // what it wrote). Once an index exists, Ingest indexes every new capture in
  // its own transaction.
  // `progress` (may be empty) gets (done, total, stage). Captures that cannot
  // be analysed are listed in report->skipped, not an error; InvalidArgument
  // for an option out of range (a pattern angle outside (0, 180]);
  // ResourceLimit, before anything is written, when its estimated memory is
  // above options.memory_limit_bytes (EstimateIndexBuild). On failure the
  // previous index, if any, is unchanged.
  Status BuildIndex(const std::function<void(size_t, size_t, const char*)>& progress,
                    IndexBuildReport* report, const IndexBuildOptions& options = {});
  // The peak memory BuildIndex(options) would take on the stored sequences
  // and the limit it would be held to (BuildIndex refuses with ResourceLimit,
  // before writing anything, when out->heap_bytes > out->limit_bytes).
  Status EstimateIndexBuild(const IndexBuildOptions& options, IndexBuildEstimate* out) const;
  // Counts of the index; out->exists is false (and the rest empty) without one.
  Status IndexStat(IndexStats* out) const;
  // The pattern list of sequence `id` for `node`. NotFound without an index
  // or without that sequence.
  Status Segments(uint64_t id, Node node, std::vector<SegmentInfo>* out) const;

  // World positions of frames [begin, end) of sequence `id` (positions.h; the
  // range as Snapshot::ReadMotion takes it, UINT32_MAX to the end), its
  // points labelled by the body map the sequence was stored with.
  // InvalidArgument, naming the range, for frames outside the sequence.
  Status Positions(uint64_t id, uint32_t begin, uint32_t end, JointPositions* out) const;
  // The ISOMAP curve of `node` of sequence `id`, with its stored segments and
  // patterns (positions.h). NotFound when the database has no index.
  Status Curve(uint64_t id, Node node, NodeCurve* out) const;

  // Finds the stored sequences most like `example` (see query.h), best first,
  // in a snapshot of its own (Snapshot::Query runs in one the caller holds).
  // NotFound when the database has no index; InvalidArgument for options out
  // of range (top_k 0, alpha outside [0, 1], an unknown node); NotSupported
  // for an index to rebuild first.
  Status Query(const Motion& example, const QueryOptions& options, std::vector<QueryHit>* hits,
               QueryStats* stats = nullptr) const;
  // The same with frames [begin, end) of stored sequence `id` as the example
  // (end = UINT32_MAX: to its end). InvalidArgument when the range is empty or
  // runs past the sequence.
  Status QueryStored(uint64_t id, uint32_t begin, uint32_t end, const QueryOptions& options,
                     std::vector<QueryHit>* hits, QueryStats* stats = nullptr) const;

  // Reads what queries keep in memory and would otherwise read as they go
  // (every indexed sequence's summary and signature shape, ~8.5 KB each):
  // for a process about to answer many queries (a server, a benchmark), so
  // that none of them pays for those reads. Without it, a handle's second
  // query starts a thread that reads them in the background. NotFound
  // without an index.
  Status Preload() const;

  // Writes a consistent, compacted copy of the database into directory `to`
  // (created; it must not hold a database) from one snapshot, while writers
  // go on (`motiondb backup`). The pages are checked first: a damaged
  // database is refused (Corruption) — `RecoverDatabase` salvages it.
  Status Backup(const std::filesystem::path& to) const;

  // The directory the database was opened in.
  const std::filesystem::path& path() const;

  // Opaque: the state behind the handle, defined inside the engine.
  struct Impl;

 private:
  friend struct internal::Access;
  explicit Database(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace motiondb
