#include "engine/pattern/kmeans.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "engine/pattern/qt_cluster.h"
#include "engine/pattern/synthetic.h"

namespace motiondb::pattern {
namespace {

// Best one-to-one matching by trying every permutation (small cases only).
double BruteMatchedAccuracy(const std::vector<int32_t>& labels,
                            const std::vector<uint32_t>& assignment, int k) {
  std::vector<int> perm(std::max(k, 1 + *std::max_element(labels.begin(), labels.end())));
  std::iota(perm.begin(), perm.end(), 0);
  int64_t best = 0;
  do {
    int64_t correct = 0;
    for (size_t i = 0; i < labels.size(); ++i) correct += perm[assignment[i]] == labels[i];
    best = std::max(best, correct);
  } while (std::next_permutation(perm.begin(), perm.end()));
  return double(best) / labels.size();
}

TEST(ClusteringAccuracyTest, HandExamples) {
  const std::vector<int32_t> labels = {0, 0, 0, 1, 1, 2};
  EXPECT_DOUBLE_EQ(Purity(labels, {5, 5, 5, 7, 7, 9}), 1.0);
  EXPECT_DOUBLE_EQ(MatchedAccuracy(labels, {5, 5, 5, 7, 7, 9}), 1.0);
  // One cluster for everything: purity 3/6, matched 3/6.
  EXPECT_DOUBLE_EQ(Purity(labels, {0, 0, 0, 0, 0, 0}), 0.5);
  EXPECT_DOUBLE_EQ(MatchedAccuracy(labels, {0, 0, 0, 0, 0, 0}), 0.5);
  // Singletons: pure, but only 3 clusters can be matched.
  EXPECT_DOUBLE_EQ(Purity(labels, {0, 1, 2, 3, 4, 5}), 1.0);
  EXPECT_DOUBLE_EQ(MatchedAccuracy(labels, {0, 1, 2, 3, 4, 5}), 0.5);
}

TEST(ClusteringAccuracyTest, HungarianEqualsPermutationSearch) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const int labels_k = 1 + int(rng() % 5), clusters_k = 1 + int(rng() % 6);
    std::vector<int32_t> labels(30);
    std::vector<uint32_t> assignment(30);
    for (int i = 0; i < 30; ++i) {
      labels[i] = int32_t(rng() % labels_k);
      assignment[i] = uint32_t(rng() % clusters_k);
    }
    EXPECT_DOUBLE_EQ(MatchedAccuracy(labels, assignment),
                     BruteMatchedAccuracy(labels, assignment, clusters_k))
        << trial;
  }
}

TEST(KMeansTest, RecoversSeparatedClustersDeterministically) {
  SyntheticSpec spec;
  spec.points = 600;
  spec.dim = 16;
  spec.clusters = 6;
  spec.size_skew = 0.0;
  const SyntheticData data = MakeSyntheticClusters(spec);
  KMeansResult a, b;
  ASSERT_TRUE(KMeans(data.points, 6, 42, &a).ok());
  ASSERT_TRUE(KMeans(data.points, 6, 42, &b).ok());
  EXPECT_EQ(a.assignment, b.assignment);
  EXPECT_GT(MatchedAccuracy(data.labels, a.assignment), 0.8);
  // QT with a diameter of twice the within-cluster RMS distance finds them too.
  std::vector<Cluster> clusters;
  ASSERT_TRUE(QtPatterns(data.points, 1.0f, 0.5f, &clusters).ok());
  std::vector<uint32_t> qt(data.points.rows());
  for (size_t c = 0; c < clusters.size(); ++c)
    for (uint32_t m : clusters[c].members) qt[m] = uint32_t(c);
  EXPECT_GT(MatchedAccuracy(data.labels, qt), 0.95);
}

TEST(KMeansTest, RejectsBadK) {
  KMeansResult r;
  EXPECT_TRUE(KMeans(Eigen::MatrixXf::Zero(3, 2), 0, 1, &r).IsInvalidArgument());
  EXPECT_TRUE(KMeans(Eigen::MatrixXf::Zero(3, 2), 4, 1, &r).IsInvalidArgument());
  ASSERT_TRUE(KMeans(Eigen::MatrixXf::Zero(3, 2), 3, 1, &r).ok());  // coincident points
}

}  // namespace
}  // namespace motiondb::pattern
