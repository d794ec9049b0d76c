#include "engine/features/frame_features.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace motiondb::features {

namespace {

enum class Frame : uint8_t { kChest, kHeading };

struct DirectionSpec {
  Point from;
  Point to;
  Frame frame;
};

// The 18 directions, in leaf order (features.h lists what each leaf holds).
// Entry 3 (pelvis->pelvis) is a placeholder: it is the chest's left axis.
constexpr int kChestLateralEntry = 3;
constexpr DirectionSpec kDirections[kDirectionCount] = {
    {Point::kChest, Point::kNeck, Frame::kChest},               // head
    {Point::kNeck, Point::kHead, Frame::kChest},
    {Point::kPelvis, Point::kChest, Frame::kHeading},           // torso
    {Point::kPelvis, Point::kPelvis, Frame::kHeading},
    {Point::kLeftArmRoot, Point::kLeftShoulder, Frame::kChest},  // left_arm
    {Point::kLeftShoulder, Point::kLeftElbow, Frame::kChest},
    {Point::kLeftElbow, Point::kLeftWrist, Frame::kChest},       // left_hand
    {Point::kLeftWrist, Point::kLeftHandEnd, Frame::kChest},
    {Point::kRightArmRoot, Point::kRightShoulder, Frame::kChest},  // right_arm
    {Point::kRightShoulder, Point::kRightElbow, Frame::kChest},
    {Point::kRightElbow, Point::kRightWrist, Frame::kChest},       // right_hand
    {Point::kRightWrist, Point::kRightHandEnd, Frame::kChest},
    {Point::kLeftHip, Point::kLeftKnee, Frame::kHeading},     // left_leg
    {Point::kLeftKnee, Point::kLeftAnkle, Frame::kHeading},   // left_foot
    {Point::kLeftAnkle, Point::kLeftToe, Frame::kHeading},
    {Point::kRightHip, Point::kRightKnee, Frame::kHeading},   // right_leg
    {Point::kRightKnee, Point::kRightAnkle, Frame::kHeading}, // right_foot
    {Point::kRightAnkle, Point::kRightToe, Frame::kHeading},
};

// The floor is the height below which the feet are in only this fraction of
// frames: a glitch or a foot through the floor lasting a few frames does not
// move it, while feet are on the ground far more often than this even in a
// sequence of jumps.
constexpr double kFloorQuantile = 0.05;

// Vectors shorter than this fraction of the leg length have no direction
// (coincident points); far below any segment of a body, far above rounding.
constexpr double kDegenerateFraction = 1e-9;

// An orthonormal frame written as (forward, left, up) rows.
struct BodyFrame {
  Eigen::Matrix3d axes;  // rows: forward, left, up
  Eigen::Vector3d Local(const Eigen::Vector3d& v) const { return axes * v; }
};

// The frame whose up is `up` and whose left is `side` made orthogonal to it;
// false when `side` is (nearly) parallel to `up`.
bool MakeFrame(const Eigen::Vector3d& up, const Eigen::Vector3d& side, double min_norm,
               BodyFrame* out) {
  Eigen::Vector3d left = side - side.dot(up) * up;
  if (!(left.norm() > min_norm)) return false;
  left.normalize();
  out->axes.row(0) = left.cross(up);
  out->axes.row(1) = left;
  out->axes.row(2) = up;
  return true;
}

double WrapAngle(double a) {
  return std::remainder(a, 2.0 * std::numbers::pi);  // (-pi, pi]
}


}  // namespace

