// One sequence through the index pipeline up to the pattern stage: body map ->
// features -> per-node ISOMAP segmentation -> one descriptor per segment.
//
// The same function serves stored captures (at ingest and index build) and
// queries, so both are segmented and described identically.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "engine/body/body_map.h"
#include "engine/features/features.h"
#include "engine/index/params.h"
#include "engine/segment/timings.h"
#include "motiondb/motion.h"
#include "motiondb/status.h"

namespace motiondb::index {

struct NodeSegments {
  std::vector<uint32_t> cuts;      // analysis frames: 0 = cuts[0] < ... < cuts.back() = frames
  Eigen::MatrixXf descriptors;     // one row per segment (pattern/descriptor.h)
  // Source frame range [begin, end) of each segment.
  std::vector<uint32_t> begins, ends;
  size_t size() const { return begins.size(); }
};

struct SequenceAnalysis {
  features::SequenceFeatures features;
  std::array<NodeSegments, kNodeCount> nodes;
  std::array<bool, kNodeCount> analysed{};  // which nodes were computed
};

// The length of `node`'s segment descriptors (pattern::DescriptorDim of its
// features' width): what every pattern of the node has, even before the
// node has any.
int NodeDescriptorDim(Node node);

// CPU seconds per step of AnalyzeMotion (segment/timings.h), summed over
// calls and over the threads that ran them.
struct AnalysisTimings {
  double features = 0;
  segment::SegmentTimings segment;
  double descriptors = 0;

  AnalysisTimings& operator+=(const AnalysisTimings& o) {
    features += o.features;
    segment += o.segment;
    descriptors += o.descriptors;
    return *this;
  }
};

// Which nodes to analyse (index = Node value).
using NodeMask = std::array<bool, kNodeCount>;
NodeMask AllNodes();

// Features of `motion` (mapped by `map`) and, for every node in `mask`, its
// segments and descriptors. A sequence too short to segment gets one segment;
// one of 0 frames gets none. Adds its CPU time per step to *timings when given.
// The nodes are segmented on `threads` threads (1 or 2): 1 on the calling
// thread alone, for callers that already analyse captures on every core.
// The result is the same either way.
Status AnalyzeMotion(const Motion& motion, const body::BodyMap& map, const IndexParams& params,
                     const NodeMask& mask, SequenceAnalysis* out, AnalysisTimings* timings = nullptr,
                     size_t threads = 2);

// Descriptors and source ranges of `node` from cuts already known (an index
// rebuild re-uses stored cuts and skips ISOMAP).
Status DescribeSegments(const features::SequenceFeatures& features, Node node,
                        std::vector<uint32_t> cuts, NodeSegments* out);

}  // namespace motiondb::index
