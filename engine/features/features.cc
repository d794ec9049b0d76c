#include "engine/features/features.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "engine/core/halves.h"
#include "engine/features/body_points.h"
#include "engine/features/frame_features.h"
#include "engine/features/resample.h"

namespace motiondb::features {

namespace {

// Directions per leaf (frame_features.cc's table, in leaf order).
constexpr std::array<int, kLeafCount> kLeafDirections = {2, 2, 2, 2, 2, 2, 1, 2, 1, 2};

size_t LeafIndex(Node leaf) { return static_cast<size_t>(static_cast<int>(leaf) - kFirstLeaf); }

// Slower than one frame per second a capture cannot show human movement, whose
// primitives last 0.25-2 s (segment.h): such a frame time is a broken file, and
// accepting it would let a few source frames stand for hours of analysis
// frames (a frame time of 1e30 s for more than 2^32 of them). The bound is
// generous: real captures run at 24-240 fps.
constexpr double kMaxFrameTime = 1.0;  // seconds

Status ValidateMotion(const Motion& motion) {
  if (!std::isfinite(motion.frame_time) || !(motion.frame_time > 0) || motion.frame_time > kMaxFrameTime)
    return Status::InvalidArgument("features: frame time must be in (0, 1] s, got " +
                                   std::to_string(motion.frame_time));
  // AnalysisFrameCount's uint32 result: at most 30 analysis frames per source
  // frame, so only inputs near 2^32 / 30 frames come close.
  if (motion.frame_count > 0 &&
      static_cast<double>(motion.frame_count - 1) * motion.frame_time * kAnalysisFps >= double{UINT32_MAX})
    return Status::InvalidArgument("features: " + std::to_string(motion.frame_count) +
                                   " frames are more than 2^32 analysis frames");
  const size_t expected = static_cast<size_t>(motion.frame_count) * motion.channel_count();
  if (motion.values.size() != expected)
    return Status::InvalidArgument("features: motion has " + std::to_string(motion.values.size()) +
                                   " values, its skeleton needs " + std::to_string(expected));
  return Status::OK();
}

// The hips swing about the vertical by +-5-10 degrees in every stride; that
// yaw is pose (the legs and torso directions keep it), not travel. The heading
// that root travel is measured against is therefore averaged over one stride
// (~1 s at a natural walk, 0.7 s running), which cancels the swing at the
// stride frequency and its harmonics.
constexpr double kStrideSeconds = 1.0;

// The torso's root-travel terms of analysis frame k: velocity and turn rate by
// central differences of the resampled pelvis and the travel heading (one-sided
// at the ends), per kStepSeconds and leg length, and the height.
void RootTravel(const RowMatrix& rows, const Eigen::VectorXd& travel_heading,
                const BodyMeasure& m, Eigen::Index k, float weight, Eigen::MatrixXf* torso) {
  const Eigen::Index n = rows.rows();
  const Eigen::Index prev = k > 0 ? k - 1 : k;
  const Eigen::Index next = k + 1 < n ? k + 1 : k;
  const double span = static_cast<double>(next - prev) / kAnalysisFps;  // seconds
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  double turn = 0.0;
  if (span > 0) {
    velocity = (rows.block<1, 3>(next, kRowPelvisCol) - rows.block<1, 3>(prev, kRowPelvisCol))
                   .transpose() / span;
    turn = (travel_heading[next] - travel_heading[prev]) / span;
  }
  const double heading = travel_heading[k];
  const double scale = kStepSeconds / m.leg_length;
  (*torso)(k, kTorsoVelocityCol) =
      weight * static_cast<float>(velocity.dot(HeadingForward(m, heading)) * scale);
  (*torso)(k, kTorsoVelocityCol + 1) =
      weight * static_cast<float>(velocity.dot(HeadingLeft(m, heading)) * scale);
  (*torso)(k, kTorsoVelocityCol + 2) = weight * static_cast<float>(velocity.dot(m.up) * scale);
  (*torso)(k, kTorsoTurnCol) = weight * static_cast<float>(turn * kStepSeconds);
  (*torso)(k, kTorsoHeightCol) = weight * static_cast<float>(rows(k, kRowHeightCol));
}

void AssembleLeaves(const RowMatrix& rows, const BodyMeasure& m, SequenceFeatures* out) {
  const int half_stride = static_cast<int>(std::lround(0.5 * kStrideSeconds * kAnalysisFps));
  const Eigen::VectorXd travel_heading = MovingAverage(rows.col(kRowHeadingCol), half_stride);
  int direction = 0;
  for (int l = 0; l < kLeafCount; ++l) {
    const Node leaf = static_cast<Node>(kFirstLeaf + l);
    const float w = TermWeight(leaf);
    Eigen::MatrixXf& x = out->leaf[static_cast<size_t>(l)];
    x.setZero(out->frames, kLeafDims[static_cast<size_t>(l)]);
    for (Eigen::Index k = 0; k < rows.rows(); ++k) {
      for (int d = 0; d < kLeafDirections[static_cast<size_t>(l)]; ++d) {
        // Averaging unit vectors shortens them; put them back on the sphere.
        Eigen::Vector3d v = rows.block<1, 3>(k, 3 * (direction + d)).transpose();
        if (v.norm() > 0) v.normalize();
        x.block<1, 3>(k, 3 * d) = w * v.transpose().cast<float>();
      }
      if (leaf == Node::kTorso) RootTravel(rows, travel_heading, m, k, w, &x);
    }
    direction += kLeafDirections[static_cast<size_t>(l)];
  }
}

}  // namespace

int NodeDim(Node n) {
  int dim = 0;
  for (Node leaf : NodeLeaves(n)) dim += kLeafDims[LeafIndex(leaf)];
  return dim;
}

float TermWeight(Node leaf) {
  return 1.0f / std::sqrt(static_cast<float>(kLeafTerms[LeafIndex(leaf)]));
}

uint32_t SequenceFeatures::SourceFrame(uint32_t analysis_frame) const {
  return NearestSourceFrame(analysis_frame, source_frames, source_fps, fps);
}

uint32_t SequenceFeatures::AnalysisFrame(uint32_t source_frame) const {
  return NearestSourceFrame(source_frame, frames, fps, source_fps);
}

Eigen::MatrixXf SequenceFeatures::Node(motiondb::Node n) const {
  const std::span<const motiondb::Node> leaves = NodeLeaves(n);
  if (leaves.size() == 1) return Leaf(leaves[0]);
  Eigen::MatrixXf out(frames, NodeDim(n));
  Eigen::Index col = 0;
  for (motiondb::Node l : leaves) {
    const Eigen::MatrixXf& x = Leaf(l);
    out.middleCols(col, x.cols()) = x;
    col += x.cols();
  }
  // Divided by sqrt(#leaves) so every node's vectors have norm ~1 (features.h).
  out /= std::sqrt(static_cast<float>(leaves.size()));
  return out;
}

float RoundToHalf(float v) { return HalfToFloat(FloatToHalf(v)); }

SequenceFeatures Coarsen(const SequenceFeatures& f, int step) {
  SequenceFeatures out;
  out.frames = (f.frames + static_cast<uint32_t>(step) - 1) / static_cast<uint32_t>(step);
  out.fps = f.fps / step;
  out.source_fps = f.source_fps;
  out.source_frames = f.source_frames;
  for (size_t l = 0; l < f.leaf.size(); ++l) {
    const Eigen::MatrixXf& x = f.leaf[l];
    Eigen::MatrixXf& y = out.leaf[l];
    y.resize(out.frames, x.cols());
    for (Eigen::Index i = 0; i < y.rows(); ++i) {
      const Eigen::Index b = i * step, e = std::min<Eigen::Index>(b + step, x.rows());
      y.row(i) = x.middleRows(b, e - b).colwise().mean();
    }
    RoundToHalves(y.data(), static_cast<size_t>(y.size()));
  }
  return out;
}

Status ComputeFeatures(const Motion& motion, const body::BodyMap& map, SequenceFeatures* out) {
  MOTIONDB_RETURN_IF_ERROR(ValidateMotion(motion));
  BodyPoints points;
  MOTIONDB_RETURN_IF_ERROR(points.Resolve(motion, map));

  SequenceFeatures f;
  f.source_fps = SnapFrameRate(motion.fps());
  f.source_frames = motion.frame_count;
  f.frames = AnalysisFrameCount(motion.frame_count, f.source_fps, kAnalysisFps);
  if (f.frames == 0) {
    for (int l = 0; l < kLeafCount; ++l)
      f.leaf[static_cast<size_t>(l)].resize(0, kLeafDims[static_cast<size_t>(l)]);
    *out = std::move(f);
    return Status::OK();
  }
  const BodyMeasure measure = MeasureBody(points);
  const RowMatrix rows =
      ResampleRows(FrameRows(points, measure), f.source_fps, kAnalysisFps, f.frames);
  AssembleLeaves(rows, measure, &f);
  *out = std::move(f);
  return Status::OK();
}

}  // namespace motiondb::features
