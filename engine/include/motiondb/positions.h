// What pictures of motion are drawn from: world-space positions of a capture's
// joints, each labelled with the body node it belongs to, and the ISOMAP curve
// of one node of a stored sequence with its cuts.
//
//   motiondb::JointPositions p;
//   Status s = db->Positions(id, 0, UINT32_MAX, &p);     // a stored sequence
//   s = motiondb::ComputePositions(motion, &p);           // a Motion (a file)
//   p.at(f, j)  -> {x, y, z} of point j in frame f
//
// Points are the skeleton's joints followed by one point per end site (the tip
// of a leaf bone: the top of the head, a toe), so drawing a line from every
// point to its parent draws every bone. Coordinates are the capture's own
// (file units, its own up axis): a drawing finds the up axis from the body.
//
// Thread safety: plain values.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "motiondb/motion.h"
#include "motiondb/status.h"

namespace motiondb {

struct JointPositions {
  std::vector<std::string> names;  // joint names; an end site is "<joint>.end"
  std::vector<int32_t> parents;    // index of the parent point, -1 for the root
  // The leaf node (Node::kHead .. kRightFoot) each point belongs to on the
  // body map, or Node::kBody for points outside the mapped body (a reference
  // joint above the hips). A bone is drawn in its parent point's leaf.
  std::vector<Node> nodes;
  uint32_t first_frame = 0;   // source frame of frame 0 (a range of a stored sequence)
  uint32_t frame_count = 0;
  double frame_time = 1.0 / 30.0;
  std::vector<float> xyz;     // frame_count * points * 3, frame-major

  size_t points() const { return parents.size(); }
  std::array<float, 3> at(size_t frame, size_t point) const {
    const float* p = xyz.data() + (frame * points() + point) * 3;
    return {p[0], p[1], p[2]};
  }
};

// Forward kinematics of every frame of `motion`, its joints labelled by the
// body map the built-in rules give, from its names and its own standing poses
// as ingest maps it (points stay Node::kBody when the motion does not map).
// InvalidArgument for an inconsistent Motion.
Status ComputePositions(const Motion& motion, JointPositions* out);

// The ISOMAP curve that cut one node of a stored sequence (docs/design.md#segmentation),
// recomputed from the stored frames with the index's own parameters, and the
// sequence's stored pattern list for that node (Database::NodeCurve).
struct NodeCurve {
  Node node = Node::kBody;
  double fps = 30;               // the analysis rate of the curve's points
  // Per analysis frame: its first (up to) 3 embedding coordinates, and the
  // source frame it stands for.
  std::vector<std::array<float, 3>> points;
  std::vector<uint32_t> source_frames;
  int dims = 0;                  // coordinates filled in (fewer for a short sequence)
  // The stored segments, in source frames, with their pattern ids; `cuts` are
  // the segments' first analysis frames (cuts[0] = 0).
  std::vector<uint32_t> cuts;
  std::vector<uint32_t> begins, ends, patterns;
};

}  // namespace motiondb
