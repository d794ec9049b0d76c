#include "engine/segment/curve_analysis.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/segment/scratch.h"

namespace motiondb::segment {

namespace {

// Scratch arrays of this file (scratch.h), one per use.
struct NoveltyBand;
struct NoveltyAfter;
struct NoveltyBefore;

// The median of `values` (the upper one for an even count); 0 when empty.
double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  auto mid = values.begin() + values.size() / 2;
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

// The highest speed met walking from `from` in direction `step` before the
// speed drops below `floor`, at most `reach` frames away.
double PeakTowards(const std::vector<double>& speed, int64_t from, int step, double floor,
                   uint32_t reach) {
  double peak = floor;
  const int64_t n = static_cast<int64_t>(speed.size());
  for (int64_t j = from + step, taken = 1; j >= 0 && j < n && taken <= reach; j += step, ++taken) {
    if (speed[j] < floor) break;
    peak = std::max(peak, speed[j]);
  }
  return peak;
}

// For a maximum of x at t (sign = +1; -1 for a minimum): the frame of the
// nearest real opposite extreme in direction `step` — the running minimum once
// x has climbed back by half of the excursion so far (smaller wiggles are noise
// on the way down) — or where x passes x[t] again, at most `reach` frames away.
int64_t OppositeExtreme(const Eigen::VectorXd& x, int64_t t, int step, double sign, uint32_t reach) {
  int64_t best = t;
  const int64_t n = x.size();
  for (int64_t j = t + step, taken = 1; j >= 0 && j < n && taken <= reach; j += step, ++taken) {
    const double depth = sign * (x[t] - x[j]);       // how far below x[t], for a maximum
    const double deepest = sign * (x[t] - x[best]);
    if (depth < 0 || depth < 0.5 * deepest) break;  // passed x[t], or climbed back halfway
    if (depth > deepest) best = j;
  }
  return best;
}

// The extent of one axis over frames [first, last].
double AxisRange(const Eigen::MatrixXd& curve, Eigen::Index axis, int64_t first, int64_t last) {
  const auto span = curve.col(axis).segment(first, last - first + 1);
  return span.maxCoeff() - span.minCoeff();
}

// Axes come in decreasing order of variance. When a lower (larger) axis moves
// at least half as far over the same span, the extreme belongs to that larger
// mode and is left to it: a round loop (a sine with its velocity, which is a
// circle in feature space) then gets its cuts at the extremes of one fixed axis
// in every cycle, instead of at whichever of two equal axes noise favours.
bool LowerAxisDominates(const Eigen::MatrixXd& curve, Eigen::Index axis, int64_t first, int64_t last) {
  const double own = AxisRange(curve, axis, first, last);
  for (Eigen::Index lower = 0; lower < axis; ++lower) {
    if (AxisRange(curve, lower, first, last) >= 0.5 * own) return true;
  }
  return false;
}

// The curve with each frame's coordinates side by side (Eigen's matrices are
// column-major, and a row of one is a strided gather).
struct FrameRows {
  explicit FrameRows(const Eigen::MatrixXd& curve)
      : dims(curve.cols()), values(static_cast<size_t>(curve.rows() * curve.cols())) {
    for (Eigen::Index t = 0; t < curve.rows(); ++t)
      for (Eigen::Index c = 0; c < dims; ++c) values[static_cast<size_t>(t * dims + c)] = curve(t, c);
  }
  // |frame a - frame b|^2, summed over the axes in order as Eigen's
  // squaredNorm of a row difference does (so the bits are the same).
  double SquaredDistance(int64_t a, int64_t b) const {
    const double* x = values.data() + a * dims;
    const double* y = values.data() + b * dims;
    double sum = 0;
    for (int64_t c = 0; c < dims; ++c) sum += (x[c] - y[c]) * (x[c] - y[c]);
    return sum;
  }
  int64_t dims;
  std::vector<double> values;
};

// Length of the curve from frame `first` to `last`, measured with chords of
// `stride` frames (and a shorter last one).
double PathLength(const FrameRows& curve, int64_t first, int64_t last, uint32_t stride) {
  double length = 0;
  const int64_t step = std::max<uint32_t>(stride, 1);
  for (int64_t j = first; j < last; j += step) {
    length += std::sqrt(curve.SquaredDistance(std::min(j + step, last), j));
  }
  return length;
}

}  // namespace

Eigen::MatrixXd SmoothAlongTime(const Eigen::MatrixXd& curve, double sigma_frames) {
  const Eigen::Index n = curve.rows();
  if (sigma_frames <= 0 || n < 2) return curve;
  // Three sigmas hold 99.7% of the kernel's weight.
  const Eigen::Index radius = static_cast<Eigen::Index>(std::ceil(3.0 * sigma_frames));
  Eigen::VectorXd kernel(2 * radius + 1);
  for (Eigen::Index o = -radius; o <= radius; ++o) {
    kernel(o + radius) = std::exp(-0.5 * (o / sigma_frames) * (o / sigma_frames));
  }
  kernel /= kernel.sum();
  // Column by column (contiguous), each value summing its taps in kernel order.
  Eigen::MatrixXd smooth(n, curve.cols());
  for (Eigen::Index c = 0; c < curve.cols(); ++c) {
    const double* in = curve.col(c).data();
    for (Eigen::Index t = 0; t < n; ++t) {
      double sum = 0;
      for (Eigen::Index o = -radius; o <= radius; ++o)
        sum += kernel(o + radius) * in[std::clamp<Eigen::Index>(t + o, 0, n - 1)];
      smooth(t, c) = sum;
    }
  }
  return smooth;
}

std::vector<double> CurveSpeed(const Eigen::MatrixXd& curve) {
  const Eigen::Index n = curve.rows();
  std::vector<double> speed(n, 0.0);
  if (n < 2) return speed;
  for (Eigen::Index t = 0; t < n; ++t) {
    const Eigen::Index before = std::max<Eigen::Index>(t - 1, 0);
    const Eigen::Index after = std::min<Eigen::Index>(t + 1, n - 1);
    speed[t] = (curve.row(after) - curve.row(before)).norm() / static_cast<double>(after - before);
  }
  return speed;
}

std::vector<KeyPoint> SpeedMinima(const std::vector<double>& speed, uint32_t reach) {
  std::vector<KeyPoint> minima;
  const int64_t n = static_cast<int64_t>(speed.size());
  for (int64_t t = 1; t + 1 < n; ++t) {
    // Strict on the left, loose on the right: a flat-bottomed dip counts once,
    // at its first frame; an entirely flat stretch never starts with a drop.
    if (!(speed[t] < speed[t - 1] && speed[t] <= speed[t + 1])) continue;
    const double left = PeakTowards(speed, t, -1, speed[t], reach);
    const double right = PeakTowards(speed, t, +1, speed[t], reach);
    const double lower_peak = std::min(left, right);
    const double salience = lower_peak > 0 ? (lower_peak - speed[t]) / lower_peak : 0.0;
    minima.push_back({static_cast<uint32_t>(t), salience});
  }
  return minima;
}

std::vector<KeyPoint> AxisExtrema(const Eigen::MatrixXd& curve, uint32_t reach, double floor_path,
                                  uint32_t stride) {
  std::vector<KeyPoint> extrema;
  const int64_t n = curve.rows();
  if (n < 3) return extrema;
  const FrameRows rows(curve);
  for (Eigen::Index axis = 0; axis < curve.cols(); ++axis) {
    const Eigen::VectorXd x = curve.col(axis);
    for (int64_t t = 1; t + 1 < n; ++t) {
      const bool is_max = x[t] > x[t - 1] && x[t] >= x[t + 1];
      const bool is_min = x[t] < x[t - 1] && x[t] <= x[t + 1];
      if (!is_max && !is_min) continue;
      const double sign = is_max ? 1.0 : -1.0;
      const int64_t left = OppositeExtreme(x, t, -1, sign, reach);
      const int64_t right = OppositeExtreme(x, t, +1, sign, reach);
      if (LowerAxisDominates(curve, axis, left, right)) continue;
      const double swing = sign * (x[t] - sign * std::max(sign * x[left], sign * x[right]));
      const double path = std::max(PathLength(rows, left, right, stride), floor_path);
      if (!(path > 0)) continue;
      extrema.push_back({static_cast<uint32_t>(t), std::clamp(2.0 * swing / path, 0.0, 1.0)});
    }
  }
  return extrema;
}

std::vector<double> NoveltyScores(const Eigen::MatrixXd& curve, uint32_t window,
                                  uint32_t min_side) {
  const int64_t n = curve.rows();
  std::vector<double> novelty(n, 0.0);
  // A window longer than the sequence is clipped to it at every t anyway.
  const int64_t w = std::min<int64_t>(window, n);
  if (n < 2 || w < 1) return novelty;
  // Every array below is a set of rows over frames x in [-w, n + w): `w`
  // columns of padding on each side, so shifted reads need no bounds checks
  // and every loop runs over contiguous memory, one lane per frame.
  const int64_t stride = n + 2 * w;
  const double inf = std::numeric_limits<double>::infinity();
  auto cell = [&](std::vector<double>& rows, int64_t r, int64_t x) -> double& {
    return rows[static_cast<size_t>(r * stride + x + w)];
  };
  // band(o, x) = squared distance between frames x and x - o, for the offsets
  // 1 <= o <= 2w - 1 a window pair can have (summed axis by axis in axis
  // order, as a squaredNorm of the row difference sums); +inf where x - o or
  // x is outside the sequence, so no minimum below ever takes it.
  const int64_t span = 2 * w - 1;
  ScratchLease<NoveltyBand> band_lease(static_cast<size_t>((span + 1) * stride), inf);
  std::vector<double>& band = band_lease.array();
  for (int64_t o = 1; o <= std::min(span, n - 1); ++o) {
    double* __restrict row = &cell(band, o, 0);
    for (int64_t x = o; x < n; ++x) row[x] = 0;
    for (Eigen::Index c = 0; c < curve.cols(); ++c) {
      const double* v = curve.col(c).data();
      for (int64_t x = o; x < n; ++x) row[x] += (v[x] - v[x - o]) * (v[x] - v[x - o]);
    }
  }
  // The nearest-frame distances of every t at once, as minima over windows
  // of offsets that all contain offset w: each is the minimum of a suffix and
  // a prefix of the offsets around w (the van Herk / Gil-Werman split), built
  // one offset at a time across all frames. Minima are exact, so the scores
  // are those of the direct double loop, bit for bit.
  // after(u, j), u = j - t in [0, w): nearest to frame j among the frames
  // [max(t - w, 0), t) before t, i.e. offsets [u + 1, u + w].
  ScratchLease<NoveltyAfter> after_lease(static_cast<size_t>(w * stride), 0.0);
  std::vector<double>& after = after_lease.array();
  for (int64_t x = 0; x < n; ++x) cell(after, w - 1, x) = cell(band, w, x);
  for (int64_t u = w - 2; u >= 0; --u) {
    double* __restrict out = &cell(after, u, 0);
    const double* next = &cell(after, u + 1, 0);
    const double* b = &cell(band, u + 1, 0);
    for (int64_t x = 0; x < n; ++x) out[x] = std::min(b[x], next[x]);
  }
  std::vector<double> prefix(static_cast<size_t>(n), inf);
  for (int64_t u = 1; u < w; ++u) {
    double* __restrict out = &cell(after, u, 0);
    const double* b = &cell(band, u + w, 0);
    for (int64_t x = 0; x < n; ++x) prefix[x] = std::min(prefix[x], b[x]), out[x] = std::min(out[x], prefix[x]);
  }
  // before(v, i), v = t - i in [1, w]: nearest to frame i among the frames
  // [t, min(t + w, n)) from t on, i.e. offsets [v, v + w - 1], read along
  // band's diagonals: diagonal(o, i) = band(o, i + o).
  ScratchLease<NoveltyBefore> before_lease(static_cast<size_t>((w + 1) * stride), 0.0);
  std::vector<double>& before = before_lease.array();
  auto diagonal_min = [&](int64_t o, const double* with, double* out) {
    const double* b = &cell(band, o, 0) + o;  // b[i] = band(o, i + o)
    for (int64_t i = 0; i < std::max<int64_t>(n - o, 0); ++i) out[i] = std::min(b[i], with[i]);
    for (int64_t i = std::max<int64_t>(n - o, 0); i < n; ++i) out[i] = with[i];  // i + o past the end
  };
  std::vector<double> all_inf(static_cast<size_t>(n), inf);
  diagonal_min(w, all_inf.data(), &cell(before, w, 0));
  for (int64_t v = w - 1; v >= 1; --v) diagonal_min(v, &cell(before, v + 1, 0), &cell(before, v, 0));
  std::fill(prefix.begin(), prefix.end(), inf);
  for (int64_t v = 2; v <= w; ++v) {
    diagonal_min(v + w - 1, prefix.data(), prefix.data());
    double* __restrict out = &cell(before, v, 0);
    for (int64_t i = 0; i < n; ++i) out[i] = std::min(out[i], prefix[i]);
  }
  // Square roots in place (vectorised; IEEE square roots are exact to the
  // bit); the padding stays 0, so it adds nothing to the sums below.
  for (int64_t u = 0; u < w; ++u) {
    Eigen::Map<Eigen::ArrayXd> row(&cell(after, u, 0), n);
    row = row.sqrt();
  }
  for (int64_t v = 1; v <= w; ++v) {
    Eigen::Map<Eigen::ArrayXd> row(&cell(before, v, 0), n);
    row = row.sqrt();
  }
  // forward(t) sums sqrt(after) over j = t, t + 1, ... (u ascending) and
  // backward(t) over i = ..., t - 2, t - 1 (v descending), in the direct
  // loop's order; terms past the sequence's ends read the zero padding.
  std::vector<double> forward(static_cast<size_t>(n), 0.0), backward(static_cast<size_t>(n), 0.0);
  for (int64_t u = 0; u < w; ++u) {
    const double* a = &cell(after, u, 0) + u;  // a[t] = after(u, t + u)
    for (int64_t t = 0; t < n; ++t) forward[t] += a[t];
  }
  for (int64_t v = w; v >= 1; --v) {
    const double* b = &cell(before, v, 0) - v;  // b[t] = before(v, t - v)
    for (int64_t t = 0; t < n; ++t) backward[t] += b[t];
  }
  for (int64_t t = 1; t < n; ++t) {
    const int64_t begin = std::max<int64_t>(t - w, 0), end = std::min<int64_t>(t + w, n);
    if (std::min(t - begin, end - t) < static_cast<int64_t>(std::max<uint32_t>(min_side, 1))) continue;
    novelty[t] = 0.5 * (forward[t] / static_cast<double>(end - t) + backward[t] / static_cast<double>(t - begin));
  }
  return novelty;
}

std::vector<uint32_t> DetectTransitions(const std::vector<double>& novelty,
                                        const std::vector<double>& speed, uint32_t separation,
                                        double ratio) {
  std::vector<double> scored;
  for (double v : novelty) {
    if (v > 0) scored.push_back(v);
  }
  const double typical = std::max(Median(scored), Median(speed));
  if (!(typical > 0)) return {};  // nothing moves: no motion type to change
  const int64_t n = static_cast<int64_t>(novelty.size());
  const int64_t reach = separation;
  std::vector<uint32_t> peaks;
  for (int64_t t = 0; t < n; ++t) {
    if (novelty[t] < ratio * typical) continue;
    bool is_peak = true;
    for (int64_t o = std::max<int64_t>(t - reach, 0); o <= std::min(t + reach, n - 1) && is_peak; ++o) {
      // Ties go to the earlier frame, so a flat-topped peak is reported once.
      is_peak = novelty[o] < novelty[t] || (novelty[o] == novelty[t] && o >= t);
    }
    if (is_peak) peaks.push_back(static_cast<uint32_t>(t));
  }
  std::stable_sort(peaks.begin(), peaks.end(),
                   [&](uint32_t a, uint32_t b) { return novelty[a] > novelty[b]; });
  return peaks;
}

}  // namespace motiondb::segment
