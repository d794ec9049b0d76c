#include "tools/view/pictures.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <memory>

#include "tools/view/canvas.h"
#include "tools/view/figure.h"
#include "tools/view/image_codec.h"

namespace motiondb::view {

namespace {

const Color kWhite{255, 255, 255};
const Color kInk{0x22, 0x22, 0x22};
const Color kMuted{0x77, 0x77, 0x77};
const Color kRule{0xcc, 0xcc, 0xcc};
constexpr double kMargin = 14;
constexpr double kLabelSize = 13;
constexpr double kSmallSize = 10;

// Distinct colours for consecutive segments of a curve (Tableau 10).
const Color kCycle[] = {{0x4e, 0x79, 0xa7}, {0xf2, 0x8e, 0x2b}, {0xe1, 0x57, 0x59}, {0x76, 0xb7, 0xb2},
                        {0x59, 0xa1, 0x4f}, {0xed, 0xc9, 0x48}, {0xb0, 0x7a, 0xa1}, {0xff, 0x9d, 0xa7},
                        {0x9c, 0x75, 0x5f}, {0xba, 0xb0, 0xac}};

std::string Format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

std::unique_ptr<Canvas> MakeCanvas(ImageFormat format, int w, int h) {
  if (format == ImageFormat::kSvg) return std::make_unique<SvgCanvas>(w, h, kWhite);
  return std::make_unique<RasterCanvas>(w, h, kWhite);
}

Status Encode(Canvas& canvas, ImageFormat format, std::string* bytes) {
  if (format == ImageFormat::kSvg) {
    *bytes = static_cast<SvgCanvas&>(canvas).Finish();
    return Status::OK();
  }
  return EncodePng(static_cast<RasterCanvas&>(canvas).image(), bytes);
}

// The ten leaves' colours in a line (or lines) from (x, y); returns the height used.
double DrawLegend(Canvas& canvas, double x, double y, double max_width) {
  canvas.BeginGroup("legend");
  double cx = x, cy = y;
  for (int n = kFirstLeaf; n < kNodeCount; ++n) {
    const std::string name(NodeName(static_cast<Node>(n)));
    const double w = 14 + TextWidth(name, kSmallSize) + 12;
    if (cx > x && cx + w > x + max_width) cx = x, cy += 16;
    canvas.Rect({cx, cy - 9}, 10, 10, NodeColor(static_cast<Node>(n)), "swatch");
    canvas.Text({cx + 14, cy}, kSmallSize, kInk, Anchor::kStart, name);
    cx += w;
  }
  canvas.EndGroup();
  return cy - y + 16;
}

uint32_t PoseFrame(int i, int count, uint32_t frames) {
  if (count <= 1 || frames <= 1) return 0;
  return static_cast<uint32_t>(std::lround(double(i) * (frames - 1) / (count - 1)));
}

// Axes of a plot in box (x, y, w, h) mapping [x0, x1] x [y0, y1].
struct Axes {
  double x, y, w, h, x0, x1, y0, y1;
  Point At(double u, double v) const {
    return {x + (u - x0) / (x1 - x0) * w, y + h - (v - y0) / (y1 - y0) * h};
  }
};

void DrawFrame(Canvas& canvas, const Axes& a) {
  canvas.Line({a.x, a.y + a.h}, {a.x + a.w, a.y + a.h}, 1, kMuted, "axis");
  canvas.Line({a.x, a.y}, {a.x, a.y + a.h}, 1, kMuted, "axis");
}

}  // namespace

Status FormatFromPath(const std::filesystem::path& path, ImageFormat* out) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".svg") *out = ImageFormat::kSvg;
  else if (ext == ".png") *out = ImageFormat::kPng;
  else if (ext == ".gif") *out = ImageFormat::kGif;
  else return Status::InvalidArgument(path.string() + ": the picture's name must end in .svg, .png or .gif");
  return Status::OK();
}

