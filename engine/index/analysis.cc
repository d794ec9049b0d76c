#include "engine/index/analysis.h"


#include "engine/core/parallel.h"
#include "engine/pattern/descriptor.h"
#include "engine/segment/segment.h"

namespace motiondb::index {

int NodeDescriptorDim(Node node) { return pattern::DescriptorDim(features::NodeDim(node)); }

NodeMask AllNodes() {
  NodeMask m;
  m.fill(true);
  return m;
}

namespace {

// DescribeSegments with the node's frames already assembled.
Status DescribeNodeSegments(const features::SequenceFeatures& features, const Eigen::MatrixXf& frames,
                            std::vector<uint32_t> cuts, NodeSegments* out) {
  NodeSegments segs;
  const size_t count = cuts.size() < 2 ? 0 : cuts.size() - 1;
  segs.descriptors.resize(static_cast<Eigen::Index>(count), pattern::DescriptorDim(static_cast<int>(frames.cols())));
  for (size_t i = 0; i < count; ++i) {
    Eigen::VectorXf d;
    MOTIONDB_RETURN_IF_ERROR(pattern::SegmentDescriptor(frames, cuts[i], cuts[i + 1], &d));
    segs.descriptors.row(static_cast<Eigen::Index>(i)) = d.transpose();
    segs.begins.push_back(features.SourceFrame(cuts[i]));
    // The end is exclusive: the source frame of the next segment's start, or the
    // capture's end for the last one.
    segs.ends.push_back(i + 1 == count ? features.source_frames : features.SourceFrame(cuts[i + 1]));
  }
  segs.cuts = std::move(cuts);
  *out = std::move(segs);
  return Status::OK();
}

}  // namespace

Status DescribeSegments(const features::SequenceFeatures& features, Node node, std::vector<uint32_t> cuts,
                        NodeSegments* out) {
  return DescribeNodeSegments(features, features.Node(node), std::move(cuts), out);
}

Status AnalyzeMotion(const Motion& motion, const body::BodyMap& map, const IndexParams& params,
                     const NodeMask& mask, SequenceAnalysis* out, AnalysisTimings* timings,
                     size_t threads) {
  SequenceAnalysis a;
  segment::StageClock clock(timings != nullptr);
  AnalysisTimings spent[2];
  MOTIONDB_RETURN_IF_ERROR(features::ComputeFeatures(motion, map, &a.features));
  clock.Lap(&spent[0].features);
  // Nodes are independent: segment them on two threads (the machines motiondb
  // targets have at least two cores; ISOMAP dominates ingest time), or on
  // this one alone, in node order, when the caller keeps the cores busy.
  Status status[kNodeCount];
  const int stride = threads >= 2 ? 2 : 1;
  auto work = [&](int parity) {
    AnalysisTimings& t = spent[parity];
    for (int n = parity; n < kNodeCount; n += stride) {
      if (!mask[n]) continue;
      const Node node = static_cast<Node>(n);
      segment::StageClock node_clock(timings != nullptr);
      const Eigen::MatrixXf frames = a.features.Node(node);
      node_clock.Lap(&t.features);
      std::vector<uint32_t> cuts;
      if (a.features.frames > 0) {
        status[n] = segment::SegmentSequence(frames, params.segment, &cuts, timings ? &t.segment : nullptr);
        if (!status[n].ok()) continue;
      }
      node_clock = segment::StageClock(timings != nullptr);
      status[n] = DescribeNodeSegments(a.features, frames, std::move(cuts), &a.nodes[n]);
      node_clock.Lap(&t.descriptors);
      a.analysed[n] = status[n].ok();
    }
  };
  if (stride == 1) {
    work(0);
  } else {
    RunOnThreads(2, work);
  }
  for (const Status& s : status) MOTIONDB_RETURN_IF_ERROR(s);
  if (timings) *timings += spent[0], *timings += spent[1];
  *out = std::move(a);
  return Status::OK();
}

}  // namespace motiondb::index
