// The pictures motiondb draws: takes as filmstrips (SVG, PNG) or animations
// (GIF), a node's ISOMAP curve with its cuts and patterns, and a retrieval
// evaluation's per-class AP and precision-recall curve.
//
// Every function draws through a Canvas (canvas.h) and returns the encoded
// file's bytes; the caller writes them. Errors are InvalidArgument for input
// that cannot be drawn (no frames, an unsupported format for the picture).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "motiondb/positions.h"
#include "motiondb/status.h"

namespace motiondb::view {

enum class ImageFormat { kSvg, kPng, kGif };

// By the path's extension (.svg, .png, .gif, any case); InvalidArgument naming
// the path otherwise.
Status FormatFromPath(const std::filesystem::path& path, ImageFormat* out);

// One row of a picture: a take and the line of text above it.
struct Take {
  JointPositions positions;
  std::string label;
};

struct TakeOptions {
  Node highlight = Node::kBody;  // the node drawn in full colour (kBody: all)
  int poses = 8;                 // filmstrip: evenly spaced poses per row (first and last frame included)
  int cell_height = 180;         // pixels of one pose's cell
  // GIF: frames per second, and at most this many frames (longer takes are
  // sampled more sparsely). Every row plays its whole take in the same time,
  // so an example and its hits start and end together.
  double gif_fps = 15;
  int max_gif_frames = 300;
};

// Rows of takes, each from its own fixed camera framing the whole take: a
// filmstrip of `poses` poses per row (SVG, PNG), or one animated cell per row
// (GIF). A legend of the body's colours closes the picture.
Status RenderTakes(const std::vector<Take>& takes, const TakeOptions& options, ImageFormat format,
                   std::string* bytes);

// The ISOMAP curve of one node (Database::Curve): its first two coordinates
// as a curve coloured by segment, and its coordinates over time with the cuts
// and each segment's pattern id. SVG or PNG.
Status PlotCurve(const NodeCurve& curve, const std::string& title, ImageFormat format, std::string* bytes);

// What `motiondb eval` measured, for PlotRetrieval.
struct RetrievalSummary {
  std::string title;
  std::vector<std::pair<std::string, double>> class_ap;  // label, AP
  double map = 0;
  std::vector<double> interpolated_precision;            // at recall 0, 0.1, ..., 1
};

// Per-class AP as bars and the precision-recall curve. SVG or PNG.
Status PlotRetrieval(const RetrievalSummary& summary, ImageFormat format, std::string* bytes);

}  // namespace motiondb::view