BodyMeasure MeasureBody(const BodyPoints& points) {
  BodyMeasure m;
  const uint32_t n = points.frames();
  // Up: capture systems use an axis-aligned up, and the head is above the
  // pelvis on average over any human sequence (even one with a cartwheel), so
  // the mean pelvis->head direction snapped to the nearest signed axis is it.
  // The rest pose cannot tell: Bandai's lies along X.
  Eigen::Vector3d mean_up = Eigen::Vector3d::Zero();
  double legs = 0.0;
  for (uint32_t f = 0; f < n; ++f) {
    const Eigen::Vector3d d = points.at(f, Point::kHead) - points.at(f, Point::kPelvis);
    if (d.norm() > 0) mean_up += d.normalized();
    auto leg = [&](Point hip) {
      const Point knee = static_cast<Point>(static_cast<int>(hip) + 1);
      const Point ankle = static_cast<Point>(static_cast<int>(hip) + 2);
      return (points.at(f, knee) - points.at(f, hip)).norm() +
             (points.at(f, ankle) - points.at(f, knee)).norm();
    };
    legs += 0.5 * (leg(Point::kLeftHip) + leg(Point::kRightHip));
  }
  Eigen::Index up_axis = 1;  // BVH's convention when nothing tells
  if (mean_up.norm() > 0) mean_up.cwiseAbs().maxCoeff(&up_axis);
  m.up = Eigen::Vector3d::Unit(up_axis) * (mean_up[up_axis] < 0 ? -1.0 : 1.0);
  m.e1 = Eigen::Vector3d::Unit((up_axis + 1) % 3);
  m.e2 = m.up.cross(m.e1);
  m.leg_length = legs / static_cast<double>(n);

  std::vector<double> lowest(n);
  for (uint32_t f = 0; f < n; ++f) {
    double low = std::min(points.at(f, Point::kLeftAnkle).dot(m.up),
                          points.at(f, Point::kRightAnkle).dot(m.up));
    if (points.toe_resolved(true)) low = std::min(low, points.at(f, Point::kLeftToe).dot(m.up));
    if (points.toe_resolved(false)) low = std::min(low, points.at(f, Point::kRightToe).dot(m.up));
    lowest[f] = low;
  }
  const size_t q = static_cast<size_t>(kFloorQuantile * static_cast<double>(n - 1));
  std::nth_element(lowest.begin(), lowest.begin() + static_cast<std::ptrdiff_t>(q), lowest.end());
  m.floor = lowest[q];
  return m;
}

Eigen::Vector3d HeadingForward(const BodyMeasure& m, double heading) {
  return std::cos(heading) * m.e1 + std::sin(heading) * m.e2;
}

Eigen::Vector3d HeadingLeft(const BodyMeasure& m, double heading) {
  return m.up.cross(HeadingForward(m, heading));
}

RowMatrix FrameRows(const BodyPoints& points, const BodyMeasure& m) {
  const uint32_t n = points.frames();
  const double min_norm = kDegenerateFraction * m.leg_length;
  RowMatrix rows(n, kRowCols);
  BodyFrame heading_frame;
  MakeFrame(m.up, m.e2, min_norm, &heading_frame);  // facing e1 until the hips say otherwise
  BodyFrame chest_frame = heading_frame;
  double heading = 0.0, last_raw_heading = 0.0;
  for (uint32_t f = 0; f < n; ++f) {
    auto at = [&](Point p) { return points.at(f, p); };
    // Frames of the previous row stay when this frame's landmarks are degenerate.
    MakeFrame(m.up, at(Point::kLeftHip) - at(Point::kRightHip), min_norm, &heading_frame);
    const Eigen::Vector3d spine = at(Point::kChest) - at(Point::kPelvis);
    if (spine.norm() > min_norm)
      MakeFrame(spine.normalized(), at(Point::kLeftShoulder) - at(Point::kRightShoulder), min_norm,
                &chest_frame);

    for (int d = 0; d < kDirectionCount; ++d) {
      const DirectionSpec& spec = kDirections[d];
      const BodyFrame& frame = spec.frame == Frame::kChest ? chest_frame : heading_frame;
      Eigen::Vector3d v = at(spec.to) - at(spec.from);
      if (d == kChestLateralEntry) v = chest_frame.axes.row(1).transpose();
      const bool missing_toe = (spec.to == Point::kLeftToe && !points.toe_resolved(true)) ||
                               (spec.to == Point::kRightToe && !points.toe_resolved(false));
      Eigen::Vector3d local;
      if (missing_toe) {
        local = Eigen::Vector3d::UnitX();  // a foot flat and pointing forward
      } else if (v.norm() > min_norm) {
        local = frame.Local(v).normalized();
      } else {
        local = f > 0 ? Eigen::Vector3d(rows.block<1, 3>(f - 1, 3 * d).transpose())
                      : Eigen::Vector3d::UnitZ();
      }
      rows.block<1, 3>(f, 3 * d) = local.transpose();
    }

    const Eigen::Vector3d pelvis = at(Point::kPelvis);
    rows.block<1, 3>(f, kRowPelvisCol) = pelvis.transpose();
    // Unwrapped heading: successive frames differ by far less than half a turn.
    const Eigen::Vector3d forward = heading_frame.axes.row(0).transpose();
    const double raw = std::atan2(forward.dot(m.e2), forward.dot(m.e1));
    heading = f == 0 ? raw : heading + WrapAngle(raw - last_raw_heading);
    last_raw_heading = raw;
    rows(f, kRowHeadingCol) = heading;
    rows(f, kRowHeightCol) = (pelvis.dot(m.up) - m.floor) / m.leg_length;
  }
  return rows;
}

}  // namespace motiondb::features
