#include "engine/pattern/pattern_library.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "engine/pattern/ball_tree.h"
#include "engine/pattern/point_set.h"
#include "engine/pattern/synthetic.h"
#include "engine/pattern/threshold.h"

namespace motiondb::pattern {
namespace {

// The reference: a linear scan, lowest id among equals.
PatternMatch LinearNearest(const PatternLibrary& library, const Eigen::VectorXf& q) {
  PatternMatch best;
  for (uint32_t i = 0; i < library.size(); ++i) {
    const float d = (library.pattern(i).representative - q).norm();
    if (d < best.distance) best.index = i, best.distance = d;
  }
  return best;
}

TEST(PatternLibraryTest, NearestMatchesLinearScanWhileGrowing) {
  SyntheticSpec spec;
  spec.points = 3000;
  spec.dim = 24;
  spec.clusters = 40;
  spec.outlier_fraction = 0.1;
  const Eigen::MatrixXf points = MakeSyntheticClusters(spec).points;
  PatternLibrary library(spec.dim);
  std::mt19937_64 rng(3);
  for (uint32_t i = 0; i < 2000; ++i) {
    Pattern p;
    // Every fifth pattern repeats an earlier one: ties must go to the lower id.
    p.representative = (i % 5 == 4) ? library.pattern(rng() % i).representative
                                     : Eigen::VectorXf(points.row(i).transpose());
    uint32_t id;
    ASSERT_TRUE(library.Add(p, &id).ok());
    ASSERT_EQ(id, i);
    if (i % 97 == 0 || i == 1999) {
      for (uint32_t q = 2000; q < 2100; ++q) {
        const Eigen::VectorXf query = points.row(q).transpose();
        const PatternMatch want = LinearNearest(library, query);
        const PatternMatch got = NearestPattern(query, library);
        ASSERT_EQ(got.index, want.index) << "size " << library.size() << " query " << q;
        EXPECT_NEAR(got.distance, want.distance, 1e-4f * (1 + want.distance));
      }
      // A query equal to a duplicated pattern finds its lowest id.
      const PatternMatch self = library.Nearest(library.pattern(i).representative);
      EXPECT_EQ(self.distance, 0.0f);
      EXPECT_LE(self.index, int64_t{i});
    }
  }
}

// Within: the ball tree plus the unindexed tail give exactly a linear scan's set.
TEST(PatternLibraryTest, WithinMatchesLinearScanWhileGrowing) {
  SyntheticSpec spec;
  spec.points = 1200;
  spec.dim = 16;
  spec.clusters = 20;
  const Eigen::MatrixXf points = MakeSyntheticClusters(spec).points;
  PatternLibrary library(spec.dim);
  for (uint32_t i = 0; i < 1000; ++i) {
    Pattern p;
    p.representative = points.row(i).transpose();
    ASSERT_TRUE(library.Add(p).ok());
    if (i % 111 != 0 && i != 999) continue;
    for (uint32_t q = 1000; q < 1040; ++q) {
      const Eigen::VectorXf query = points.row(q).transpose();
      std::vector<float> d(library.size());
      for (uint32_t k = 0; k < library.size(); ++k) d[k] = (library.pattern(k).representative - query).norm();
      std::vector<float> sorted = d;
      std::sort(sorted.begin(), sorted.end());
      const float radius = sorted[sorted.size() / 10];  // about a tenth of the library inside
      // Points within rounding of the sphere may fall either way; all others must agree.
      auto ambiguous = [&](uint32_t k) { return std::abs(d[k] - radius) <= 1e-4f * (1 + radius); };
      std::vector<uint32_t> want, got;
      for (uint32_t k = 0; k < library.size(); ++k)
        if (d[k] <= radius && !ambiguous(k)) want.push_back(k);
      for (const auto& [id, d2] : library.Within(query, radius)) {
        EXPECT_NEAR(std::sqrt(d2), d[id], 1e-3f * (1 + d[id]));
        if (!ambiguous(id)) got.push_back(id);
      }
      EXPECT_EQ(got, want);
    }
  }
  EXPECT_TRUE(library.Within(Eigen::VectorXf::Zero(3), 1.0f).empty());  // wrong length
}

TEST(PatternLibraryTest, AssignJoinsOrFounds) {
  PatternLibrary library(2);
  uint32_t id;
  bool founded;
  ASSERT_TRUE(library.Assign(Eigen::Vector2f(0, 0), 0.5f, &id, &founded).ok());
  EXPECT_TRUE(founded);
  EXPECT_EQ(id, 0u);
  ASSERT_TRUE(library.Assign(Eigen::Vector2f(0.3f, 0.4f), 0.5f, &id, &founded).ok());
  EXPECT_FALSE(founded);
  EXPECT_EQ(id, 0u);
  EXPECT_EQ(library.pattern(0).count, 2u);
  EXPECT_FLOAT_EQ(library.pattern(0).radius, 0.5f);
  ASSERT_TRUE(library.Assign(Eigen::Vector2f(3, 0), 0.5f, &id, &founded).ok());
  EXPECT_TRUE(founded);
  EXPECT_EQ(id, 1u);
  EXPECT_FLOAT_EQ(DefaultJoinDistance(1.0f), 0.5f);
}

TEST(PatternLibraryTest, EmptyAndBadInput) {
  PatternLibrary library(3);
  EXPECT_EQ(library.Nearest(Eigen::Vector3f(1, 2, 3)).index, -1);
  Pattern p;
  p.representative = Eigen::Vector2f(1, 2);
  EXPECT_TRUE(library.Add(p).IsInvalidArgument());
  p.representative = Eigen::Vector3f(1, NAN, 3);
  EXPECT_TRUE(library.Add(p).IsInvalidArgument());
  EXPECT_EQ(library.size(), 0u);
}

TEST(PatternLibraryTest, FromClusters) {
  Eigen::MatrixXf points(4, 1);
  points << 0, 1, 10, 11;
  std::vector<Cluster> clusters;
  ASSERT_TRUE(QtPatterns(points, 1.0f, DefaultMergeDiameter(1.0f), &clusters).ok());
  PatternLibrary library(1);
  ASSERT_TRUE(PatternLibrary::FromClusters(points, clusters, &library).ok());
  ASSERT_EQ(library.size(), 2u);
  EXPECT_EQ(library.pattern(0).count, 2u);
  EXPECT_EQ(library.pattern(0).representative[0], 0.0f);
  EXPECT_EQ(library.Nearest(Eigen::VectorXf::Constant(1, 9.0f)).index, 1);
}

TEST(BallTreeTest, RadiusSearchMatchesLinearScan) {
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    SyntheticSpec spec;
    spec.points = 500 + 50 * seed;
    spec.dim = 1 + int(seed * 5 % 70);
    spec.clusters = 1 + int(seed % 30);
    spec.outlier_fraction = 0.05 * (seed % 4);
    spec.seed = seed;
    Eigen::MatrixXf m = MakeSyntheticClusters(spec).points;
    for (int r = 0; r < 40; ++r) m.row(r) = m.row(100 + r % 3);  // duplicates
    const PointSet points(m);
    const BallTree tree(points, points.size());
    const float radius2 = 0.5f * seed / 10.0f;
    for (uint32_t q = 0; q < points.size(); q += 37) {
      std::vector<std::pair<uint32_t, float>> got, want;
      tree.RadiusSearch(points.row(q), radius2, q, &got);
      for (uint32_t p = 0; p < points.size(); ++p) {
        const float d2 = points.SquaredDistance(q, p);
        if (p != q && d2 <= radius2) want.emplace_back(p, d2);
      }
      std::sort(got.begin(), got.end());
      ASSERT_EQ(got, want) << "seed " << seed << " query " << q;
    }
  }
}

}  // namespace
}  // namespace motiondb::pattern
