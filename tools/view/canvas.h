// Canvas: the few drawing operations every picture of motiondb is made of —
// lines, polylines, discs, rectangles and text — with two implementations:
// SvgCanvas writes SVG text, RasterCanvas paints an RGB image (anti-aliased)
// for PNG and GIF. Pictures are drawn once against this interface, so an SVG
// and a PNG of the same picture show the same thing.
//
// Coordinates are pixels, x to the right, y down, origin top-left.
// Thread safety: a canvas is used by one thread at a time.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace motiondb::view {

struct Color {
  uint8_t r = 0, g = 0, b = 0;
  float alpha = 1;  // opacity in [0, 1]
  friend bool operator==(const Color&, const Color&) = default;
};
// "#rrggbb".
std::string HexColor(Color c);
// `c` mixed with white: amount 0 keeps c, 1 gives white.
Color Lighten(Color c, float amount);

struct Point {
  double x = 0, y = 0;
};

enum class Anchor { kStart, kMiddle, kEnd };

class Canvas {
 public:
  virtual ~Canvas() = default;
  virtual int width() const = 0;
  virtual int height() const = 0;

  // `cls` names the element's role in SVG (class="bone left_arm"): tests and
  // style sheets find parts by it. Raster canvases ignore it.
  virtual void Line(Point a, Point b, double width, Color c, std::string_view cls = {}) = 0;
  virtual void Polyline(std::span<const Point> points, double width, Color c, std::string_view cls = {}) = 0;
  virtual void Disc(Point center, double radius, Color fill, std::string_view cls = {}) = 0;
  virtual void Rect(Point corner, double w, double h, Color fill, std::string_view cls = {}) = 0;
  // Text on a baseline at `at`, `size` pixels high (cap height about 0.72 of it).
  virtual void Text(Point at, double size, Color c, Anchor anchor, std::string_view text,
                    std::string_view cls = {}) = 0;
  // Groups nest; SVG writes <g class="...">, raster canvases ignore them.
  virtual void BeginGroup(std::string_view cls) = 0;
  virtual void EndGroup() = 0;
};

// Width of `text` at `size` in the font both canvases use (DejaVu Sans), for
// layout: SVG viewers substitute a similar sans-serif where DejaVu is missing.
double TextWidth(std::string_view text, double size);

class SvgCanvas final : public Canvas {
 public:
  SvgCanvas(int width, int height, Color background);
  int width() const override { return width_; }
  int height() const override { return height_; }
  void Line(Point a, Point b, double width, Color c, std::string_view cls = {}) override;
  void Polyline(std::span<const Point> points, double width, Color c, std::string_view cls = {}) override;
  void Disc(Point center, double radius, Color fill, std::string_view cls = {}) override;
  void Rect(Point corner, double w, double h, Color fill, std::string_view cls = {}) override;
  void Text(Point at, double size, Color c, Anchor anchor, std::string_view text,
            std::string_view cls = {}) override;
  void BeginGroup(std::string_view cls) override;
  void EndGroup() override;
  // The whole document (closes open groups).
  std::string Finish();

 private:
  int width_, height_;
  int open_groups_ = 0;
  std::string out_;
};

// An RGB image, row-major, 3 bytes per pixel.
struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;
};

class RasterCanvas final : public Canvas {
 public:
  RasterCanvas(int width, int height, Color background);
  // Draws over a copy of `image` (a picture's still parts, drawn once).
  explicit RasterCanvas(Image image) : image_(std::move(image)) {}
  int width() const override { return image_.width; }
  int height() const override { return image_.height; }
  void Line(Point a, Point b, double width, Color c, std::string_view cls = {}) override;
  void Polyline(std::span<const Point> points, double width, Color c, std::string_view cls = {}) override;
  void Disc(Point center, double radius, Color fill, std::string_view cls = {}) override;
  void Rect(Point corner, double w, double h, Color fill, std::string_view cls = {}) override;
  void Text(Point at, double size, Color c, Anchor anchor, std::string_view text,
            std::string_view cls = {}) override;
  void BeginGroup(std::string_view) override {}
  void EndGroup() override {}
  const Image& image() const { return image_; }
  Image TakeImage() { return std::move(image_); }

 private:
  void Blend(int x, int y, Color c, float coverage);
  Image image_;
};

}  // namespace motiondb::view
