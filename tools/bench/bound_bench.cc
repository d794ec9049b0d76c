// bound_bench: how tight each lower bound of the exact stage's distance is,
// and how many alignments it would leave a top-k query, on a real database.
// Prints a plain table; not run by ctest.
//
//   build/tools/bench/bound_bench DB [--queries N] [--node NAME] [--top K]
//
// For each of N stored sequences (spread over the ids) as the example, every
// other indexed sequence is a candidate: its global terms g, its alignment A
// (exact), and each bound b of A. A candidate must be aligned when
// g + Sat(b) < d_k, the k-th best distance (what a best-first visit cannot
// rule out), so the count per bound is the alignments a perfect visit order
// still pays. Before any alignment bound, the first row counts the
// candidates under the global terms' key alone (GlobalKeyWidth: the bound
// stage reaches these and reads their pyramids). Bounds: none (b = 0), LB_Keogh, LB_Enhanced with --bands V
// at each end (dtw.h: exact minima over the first and last V bands of the
// alignment, LB_Keogh between), and AlignmentBound (what the exact stage
// uses: the larger of LB_Keogh and LB_Enhanced with its own bands).
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "engine/features/signature.h"
#include "engine/index/index_store.h"
#include "engine/query/hot_index.h"
#include "engine/query/motion_distance.h"
#include "engine/store/lmdb_env.h"
#include "motiondb/motion.h"

namespace mq = motiondb::query;
namespace mf = motiondb::features;
using motiondb::Node;
using motiondb::Status;

namespace {

void Check(const Status& s) {
  if (s.ok()) return;
  std::fprintf(stderr, "bound_bench: %s\n", s.ToString().c_str());
  std::exit(1);
}

mq::FrameView View(const mf::FrameMatrix& m) {
  return {m.data(), static_cast<size_t>(m.rows()), static_cast<size_t>(m.cols())};
}

// LB_Keogh alone, and LB_Enhanced with `bands` at each end, of A.
void Bounds(const mq::QueryView& q, std::span<const mq::FrameView> h, size_t bands, float* keogh,
            float* enhanced) {
  const float pairs = 2.0f * mf::kSignatureFrames;
  constexpr size_t n = mf::kSignatureFrames;
  *keogh = *enhanced = 0;
  for (size_t k = 0; k < h.size(); ++k) {
    std::array<float, n + 1> tail;
    const float lb = mq::LbKeogh(View(q.upper[k]), View(q.lower[k]), h[k], mq::kNoAlignment, tail.data());
    const size_t radius = mq::BandRadius(n, n, mq::kDefaultDtwBand);
    const float ends = mq::LbEnhancedEnds(h[k], View(q.aspects[k]), radius, bands);
    *keogh += lb / pairs;
    *enhanced += (ends + tail[bands] - tail[n - bands]) / pairs;
  }
}

struct Candidate {
  float key = 0, global = 0, alignment = 0, keogh = 0, enhanced = 0, stage = 0, projected = 0;
};

// An aspect's frames (a view) as a matrix.
mf::FrameMatrix Copy(const mq::FrameView& v) {
  mf::FrameMatrix m(v.frames, v.dims);
  for (size_t f = 0; f < v.frames; ++f)
    for (size_t d = 0; d < v.dims; ++d) m(f, d) = v.frame(f)[d] * v.scale;
  return m;
}

// The `axes` principal axes (rows) of the frames of every aspect `a` of the
// sampled rows: the eigenvectors of the frames' second moment.
Eigen::MatrixXf Axes(const std::vector<mf::SequenceSignature>& s, Node node, size_t aspect, int axes) {
  Eigen::MatrixXd moment;
  for (size_t r = 0; r < s.size(); r += std::max<size_t>(1, s.size() / 2000)) {
    const mq::AspectViews v = mq::ViewAspects(s[r].shape.data(), s[r].leaf_ms, node);
    const Eigen::MatrixXd m = Copy(v.view[aspect]).cast<double>();
    if (moment.size() == 0) moment = Eigen::MatrixXd::Zero(m.cols(), m.cols());
    moment += m.transpose() * m;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(moment);
  const int k = std::min<int>(axes, static_cast<int>(moment.cols()));
  return eig.eigenvectors().rightCols(k).transpose().cast<float>();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bound_bench DB [--queries N] [--node NAME] [--top K] [--bands V]\n");
    return 2;
  }
  const std::string path = argv[1];
  size_t queries = 20, top = 10, bands = 2;
  int axes = 8;
  Node node = Node::kBody;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--queries") queries = std::stoul(value);
    else if (flag == "--top") top = std::stoul(value);
    else if (flag == "--bands") bands = std::stoul(value);
    else if (flag == "--axes") axes = std::stoi(value);
    else if (flag == "--node") {
      const auto parsed = motiondb::ParseNode(value);
      if (!parsed) return std::fprintf(stderr, "unknown node %s\n", value.c_str()), 2;
      node = *parsed;
    } else return std::fprintf(stderr, "unknown flag %s\n", flag.c_str()), 2;
  }
  std::unique_ptr<motiondb::store::Env> env;
  motiondb::store::EnvOptions options;
  options.read_only = true;
  Check(motiondb::store::Env::Open(path, options, &env));
  std::unique_ptr<motiondb::store::ReadTxn> txn;
  Check(env->BeginRead(&txn));
  std::shared_ptr<const mq::HotIndex> hot;
  Check(mq::HotIndex::Load(*txn, 0, &hot));
  const size_t n = hot->size();
  std::vector<mf::SequenceSignature> signatures(n);
  for (size_t r = 0; r < n; ++r) Check(motiondb::index::LoadSignature(*txn, hot->row(r).sequence_id, &signatures[r]));
  const std::span<const float> table = hot->GlobalTable(node);
  const size_t width = static_cast<size_t>(mq::GlobalTermsWidth(node));
  const int key_width = mq::GlobalKeyWidth(node);

