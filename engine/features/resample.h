// Resampling feature rows from a capture's frame rate to the analysis rate, and
// the mapping between analysis frames and source frames.
//
// Analysis frame k lies at time k / analysis_fps; its value is a triangular
// (Bartlett) weighted average of the source rows within half-width
// h = max(1 / analysis_fps, 1 / source_fps) of that time. When the source is
// faster this is a low-pass before decimation (the triangle's response is
// sinc^2, -3 dB near 0.44 * analysis_fps, and it nulls the analysis rate and its
// multiples, where decimation would alias); when the source is slower it is
// exactly linear interpolation; at equal rates an exact copy. Past the ends the
// rows are extended by point reflection, which keeps end frames unbiased.
//
// Pure functions; thread-safe.
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace motiondb::features {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// A file's frame rate, snapped to the nearest integer rate when it is within
// 2e-4 of it: frame times are printed with 4-6 significant digits
// ("0.008333" is 120 fps to 4e-5), while the nearest real non-integer rate,
// NTSC's 29.97, is 1e-3 away from 30 and stays as it is.
double SnapFrameRate(double fps);

// Number of analysis frames covering source frames [0, source_frames): the
// analysis times k / analysis_fps that are <= the last source frame's time.
uint32_t AnalysisFrameCount(uint32_t source_frames, double source_fps, double analysis_fps);

// The source frame nearest to analysis frame k's time, clamped to the sequence.
uint32_t NearestSourceFrame(uint32_t k, uint32_t source_frames, double source_fps,
                            double analysis_fps);

// Resamples `source` (one row per source frame) to `frames` analysis rows.
// REQUIRES: source.rows() >= 1, both rates > 0.
RowMatrix ResampleRows(const RowMatrix& source, double source_fps, double analysis_fps,
                       uint32_t frames);

// Centred moving average of `x` over 2 * half + 1 samples (fewer when x is
// shorter: the longest with two whole positions). Within `half` samples of an
// end, where the window would leave the series, the average continues along
// the line through the nearest whole windows' averages (one window apart when
// the series holds two): a linear trend passes unchanged, and an oscillation
// of the window's period, the reason to average, stays out of the ends. A
// point reflection at the ends (ResampleRows') would not do here: the
// average at an end sample would be that sample, oscillation and all — a
// capture that starts mid-stride read as turning.
Eigen::VectorXd MovingAverage(const Eigen::VectorXd& x, int half);

}  // namespace motiondb::features
