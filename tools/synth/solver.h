// The solver of the synthetic generator: turns a BodyPose (pose.h), placed in
// the world by the travel state of its body frame, into one frame of BVH
// channel values for the skeleton of body.h.
//
// Legs are solved by analytic two-bone inverse kinematics (hip and knee from
// the ankle target, the foot turned to its requested pitch relative to the
// ground); every other joint takes the pose's angles as they are. Unreachable
// ankle targets are approached as closely as the leg allows (the leg goes
// straight toward them), never producing a non-finite value.
//
// Values are rounded the way mocap exporters write them: angles to 1e-4
// degree, positions to 1e-3 cm (10 micrometres, below any capture system's
// resolution), then stored as float32.
#pragma once

#include <Eigen/Geometry>
#include <span>

#include "motiondb/motion.h"
#include "tools/synth/body.h"
#include "tools/synth/pose.h"

namespace motiondb::synth {

// Where the body frame is in the world: its ground point and heading (yaw
// about +Y, degrees; 0 faces +Z).
struct Travel {
  double x = 0, z = 0;
  double heading = 0;
};

// Continuity state carried from frame to frame: the previous root yaw, so that
// the written yaw channel never jumps by 360 degrees.
struct SolverState {
  bool has_previous = false;
  double root_yaw = 0;
};

// Writes the channel values of one frame into `out` (skeleton.channel_count()
// of them). REQUIRES: `skeleton` == BuildSkeleton(body).
void SolveFrame(const BodyDims& body, const Skeleton& skeleton, const BodyPose& pose,
                const Travel& travel, SolverState* state, std::span<float> out);

// Euler angles (degrees, by axis x, y, z) of `q` for the channel order Z X Y,
// i.e. q = Rz(z) * Rx(x) * Ry(y). Continuous while |x| < 90 degrees.
std::array<double, 3> EulerZXY(const Eigen::Quaterniond& q);

}  // namespace motiondb::synth
