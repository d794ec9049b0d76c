#include "tools/view/figure.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace motiondb::view {

namespace {

constexpr double kPi = 3.14159265358979323846;

Vec3 Add(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3 Sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 Mul(const Vec3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double Dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3 Normalized(const Vec3& a) {
  const double n = std::sqrt(Dot(a, a));
  return n > 0 ? Mul(a, 1 / n) : a;
}
Vec3 ToVec(const std::array<float, 3>& p) { return {p[0], p[1], p[2]}; }
// Rotation of v about unit axis k by `radians` (Rodrigues).
Vec3 Rotate(const Vec3& v, const Vec3& k, double radians) {
  const double c = std::cos(radians), s = std::sin(radians);
  return Add(Add(Mul(v, c), Mul(Cross(k, v), s)), Mul(k, Dot(k, v) * (1 - c)));
}

bool RightSide(Node n) {
  return n == Node::kRightArm || n == Node::kRightHand || n == Node::kRightLeg || n == Node::kRightFoot;
}
bool LeftSide(Node n) {
  return n == Node::kLeftArm || n == Node::kLeftHand || n == Node::kLeftLeg || n == Node::kLeftFoot;
}

// At most ~400 frames of a take are read to frame it: enough to find its
// extent (a pose changes little in 1/400 of a take), and framing stays cheap
// for a long capture.
std::vector<uint32_t> SampleFrames(uint32_t frames) {
  std::vector<uint32_t> out;
  const uint32_t step = std::max<uint32_t>(1, frames / 400);
  for (uint32_t f = 0; f < frames; f += step) out.push_back(f);
  if (frames && out.back() != frames - 1) out.push_back(frames - 1);
  return out;
}

// 1, 2 or 5 times a power of ten, nearest above x.
double NiceStep(double x) {
  if (!(x > 0)) return 1;
  const double p = std::pow(10.0, std::floor(std::log10(x)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= x) return m * p;
  return 10 * p;
}

}  // namespace

Color NodeColor(Node leaf) {
  switch (leaf) {
    case Node::kHead: return {0x8e, 0x5e, 0xa2};
    case Node::kTorso: return {0x4d, 0x4d, 0x4d};
    case Node::kLeftArm: return {0x1f, 0x5f, 0xb4};
    case Node::kLeftHand: return {0x5a, 0xa9, 0xe6};
    case Node::kRightArm: return {0xc0, 0x23, 0x2b};
    case Node::kRightHand: return {0xf0, 0x7b, 0x72};
    case Node::kLeftLeg: return {0x1e, 0x8a, 0x4c};
    case Node::kLeftFoot: return {0x7c, 0xcf, 0x8e};
    case Node::kRightLeg: return {0xd9, 0x6c, 0x06};
    case Node::kRightFoot: return {0xf5, 0xb0, 0x5b};
    default: return {0x99, 0x99, 0x99};
  }
}

Stage Stage::Frame(const JointPositions& take) {
  Stage s;
  const size_t n = take.points();
  const std::vector<uint32_t> frames = SampleFrames(take.frame_count);
  auto centroid = [&](uint32_t f, auto&& pick) {
    Vec3 sum{0, 0, 0};
    int count = 0;
    for (size_t j = 0; j < n; ++j)
      if (pick(take.nodes[j])) sum = Add(sum, ToVec(take.at(f, j))), ++count;
    return std::pair{count ? Mul(sum, 1.0 / count) : sum, count};
  };
  // Up: the world axis nearest feet -> head, or Y when the body is unmapped.
  Vec3 rise{0, 0, 0}, lateral{0, 0, 0};
  for (uint32_t f : frames) {
    auto [head, nh] = centroid(f, [](Node m) { return m == Node::kHead; });
    auto [feet, nf] = centroid(f, [](Node m) { return m == Node::kLeftFoot || m == Node::kRightFoot; });
    if (nh && nf) rise = Add(rise, Sub(head, feet));
    auto [right, nr] = centroid(f, RightSide);
    auto [left, nl] = centroid(f, LeftSide);
    if (nr && nl) lateral = Add(lateral, Sub(right, left));
  }
  if (Dot(rise, rise) > 0) {
    int axis = 0;
    for (int a = 1; a < 3; ++a)
      if (std::abs(rise[a]) > std::abs(rise[axis])) axis = a;
    s.up_axis_ = axis;
  }
  s.up_ = {0, 0, 0};
  s.up_[s.up_axis_] = (Dot(rise, rise) > 0 && rise[s.up_axis_] < 0) ? -1 : 1;
  const int h0 = (s.up_axis_ + 1) % 3, h1 = (s.up_axis_ + 2) % 3;  // the ground's axes

  // Extent: height of the body, the ground under everything, the trajectory.
  double lowest = INFINITY;
  std::vector<double> heights;
  s.ground_min_ = {INFINITY, INFINITY};
  s.ground_max_ = {-INFINITY, -INFINITY};
  std::array<double, 2> root_min{INFINITY, INFINITY}, root_max{-INFINITY, -INFINITY};
  std::vector<std::array<double, 2>> roots;
  for (uint32_t f : frames) {
    double lo = INFINITY, hi = -INFINITY;
    for (size_t j = 0; j < n; ++j) {
      const Vec3 p = ToVec(take.at(f, j));
      const double h = Dot(p, s.up_);
      lo = std::min(lo, h), hi = std::max(hi, h);
      s.ground_min_ = {std::min(s.ground_min_[0], p[h0]), std::min(s.ground_min_[1], p[h1])};
      s.ground_max_ = {std::max(s.ground_max_[0], p[h0]), std::max(s.ground_max_[1], p[h1])};
    }
    if (n) {
      const Vec3 r = ToVec(take.at(f, 0));
      roots.push_back({r[h0], r[h1]});
      root_min = {std::min(root_min[0], r[h0]), std::min(root_min[1], r[h1])};
      root_max = {std::max(root_max[0], r[h0]), std::max(root_max[1], r[h1])};
    }
    lowest = std::min(lowest, lo);
    heights.push_back(hi - lo);
  }
  if (heights.empty() || !std::isfinite(lowest)) return s;  // nothing to frame: the defaults
  std::nth_element(heights.begin(), heights.begin() + heights.size() / 2, heights.end());
  s.body_height_ = heights[heights.size() / 2] > 0 ? heights[heights.size() / 2] : 1;
  s.ground_ = lowest * s.up_[s.up_axis_];
  const double pad = 0.15 * s.body_height_;
  s.ground_min_ = {s.ground_min_[0] - pad, s.ground_min_[1] - pad};
  s.ground_max_ = {s.ground_max_[0] + pad, s.ground_max_[1] + pad};

  // The side to look from: across the travel when the take travels, else the
  // actor's front, turned 35 degrees.
  Vec3 look_from;
  const double travel = std::hypot(root_max[0] - root_min[0], root_max[1] - root_min[1]);
  if (travel > 0.5 * s.body_height_) {
    // The principal direction of the root's ground track.
    double mx = 0, my = 0;
    for (auto& r : roots) mx += r[0], my += r[1];
    mx /= roots.size(), my /= roots.size();
    double sxx = 0, sxy = 0, syy = 0;
    for (auto& r : roots) sxx += (r[0] - mx) * (r[0] - mx), sxy += (r[0] - mx) * (r[1] - my), syy += (r[1] - my) * (r[1] - my);
    const double angle = 0.5 * std::atan2(2 * sxy, sxx - syy);
    Vec3 dir{0, 0, 0};
    dir[h0] = std::cos(angle), dir[h1] = std::sin(angle);
    look_from = Rotate(Normalized(Cross(s.up_, dir)), s.up_, -20 * kPi / 180);
  } else {
    Vec3 right = Sub(lateral, Mul(s.up_, Dot(lateral, s.up_)));
    if (Dot(right, right) == 0) right[h0] = 1;
    const Vec3 forward = Normalized(Cross(s.up_, Normalized(right)));
    look_from = Rotate(forward, s.up_, 35 * kPi / 180);
  }
  const double elevation = 20 * kPi / 180;
  const Vec3 camera = Add(Mul(look_from, std::cos(elevation)), Mul(s.up_, std::sin(elevation)));
  s.view_ = Mul(camera, -1);
  s.right_ = Normalized(Cross(s.view_, s.up_));
  s.screen_up_ = Cross(s.right_, s.view_);

  // Frame the poses and the ground's corners.
  s.umin_ = s.vmin_ = INFINITY;
  s.umax_ = s.vmax_ = -INFINITY;
  auto include = [&](const Vec3& p) {
    const double u = Dot(p, s.right_), v = Dot(p, s.screen_up_);
    s.umin_ = std::min(s.umin_, u), s.umax_ = std::max(s.umax_, u);
    s.vmin_ = std::min(s.vmin_, v), s.vmax_ = std::max(s.vmax_, v);
  };
  for (uint32_t f : frames)
    for (size_t j = 0; j < n; ++j) include(ToVec(take.at(f, j)));
  for (int c = 0; c < 4; ++c) {
    Vec3 corner{0, 0, 0};
    corner[s.up_axis_] = s.ground_;
    corner[h0] = c & 1 ? s.ground_max_[0] : s.ground_min_[0];
    corner[h1] = c & 2 ? s.ground_max_[1] : s.ground_min_[1];
    include(corner);
  }
  const double margin = 0.04 * std::max(s.umax_ - s.umin_, s.vmax_ - s.vmin_);
  s.umin_ -= margin, s.umax_ += margin, s.vmin_ -= margin, s.vmax_ += margin;
  return s;
}

void Stage::Fit(double x, double y, double w, double h) {
  scale_ = std::min(w / (umax_ - umin_), h / (vmax_ - vmin_));
  ox_ = x + (w - (umax_ - umin_) * scale_) / 2 - umin_ * scale_;
  oy_ = y + (h - (vmax_ - vmin_) * scale_) / 2 + vmax_ * scale_;
}

Point Stage::Project(const Vec3& p) const { return {ox_ + Dot(p, right_) * scale_, oy_ - Dot(p, screen_up_) * scale_}; }

double Stage::Depth(const Vec3& p) const { return Dot(p, view_); }

Vec3 Stage::OnGround(const std::array<float, 3>& p) const {
  Vec3 g = ToVec(p);
  g[up_axis_] = ground_;
  return g;
}

void Stage::DrawGround(Canvas& canvas, const JointPositions& take) const {
  const int h0 = (up_axis_ + 1) % 3, h1 = (up_axis_ + 2) % 3;
  const double step = NiceStep(body_height_ / 2);
  auto at = [&](double a, double b) {
    Vec3 p{0, 0, 0};
    p[up_axis_] = ground_, p[h0] = a, p[h1] = b;
    return Project(p);
  };
  canvas.BeginGroup("ground");
  const Color grid{0xdd, 0xdd, 0xdd};
  for (double a = std::ceil(ground_min_[0] / step) * step; a <= ground_max_[0]; a += step)
    canvas.Line(at(a, ground_min_[1]), at(a, ground_max_[1]), 1, grid, "grid");
  for (double b = std::ceil(ground_min_[1] / step) * step; b <= ground_max_[1]; b += step)
    canvas.Line(at(ground_min_[0], b), at(ground_max_[0], b), 1, grid, "grid");
  if (take.points() > 0 && take.frame_count > 0) {
    std::vector<Point> track;
    for (uint32_t f : SampleFrames(take.frame_count)) track.push_back(Project(OnGround(take.at(f, 0))));
    canvas.Polyline(track, std::max(1.0, scale_ * body_height_ / 120), {0x9a, 0x9a, 0x9a}, "trajectory");
  }
  canvas.EndGroup();
}

void Stage::DrawRoot(Canvas& canvas, const JointPositions& take, uint32_t frame) const {
  if (take.points() == 0 || take.frame_count == 0) return;
  const uint32_t f = std::min(frame, take.frame_count - 1);
  canvas.Disc(Project(OnGround(take.at(f, 0))), std::max(2.0, scale_ * body_height_ / 45), {0x70, 0x70, 0x70}, "root");
}

void Stage::DrawPose(Canvas& canvas, const JointPositions& take, uint32_t frame, Node highlight) const {
  if (take.frame_count == 0) return;
  frame = std::min(frame, take.frame_count - 1);
  const double width = std::max(1.5, scale_ * body_height_ / 45);
  std::array<bool, kNodeCount> lit{};
  for (Node leaf : NodeLeaves(highlight)) lit[static_cast<int>(leaf)] = true;
  struct Bone {
    double depth;
    size_t from, to;
  };
  std::vector<Bone> bones;
  double mean_depth = 0;
  for (size_t j = 0; j < take.points(); ++j) {
    const int parent = take.parents[j];
    if (parent < 0) continue;
    const Vec3 a = ToVec(take.at(frame, parent)), b = ToVec(take.at(frame, j));
    if (Dot(Sub(a, b), Sub(a, b)) == 0) continue;
    bones.push_back({Depth(Mul(Add(a, b), 0.5)), static_cast<size_t>(parent), j});
    mean_depth += bones.back().depth;
  }
  if (!bones.empty()) mean_depth /= bones.size();
  std::stable_sort(bones.begin(), bones.end(), [](const Bone& x, const Bone& y) { return x.depth > y.depth; });
  canvas.BeginGroup("pose");
  for (const Bone& bone : bones) {
    const Node node = take.nodes[bone.from];
    const bool on = highlight == Node::kBody || (node != Node::kBody && lit[static_cast<int>(node)]);
    Color c = NodeColor(node);
    // Far-side bones a little paler, for depth; parts outside the highlight much paler.
    if (bone.depth > mean_depth + 0.05 * body_height_) c = Lighten(c, 0.2f);
    if (!on) c = Lighten(c, 0.65f);
    const double w = on && highlight != Node::kBody ? width * 1.6 : width;
    const std::string cls = "bone " + std::string(NodeName(node)) + (on && highlight != Node::kBody ? " lit" : "");
    canvas.Line(Project(ToVec(take.at(frame, bone.from))), Project(ToVec(take.at(frame, bone.to))), w, c, cls);
  }
  // The head: a disc at its highest point.
  int top = -1;
  for (size_t j = 0; j < take.points(); ++j)
    if (take.nodes[j] == Node::kHead &&
        (top < 0 || Dot(ToVec(take.at(frame, j)), up_) > Dot(ToVec(take.at(frame, top)), up_)))
      top = static_cast<int>(j);
  if (top >= 0) {
    const bool on = highlight == Node::kBody || lit[static_cast<int>(Node::kHead)];
    Color c = NodeColor(Node::kHead);
    if (!on) c = Lighten(c, 0.65f);
    canvas.Disc(Project(ToVec(take.at(frame, top))), width * 1.8, c, "head");
  }
  canvas.EndGroup();
}

}  // namespace motiondb::view