Status RenderTakes(const std::vector<Take>& takes, const TakeOptions& options, ImageFormat format,
                   std::string* bytes) {
  if (takes.empty()) return Status::InvalidArgument("nothing to draw: no takes");
  for (const Take& t : takes)
    if (t.positions.frame_count == 0) return Status::InvalidArgument("nothing to draw: '" + t.label + "' has no frames");
  if (options.poses < 1 || options.poses > 64) return Status::InvalidArgument("poses must be in [1, 64]");
  if (options.cell_height < 40 || options.cell_height > 2000)
    return Status::InvalidArgument("cell height must be in [40, 2000] pixels");
  std::vector<Stage> stages;
  std::vector<double> aspects;
  for (const Take& t : takes) {
    stages.push_back(Stage::Frame(t.positions));
    aspects.push_back(stages.back().aspect());
  }
  std::vector<double> sorted = aspects;
  std::sort(sorted.begin(), sorted.end());
  const double aspect = std::clamp(sorted[sorted.size() / 2], 0.6, 2.4);
  const bool gif = format == ImageFormat::kGif;
  const int poses = gif ? 1 : options.poses;
  const double cell_h = options.cell_height, cell_w = std::round(cell_h * aspect), gap = 6;
  const double row_h = kLabelSize + 8 + cell_h + (gif ? 0 : kSmallSize + 6) + 10;
  double label_w = 0;
  for (const Take& t : takes) label_w = std::max(label_w, TextWidth(t.label, kLabelSize));
  const double content_w = std::max(poses * cell_w + (poses - 1) * gap, std::min(label_w, 1600.0));
  const int width = static_cast<int>(std::ceil(2 * kMargin + std::max(content_w, 260.0)));
  // Legend lines at this width, measured by drawing into a throwaway canvas.
  SvgCanvas probe(width, 100, kWhite);
  const double legend_h = DrawLegend(probe, kMargin, 0, width - 2 * kMargin);
  const int height = static_cast<int>(std::ceil(kMargin + takes.size() * row_h + legend_h + kMargin));

  // What does not move (labels, cells, ground, legend), then what does: an
  // animation draws the first part once and each frame over a copy of it.
  auto cell_origin = [&](size_t r, int i) {
    return Point{kMargin + i * (cell_w + gap), kMargin + r * row_h + kLabelSize + 8};
  };
  std::vector<std::vector<Stage>> fitted(takes.size());
  for (size_t r = 0; r < takes.size(); ++r)
    for (int i = 0; i < poses; ++i) {
      Stage stage = stages[r];
      const Point o = cell_origin(r, i);
      stage.Fit(o.x + 3, o.y + 3, cell_w - 6, cell_h - 6);
      fitted[r].push_back(stage);
    }
  auto draw_still = [&](Canvas& canvas) {
    for (size_t r = 0; r < takes.size(); ++r) {
      const Take& t = takes[r];
      canvas.BeginGroup(r == 0 ? "row example" : "row");
      canvas.Text({kMargin, kMargin + r * row_h + kLabelSize}, kLabelSize, kInk, Anchor::kStart, t.label, "label");
      for (int i = 0; i < poses; ++i) {
        const Point o = cell_origin(r, i);
        canvas.BeginGroup("cell");
        canvas.Rect(o, cell_w, cell_h, {0xf7, 0xf7, 0xf5}, "cell-background");
        fitted[r][i].DrawGround(canvas, t.positions);
        if (!gif)
          canvas.Text({o.x + cell_w / 2, o.y + cell_h + kSmallSize + 3}, kSmallSize, kMuted, Anchor::kMiddle,
                      "frame " + std::to_string(t.positions.first_frame + PoseFrame(i, poses, t.positions.frame_count)),
                      "frame");
        canvas.EndGroup();
      }
      canvas.EndGroup();
    }
    DrawLegend(canvas, kMargin, kMargin + takes.size() * row_h + 10, width - 2 * kMargin);
  };
  auto draw_moving = [&](Canvas& canvas, int gif_frame, int gif_frames) {
    for (size_t r = 0; r < takes.size(); ++r) {
      const Take& t = takes[r];
      canvas.BeginGroup(r == 0 ? "poses example" : "poses");
      for (int i = 0; i < poses; ++i) {
        const uint32_t f = gif ? PoseFrame(gif_frame, gif_frames, t.positions.frame_count)
                               : PoseFrame(i, poses, t.positions.frame_count);
        fitted[r][i].DrawRoot(canvas, t.positions, f);
        fitted[r][i].DrawPose(canvas, t.positions, f, options.highlight);
      }
      canvas.EndGroup();
    }
  };

  if (!gif) {
    auto canvas = MakeCanvas(format, width, height);
    draw_still(*canvas);
    draw_moving(*canvas, 0, 1);
    return Encode(*canvas, format, bytes);
  }
  if (!(options.gif_fps > 0 && options.gif_fps <= 50)) return Status::InvalidArgument("GIF rate must be in (0, 50] fps");
  if (options.max_gif_frames < 2 || options.max_gif_frames > 3000)
    return Status::InvalidArgument("GIF frames must be in [2, 3000]");
  double seconds = 0;
  for (const Take& t : takes) seconds = std::max(seconds, t.positions.frame_count * t.positions.frame_time);
  const int frames = std::clamp(static_cast<int>(std::lround(seconds * options.gif_fps)), 2, options.max_gif_frames);
  // The delay keeps the longest take at its real speed (GIF counts 1/100 s).
  const int delay_cs = std::clamp(static_cast<int>(std::lround(seconds * 100 / frames)), 2, 100);
  RasterCanvas still(width, height, kWhite);
  draw_still(still);
  std::vector<Image> images;
  images.reserve(frames);
  for (int k = 0; k < frames; ++k) {
    RasterCanvas canvas(still.image());
    draw_moving(canvas, k, frames);
    images.push_back(canvas.TakeImage());
  }
  return EncodeGif(images, delay_cs, bytes);
}

