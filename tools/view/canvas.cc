#include "tools/view/canvas.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>

#include <stb_truetype.h>

#include "tools/view/embedded_file.h"

std::span<const motiondb::EmbeddedFile> motiondb_view_fonts();

namespace motiondb::view {

namespace {

// The font both canvases letter in, compiled into the binary.
const stbtt_fontinfo& Font() {
  static stbtt_fontinfo font;
  static std::once_flag once;
  std::call_once(once, [] {
    const auto& bytes = motiondb_view_fonts()[0].bytes;
    const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
    stbtt_InitFont(&font, data, stbtt_GetFontOffsetForIndex(data, 0));
  });
  return font;
}

// Next code point of UTF-8 `s` at `i` (U+FFFD for a malformed byte).
int NextCodepoint(std::string_view s, size_t* i) {
  const auto b = static_cast<unsigned char>(s[(*i)++]);
  if (b < 0x80) return b;
  int extra = b >= 0xF0 ? 3 : b >= 0xE0 ? 2 : b >= 0xC0 ? 1 : -1;
  if (extra < 0) return 0xFFFD;
  int cp = b & (0x3F >> extra);
  for (int k = 0; k < extra; ++k) {
    if (*i >= s.size() || (static_cast<unsigned char>(s[*i]) & 0xC0) != 0x80) return 0xFFFD;
    cp = (cp << 6) | (static_cast<unsigned char>(s[(*i)++]) & 0x3F);
  }
  return cp;
}

std::string Escape(std::string_view text) {
  std::string out;
  for (size_t i = 0; i < text.size();) {
    const size_t start = i;
    const int cp = NextCodepoint(text, &i);
    switch (cp) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case 0xFFFD: out += "\xEF\xBF\xBD"; break;
      default:
        if (cp < 0x20) out += ' ';  // control bytes are not XML
        else out.append(text.substr(start, i - start));
    }
  }
  return out;
}

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

std::string ClassAttr(std::string_view cls) {
  return cls.empty() ? std::string() : " class=\"" + Escape(cls) + "\"";
}

std::string Opacity(const char* attr, Color c) {
  return c.alpha >= 1 ? std::string() : std::string(" ") + attr + "=\"" + Num(c.alpha) + "\"";
}

}  // namespace

std::string HexColor(Color c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c.r, c.g, c.b);
  return buf;
}

Color Lighten(Color c, float amount) {
  auto mix = [amount](uint8_t v) { return static_cast<uint8_t>(std::lround(v + (255 - v) * amount)); };
  return {mix(c.r), mix(c.g), mix(c.b), c.alpha};
}

double TextWidth(std::string_view text, double size) {
  const stbtt_fontinfo& font = Font();
  const float scale = stbtt_ScaleForMappingEmToPixels(&font, static_cast<float>(size));
  double w = 0;
  for (size_t i = 0; i < text.size();) {
    int advance = 0, bearing = 0;
    stbtt_GetCodepointHMetrics(&font, NextCodepoint(text, &i), &advance, &bearing);
    w += advance * scale;
  }
  return w;
}

// ---- SVG ----

SvgCanvas::SvgCanvas(int width, int height, Color background) : width_(width), height_(height) {
  out_ = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(width) + "\" height=\"" +
         std::to_string(height) + "\" viewBox=\"0 0 " + std::to_string(width) + " " + std::to_string(height) +
         "\" font-family=\"DejaVu Sans, Verdana, sans-serif\">\n";
  out_ += "<rect class=\"background\" width=\"100%\" height=\"100%\" fill=\"" + HexColor(background) + "\"/>\n";
}

void SvgCanvas::Line(Point a, Point b, double width, Color c, std::string_view cls) {
  out_ += "<line" + ClassAttr(cls) + " x1=\"" + Num(a.x) + "\" y1=\"" + Num(a.y) + "\" x2=\"" + Num(b.x) +
          "\" y2=\"" + Num(b.y) + "\" stroke=\"" + HexColor(c) + "\" stroke-width=\"" + Num(width) +
          "\" stroke-linecap=\"round\"" + Opacity("stroke-opacity", c) + "/>\n";
}

