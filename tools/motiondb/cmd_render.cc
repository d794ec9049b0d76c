// motiondb render: a stored sequence as a stick-figure filmstrip (SVG, PNG)
// or animation (GIF); and the pictures of query --render, segments --plot and
// eval --plot (pictures.h).
#include <cstdio>
#include <fstream>

#include "motiondb/positions.h"
#include "tools/motiondb/cli.h"
#include "tools/motiondb/pictures.h"

namespace motiondb::cli {

Status PlotFormat(const std::string& path, view::ImageFormat* out) {
  MOTIONDB_RETURN_IF_ERROR(view::FormatFromPath(path, out));
  if (*out == view::ImageFormat::kGif) return Status::InvalidArgument(path + ": a plot is drawn as .svg or .png");
  return Status::OK();
}

Status WritePicture(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (out) out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (out) out.close();
  if (!out) return Status::IOError(path + ": cannot write the picture");
  return Status::OK();
}

std::string RangeText(uint32_t begin, uint32_t end) {
  return "frames [" + std::to_string(begin) + ", " + std::to_string(end) + ")";
}

Status RenderHits(const Database& db, view::Take example, const std::vector<QueryHit>& hits, Node node,
                  const std::string& path) {
  view::ImageFormat format;
  MOTIONDB_RETURN_IF_ERROR(view::FormatFromPath(path, &format));
  std::vector<view::Take> rows;
  rows.push_back(std::move(example));
  for (size_t i = 0; i < hits.size(); ++i) {
    const QueryHit& h = hits[i];
    view::Take t;
    MOTIONDB_RETURN_IF_ERROR(db.Positions(h.id, h.begin, h.end, &t.positions));
    char score[32];
    std::snprintf(score, sizeof score, "%.3f", h.score);
    t.label = "#" + std::to_string(i + 1) + "  " + h.name + "  score " + score + "  " + RangeText(h.begin, h.end);
    rows.push_back(std::move(t));
  }
  view::TakeOptions options;
  options.highlight = node;
  options.cell_height = 140;
  options.poses = 6;
  std::string bytes;
  MOTIONDB_RETURN_IF_ERROR(view::RenderTakes(rows, options, format, &bytes));
  return WritePicture(path, bytes);
}

Status PlotSegments(const Database& db, const SequenceInfo& info, Node node, const std::string& path) {
  view::ImageFormat format;
  MOTIONDB_RETURN_IF_ERROR(view::FormatFromPath(path, &format));
  NodeCurve curve;
  MOTIONDB_RETURN_IF_ERROR(db.Curve(info.id, node, &curve));
  const std::string title = info.name + "  ·  " + std::string(NodeName(node)) + "  ·  ISOMAP curve, " +
                            std::to_string(curve.patterns.size()) + " segments (pattern ids)";
  std::string bytes;
  MOTIONDB_RETURN_IF_ERROR(view::PlotCurve(curve, title, format, &bytes));
  return WritePicture(path, bytes);
}

Status PlotRetrieval(const view::RetrievalSummary& summary, const std::string& path) {
  view::ImageFormat format;
  MOTIONDB_RETURN_IF_ERROR(view::FormatFromPath(path, &format));
  std::string bytes;
  MOTIONDB_RETURN_IF_ERROR(view::PlotRetrieval(summary, format, &bytes));
  return WritePicture(path, bytes);
}

namespace {

struct RenderArgs {
  std::string db, seq, frames, node = "body", out;
  int poses = view::TakeOptions().poses;
  int height = view::TakeOptions().cell_height;
};

int RunRender(const RenderArgs& a) {
  uint32_t begin = 0, end = 0;
  Status s;
  auto node = ParseNode(a.node);
  if (!node) s = Status::InvalidArgument("unknown node '" + a.node + "' (body, upper_body, ..., right_foot)");
  view::ImageFormat format;
  if (s.ok()) s = view::FormatFromPath(a.out, &format);
  if (!s.ok()) return Report("render", s), kExitUsage;
  std::unique_ptr<Database> db;
  SequenceInfo info;
  view::Take take;
  s = OpenDatabase(a.db, true, &db);
  if (s.ok()) s = db->Find(a.seq, &info);
  // --frames follows the one rule of cli_args.h: a range past the end is a usage error.
  if (s.ok()) {
    const Status range = FrameRange(a.frames, info.frame_count, "sequence '" + info.name + "'", &begin, &end);
    if (!range.ok()) return Report("render", range), kExitUsage;
  }
  if (s.ok()) s = db->Positions(info.id, begin, end, &take.positions);
  if (s.ok() && take.positions.frame_count == 0) s = Status::InvalidArgument(info.name + " has no frames to draw");
  take.label = info.name + "  " + RangeText(take.positions.first_frame,
                                             take.positions.first_frame + take.positions.frame_count);
  if (*node != Node::kBody) take.label += "  (" + std::string(NodeName(*node)) + ")";
  view::TakeOptions options;
  options.highlight = *node;
  options.poses = a.poses;
  options.cell_height = a.height;
  std::string bytes;
  if (s.ok()) s = view::RenderTakes({take}, options, format, &bytes);
  if (s.ok()) s = WritePicture(a.out, bytes);
  if (!s.ok()) return Report("render", s);
  return kExitOk;
}

}  // namespace

void AddRender(CLI::App& app, Outcome& out) {
  auto* cmd = app.add_subcommand(
      "render", "Draw a stored sequence as a stick figure: a filmstrip (.svg, .png) or an animation (.gif)");
  auto a = std::make_shared<RenderArgs>();
  cmd->add_option("DB", a->db, "Database directory")->required();
  cmd->add_option("SEQ", a->seq, "Sequence id or name")->required();
  cmd->add_option("--frames", a->frames, "Frames A:B, A < B <= the sequence's frames (default: all)");
  cmd->add_option("--node", a->node, "Body node to highlight (body, left_arm_chain, ...)")->capture_default_str();
  cmd->add_option("-o,--output", a->out, "The picture: OUT.svg, OUT.png or OUT.gif")->required();
  cmd->add_option("--poses", a->poses, "Poses in the filmstrip")->capture_default_str()->check(WholeIn(1, 64));
  cmd->add_option("--height", a->height, "Pixels of one pose's cell")->capture_default_str()->check(WholeIn(40, 2000));
  cmd->callback([&out, a] { out.exit_code = RunRender(*a); });
}

}  // namespace motiondb::cli