Status PlotCurve(const NodeCurve& curve, const std::string& title, ImageFormat format, std::string* bytes) {
  if (format == ImageFormat::kGif) return Status::InvalidArgument("a curve is drawn as SVG or PNG, not GIF");
  if (curve.points.size() < 2 || curve.dims < 1)
    return Status::InvalidArgument("the curve has fewer than two points: nothing to plot");
  const int width = 960, height = 460;
  auto canvas = MakeCanvas(format, width, height);
  canvas->Text({kMargin, kMargin + kLabelSize}, kLabelSize + 1, kInk, Anchor::kStart, title, "title");
  const size_t n = curve.points.size();
  // Left: coordinate 2 against coordinate 1 (or 1 against time for a 1-d curve).
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (const auto& p : curve.points)
    for (int d = 0; d < curve.dims; ++d) lo[d] = std::min<double>(lo[d], p[d]), hi[d] = std::max<double>(hi[d], p[d]);
  for (int d = 0; d < 3; ++d)
    if (!(hi[d] > lo[d])) lo[d] = (d < curve.dims ? lo[d] : 0) - 1, hi[d] = lo[d] + 2;
  // Each axis spans its own coordinate: ISOMAP's first coordinate often
  // carries most of the variance, and equal scales would flatten the rest.
  const double top = 50, box = height - top - 40;
  const double p0 = 0.05 * (hi[0] - lo[0]), p1 = 0.05 * (hi[1] - lo[1]);
  Axes left{kMargin + 30, top, box, box, lo[0] - p0, hi[0] + p0, lo[1] - p1, hi[1] + p1};
  DrawFrame(*canvas, left);
  canvas->Text({left.x + left.w / 2, left.y + left.h + 28}, kSmallSize + 1, kMuted, Anchor::kMiddle,
               "ISOMAP coordinate 1");
  canvas->Text({left.x - 10, left.y - 8}, kSmallSize + 1, kMuted, Anchor::kStart,
               curve.dims > 1 ? "coordinate 2" : "(one coordinate)");
  auto xy = [&](size_t f) {
    return left.At(curve.points[f][0], curve.dims > 1 ? curve.points[f][1] : 0.0);
  };
  canvas->BeginGroup("curve");
  for (size_t s = 0; s < std::max<size_t>(1, curve.cuts.size()); ++s) {
    const size_t b = curve.cuts.empty() ? 0 : std::min<size_t>(curve.cuts[s], n - 1);
    const size_t e = s + 1 < curve.cuts.size() ? std::min<size_t>(curve.cuts[s + 1], n - 1) : n - 1;
    std::vector<Point> pts;
    for (size_t f = b; f <= e; ++f) pts.push_back(xy(f));
    canvas->Polyline(pts, 2, kCycle[s % 10], "segment");
  }
  canvas->EndGroup();
  canvas->BeginGroup("cuts");
  for (size_t s = 0; s < curve.cuts.size(); ++s) {
    const size_t f = std::min<size_t>(curve.cuts[s], n - 1);
    canvas->Disc(xy(f), 4, kInk, "cut");
    // The segment's pattern id beside its middle point.
    const size_t e = s + 1 < curve.cuts.size() ? std::min<size_t>(curve.cuts[s + 1], n - 1) : n - 1;
    const Point mid = xy((f + e) / 2);
    if (s < curve.patterns.size())
      canvas->Text({mid.x + 5, mid.y - 5}, kSmallSize, kCycle[s % 10], Anchor::kStart,
                   std::string("#").append(std::to_string(curve.patterns[s])), "pattern");
  }
  canvas->EndGroup();

  // Right: each coordinate over time, the cuts as verticals, pattern ids in each segment.
  const double rx = left.x + left.w + 60, rw = width - rx - kMargin - 10;
  const double frames_end = curve.source_frames.empty() ? n : curve.source_frames.back() + 1.0;
  double vlo = INFINITY, vhi = -INFINITY;
  for (int d = 0; d < curve.dims; ++d) vlo = std::min(vlo, lo[d]), vhi = std::max(vhi, hi[d]);
  const double pad = 0.08 * (vhi - vlo);
  Axes right{rx, top + 20, rw, box - 20, 0, frames_end, vlo - pad, vhi + pad};
  DrawFrame(*canvas, right);
  canvas->Text({right.x + right.w / 2, left.y + left.h + 28}, kSmallSize + 1, kMuted, Anchor::kMiddle,
               "source frame");
  for (int t = 0; t <= 4; ++t) {
    const double f = std::round(frames_end * t / 4);
    const Point p = right.At(f, right.y0);
    canvas->Line(p, {p.x, p.y + 4}, 1, kMuted);
    canvas->Text({p.x, p.y + 15}, kSmallSize, kMuted, Anchor::kMiddle, Format("%.0f", f));
  }
  const Color dim_colors[3] = {{0x22, 0x22, 0x22}, {0x88, 0x88, 0x88}, {0xbb, 0xbb, 0xbb}};
  for (int d = curve.dims - 1; d >= 0; --d) {
    std::vector<Point> pts;
    for (size_t f = 0; f < n; ++f)
      pts.push_back(right.At(f < curve.source_frames.size() ? curve.source_frames[f] : f, curve.points[f][d]));
    canvas->Polyline(pts, d == 0 ? 1.8 : 1.2, dim_colors[d], "coordinate");
    canvas->Text({right.x + right.w + 4, pts.back().y + 4}, kSmallSize, dim_colors[d], Anchor::kStart,
                 std::to_string(d + 1));
  }
  canvas->BeginGroup("segments");
  for (size_t s = 0; s < curve.begins.size(); ++s) {
    const double b = curve.begins[s], e = s < curve.ends.size() ? curve.ends[s] : frames_end;
    const Point pb = right.At(b, right.y1), pe = right.At(e, right.y1);
    canvas->Rect({pb.x, right.y - 16}, std::max(1.0, pe.x - pb.x), 12, Lighten(kCycle[s % 10], 0.45f), "band");
    if (s > 0) canvas->Line({pb.x, right.y - 16}, {pb.x, right.y + right.h}, 1, kRule, "cut");
    if (pe.x - pb.x > 18 || curve.begins.size() < 24)
      canvas->Text({(pb.x + pe.x) / 2, right.y - 6}, kSmallSize - 1, kInk, Anchor::kMiddle,
                   std::to_string(s < curve.patterns.size() ? curve.patterns[s] : 0), "pattern");
  }
  canvas->EndGroup();
  return Encode(*canvas, format, bytes);
}

