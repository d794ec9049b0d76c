// The Eigen/Spectra-heavy part of the segmenter lives in this one translation
// unit (Spectra alone costs ~25 s of compile time).
#include "engine/segment/isomap.h"

#include <Eigen/Dense>
#include <Spectra/SymEigsSolver.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "engine/segment/neighbor_graph.h"
#include "engine/segment/scratch.h"
#include "engine/segment/simd.h"

namespace motiondb::segment {

namespace {

// Scratch arrays of this file (scratch.h), one per use.
struct FrameColumns;
struct SquaredGeodesics;
struct GramMatrix;

// Up to this size a dense eigendecomposition (O(n^3), exact, no convergence
// question) is cheaper than setting up Lanczos iterations: measured on
// synthetic Gram matrices, the two cost the same at ~30 frames and the dense
// solver 1.5x as much at 40, 3.7x at 64 (docs/experiments.md, "ISOMAP's CPU
// per node"); with every second frame embedded many nodes have 33-64.
constexpr Eigen::Index kDenseEigenLimit = 32;
// Eigenvalues below this fraction of the largest are rounding noise of a
// rank-deficient Gram matrix (double precision has ~1e-16 relative error, and
// the matrix products here amplify it by at most ~1e4): their axes are zero.
constexpr double kRelativeEigenFloor = 1e-12;
// Lanczos stops when every wanted eigenpair's residual is below this
// fraction of its eigenvalue: the embedded curve is then right to ~1e-6 of
// its largest axis, far below what the cut rule resolves after smoothing it
// (saliences against 0.5, novelty ratios against 3). 1e-6 instead of 1e-10
// saves 19 % of the matrix products and gave the same cuts on every node of
// dataset-2 and its 2,730 variants (docs/experiments.md, "ISOMAP's CPU per
// node").
constexpr double kLanczosTolerance = 1e-6;

Status CheckArguments(const Eigen::MatrixXf& frames, int neighbors, int dims, int landmarks) {
  if (neighbors < 1) return Status::InvalidArgument("isomap: neighbors must be >= 1");
  if (dims < 1) return Status::InvalidArgument("isomap: dims must be >= 1");
  if (landmarks < 1) return Status::InvalidArgument("isomap: landmarks must be >= 1");
  for (Eigen::Index f = 0; f < frames.rows(); ++f) {
    for (Eigen::Index c = 0; c < frames.cols(); ++c) {
      if (!std::isfinite(frames(f, c))) {
        return Status::InvalidArgument("isomap: frame " + std::to_string(f) + ", value " +
                                       std::to_string(c) + " is not finite");
      }
    }
  }
  return Status::OK();
}

// -1/2 H S H for a symmetric matrix of squared distances S (H = I - 11^T/n):
// the Gram matrix of the centred configuration (classical MDS).
// One pass, each element computed as -0.5 * (((s - r_i) - r_j) + m), the
// order the four whole-matrix steps of the textbook form take. Returns false
// when every element is 0 (nothing moves).
MOTIONDB_AVX512_CLONE
bool CentreColumns(const double* __restrict in, Eigen::Index in_stride, const double* __restrict row_mean,
                   Eigen::Index n, double total_mean, double* __restrict out) {
  int nonzero = 0;  // an integer OR, which the vector loop can reduce
  for (Eigen::Index j = 0; j < n; ++j, in += in_stride, out += n) {
    const double r_j = row_mean[j];
    for (Eigen::Index i = 0; i < n; ++i) {
      out[i] = -0.5 * (((in[i] - row_mean[i]) - r_j) + total_mean);
      nonzero |= out[i] != 0.0;
    }
  }
  return nonzero != 0;
}

bool DoubleCentre(const Eigen::Ref<const Eigen::MatrixXd>& squared, Eigen::Map<Eigen::MatrixXd>* gram) {
  const Eigen::VectorXd row_mean = squared.rowwise().mean();
  const double total_mean = row_mean.mean();
  return CentreColumns(squared.data(), squared.outerStride(), row_mean.data(), squared.rows(), total_mean,
                       gram->data());
}

void DenseTopEigenpairs(const Eigen::Ref<const Eigen::MatrixXd>& sym, int count, Eigen::VectorXd* values,
                        Eigen::MatrixXd* vectors) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(sym);
  // Eigen sorts ascending: the largest are the last columns, reversed.
  *values = solver.eigenvalues().tail(count).reverse();
  *vectors = solver.eigenvectors().rightCols(count).rowwise().reverse();
}

// y = a x for a symmetric n x n matrix stored whole, column-major: y is the
// sum of a's columns weighted by x, so every element of y adds its own terms
// in column order and the vector loop (simd.h) gives the bits of the scalar
// one. It reads the matrix once, contiguously, where Eigen's symmetric
// product, reading one triangle, ran at a third of the speed on the Gram
// matrices of MDS (callgrind, 3.2 against 1.1 instructions per element).
MOTIONDB_AVX512_CLONE
void SymmetricProduct(const double* a, Eigen::Index n, const double* x, double* y) {
  for (Eigen::Index i = 0; i < n; ++i) y[i] = 0.0;
  Eigen::Index j = 0;
  // Four columns per pass over y (one load and store of y for four terms),
  // each added in column order as the one-column loop below adds them.
  for (; j + 4 <= n; j += 4) {
    const double* __restrict c0 = a + j * n;
    const double* __restrict c1 = c0 + n;
    const double* __restrict c2 = c1 + n;
    const double* __restrict c3 = c2 + n;
    const double w0 = x[j], w1 = x[j + 1], w2 = x[j + 2], w3 = x[j + 3];
    double* __restrict out = y;
    for (Eigen::Index i = 0; i < n; ++i) out[i] = (((out[i] + c0[i] * w0) + c1[i] * w1) + c2[i] * w2) + c3[i] * w3;
  }
  for (; j < n; ++j) {
    const double* __restrict column = a + j * n;
    const double weight = x[j];
    double* __restrict out = y;
    for (Eigen::Index i = 0; i < n; ++i) out[i] += column[i] * weight;
  }
}

// The Lanczos solver's view of a symmetric matrix (Spectra's operator concept).
class SymmetricOp {
 public:
  using Scalar = double;
  explicit SymmetricOp(const Eigen::Ref<const Eigen::MatrixXd>& a) : a_(a.data()), n_(a.rows()) {}
  Eigen::Index rows() const { return n_; }
  Eigen::Index cols() const { return n_; }
  void perform_op(const double* x, double* y) const { SymmetricProduct(a_, n_, x, y); }

