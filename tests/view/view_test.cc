// The pictures (tools/view): structural checks of the SVG, a golden PNG
// compared with a tolerance, the GIF's frames, and the codecs.
#include <gif_lib.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <regex>
#include <sstream>

#include "testing/test_env.h"
#include "tools/view/canvas.h"
#include "tools/view/figure.h"
#include "tools/view/image_codec.h"
#include "tools/view/pictures.h"

namespace motiondb::view {
namespace {

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// A figure of 15 points, Y up, 1.7 units tall, facing +Z, walking along +X
// and waving its left hand: every leaf has a bone.
JointPositions WalkingFigure(uint32_t frames) {
  JointPositions p;
  struct J { const char* name; int parent; Node node; float x, y, z; };
  const J joints[] = {
      {"hips", -1, Node::kTorso, 0, 0.95f, 0},         {"chest", 0, Node::kTorso, 0, 1.35f, 0},
      {"head", 1, Node::kHead, 0, 1.55f, 0},            {"head.end", 2, Node::kHead, 0, 1.72f, 0},
      {"l_shoulder", 1, Node::kLeftArm, 0.2f, 1.35f, 0}, {"l_elbow", 4, Node::kLeftHand, 0.45f, 1.35f, 0},
      {"l_hand", 5, Node::kLeftHand, 0.65f, 1.35f, 0},  {"r_shoulder", 1, Node::kRightArm, -0.2f, 1.35f, 0},
      {"r_elbow", 7, Node::kRightHand, -0.25f, 1.1f, 0}, {"r_hand", 8, Node::kRightHand, -0.25f, 0.85f, 0},
      {"l_hip", 0, Node::kLeftLeg, 0.1f, 0.95f, 0},     {"l_knee", 10, Node::kLeftFoot, 0.1f, 0.5f, 0},
      {"l_ankle", 11, Node::kLeftFoot, 0.1f, 0.05f, 0}, {"r_hip", 0, Node::kRightLeg, -0.1f, 0.95f, 0},
      {"r_knee", 13, Node::kRightFoot, -0.1f, 0.5f, 0},
  };
  for (const J& j : joints) p.names.push_back(j.name), p.parents.push_back(j.parent), p.nodes.push_back(j.node);
  // The right ankle, last, so the chain stays parent-first.
  p.names.push_back("r_ankle"), p.parents.push_back(14), p.nodes.push_back(Node::kRightFoot);
  p.frame_count = frames;
  for (uint32_t f = 0; f < frames; ++f) {
    const float t = frames > 1 ? float(f) / (frames - 1) : 0;
    const float dx = 2.0f * t, wave = 0.25f * std::sin(6.28f * 2 * t);
    for (const J& j : joints) {
      const bool hand = std::string(j.name) == "l_hand";
      p.xyz.insert(p.xyz.end(), {j.x + dx, j.y + (hand ? 0.3f + wave : 0), j.z});
    }
    p.xyz.insert(p.xyz.end(), {-0.1f + dx, 0.05f, 0.1f * std::sin(6.28f * t)});
  }
  return p;
}

TEST(Canvas, SvgEscapesTextAndNamesParts) {
  SvgCanvas svg(100, 50, {255, 255, 255});
  svg.BeginGroup("g1");
  svg.Text({1, 20}, 12, {0, 0, 0}, Anchor::kStart, "a<b & \"c\"\x01 \xff");
  svg.Line({0, 0}, {10, 10}, 2, {255, 0, 0}, "bone left_arm");
  const std::string s = svg.Finish();
  EXPECT_NE(s.find("a&lt;b &amp; &quot;c&quot;  \xEF\xBF\xBD"), std::string::npos) << s;
  EXPECT_NE(s.find("<line class=\"bone left_arm\""), std::string::npos);
  EXPECT_NE(s.find("stroke=\"#ff0000\""), std::string::npos);
  EXPECT_EQ(Count(s, "<g"), Count(s, "</g>"));
  EXPECT_EQ(s.rfind("</svg>\n"), s.size() - 7);
}

TEST(Canvas, RasterLineCoversItsWidth) {
  RasterCanvas c(20, 10, {255, 255, 255});
  c.Line({2, 5.3}, {18, 5.3}, 2, {0, 0, 0});  // covers y in [4.3, 6.3]
  const Image& im = c.image();
  auto at = [&](int x, int y) { return im.rgb[(y * im.width + x) * 3]; };
  EXPECT_EQ(at(10, 5), 0);    // inside: full coverage
  EXPECT_EQ(at(10, 2), 255);  // outside: untouched
  EXPECT_EQ(at(10, 8), 255);
  EXPECT_GT(at(10, 6), 0);    // the anti-aliased edges, by how much of the pixel is covered
  EXPECT_LT(at(10, 6), 255);
  EXPECT_LT(at(10, 4), at(10, 6));
}

TEST(Canvas, RasterTextPaintsGlyphs) {
  RasterCanvas c(120, 30, {255, 255, 255});
  c.Text({4, 20}, 14, {0, 0, 0}, Anchor::kStart, "walk 0.93");
  size_t dark = 0;
  for (size_t i = 0; i < c.image().rgb.size(); i += 3) dark += c.image().rgb[i] < 128;
  EXPECT_GT(dark, 40u);
  EXPECT_GT(TextWidth("walk 0.93", 14), 40);
  EXPECT_LT(TextWidth("walk 0.93", 14), 90);
}

TEST(Codec, PngRoundTripsExactly) {
  Image im{7, 3, {}};
  for (int i = 0; i < 7 * 3 * 3; ++i) im.rgb.push_back(static_cast<uint8_t>(i * 11));
  std::string bytes;
  ASSERT_TRUE(EncodePng(im, &bytes).ok());
  Image back;
  ASSERT_TRUE(DecodePng(bytes, &back).ok());
  EXPECT_EQ(back.width, 7);
  EXPECT_EQ(back.rgb, im.rgb);
  EXPECT_TRUE(DecodePng("not a png", &back).IsInvalidArgument());
  EXPECT_TRUE(EncodePng(Image{2, 2, {1, 2, 3}}, &bytes).IsInvalidArgument());
}

struct GifFrames {
  int width = 0, height = 0, frames = 0, colors = 0;
};

GifFrames ReadGif(const std::string& bytes) {
  struct Source { const std::string* s; size_t at = 0; } src{&bytes};
  auto read = [](GifFileType* gif, GifByteType* buf, int n) {
    auto* s = static_cast<Source*>(gif->UserData);
    const int k = static_cast<int>(std::min<size_t>(n, s->s->size() - s->at));
    std::memcpy(buf, s->s->data() + s->at, k);
    s->at += k;
    return k;
  };
  int error = 0;
  GifFileType* gif = DGifOpen(&src, read, &error);
  GifFrames out;
  if (!gif) return out;
  if (DGifSlurp(gif) == GIF_OK) {
    out.width = gif->SWidth, out.height = gif->SHeight, out.frames = gif->ImageCount;
    out.colors = gif->SColorMap ? gif->SColorMap->ColorCount : 0;
  }
  DGifCloseFile(gif, &error);
  return out;
}

TEST(Codec, GifKeepsFramesAndFewColoursExactly) {
  std::vector<Image> frames;
  for (int k = 0; k < 3; ++k) {
    RasterCanvas c(16, 8, {255, 255, 255});
    c.Rect({double(k * 4), 0}, 4, 8, {200, 10, 10});
    frames.push_back(c.TakeImage());
  }
  std::string bytes;
  ASSERT_TRUE(EncodeGif(frames, 10, &bytes).ok());
  const GifFrames g = ReadGif(bytes);
  EXPECT_EQ(g.width, 16);
  EXPECT_EQ(g.height, 8);
  EXPECT_EQ(g.frames, 3);
  EXPECT_EQ(g.colors, 256);
  EXPECT_TRUE(EncodeGif({}, 10, &bytes).IsInvalidArgument());
  frames[1].width = 8;
  EXPECT_TRUE(EncodeGif(frames, 10, &bytes).IsInvalidArgument());
}

TEST(Format, ByExtension) {
  ImageFormat f;
  ASSERT_TRUE(FormatFromPath("a/b.SVG", &f).ok());
  EXPECT_EQ(f, ImageFormat::kSvg);
  ASSERT_TRUE(FormatFromPath("x.gif", &f).ok());
  EXPECT_EQ(f, ImageFormat::kGif);
  const Status s = FormatFromPath("out.jpg", &f);
  EXPECT_TRUE(s.IsInvalidArgument());
  EXPECT_NE(s.message().find("out.jpg"), std::string::npos);
}

TEST(Stage, StandsTheFigureUpAndFramesTheWholeTake) {
  const JointPositions p = WalkingFigure(40);
  Stage stage = Stage::Frame(p);
  EXPECT_NEAR(stage.body_height(), 1.67, 0.05);
  EXPECT_GT(stage.aspect(), 1.0);  // it walks 2 units: wider than tall
  stage.Fit(0, 0, 400, 200);
  for (uint32_t f = 0; f < p.frame_count; ++f) {
    const Point head = stage.Project(p.at(f, 3)), foot = stage.Project(p.at(f, 12));
    EXPECT_LT(head.y, foot.y);  // the head is above the feet on screen
    for (size_t j = 0; j < p.points(); ++j) {
      const Point q = stage.Project(p.at(f, j));
      EXPECT_GE(q.x, 0);
      EXPECT_LE(q.x, 400);
      EXPECT_GE(q.y, 0);
      EXPECT_LE(q.y, 200);
    }
  }
  // Z-up: the same figure with its axes turned stands up too.
  JointPositions z = p;
  for (size_t i = 0; i < z.xyz.size(); i += 3) std::swap(z.xyz[i + 1], z.xyz[i + 2]);
  Stage zs = Stage::Frame(z);
  zs.Fit(0, 0, 400, 200);
  EXPECT_LT(zs.Project(z.at(0, 3)).y, zs.Project(z.at(0, 12)).y);
}

TEST(RenderTakes, SvgHasOneRowPerTakeAndEveryBoneOfEveryPose) {
  std::vector<Take> takes = {{WalkingFigure(30), "example  walk <1>"}, {WalkingFigure(50), "#1  hit  score 0.9"}};
  TakeOptions options;
  options.poses = 5;
  std::string svg;
  ASSERT_TRUE(RenderTakes(takes, options, ImageFormat::kSvg, &svg).ok());
  EXPECT_EQ(Count(svg, "<g class=\"row"), 2u);
  EXPECT_EQ(Count(svg, "<g class=\"row example\""), 1u);
  EXPECT_EQ(Count(svg, "<g class=\"pose\""), 10u);
  EXPECT_EQ(Count(svg, "class=\"bone "), 10u * 15);  // 15 bones a pose
  EXPECT_EQ(Count(svg, "class=\"trajectory\""), 10u);
  EXPECT_NE(svg.find("example  walk &lt;1&gt;"), std::string::npos);
  EXPECT_NE(svg.find(">frame 49<"), std::string::npos);  // the last pose is the last frame
  EXPECT_EQ(Count(svg, "class=\"swatch\""), 10u);        // the legend: ten leaves
  EXPECT_EQ(Count(svg, " lit\""), 0u);                   // whole body: nothing singled out
  // Every leaf is drawn in its colour (a bone on the far side a little paler).
  for (int n = kFirstLeaf; n < kNodeCount; ++n) {
    const std::string name(NodeName(static_cast<Node>(n)));
    std::smatch m;
    ASSERT_TRUE(std::regex_search(svg, m, std::regex("class=\"bone " + name + "\"[^>]* stroke=\"(#[0-9a-f]{6})\"")))
        << name;
    const Color c = NodeColor(static_cast<Node>(n));
    EXPECT_TRUE(m[1] == HexColor(c) || m[1] == HexColor(Lighten(c, 0.2f))) << name << " " << m[1];
  }
}

TEST(RenderTakes, HighlightsTheChosenNodesLeaves) {
  TakeOptions options;
  options.poses = 2;
  options.highlight = Node::kLeftArmChain;  // left_arm + left_hand: a bone each
  std::string svg;
  ASSERT_TRUE(RenderTakes({{WalkingFigure(10), "x"}}, options, ImageFormat::kSvg, &svg).ok());
  EXPECT_EQ(Count(svg, " lit\""), 2u * 2);
  EXPECT_EQ(Count(svg, "class=\"bone left_arm lit\""), 2u);
  EXPECT_EQ(Count(svg, "class=\"bone left_hand lit\""), 2u);
  EXPECT_EQ(Count(svg, "class=\"bone right_arm lit\""), 0u);
}

TEST(RenderTakes, RefusesWhatCannotBeDrawn) {
  std::string out;
  EXPECT_TRUE(RenderTakes({}, {}, ImageFormat::kPng, &out).IsInvalidArgument());
  EXPECT_TRUE(RenderTakes({{JointPositions{}, "empty"}}, {}, ImageFormat::kPng, &out).IsInvalidArgument());
  TakeOptions bad;
  bad.poses = 0;
  EXPECT_TRUE(RenderTakes({{WalkingFigure(3), "x"}}, bad, ImageFormat::kSvg, &out).IsInvalidArgument());
}

// The PNG filmstrip against tests/view/golden/walking_figure.png, with a
// tolerance for anti-aliasing and font rasteriser differences: at most 1 % of
// pixels may differ by more than 48 in a channel. MOTIONDB_UPDATE_GOLDEN=1
// writes the golden image anew.
TEST(RenderTakes, PngMatchesTheGoldenImage) {
  TakeOptions options;
  options.poses = 4;
  options.cell_height = 120;
  options.highlight = Node::kLeftArmChain;
  std::string png;
  ASSERT_TRUE(RenderTakes({{WalkingFigure(40), "walking figure, left arm chain"}}, options, ImageFormat::kPng, &png).ok());
  const std::string golden_path = (testing::SourceDir() / "tests/view/golden/walking_figure.png").string();
  if (std::getenv("MOTIONDB_UPDATE_GOLDEN")) {
    std::ofstream(golden_path, std::ios::binary) << png;
    GTEST_SKIP() << "wrote " << golden_path;
  }
  std::ifstream in(golden_path, std::ios::binary);
  ASSERT_TRUE(in) << golden_path;
  std::stringstream golden_bytes;
  golden_bytes << in.rdbuf();
  Image got, want;
  ASSERT_TRUE(DecodePng(png, &got).ok());
  ASSERT_TRUE(DecodePng(golden_bytes.str(), &want).ok());
  ASSERT_EQ(got.width, want.width);
  ASSERT_EQ(got.height, want.height);
  size_t off = 0, painted = 0;
  for (size_t i = 0; i < got.rgb.size(); i += 3) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(int(got.rgb[i + c]) - int(want.rgb[i + c])));
    off += worst > 48;
    painted += got.rgb[i] < 200 || got.rgb[i + 1] < 200 || got.rgb[i + 2] < 200;
  }
  EXPECT_LE(off, got.rgb.size() / 3 / 100) << "pixels that differ";
  EXPECT_GT(painted, got.rgb.size() / 3 / 50) << "the picture is nearly blank";
}