  std::vector<Eigen::MatrixXf> basis;
  for (size_t a = 0; a < static_cast<size_t>(mf::AspectCount(node)); ++a) basis.push_back(Axes(signatures, node, a, axes));
  // DTW of the aspects projected on the axes: a lower bound of A.
  const size_t radius = mq::BandRadius(mf::kSignatureFrames, mf::kSignatureFrames, mq::kDefaultDtwBand);
  auto projected = [&](const std::vector<mf::FrameMatrix>& q, std::span<const mq::FrameView> h) {
    float sum = 0;
    for (size_t a = 0; a < h.size(); ++a) {
      const mf::FrameMatrix pq = q[a] * basis[a].transpose(), ph = Copy(h[a]) * basis[a].transpose();
      sum += mq::DtwDistance(View(ph), View(pq), radius);
    }
    return sum / (2.0f * mf::kSignatureFrames);
  };
  double keogh_share = 0, enhanced_share = 0, projected_share = 0;
  size_t under_key = 0, near = 0, need_none = 0, need_keogh = 0, need_enhanced = 0, need_stage = 0, need_projected = 0,
         need_both = 0;
  for (size_t qi = 0; qi < queries; ++qi) {
    const size_t qr = (qi * n) / queries;
    const mq::QueryView q = mq::PrepareQuery(signatures[qr], node);
    std::vector<Candidate> c;
    c.reserve(n);
    for (size_t r = 0; r < n; ++r) {
      if (r == qr) continue;
      const mq::AspectViews views = mq::ViewAspects(signatures[r].shape.data(), signatures[r].leaf_ms, node);
      Candidate x;
      x.key = mq::GlobalTermsDistance(q.terms.data(), table.data() + r * width, key_width);
      x.global = mq::GlobalTermsDistance(q.terms.data(), table.data() + r * width, static_cast<int>(width));
      x.alignment = mq::AlignmentCost(q, views.span());
      Bounds(q, views.span(), bands, &x.keogh, &x.enhanced);
      x.stage = mq::AlignmentBound(q, views.span());
      x.projected = projected(q.aspects, views.span());
      c.push_back(x);
    }
    std::vector<float> d;
    for (const Candidate& x : c) d.push_back(x.global + mq::SaturatedAlignment(x.alignment));
    std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(top - 1), d.end());
    const float dk = d[top - 1];
    for (const Candidate& x : c) {
      under_key += x.key < dk;
      need_none += x.global < dk;
      need_keogh += x.global + mq::SaturatedAlignment(x.keogh) < dk;
      need_enhanced += x.global + mq::SaturatedAlignment(x.enhanced) < dk;
      need_stage += x.global + mq::SaturatedAlignment(x.stage) < dk;
      need_projected += x.global + mq::SaturatedAlignment(x.projected) < dk;
      need_both += x.global + mq::SaturatedAlignment(std::max(x.projected, x.stage)) < dk;
      if (x.stage > x.alignment) std::fprintf(stderr, "AlignmentBound above the alignment!\n");
      if (x.projected > x.alignment * 1.0001f + 1e-6f) std::fprintf(stderr, "projected DTW above the alignment!\n");
      if (x.global + mq::SaturatedAlignment(x.alignment) < 2 * dk && x.alignment > 0) {
        ++near;
        keogh_share += x.keogh / x.alignment;
        enhanced_share += x.enhanced / x.alignment;
        projected_share += x.projected / x.alignment;
      }
    }
  }
  const double q = static_cast<double>(queries);
  std::printf("%s, node %s: %zu candidates, %zu queries, top %zu\n", path.c_str(),
              std::string(motiondb::NodeName(node)).c_str(), n - 1, queries, top);
  std::printf("under the global terms' key: %.1f per query\n", under_key / q);
  std::printf("bound         share of A (candidates within 2 d_k)   alignments left per query\n");
  std::printf("none          %8.3f                                %10.1f\n", 0.0, need_none / q);
  std::printf("LB_Keogh      %8.3f                                %10.1f\n", keogh_share / near, need_keogh / q);
  std::printf("LB_Enhanced%zu  %8.3f                                %10.1f\n", bands, enhanced_share / near,
              need_enhanced / q);
  std::printf("AlignmentBound                                       %10.1f\n", need_stage / q);
  std::printf("DTW on %d axes %8.3f                                %10.1f\n", axes, projected_share / near, need_projected / q);
  std::printf("the larger of both                                   %10.1f\n", need_both / q);
  return 0;
}