 private:
  const double* a_;
  Eigen::Index n_;
};

// The `count` algebraically largest eigenpairs of a symmetric matrix, values in
// decreasing order. REQUIRES: count <= rows.
void TopEigenpairs(const Eigen::Ref<const Eigen::MatrixXd>& sym, int count, Eigen::VectorXd* values,
                   Eigen::MatrixXd* vectors) {
  const Eigen::Index n = sym.rows();
  // Spectra needs count < ncv <= n; 2*count+1 Lanczos vectors (at least 20) is
  // its documented rule of thumb for fast convergence.
  if (n <= kDenseEigenLimit || count + 1 >= n) {
    DenseTopEigenpairs(sym, count, values, vectors);
    return;
  }
  SymmetricOp op(sym);
  const Eigen::Index ncv = std::min<Eigen::Index>(n, std::max(2 * count + 1, 20));
  Spectra::SymEigsSolver<SymmetricOp> solver(op, count, ncv);
  solver.init();
  solver.compute(Spectra::SortRule::LargestAlge, /*maxit=*/1000, kLanczosTolerance);
  if (solver.info() != Spectra::CompInfo::Successful) {
    DenseTopEigenpairs(sym, count, values, vectors);  // rare: clustered spectra
    return;
  }
  *values = solver.eigenvalues();
  *vectors = solver.eigenvectors();
}

// Each column's sign is fixed so that its entry of largest magnitude (the first
// such entry on ties) is positive: eigenvectors have no sign of their own.
void CanonicalizeSigns(Eigen::MatrixXd* coords) {
  for (Eigen::Index c = 0; c < coords->cols(); ++c) {
    Eigen::Index at = 0;
    coords->col(c).cwiseAbs().maxCoeff(&at);
    if ((*coords)(at, c) < 0) coords->col(c) *= -1.0;
  }
}

// Classical MDS of a symmetric squared-distance matrix: n x dims coordinates.
Eigen::MatrixXd ClassicalMds(const Eigen::Ref<const Eigen::MatrixXd>& squared, int dims) {
  const Eigen::Index n = squared.rows();
  Eigen::MatrixXd coords = Eigen::MatrixXd::Zero(n, dims);
  ScratchLease<GramMatrix> gram_lease(static_cast<size_t>(n * n));
  Eigen::Map<Eigen::MatrixXd> gram(gram_lease.data(), n, n);
  const bool moves = DoubleCentre(squared, &gram);
  if (n < 2 || !moves) return coords;
  const int count = static_cast<int>(std::min<Eigen::Index>(dims, n));
  Eigen::VectorXd values;
  Eigen::MatrixXd vectors;
  TopEigenpairs(gram, count, &values, &vectors);
  const double floor = std::max(values(0), 0.0) * kRelativeEigenFloor;
  for (int c = 0; c < count; ++c) {
    if (values(c) > floor) coords.col(c) = vectors.col(c) * std::sqrt(values(c));
  }
  return coords;
}

// The frames as columns of doubles (what the neighbour search takes), in a
// scratch array: `lease` must outlive the map.
Eigen::Map<Eigen::MatrixXd> FramesAsColumns(const Eigen::MatrixXf& frames,
                                            ScratchLease<FrameColumns>* lease) {
  Eigen::Map<Eigen::MatrixXd> points(lease->data(), frames.cols(), frames.rows());
  points = frames.transpose().cast<double>();
  return points;
}

// Centres the configuration and rotates it onto its principal axes, so a
// landmark embedding is laid out like a full one (largest variance first).
void AlignPrincipalAxes(Eigen::MatrixXd* coords) {
  coords->rowwise() -= coords->colwise().mean();
  const Eigen::MatrixXd scatter = coords->transpose() * (*coords);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(scatter);
  *coords = (*coords) * solver.eigenvectors().rowwise().reverse();
}

}  // namespace

