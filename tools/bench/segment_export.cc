// segment_export: the stored segments of one node of an indexed database as a
// labelled TSV, the input of qt_accuracy (clustering accuracy against labels on
// real segments, the paper's Table 1).
//
//   segment_export DB NODE [--column C] [--labels TSV] [--class LABEL=CLASS]...
//                  [--rest CLASS] > segments.tsv
//
// One line per segment, in the order the index build clustered them (stored
// sequence order, then segment order): "class<TAB>descriptor values". The
// descriptors are recomputed from the stored frames, with the landmarks and the
// cuts the index stored, by the index's own DescribeSegments — so they are the
// very points the build's QT saw, and QT on them with the index's diameters
// gives the build's patterns again. A '#' header line carries the node's
// qt.max_diameter and qt.merge_diameter and its stored pattern count, which
// qt_accuracy takes as its defaults.
//
// The class of a segment is its sequence's label in column C (default
// "content"): its tag C, or else the row of --labels whose name has the same
// file name as the sequence (a labels.tsv that names "dataset-2/x.bvh" labels a
// sequence ingested as "x.bvh"). --class maps a label to a coarser class
// (repeatable); --rest names the class of every label not mapped (otherwise
// labels pass unchanged). C = "pattern" takes the stored pattern id of each
// segment instead, which checks that qt_accuracy's QT reproduces the index.
// Sequences without a label, or not indexed, are skipped with a note on stderr.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/index/analysis.h"
#include "engine/index/index_store.h"
#include "motiondb/ingest.h"
#include "engine/store/catalog.h"

namespace {

using namespace motiondb;

struct Args {
  std::string db, node, column = "content", labels, rest;
  std::map<std::string, std::string> classes;
};

std::string FileName(const std::string& name) { return std::filesystem::path(name).filename().string(); }

// The sequence's label in `column`, or "" when it has none.
std::string SequenceLabel(const SequenceInfo& info, const Args& args,
                          const std::map<std::string, Tags>& table) {
  const Tags* tags = &info.tags;
  auto from_table = table.find(FileName(info.name));
  for (int pass = 0; pass < 2; ++pass) {
    for (const auto& [key, value] : *tags)
      if (key == args.column) return value;
    if (from_table == table.end()) break;
    tags = &from_table->second;
  }
  return "";
}

std::string ClassOf(const std::string& label, const Args& args) {
  auto it = args.classes.find(label);
  if (it != args.classes.end()) return it->second;
  return args.rest.empty() ? label : args.rest;
}

// The node's descriptors of one indexed sequence, from the stored cuts.
Status Describe(const store::Txn& txn, const store::SequenceRow& row, Node node,
                index::PatternList* list, index::NodeSegments* segs) {
  index::SequenceIndex si;
  MOTIONDB_RETURN_IF_ERROR(index::LoadSequenceIndex(txn, row.info.id, &si));
  MOTIONDB_RETURN_IF_ERROR(index::LoadPatternList(txn, row.info.id, node, list));
  Motion motion;
  MOTIONDB_RETURN_IF_ERROR(store::LoadMotion(txn, row, 0, row.info.frame_count, &motion));
  features::SequenceFeatures features;
  MOTIONDB_RETURN_IF_ERROR(features::ComputeFeatures(motion, index::MapFromLandmarks(si.landmarks), &features));
  return index::DescribeSegments(features, node, list->cuts, segs);
}

Status Export(const Args& args) {
  const std::optional<Node> node = ParseNode(args.node);
  if (!node) return Status::InvalidArgument("unknown node '" + args.node + "'");
  // Label rows keyed by file name (see the file comment).
  std::map<std::string, Tags> table;
  if (!args.labels.empty()) {
    ingest::LabelTable labels;
    MOTIONDB_RETURN_IF_ERROR(ingest::ReadLabels(args.labels, &labels));
    for (const auto& [name, tags] : labels.rows) table[FileName(name)] = tags;
  }
  std::unique_ptr<store::Env> env;
  store::EnvOptions options;
  options.read_only = true;
  MOTIONDB_RETURN_IF_ERROR(store::Env::Open(args.db, options, &env));
  std::unique_ptr<store::ReadTxn> txn;
  MOTIONDB_RETURN_IF_ERROR(env->BeginRead(&txn));
  index::IndexMeta meta;
  bool indexed = false;
  MOTIONDB_RETURN_IF_ERROR(index::LoadIndexMeta(*txn, &meta, &indexed));
  if (!indexed) return Status::InvalidArgument(args.db + ": no index (run motiondb index build)");
  const int n = static_cast<int>(*node);
  std::printf("# node %s diameter %.9g merge %.9g patterns %u\n", args.node.c_str(),
              meta.params.max_diameter[n], meta.params.merge_diameter[n], meta.pattern_count[n]);

  std::vector<store::SequenceRow> rows;
  MOTIONDB_RETURN_IF_ERROR(store::ListSequences(*txn, &rows));
  for (const store::SequenceRow& row : rows) {
    const bool by_pattern = args.column == "pattern";
    const std::string label = by_pattern ? "" : SequenceLabel(row.info, args, table);
    if (!by_pattern && label.empty()) {
      std::fprintf(stderr, "segment_export: %s: no '%s' label, skipped\n", row.info.name.c_str(),
                   args.column.c_str());
      continue;
    }
    index::PatternList list;
    index::NodeSegments segs;
    Status s = Describe(*txn, row, *node, &list, &segs);
    if (!s.ok()) {
      std::fprintf(stderr, "segment_export: %s: %s, skipped\n", row.info.name.c_str(), s.message().c_str());
      continue;
    }
    for (Eigen::Index i = 0; i < segs.descriptors.rows(); ++i) {
      const std::string cls = by_pattern ? std::to_string(list.patterns[static_cast<size_t>(i)]) : ClassOf(label, args);
      std::fputs(cls.c_str(), stdout);
      for (Eigen::Index c = 0; c < segs.descriptors.cols(); ++c) std::printf("\t%.9g", segs.descriptors(i, c));
      std::fputc('\n', stdout);
    }
  }
  return Status::OK();
}

int Usage() {
  std::fprintf(stderr,
               "usage: segment_export DB NODE [--column C] [--labels TSV] [--class LABEL=CLASS]...\n"
               "                      [--rest CLASS] > segments.tsv\n");
  return EXIT_FAILURE;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--column" && has_value) args.column = argv[++i];
    else if (arg == "--labels" && has_value) args.labels = argv[++i];
    else if (arg == "--rest" && has_value) args.rest = argv[++i];
    else if (arg == "--class" && has_value) {
      const std::string spec = argv[++i];
      const size_t eq = spec.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size()) return Usage();
      args.classes[spec.substr(0, eq)] = spec.substr(eq + 1);
    } else if (arg.empty() || arg[0] == '-') return Usage();
    else positional.push_back(arg);
  }
  if (positional.size() != 2) return Usage();
  args.db = positional[0];
  args.node = positional[1];
  const Status s = Export(args);
  if (!s.ok()) {
    std::fprintf(stderr, "segment_export: %s\n", s.message().c_str());
    return EXIT_FAILURE;
  }
  return EXIT_SUCCESS;
}
