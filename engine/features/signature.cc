#include "engine/features/signature.h"

#include <algorithm>
#include <cmath>
#include <span>

#include "engine/core/halves.h"

namespace motiondb::features {

namespace {

// The RMS (per frame) of a node's movement is divided out with this floor
// added: features are unit directions, so 0.1 is a swing of ~6 degrees around
// the mean pose; below it a stretch is essentially still and its jitter must
// not be blown up to the scale of a real movement. Floors of 0.03-0.3 retrieve
// alike (docs/experiments.md, "Normalised aspects").
constexpr float kStillnessFloor = 0.1f;

// `x` (n frames) at `frames` frames: the mean of each of `frames` equal parts
// of its time span when n >= frames (frame i covers [i, i + 1)), else linear
// interpolation at the parts' centres.
void Resample(const FrameMatrix& x, int frames, FrameMatrix* resampled) {
  const Eigen::Index n = x.rows();
  FrameMatrix& out = *resampled;
  out.setZero(frames, x.cols());
  if (n >= frames) {
    const double step = static_cast<double>(n) / frames;
    for (int k = 0; k < frames; ++k) {
      const double lo = k * step, hi = (k + 1) * step;
      for (Eigen::Index i = static_cast<Eigen::Index>(lo); i < n && i < hi; ++i) {
        const double w = std::min<double>(hi, i + 1) - std::max<double>(lo, i);
        if (w > 0) out.row(k) += static_cast<float>(w) * x.row(i);
      }
      out.row(k) /= static_cast<float>(step);
    }
    return;
  }
  for (int k = 0; k < frames; ++k) {
    const double t = std::clamp((k + 0.5) * n / frames - 0.5, 0.0, static_cast<double>(n - 1));
    const Eigen::Index i = static_cast<Eigen::Index>(t);
    const Eigen::Index j = std::min<Eigen::Index>(i + 1, n - 1);
    const float f = static_cast<float>(t - static_cast<double>(i));
    out.row(k) = (1 - f) * x.row(i) + f * x.row(j);
  }
}

}  // namespace

int LeafColumn(Node leaf) {
  static constexpr auto kColumns = [] {
    std::array<int, kLeafCount> col{};
    for (int l = 1; l < kLeafCount; ++l) col[static_cast<size_t>(l)] = col[static_cast<size_t>(l - 1)] + kLeafDims[static_cast<size_t>(l - 1)];
    return col;
  }();
  return kColumns[static_cast<size_t>(static_cast<int>(leaf) - kFirstLeaf)];
}

namespace {

// [begin, end) clamped as SignatureOf says.
void ClampStretch(const SequenceFeatures& coarse, uint32_t* begin, uint32_t* end) {
  *end = std::clamp<uint32_t>(*end, 1, coarse.frames);
  *begin = std::min(*begin, *end - 1);
}

// Each leaf's frames [begin, begin + n) less their mean, and their mean
// squared deviation (a signature's leaf_ms) into *leaf_ms; with
// `keep_centred`, the centred leaves side by side in scratch->centred (a
// copy that cost the 255 containment queries 1.3 G instructions where only
// the leaf_ms were wanted).
void CentredLeaves(const SequenceFeatures& coarse, uint32_t begin, Eigen::Index n, SignatureScratch* scratch,
                   std::array<float, kLeafCount>* leaf_ms, bool keep_centred) {
  FrameMatrix& centred = scratch->centred;
  if (keep_centred) centred.resize(n, kSignatureDims);
  for (size_t l = 0; l < kLeafCount; ++l) {
    const Node leaf = static_cast<Node>(kFirstLeaf + static_cast<int>(l));
    Eigen::MatrixXf& stretch = scratch->stretch[l];
    Eigen::MatrixXf& moved = scratch->moved[l];
    stretch = coarse.Leaf(leaf).middleRows(begin, n);
    scratch->mean[l] = stretch.colwise().mean();
    moved = stretch.rowwise() - scratch->mean[l];
    (*leaf_ms)[l] = moved.squaredNorm() / static_cast<float>(n);
    if (keep_centred) centred.middleCols(LeafColumn(leaf), moved.cols()) = moved;
  }
}

// The shape of the leaves CentredLeaves left in *scratch.
void ShapeOfCentred(SignatureScratch* scratch, FrameMatrix* shape) {
  Resample(scratch->centred, kSignatureFrames, shape);
  RoundToHalves(shape->data(), static_cast<size_t>(shape->size()));
}

}  // namespace

SequenceSignature SignatureOf(const SequenceFeatures& coarse, uint32_t begin, uint32_t end) {
  ClampStretch(coarse, &begin, &end);
  SignatureScratch scratch;
  SequenceSignature s;
  s.frames = end - begin;
  CentredLeaves(coarse, begin, s.frames, &scratch, &s.leaf_ms, /*keep_centred=*/true);
  ShapeOfCentred(&scratch, &s.shape);
  s.travel = TravelOf(coarse, begin, end);
  return s;
}

SignatureSummary ShapelessSummaryOf(const SequenceFeatures& coarse, uint32_t begin, uint32_t end,
                                    SignatureScratch* scratch) {
  ClampStretch(coarse, &begin, &end);
  SignatureSummary s;
  s.frames = end - begin;
  CentredLeaves(coarse, begin, s.frames, scratch, &s.leaf_ms, /*keep_centred=*/false);
  s.travel = TravelOf(coarse, begin, end);
  return s;
}

void ShapeOf(const SequenceFeatures& coarse, uint32_t begin, uint32_t end, SignatureScratch* scratch,
             FrameMatrix* shape) {
  ClampStretch(coarse, &begin, &end);
  std::array<float, kLeafCount> leaf_ms;
  CentredLeaves(coarse, begin, end - begin, scratch, &leaf_ms, /*keep_centred=*/true);
  ShapeOfCentred(scratch, shape);
}

namespace {

float LeafMs(const std::array<float, kLeafCount>& ms, Node leaf) {
  return ms[static_cast<size_t>(static_cast<int>(leaf) - kFirstLeaf)];
}

// The factor that normalises the leaves `part` taken together (see AspectsOf).
float AspectScale(const std::array<float, kLeafCount>& leaf_ms, std::span<const Node> part) {
  float ms = 0;
  for (Node l : part) ms += LeafMs(leaf_ms, l);
  const float k = static_cast<float>(part.size());
  return 1.0f / ((std::sqrt(ms / k) + kStillnessFloor) * std::sqrt(k));
}

constexpr Node kTorsoAlone[] = {Node::kTorso};

// NodeGlobals::uneven_turn. The turn column of a part's shape mean is its
// turn rate less the stretch's mean rate (shapes are centred), so times the
// part's steps it is how far the part turns beyond its even share.
float UnevenTurn(const SignatureSummary& s) {
  const float steps = static_cast<float>(std::max<uint32_t>(s.frames, 1)) /
                      static_cast<float>(kCoarseFps * kStepSeconds * kPyramidParts);
  const int column = LeafColumn(Node::kTorso) + kTorsoTurnCol;
  float sum = 0;
  for (int p = 0; p < kPyramidParts; ++p) {
    const float beyond = s.leaf_pyramid[static_cast<size_t>(p * kSignatureDims + column)] / TermWeight(Node::kTorso) * steps;
    sum += beyond * beyond;
  }
  const float uneven = kTurnSaturation * std::tanh(std::sqrt(sum) / kTurnSaturation) * s.travel.moving;
  return std::isfinite(uneven) ? uneven : 0.0f;
}

}  // namespace

int AspectCount(Node node) { return node == Node::kBody ? 2 : 1; }

std::span<const Node> AspectLeaves(Node node, int aspect) {
  return aspect == 0 ? NodeLeaves(node) : std::span<const Node>(kTorsoAlone);
}

void PartMeans(const FrameMatrix& m, float* out) {
  const Eigen::Index part = m.rows() / kPyramidParts;
  for (int p = 0; p < kPyramidParts; ++p) {
    const Eigen::RowVectorXf mean = m.middleRows(p * part, part).colwise().mean();
    std::copy(mean.data(), mean.data() + m.cols(), out + p * m.cols());
  }
}

SignatureSummary SummaryOf(const SequenceSignature& s) {
  SignatureSummary out;
  PartMeans(s.shape, out.leaf_pyramid.data());
  out.leaf_ms = s.leaf_ms;
  out.travel = s.travel;
  out.frames = s.frames;
  return out;
}

float LogSeconds(uint32_t frames) {
  return std::log(static_cast<float>(std::max<uint32_t>(frames, 1)) / static_cast<float>(kCoarseFps));
}

NodeGlobals GlobalsOf(const SignatureSummary& s, Node node) {
  NodeGlobals g;
  GlobalsOf(s, node, &g);
  return g;
}

void GlobalsOf(const SignatureSummary& s, Node node, NodeGlobals* out) {
  NodeGlobals& g = *out;
  g.shares.clear();
  g.pyramid.clear();
  const auto leaves = NodeLeaves(node);
  float total = 0;
  for (Node l : leaves) total += LeafMs(s.leaf_ms, l);
  const bool moves = total > 0 && std::isfinite(total);
  for (Node l : leaves) g.shares.push_back(moves ? std::sqrt(LeafMs(s.leaf_ms, l) / total) : 0.0f);
  // The first aspect's columns (its leaves' run of the shape), part after part.
  const AspectSlice slice = AspectSliceOf(s.leaf_ms, node, 0);
  const float scale = slice.scale / std::sqrt(static_cast<float>(kPyramidParts));
  g.pyramid.resize(static_cast<size_t>(kPyramidParts * slice.width));
  for (int p = 0; p < kPyramidParts; ++p) {
    const float* from = s.leaf_pyramid.data() + p * kSignatureDims + slice.column;
    float* to = g.pyramid.data() + p * slice.width;
    for (int c = 0; c < slice.width; ++c) to[c] = from[c] * scale;
  }
  g.log_seconds = LogSeconds(s.frames);
  g.log_amplitude = std::log(std::sqrt(total / static_cast<float>(leaves.size())) + kStillnessFloor);
  g.travels = node == Node::kBody;
  g.travel = s.travel;
  g.uneven_turn = g.travels ? UnevenTurn(s) : 0.0f;
}

std::vector<FrameMatrix> AspectsOf(const SequenceSignature& s, Node node) {
  std::vector<FrameMatrix> out;
  AspectsOf(s.shape.data(), s.leaf_ms, node, &out);
  return out;
}

void AspectsOf(const float* shape, const std::array<float, kLeafCount>& leaf_ms, Node node,
               std::vector<FrameMatrix>* out) {
  out->resize(static_cast<size_t>(AspectCount(node)));
  for (int a = 0; a < AspectCount(node); ++a) {
    const AspectSlice slice = AspectSliceOf(leaf_ms, node, a);
    FrameMatrix& m = (*out)[static_cast<size_t>(a)];
    m.resize(kSignatureFrames, slice.width);
    for (int f = 0; f < kSignatureFrames; ++f) {
      const float* in = shape + f * kSignatureDims + slice.column;
      float* row = m.data() + f * slice.width;
      for (int c = 0; c < slice.width; ++c) row[c] = in[c] * slice.scale;
    }
  }
}

AspectSlice AspectSliceOf(const std::array<float, kLeafCount>& leaf_ms, Node node, int aspect) {
  const std::span<const Node> leaves = AspectLeaves(node, aspect);
  AspectSlice slice;
  slice.column = LeafColumn(leaves.front());
  for (Node l : leaves) slice.width += LeafDim(l);
  slice.scale = AspectScale(leaf_ms, leaves);
  return slice;
}

NodeView ViewOf(const SequenceSignature& s, Node node) {
  return {GlobalsOf(SummaryOf(s), node), AspectsOf(s, node)};
}

}  // namespace motiondb::features
