// ISOMAP and its landmark variant on inputs whose answer is known: points along
// a curve (a 1-D manifold), disconnected clusters, constant and tiny inputs.
#include "engine/segment/isomap.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <tuple>
#include <vector>

#include "engine/segment/neighbor_graph.h"
#include "segment/procrustes.h"

namespace motiondb::segment {
namespace {

// n points along a helix: geodesic distance = arc length, so a 1-D ISOMAP
// recovers the parameter (up to sign and scale).
Eigen::MatrixXf Helix(int n, double turns) {
  Eigen::MatrixXf frames(n, 3);
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * turns * i / (n - 1);
    frames.row(i) << std::cos(a), std::sin(a), 0.5 * a;
  }
  return frames;
}

double AbsCorrelation(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const Eigen::VectorXd x = a.array() - a.mean(), y = b.array() - b.mean();
  return std::abs(x.dot(y)) / (x.norm() * y.norm());
}

TEST(NeighborGraph, SymmetricUnionOfNearestNeighbours) {
  Eigen::MatrixXd points(1, 5);
  points << 0, 1, 2, 3, 10;
  NeighborGraph graph;
  EXPECT_EQ(BuildNeighborGraph(points, 1, &graph), 1);
  // 1-NN: 0->1, 1->0 (tie 0/2 goes to the lower), 2->1 (tie), 3->2, 4->3.
  EXPECT_EQ(graph.targets, (std::vector<uint32_t>{1, 0, 2, 1, 3, 2, 4, 3}));
  EXPECT_DOUBLE_EQ(graph.weights.back(), 7.0);
}

TEST(NeighborGraph, DisconnectedComponentsAreBridged) {
  Eigen::MatrixXd points(1, 6);
  points << 0, 0.1, 0.2, 50, 50.1, 50.2;
  NeighborGraph graph;
  EXPECT_EQ(BuildNeighborGraph(points, 2, &graph), 2);
  std::vector<double> d;
  ShortestPaths(graph, 0, &d);
  EXPECT_NEAR(d[5], 50.2, 1e-9);  // through the shortest bridge 0.2 -> 50
}

TEST(NeighborGraph, AllPairsShortestPathsEqualDijkstraFromEverySource) {
  // A helix whose last 10 points are moved far off: paths of many hops, and
  // the bridge edge BuildNeighborGraph adds between the two parts.
  Eigen::MatrixXd points = Helix(120, 2).transpose().cast<double>();
  points.rightCols(10).array() += 40.0;
  NeighborGraph graph;
  BuildNeighborGraph(points, 4, &graph);
  const Eigen::MatrixXd all = AllPairsShortestPaths(graph);
  ASSERT_EQ(all.rows(), 120);
  EXPECT_EQ(all, all.transpose());  // exactly: a + b == b + a in floats
  std::vector<double> d;
  for (uint32_t s = 0; s < 120; ++s) {
    ShortestPaths(graph, s, &d);
    for (uint32_t t = 0; t < 120; ++t) EXPECT_NEAR(all(t, s), d[t], 1e-12 * (1.0 + d[t])) << s << " -> " << t;
  }
}

// Points on an integer grid, some repeated: many equal distances (ties in
// every search) and zero-weight edges; three far-apart groups to bridge.
Eigen::MatrixXd TiedPoints() {
  Eigen::MatrixXd points(2, 90);
  for (int i = 0; i < 90; ++i) {
    const int group = i / 30, j = i % 30;
    points.col(i) << (j % 7) + 100.0 * group, (j * 3) % 5;
  }
  points.col(17) = points.col(3);  // exact duplicates
  points.col(48) = points.col(47);
  return points;
}

// The undirected edges of a graph as sorted (u, v, weight) triples, u < v.
std::vector<std::tuple<uint32_t, uint32_t, double>> Triples(const NeighborGraph& graph) {
  std::vector<std::tuple<uint32_t, uint32_t, double>> out;
  for (uint32_t v = 0; v < graph.node_count(); ++v)
    for (uint32_t e = graph.offsets[v]; e < graph.offsets[v + 1]; ++e)
      if (v < graph.targets[e]) out.emplace_back(v, graph.targets[e], graph.weights[e]);
  return out;
}

TEST(NeighborGraph, EdgeListHoldsTheGraphsEdgesAndSquaredGeodesicsAreBitExact) {
  const Eigen::MatrixXd points = TiedPoints();
  NeighborGraph graph;
  std::vector<NeighborEdge> edges;
  ASSERT_EQ(BuildNeighborGraph(points, 3, &graph), 3);
  ASSERT_EQ(BuildNeighborEdges(points, 3, &edges), 3);
  std::vector<std::tuple<uint32_t, uint32_t, double>> listed;
  for (const NeighborEdge& e : edges) {
    ASSERT_LT(e.u, e.v);
    listed.emplace_back(e.u, e.v, e.weight);
  }
  std::sort(listed.begin(), listed.end());
  listed.erase(std::unique(listed.begin(), listed.end()), listed.end());
  EXPECT_EQ(listed, Triples(graph));
  // Full ISOMAP's path: the squares of AllPairsShortestPaths, bit for bit.
  const Eigen::MatrixXd squared = AllPairsShortestPaths(graph).cwiseAbs2();
  Eigen::MatrixXd from_edges(90, 90);
  AllPairsSquaredShortestPaths(90, edges, from_edges.data());
  EXPECT_EQ(std::memcmp(squared.data(), from_edges.data(), sizeof(double) * 90 * 90), 0);
}

TEST(NeighborGraph, DijkstraGivesTheSameBitsWhateverOrderTiesSettleIn) {
  const Eigen::MatrixXd points = TiedPoints();
  NeighborGraph graph;
  BuildNeighborGraph(points, 3, &graph);
  const uint32_t n = graph.node_count();
  std::vector<double> d;
  for (uint32_t s = 0; s < n; ++s) {
    // The textbook O(n^2) Dijkstra, ties settled highest frame first.
    std::vector<double> want(n, std::numeric_limits<double>::infinity());
    std::vector<bool> settled(n, false);
    want[s] = 0.0;
    for (uint32_t round = 0; round < n; ++round) {
      uint32_t v = n;
      for (uint32_t u = 0; u < n; ++u)
        if (!settled[u] && (v == n || want[u] <= want[v])) v = u;
      settled[v] = true;
      for (uint32_t e = graph.offsets[v]; e < graph.offsets[v + 1]; ++e)
        want[graph.targets[e]] = std::min(want[graph.targets[e]], want[v] + graph.weights[e]);
    }
    ShortestPaths(graph, s, &d);
    for (uint32_t t = 0; t < n; ++t) ASSERT_EQ(d[t], want[t]) << s << " -> " << t;
  }
}

TEST(Isomap, RejectsBadArguments) {
  Eigen::MatrixXf frames = Helix(20, 1), out;
  EXPECT_TRUE(Isomap(frames, 0, 2, &out).IsInvalidArgument());
  EXPECT_TRUE(Isomap(frames, 5, 0, &out).IsInvalidArgument());
  EXPECT_TRUE(LandmarkIsomap(frames, 5, 2, 0, &out).IsInvalidArgument());
  frames(7, 1) = std::nanf("");
  const Status s = Isomap(frames, 5, 2, &out);
  EXPECT_TRUE(s.IsInvalidArgument());
  EXPECT_NE(s.message().find("frame 7"), std::string::npos) << s.ToString();
}

TEST(Isomap, TinyInputs) {
  Eigen::MatrixXf out;
  ASSERT_TRUE(Isomap(Eigen::MatrixXf(0, 4), 5, 3, &out).ok());
  EXPECT_EQ(out.rows(), 0);
  EXPECT_EQ(out.cols(), 3);
  ASSERT_TRUE(Isomap(Eigen::MatrixXf::Ones(1, 4), 5, 3, &out).ok());
  EXPECT_TRUE(out.isZero());
  ASSERT_TRUE(LandmarkIsomap(Eigen::MatrixXf::Random(3, 4), 5, 6, 2, &out).ok());
  EXPECT_EQ(out.cols(), 6);
  EXPECT_TRUE(out.allFinite());
}

TEST(Isomap, ConstantSequenceIsZeroNotNan) {
  const Eigen::MatrixXf frames = Eigen::MatrixXf::Constant(200, 9, 0.3f);
  Eigen::MatrixXf out;
  ASSERT_TRUE(Isomap(frames, 10, 4, &out).ok());
  EXPECT_TRUE(out.isZero());
  ASSERT_TRUE(LandmarkIsomap(frames, 10, 4, 20, &out).ok());
  EXPECT_TRUE(out.allFinite());
  EXPECT_TRUE(out.isZero());
}

TEST(Isomap, UnrollsAHelix) {
  const Eigen::MatrixXf frames = Helix(300, 3);
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(300, 0, 1);
  Eigen::MatrixXf full, landmark;
  ASSERT_TRUE(Isomap(frames, 6, 2, &full).ok());
  ASSERT_TRUE(LandmarkIsomap(frames, 6, 2, 20, &landmark).ok());
  EXPECT_GT(AbsCorrelation(full.col(0).cast<double>(), t), 0.999);
  EXPECT_GT(AbsCorrelation(landmark.col(0).cast<double>(), t), 0.999);
}

TEST(Isomap, DisconnectedClustersStayFinite) {
  Eigen::MatrixXf frames(60, 2);
  for (int i = 0; i < 60; ++i) frames.row(i) << (i < 30 ? 0.f : 100.f) + 0.01f * i, 0.02f * (i % 7);
  Eigen::MatrixXf out;
  ASSERT_TRUE(Isomap(frames, 4, 3, &out).ok());
  EXPECT_TRUE(out.allFinite());
  EXPECT_GT(std::abs(out(0, 0) - out(59, 0)), 50.f);  // the clusters stay apart
}

TEST(Isomap, LandmarksAgreeWithFull) {
  const Eigen::MatrixXf frames = Helix(400, 2) + 0.01f * Eigen::MatrixXf::Random(400, 3);
  Eigen::MatrixXf full, all_landmarks, some_landmarks;
  ASSERT_TRUE(Isomap(frames, 8, 3, &full).ok());
  ASSERT_TRUE(LandmarkIsomap(frames, 8, 3, 400, &all_landmarks).ok());
  ASSERT_TRUE(LandmarkIsomap(frames, 8, 3, 40, &some_landmarks).ok());
  EXPECT_LT(testing::ProcrustesResidual(all_landmarks, full), 1e-4);
  EXPECT_LT(testing::ProcrustesResidual(some_landmarks, full), 0.02);
}

TEST(Isomap, Deterministic) {
  const Eigen::MatrixXf frames = Eigen::MatrixXf::Random(250, 6);
  Eigen::MatrixXf a, b;
  ASSERT_TRUE(Isomap(frames, 7, 4, &a).ok());
  ASSERT_TRUE(Isomap(frames, 7, 4, &b).ok());
  EXPECT_EQ(a, b);
  ASSERT_TRUE(LandmarkIsomap(frames, 7, 4, 30, &a).ok());
  ASSERT_TRUE(LandmarkIsomap(frames, 7, 4, 30, &b).ok());
  EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace motiondb::segment
