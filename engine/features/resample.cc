#include "engine/features/resample.h"

#include <algorithm>
#include <cmath>

namespace motiondb::features {

namespace {
constexpr double kRateSnapTolerance = 2e-4;  // relative; see SnapFrameRate
// Slack for times that should land exactly on a source frame (k * 4 at
// 120 -> 30 fps) but carry rounding error.
constexpr double kTimeSlack = 1e-9;
// Adds w * row i of `source` to `out`, the rows extended past both ends by
// point reflection (x[-i] = 2 x[0] - x[i]): a truncated kernel would pull the
// end frames towards the interior, biasing them and the velocities differenced
// from them; the reflection keeps any linear trend exact up to the last frame.
template <typename Row>
void AddExtendedRow(const RowMatrix& source, Eigen::Index i, double w, Row&& out) {
  const Eigen::Index last = source.rows() - 1;
  if (i >= 0 && i <= last) {
    out += w * source.row(i);
    return;
  }
  const Eigen::Index edge = i < 0 ? 0 : last;
  const Eigen::Index mirror = std::clamp<Eigen::Index>(2 * edge - i, 0, last);
  out += w * (2.0 * source.row(edge) - source.row(mirror));
}

}  // namespace

double SnapFrameRate(double fps) {
  const double nearest = std::round(fps);
  if (nearest >= 1.0 && std::abs(fps - nearest) <= kRateSnapTolerance * nearest) return nearest;
  return fps;
}

uint32_t AnalysisFrameCount(uint32_t source_frames, double source_fps, double analysis_fps) {
  if (source_frames == 0) return 0;
  const double last_time = static_cast<double>(source_frames - 1) / source_fps;
  return static_cast<uint32_t>(std::floor(last_time * analysis_fps + kTimeSlack)) + 1;
}

uint32_t NearestSourceFrame(uint32_t k, uint32_t source_frames, double source_fps,
                            double analysis_fps) {
  if (source_frames == 0) return 0;
  const double s = std::round(static_cast<double>(k) * source_fps / analysis_fps);
  return static_cast<uint32_t>(std::clamp(s, 0.0, static_cast<double>(source_frames - 1)));
}

RowMatrix ResampleRows(const RowMatrix& source, double source_fps, double analysis_fps,
                       uint32_t frames) {
  RowMatrix out = RowMatrix::Zero(frames, source.cols());
  // Everything in units of source frames.
  const double step = source_fps / analysis_fps;
  const double half_width = std::max(1.0, step);
  for (uint32_t k = 0; k < frames; ++k) {
    const double center = static_cast<double>(k) * step;
    const auto first = static_cast<Eigen::Index>(std::floor(center - half_width + kTimeSlack)) + 1;
    const auto last = static_cast<Eigen::Index>(std::ceil(center + half_width - kTimeSlack)) - 1;
    double total = 0.0;
    for (Eigen::Index i = first; i <= last; ++i) {
      const double w = 1.0 - std::abs(static_cast<double>(i) - center) / half_width;
      if (w <= 0.0) continue;
      AddExtendedRow(source, i, w, out.row(k));
      total += w;
    }
    out.row(k) /= total;  // total >= 1: the kernel's centre weight is within a frame
  }
  return out;
}

Eigen::VectorXd MovingAverage(const Eigen::VectorXd& x, int half) {
  const Eigen::Index n = x.size();
  Eigen::VectorXd out = Eigen::VectorXd::Zero(n);
  if (n == 0) return out;
  // At least two whole windows, so that the ends have a slope to follow.
  const Eigen::Index h = std::min<Eigen::Index>(std::max(half, 0), std::max<Eigen::Index>(n - 2, 0) / 2);
  const Eigen::Index width = 2 * h + 1;
  Eigen::VectorXd prefix(n + 1);  // prefix[i]: the sum of x[0, i)
  prefix[0] = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + x[i];
  const auto centred = [&](Eigen::Index k) {
    return (prefix[k + h + 1] - prefix[k - h]) / static_cast<double>(width);
  };
  const Eigen::Index first = h, last = n - 1 - h;  // the centres of whole windows
  for (Eigen::Index k = first; k <= last; ++k) out[k] = centred(k);
  // The ends follow the line through two whole windows' averages, `span` apart:
  // disjoint windows when the series holds two, so neither carries the
  // oscillation the window cancels.
  const Eigen::Index span = std::min(width, last - first);
  const double start_slope = span > 0 ? (centred(first + span) - centred(first)) / span : 0.0;
  const double end_slope = span > 0 ? (centred(last) - centred(last - span)) / span : 0.0;
  for (Eigen::Index k = 0; k < first; ++k) out[k] = out[first] + (k - first) * start_slope;
  for (Eigen::Index k = last + 1; k < n; ++k) out[k] = out[last] + (k - last) * end_slope;
  return out;
}

}  // namespace motiondb::features