void SvgCanvas::Polyline(std::span<const Point> points, double width, Color c, std::string_view cls) {
  if (points.empty()) return;
  out_ += "<polyline" + ClassAttr(cls) + " fill=\"none\" stroke=\"" + HexColor(c) + "\" stroke-width=\"" +
          Num(width) + "\" stroke-linecap=\"round\" stroke-linejoin=\"round\"" + Opacity("stroke-opacity", c) +
          " points=\"";
  for (size_t i = 0; i < points.size(); ++i) {
    if (i) out_ += ' ';
    out_ += Num(points[i].x);
    out_ += ',';
    out_ += Num(points[i].y);
  }
  out_ += "\"/>\n";
}

void SvgCanvas::Disc(Point center, double radius, Color fill, std::string_view cls) {
  out_ += "<circle" + ClassAttr(cls) + " cx=\"" + Num(center.x) + "\" cy=\"" + Num(center.y) + "\" r=\"" +
          Num(radius) + "\" fill=\"" + HexColor(fill) + "\"" + Opacity("fill-opacity", fill) + "/>\n";
}

void SvgCanvas::Rect(Point corner, double w, double h, Color fill, std::string_view cls) {
  out_ += "<rect" + ClassAttr(cls) + " x=\"" + Num(corner.x) + "\" y=\"" + Num(corner.y) + "\" width=\"" +
          Num(w) + "\" height=\"" + Num(h) + "\" fill=\"" + HexColor(fill) + "\"" + Opacity("fill-opacity", fill) +
          "/>\n";
}

void SvgCanvas::Text(Point at, double size, Color c, Anchor anchor, std::string_view text, std::string_view cls) {
  const char* a = anchor == Anchor::kStart ? "start" : anchor == Anchor::kMiddle ? "middle" : "end";
  out_ += "<text" + ClassAttr(cls) + " x=\"" + Num(at.x) + "\" y=\"" + Num(at.y) + "\" font-size=\"" + Num(size) +
          "\" fill=\"" + HexColor(c) + "\" text-anchor=\"" + a + "\"" + Opacity("fill-opacity", c) + ">" +
          Escape(text) + "</text>\n";
}

void SvgCanvas::BeginGroup(std::string_view cls) {
  out_ += "<g" + ClassAttr(cls) + ">\n";
  ++open_groups_;
}

void SvgCanvas::EndGroup() {
  if (open_groups_ == 0) return;
  out_ += "</g>\n";
  --open_groups_;
}

std::string SvgCanvas::Finish() {
  while (open_groups_ > 0) EndGroup();
  out_ += "</svg>\n";
  return std::move(out_);
}

// ---- raster ----

RasterCanvas::RasterCanvas(int width, int height, Color background) {
  image_.width = std::max(width, 1);
  image_.height = std::max(height, 1);
  image_.rgb.resize(static_cast<size_t>(image_.width) * image_.height * 3);
  for (size_t i = 0; i < image_.rgb.size(); i += 3) {
    image_.rgb[i] = background.r;
    image_.rgb[i + 1] = background.g;
    image_.rgb[i + 2] = background.b;
  }
}

void RasterCanvas::Blend(int x, int y, Color c, float coverage) {
  if (x < 0 || y < 0 || x >= image_.width || y >= image_.height) return;
  const float a = std::clamp(coverage * c.alpha, 0.0f, 1.0f);
  if (a <= 0) return;
  uint8_t* p = &image_.rgb[(static_cast<size_t>(y) * image_.width + x) * 3];
  p[0] = static_cast<uint8_t>(std::lround(p[0] + (c.r - p[0]) * a));
  p[1] = static_cast<uint8_t>(std::lround(p[1] + (c.g - p[1]) * a));
  p[2] = static_cast<uint8_t>(std::lround(p[2] + (c.b - p[2]) * a));
}

// A capsule of radius width/2 around the segment: each pixel is covered by
// how far its centre lies inside (one pixel of anti-aliased edge).
void RasterCanvas::Line(Point a, Point b, double width, Color c, std::string_view) {
  const double r = std::max(width, 0.5) / 2;
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min(a.x, b.x) - r - 1)));
  const int x1 = std::min(image_.width - 1, static_cast<int>(std::ceil(std::max(a.x, b.x) + r + 1)));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min(a.y, b.y) - r - 1)));
  const int y1 = std::min(image_.height - 1, static_cast<int>(std::ceil(std::max(a.y, b.y) + r + 1)));
  const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const double px = x + 0.5 - a.x, py = y + 0.5 - a.y;
      const double t = len2 > 0 ? std::clamp((px * dx + py * dy) / len2, 0.0, 1.0) : 0.0;
      const double ex = px - t * dx, ey = py - t * dy;
      const double d = std::sqrt(ex * ex + ey * ey);
      Blend(x, y, c, static_cast<float>(std::clamp(r + 0.5 - d, 0.0, 1.0)));
    }
}