Status PlotRetrieval(const RetrievalSummary& summary, ImageFormat format, std::string* bytes) {
  if (format == ImageFormat::kGif) return Status::InvalidArgument("an evaluation is drawn as SVG or PNG, not GIF");
  if (summary.class_ap.empty()) return Status::InvalidArgument("the evaluation has no classes: nothing to plot");
  double label_w = 0;
  for (const auto& [label, ap] : summary.class_ap) label_w = std::max(label_w, TextWidth(label, kSmallSize + 1));
  label_w = std::min(label_w, 260.0);
  const double bar_h = 16, bars_top = 56;
  const double bars_h = summary.class_ap.size() * (bar_h + 5);
  const int height = static_cast<int>(std::max(420.0, bars_top + bars_h + 40));
  const double bars_w = 300;
  const int width = static_cast<int>(kMargin + label_w + 10 + bars_w + 60 + 360 + kMargin);
  auto canvas = MakeCanvas(format, width, height);
  canvas->Text({kMargin, kMargin + kLabelSize}, kLabelSize + 1, kInk, Anchor::kStart, summary.title, "title");
  // Per-class AP.
  const double bx = kMargin + label_w + 10;
  canvas->Text({bx, bars_top - 10}, kSmallSize + 1, kMuted, Anchor::kStart,
               "average precision per class (mAP " + Format("%.3f", summary.map) + ")");
  canvas->BeginGroup("classes");
  for (size_t i = 0; i < summary.class_ap.size(); ++i) {
    const auto& [label, ap] = summary.class_ap[i];
    const double y = bars_top + i * (bar_h + 5);
    canvas->Text({bx - 6, y + bar_h - 4}, kSmallSize + 1, kInk, Anchor::kEnd, label, "class");
    canvas->Rect({bx, y}, bars_w, bar_h, {0xee, 0xee, 0xee});
    canvas->Rect({bx, y}, bars_w * std::clamp(ap, 0.0, 1.0), bar_h, kCycle[0], "bar");
    canvas->Text({bx + bars_w + 4, y + bar_h - 4}, kSmallSize, kInk, Anchor::kStart, Format("%.3f", ap), "value");
  }
  const double map_x = bx + bars_w * std::clamp(summary.map, 0.0, 1.0);
  canvas->Line({map_x, bars_top - 3}, {map_x, bars_top + bars_h}, 1.5, kCycle[2], "map");
  canvas->EndGroup();
  // Precision-recall.
  const double px = bx + bars_w + 60, side = std::min(360.0 - 10, height - 110.0);
  Axes pr{px, bars_top, side, side, 0, 1, 0, 1};
  canvas->Text({px, bars_top - 10}, kSmallSize + 1, kMuted, Anchor::kStart, "precision-recall (11-point, interpolated)");
  for (int t = 0; t <= 5; ++t) {
    const double v = t / 5.0;
    canvas->Line(pr.At(v, 0), pr.At(v, 1), 1, {0xee, 0xee, 0xee});
    canvas->Line(pr.At(0, v), pr.At(1, v), 1, {0xee, 0xee, 0xee});
    const Point bx_ = pr.At(v, 0), by_ = pr.At(0, v);
    canvas->Text({bx_.x, bx_.y + 14}, kSmallSize, kMuted, Anchor::kMiddle, Format("%.1f", v));
    canvas->Text({by_.x - 5, by_.y + 4}, kSmallSize, kMuted, Anchor::kEnd, Format("%.1f", v));
  }
  DrawFrame(*canvas, pr);
  canvas->Text({px + side / 2, bars_top + side + 30}, kSmallSize + 1, kMuted, Anchor::kMiddle, "recall");
  canvas->Text({px - 30, bars_top - 24 + 10}, kSmallSize + 1, kMuted, Anchor::kStart, "");
  std::vector<Point> pts;
  const size_t k = summary.interpolated_precision.size();
  for (size_t i = 0; i < k; ++i)
    pts.push_back(pr.At(k > 1 ? double(i) / (k - 1) : 0, std::clamp(summary.interpolated_precision[i], 0.0, 1.0)));
  canvas->BeginGroup("pr");
  canvas->Polyline(pts, 2, kCycle[0], "pr-curve");
  for (const Point& p : pts) canvas->Disc(p, 3, kCycle[0], "pr-point");
  canvas->EndGroup();
  canvas->Text({px + 6, bars_top + 14}, kSmallSize, kMuted, Anchor::kStart, "precision");
  return Encode(*canvas, format, bytes);
}

}  // namespace motiondb::view