TEST(RenderTakes, GifPlaysEveryRowInOneLoop) {
  TakeOptions options;
  options.cell_height = 60;
  options.gif_fps = 10;
  JointPositions a = WalkingFigure(60);  // 2 s at 30 fps: 20 GIF frames
  std::string gif;
  ASSERT_TRUE(RenderTakes({{a, "a"}, {WalkingFigure(15), "b"}}, options, ImageFormat::kGif, &gif).ok());
  const GifFrames g = ReadGif(gif);
  EXPECT_EQ(g.frames, 20);
  EXPECT_GT(g.height, 2 * 60);
}

NodeCurve Curve() {
  NodeCurve c;
  c.node = Node::kLeftArm;
  c.dims = 3;
  for (uint32_t f = 0; f < 90; ++f) {
    const float t = f / 15.0f;
    c.points.push_back({std::cos(t), std::sin(t), 0.1f * t});
    c.source_frames.push_back(f * 4);
  }
  c.cuts = {0, 30, 60};
  c.begins = {0, 120, 240};
  c.ends = {120, 240, 360};
  c.patterns = {7, 12, 7};
  return c;
}

TEST(PlotCurve, DrawsEverySegmentCutAndPattern) {
  std::string svg;
  ASSERT_TRUE(PlotCurve(Curve(), "seq · left_arm", ImageFormat::kSvg, &svg).ok());
  EXPECT_EQ(Count(svg, "class=\"segment\""), 3u);
  EXPECT_EQ(Count(svg, "<circle class=\"cut\""), 3u);
  EXPECT_EQ(Count(svg, "class=\"coordinate\""), 3u);
  EXPECT_EQ(Count(svg, ">#7<"), 2u);
  EXPECT_EQ(Count(svg, ">#12<"), 1u);
  EXPECT_EQ(Count(svg, "class=\"band\""), 3u);
  std::string png;
  ASSERT_TRUE(PlotCurve(Curve(), "t", ImageFormat::kPng, &png).ok());
  EXPECT_TRUE(PlotCurve(NodeCurve{}, "t", ImageFormat::kSvg, &svg).IsInvalidArgument());
  EXPECT_TRUE(PlotCurve(Curve(), "t", ImageFormat::kGif, &svg).IsInvalidArgument());
}