void RasterCanvas::Polyline(std::span<const Point> points, double width, Color c, std::string_view cls) {
  // Opaque strokes only meet at joints; a translucent one would darken there,
  // which these pictures never draw.
  for (size_t i = 1; i < points.size(); ++i) Line(points[i - 1], points[i], width, c, cls);
  if (points.size() == 1) Disc(points[0], width / 2, c, cls);
}

void RasterCanvas::Disc(Point center, double radius, Color fill, std::string_view) {
  const int x0 = std::max(0, static_cast<int>(std::floor(center.x - radius - 1)));
  const int x1 = std::min(image_.width - 1, static_cast<int>(std::ceil(center.x + radius + 1)));
  const int y0 = std::max(0, static_cast<int>(std::floor(center.y - radius - 1)));
  const int y1 = std::min(image_.height - 1, static_cast<int>(std::ceil(center.y + radius + 1)));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const double d = std::hypot(x + 0.5 - center.x, y + 0.5 - center.y);
      Blend(x, y, fill, static_cast<float>(std::clamp(radius + 0.5 - d, 0.0, 1.0)));
    }
}

void RasterCanvas::Rect(Point corner, double w, double h, Color fill, std::string_view) {
  // Partial coverage at the edges, so thin bars keep their exact length.
  const int x0 = std::max(0, static_cast<int>(std::floor(corner.x)));
  const int x1 = std::min(image_.width - 1, static_cast<int>(std::ceil(corner.x + w)) - 1);
  const int y0 = std::max(0, static_cast<int>(std::floor(corner.y)));
  const int y1 = std::min(image_.height - 1, static_cast<int>(std::ceil(corner.y + h)) - 1);
  for (int y = y0; y <= y1; ++y) {
    const double cy = std::clamp(std::min<double>(y + 1, corner.y + h) - std::max<double>(y, corner.y), 0.0, 1.0);
    for (int x = x0; x <= x1; ++x) {
      const double cx = std::clamp(std::min<double>(x + 1, corner.x + w) - std::max<double>(x, corner.x), 0.0, 1.0);
      Blend(x, y, fill, static_cast<float>(cx * cy));
    }
  }
}

void RasterCanvas::Text(Point at, double size, Color c, Anchor anchor, std::string_view text, std::string_view) {
  const stbtt_fontinfo& font = Font();
  const float scale = stbtt_ScaleForMappingEmToPixels(&font, static_cast<float>(size));
  double x = at.x;
  if (anchor != Anchor::kStart) x -= TextWidth(text, size) / (anchor == Anchor::kMiddle ? 2 : 1);
  std::vector<unsigned char> glyph;
  for (size_t i = 0; i < text.size();) {
    const int cp = NextCodepoint(text, &i);
    int advance = 0, bearing = 0;
    stbtt_GetCodepointHMetrics(&font, cp, &advance, &bearing);
    const float shift = static_cast<float>(x - std::floor(x));
    int gx0, gy0, gx1, gy1;
    stbtt_GetCodepointBitmapBoxSubpixel(&font, cp, scale, scale, shift, 0, &gx0, &gy0, &gx1, &gy1);
    const int w = gx1 - gx0, h = gy1 - gy0;
    if (w > 0 && h > 0) {
      glyph.assign(static_cast<size_t>(w) * h, 0);
      stbtt_MakeCodepointBitmapSubpixel(&font, glyph.data(), w, h, w, scale, scale, shift, 0, cp);
      const int ox = static_cast<int>(std::floor(x)) + gx0, oy = static_cast<int>(std::lround(at.y)) + gy0;
      for (int gy = 0; gy < h; ++gy)
        for (int gx = 0; gx < w; ++gx) Blend(ox + gx, oy + gy, c, glyph[gy * w + gx] / 255.0f);
    }
    x += advance * scale;
  }
}

}  // namespace motiondb::view
