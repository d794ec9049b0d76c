// The stick figure: a fixed camera that frames a whole take, its ground and
// root trajectory, and one pose drawn bone by bone in the colours of the body's
// ten leaves.
//
// The camera is orthographic. Its up is the capture's up axis (the world axis
// nearest the feet-to-head direction, so Y-up and Z-up captures both stand),
// and it looks at the actor from the front, 35 degrees to the side and 20
// degrees above; a take that travels more than half a body height is seen
// from across its direction of travel instead, so a walk crosses the picture
// rather than coming at the viewer.
#pragma once

#include <array>
#include <cstdint>

#include "motiondb/motion.h"
#include "motiondb/positions.h"
#include "tools/view/canvas.h"

namespace motiondb::view {

// A leaf's colour (kBody and inner nodes: the neutral grey of unmapped joints).
// Left limbs are blues and greens, right limbs reds and oranges, the upper
// part of a limb darker than the lower.
Color NodeColor(Node leaf);

using Vec3 = std::array<double, 3>;

class Stage {
 public:
  // The camera and ground for `take` (all of its frames).
  static Stage Frame(const JointPositions& take);

  // Width / height of the framed view (the take, its ground and trajectory).
  double aspect() const { return (umax_ - umin_) / (vmax_ - vmin_); }
  // Maps the framed view into the box (x, y, w, h), centred, keeping its aspect.
  void Fit(double x, double y, double w, double h);
  // Pixels per world unit after Fit.
  double scale() const { return scale_; }
  double body_height() const { return body_height_; }

  Point Project(const Vec3& p) const;
  Point Project(const std::array<float, 3>& p) const { return Project(Vec3{p[0], p[1], p[2]}); }
  // Distance along the view direction (larger is farther).
  double Depth(const Vec3& p) const;
  // p dropped onto the ground plane.
  Vec3 OnGround(const std::array<float, 3>& p) const;

  // The ground grid and the root's trajectory over the whole take.
  void DrawGround(Canvas& canvas, const JointPositions& take) const;
  // The root's place on the ground at `frame`.
  void DrawRoot(Canvas& canvas, const JointPositions& take, uint32_t frame) const;
  // The pose at `frame`: bones far to near, the leaves under `highlight` in
  // full colour and thicker, the others paler (all full when kBody).
  void DrawPose(Canvas& canvas, const JointPositions& take, uint32_t frame, Node highlight) const;

 private:
  Vec3 up_{0, 1, 0}, right_{1, 0, 0}, screen_up_{0, 1, 0}, view_{0, 0, -1};
  int up_axis_ = 1;
  double ground_ = 0, body_height_ = 1;
  std::array<double, 2> ground_min_{}, ground_max_{};  // the ground's extent on the two other axes
  double umin_ = 0, umax_ = 1, vmin_ = 0, vmax_ = 1;   // framed view, world units
  double scale_ = 1, ox_ = 0, oy_ = 0;                 // after Fit
};

}  // namespace motiondb::view
