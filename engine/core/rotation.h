// Rotation math shared by the importers, the body model and the features:
// composing a joint's Euler channels into a rotation, and forward kinematics.
//
// Conventions: column vectors, right-handed, angles in degrees unless a
// skeleton says radians. A joint with rotation channels "Z X Y" has the local
// rotation Rz * Rx * Ry (BVH). An ASF/AMC joint with axis frame C has the local
// rotation C * R(channels) * C^-1.
#pragma once

#include <Eigen/Geometry>
#include <span>
#include <vector>

#include "motiondb/motion.h"

namespace motiondb {

// Rotation about axis 0/1/2 (X/Y/Z) by `radians`.
Eigen::Quaterniond AxisRotation(int axis, double radians);

// Rotation of Euler angles applied in `order` (a permutation of "XYZ"):
// for "ZXY", Rz(a[2]) * Rx(a[0]) * Ry(a[1]); angles indexed by axis, in radians.
Eigen::Quaterniond EulerRotation(const std::array<double, 3>& radians_by_axis,
                                 std::string_view order);

// Euler angles in degrees, indexed by axis (x, y, z), with
// q = Rz(z) * Rx(x) * Ry(y) — the "Zrotation Xrotation Yrotation" channels of
// BVH. x is in [-90, 90]; at gimbal lock (|x| = 90) the pair is put in z.
std::array<double, 3> EulerZxyDegrees(const Eigen::Quaterniond& q);

// The joint's local rotation for one frame: its rotation channels composed in
// channel order (and conjugated by its axis frame for ASF/AMC).
// `channels` are the joint's values in the frame (joint.channels.size() of them).
Eigen::Quaterniond LocalRotation(const Skeleton& skeleton, const Joint& joint,
                                 const float* channels);

// The inverse of LocalRotation: writes the joint's rotation channel values (in
// the skeleton's angle unit) whose LocalRotation is `local`, into the joint's
// slots of `out` (joint.channels.size() values; position channels are left as
// they are). Of the two Euler solutions and their 360-degree equivalents, each
// channel gets the one nearest to the same channel's value in `near`, so a
// sequence of frames stays continuous (no jumps of 360 degrees, no flips near
// gimbal lock). Returns false, leaving `out` untouched, when the joint's
// rotation channels are not three distinct axes: such a joint cannot take
// every orientation.
bool RotationChannelsFor(const Skeleton& skeleton, const Joint& joint, const Eigen::Quaterniond& local,
                         const float* near, float* out);

// The joint's local translation for one frame: its rest offset, with position
// channels (when present) replacing the corresponding offset coordinates — the
// BVH convention, also used for the root of ASF/AMC. Length units as in the file.
Eigen::Vector3d LocalTranslation(const Joint& joint, const float* channels);

// World transforms of every joint of one frame.
struct Pose {
  std::vector<Eigen::Quaterniond> rotation;  // world rotation of each joint
  std::vector<Eigen::Vector3d> position;     // world position of each joint
};

// Forward kinematics of one frame (frame.size() == skeleton.channel_count()).
void ForwardKinematics(const Skeleton& skeleton, std::span<const float> frame, Pose* out);

// The world position of a joint's end site (or, for a joint without one, its
// position) in `pose`.
Eigen::Vector3d EndSitePosition(const Skeleton& skeleton, const Pose& pose, int joint);

}  // namespace motiondb