Status Isomap(const Eigen::MatrixXf& frames, int neighbors, int dims, Eigen::MatrixXf* embedding,
              SegmentTimings* timings) {
  MOTIONDB_RETURN_IF_ERROR(CheckArguments(frames, neighbors, dims, 1));
  const Eigen::Index n = frames.rows();
  if (n == 0) {
    embedding->resize(0, dims);
    return Status::OK();
  }
  SegmentTimings local;
  SegmentTimings& t = timings ? *timings : local;
  StageClock clock(timings != nullptr);
  std::vector<NeighborEdge> edges;
  {
    ScratchLease<FrameColumns> points(static_cast<size_t>(frames.size()));
    BuildNeighborEdges(FramesAsColumns(frames, &points), neighbors, &edges);
  }
  clock.Lap(&t.neighbour_graph);
  // Exactly symmetric, as the eigensolver wants (AllPairsShortestPaths).
  ScratchLease<SquaredGeodesics> squared_lease(static_cast<size_t>(n * n));
  Eigen::Map<Eigen::MatrixXd> squared(squared_lease.data(), n, n);
  AllPairsSquaredShortestPaths(static_cast<uint32_t>(n), edges, squared.data());
  clock.Lap(&t.geodesics);
  Eigen::MatrixXd coords = ClassicalMds(squared, dims);
  CanonicalizeSigns(&coords);
  *embedding = coords.cast<float>();
  clock.Lap(&t.eigen_solve);
  return Status::OK();
}