TEST(PlotRetrieval, OneBarPerClassAndTheCurve) {
  RetrievalSummary s;
  s.title = "eval";
  s.class_ap = {{"walk", 0.9}, {"run", 0.5}, {"wave", 1.0}};
  s.map = 0.8;
  for (int i = 0; i <= 10; ++i) s.interpolated_precision.push_back(1.0 - i * 0.05);
  std::string svg;
  ASSERT_TRUE(PlotRetrieval(s, ImageFormat::kSvg, &svg).ok());
  EXPECT_EQ(Count(svg, "class=\"bar\""), 3u);
  EXPECT_EQ(Count(svg, "class=\"pr-point\""), 11u);
  EXPECT_NE(svg.find(">0.500<"), std::string::npos);
  EXPECT_NE(svg.find("mAP 0.800"), std::string::npos);
  // The run bar is half the wave bar.
  std::smatch m;
  std::regex bar("class=\"bar\" x=\"[0-9.]+\" y=\"[0-9.]+\" width=\"([0-9.]+)\"");
  std::vector<double> widths;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), bar); it != std::sregex_iterator(); ++it)
    widths.push_back(std::stod((*it)[1]));
  ASSERT_EQ(widths.size(), 3u);
  EXPECT_NEAR(widths[1] * 2, widths[2], 0.2);
  EXPECT_TRUE(PlotRetrieval(RetrievalSummary{}, ImageFormat::kSvg, &svg).IsInvalidArgument());
}

}  // namespace
}  // namespace motiondb::view