Status LandmarkIsomap(const Eigen::MatrixXf& frames, int neighbors, int dims, int landmarks,
                      Eigen::MatrixXf* embedding, SegmentTimings* timings) {
  MOTIONDB_RETURN_IF_ERROR(CheckArguments(frames, neighbors, dims, landmarks));
  const Eigen::Index n = frames.rows();
  if (n == 0) {
    embedding->resize(0, dims);
    return Status::OK();
  }
  SegmentTimings local;
  SegmentTimings& t = timings ? *timings : local;
  StageClock clock(timings != nullptr);
  NeighborGraph graph;
  {
    ScratchLease<FrameColumns> points(static_cast<size_t>(frames.size()));
    BuildNeighborGraph(FramesAsColumns(frames, &points), neighbors, &graph);
  }
  clock.Lap(&t.neighbour_graph);

  // Farthest-point landmarks; their Dijkstra rows are the triangulation input.
  const Eigen::Index wanted = std::min<Eigen::Index>(landmarks, n);
  Eigen::MatrixXd to_landmark(wanted, n);  // geodesic distance, landmark x frame
  std::vector<uint32_t> chosen;
  std::vector<double> nearest(n, std::numeric_limits<double>::infinity());
  std::vector<double> distances;
  uint32_t next = 0;
  while (static_cast<Eigen::Index>(chosen.size()) < wanted) {
    chosen.push_back(next);
    ShortestPaths(graph, next, &distances);
    to_landmark.row(chosen.size() - 1) = Eigen::Map<const Eigen::RowVectorXd>(distances.data(), n);
    for (Eigen::Index f = 0; f < n; ++f) nearest[f] = std::min(nearest[f], distances[f]);
    next = static_cast<uint32_t>(std::max_element(nearest.begin(), nearest.end()) - nearest.begin());
    // Every frame coincides with a landmark: more landmarks add no information.
    if (nearest[next] == 0.0) break;
  }
  const Eigen::Index m = static_cast<Eigen::Index>(chosen.size());
  const Eigen::MatrixXd squared = to_landmark.topRows(m).cwiseAbs2();
  Eigen::MatrixXd landmark_squared(m, m);
  for (Eigen::Index j = 0; j < m; ++j) landmark_squared.col(j) = squared.col(chosen[j]);
  landmark_squared = 0.5 * (landmark_squared + landmark_squared.transpose()).eval();
  clock.Lap(&t.geodesics);

  // Landmark MDS, then triangulation (de Silva & Tenenbaum 2004, eq. 3):
  // y = -1/2 L# (delta - mean delta), where row c of L# is v_c / sqrt(lambda_c).
  const Eigen::MatrixXd landmark_coords = ClassicalMds(landmark_squared, dims);
  Eigen::MatrixXd pseudo_inverse = Eigen::MatrixXd::Zero(dims, m);
  for (int c = 0; c < dims; ++c) {
    const double scale_squared = landmark_coords.col(c).squaredNorm();  // = lambda_c
    if (scale_squared > 0.0) pseudo_inverse.row(c) = landmark_coords.col(c).transpose() / scale_squared;
  }
  const Eigen::VectorXd mean_squared = landmark_squared.rowwise().mean();
  Eigen::MatrixXd coords =
      (-0.5 * pseudo_inverse * (squared.colwise() - mean_squared)).transpose();
  AlignPrincipalAxes(&coords);
  CanonicalizeSigns(&coords);
  *embedding = coords.cast<float>();
  clock.Lap(&t.eigen_solve);
  return Status::OK();
}

}  // namespace motiondb::segment
