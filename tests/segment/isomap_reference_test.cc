// Our ISOMAP against scikit-learn's (Debian python3-sklearn), on the same frames
// with the same k-NN semantics: k neighbours excluding the frame itself, edges
// symmetrised, disconnected components joined by their shortest edges.
// Embeddings are compared up to rotation/reflection (Procrustes residual).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>
#include <sys/wait.h>

#include "engine/segment/isomap.h"
#include "segment/procrustes.h"
#include "segment/synthetic_motion.h"
#include "testing/test_env.h"

namespace motiondb::segment {
namespace {

constexpr const char* kPython = "/usr/bin/python3";

std::string Script() {
  return (motiondb::testing::SourceDir() / "tests/segment/isomap_reference.py").string();
}

void WriteFrames(const Eigen::MatrixXf& frames, const std::filesystem::path& path) {
  std::ofstream out(path);
  out.precision(9);
  for (Eigen::Index r = 0; r < frames.rows(); ++r) {
    for (Eigen::Index c = 0; c < frames.cols(); ++c) out << frames(r, c) << (c + 1 < frames.cols() ? ' ' : '\n');
  }
}

Eigen::MatrixXf ReadEmbedding(const std::filesystem::path& path, Eigen::Index rows, Eigen::Index cols) {
  Eigen::MatrixXf out(rows, cols);
  std::ifstream in(path);
  for (Eigen::Index r = 0; r < rows; ++r) {
    for (Eigen::Index c = 0; c < cols; ++c) in >> out(r, c);
  }
  if (!in) out.resize(0, 0);
  return out;
}

struct Case {
  const char* name;
  Eigen::MatrixXf frames;
  int k, dims;
  double tolerance;
};

Eigen::MatrixXf NoisyHelix() {
  Eigen::MatrixXf frames(300, 3);
  for (int i = 0; i < 300; ++i) {
    const double a = 6 * std::numbers::pi * i / 299;
    frames.row(i) << std::cos(a), std::sin(a), 0.4 * a;
  }
  return frames + 0.02f * Eigen::MatrixXf::Random(300, 3);
}

// Three well-separated clusters with k = 4: the graph falls apart into
// components that both implementations must join the same way.
Eigen::MatrixXf Clusters() {
  Eigen::MatrixXf frames = 0.05f * Eigen::MatrixXf::Random(90, 4);
  for (int i = 0; i < 90; ++i) frames(i, i % 3) += 10.0f;
  return frames;
}

std::vector<Case> Cases() {
  return {{"noisy helix", NoisyHelix(), 8, 2, 1e-4},
          {"synthetic walk->run features",
           testing::Synthesize({testing::Walk(5), testing::Run(5)}, 30, 7).frames, 10, 3, 1e-3},
          {"disconnected clusters", Clusters(), 4, 2, 1e-3}};
}

// One run of the script for every case (importing scikit-learn dominates).
class IsomapReference : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    cases_ = new std::vector<Case>(Cases());
    references_ = new std::vector<Eigen::MatrixXf>();
    if (!std::filesystem::exists(kPython)) {
      skip_ = "/usr/bin/python3 is missing (apt-get install python3-sklearn)";
      return;
    }
    dir_ = new motiondb::testing::TempDir();
    std::string command = std::string(kPython) + " '" + Script() + "'";
    for (size_t i = 0; i < cases_->size(); ++i) {
      const auto in = dir_->path() / ("frames" + std::to_string(i));
      WriteFrames((*cases_)[i].frames, in);
      command += " " + std::to_string((*cases_)[i].k) + " " + std::to_string((*cases_)[i].dims) +
                 " '" + in.string() + "' '" + in.string() + ".out'";
    }
    const int rc = std::system(command.c_str());
    if (WIFEXITED(rc) && WEXITSTATUS(rc) == 3) {
      skip_ = "numpy/scikit-learn missing for /usr/bin/python3 (apt-get install python3-sklearn)";
      return;
    }
    if (rc != 0) {
      failure_ = "reference script failed: " + command;
      return;
    }
    for (size_t i = 0; i < cases_->size(); ++i) {
      const Case& c = (*cases_)[i];
      references_->push_back(ReadEmbedding(dir_->path() / ("frames" + std::to_string(i) + ".out"),
                                           c.frames.rows(), c.dims));
    }
  }
  static void TearDownTestSuite() {
    delete cases_;
    delete references_;
    delete dir_;
    cases_ = nullptr, references_ = nullptr, dir_ = nullptr;
  }

  void Compare(size_t i) {
    if (!skip_.empty()) GTEST_SKIP() << skip_;
    ASSERT_TRUE(failure_.empty()) << failure_;
    const Case& c = (*cases_)[i];
    const Eigen::MatrixXf& reference = (*references_)[i];
    ASSERT_EQ(reference.rows(), c.frames.rows()) << "unreadable reference output";
    Eigen::MatrixXf ours;
    ASSERT_TRUE(Isomap(c.frames, c.k, c.dims, &ours).ok());
    const double residual = testing::ProcrustesResidual(ours, reference);
    std::printf("[ reference ] %s: n=%ld dim=%ld k=%d dims=%d, Procrustes residual vs sklearn %.2e\n",
                c.name, static_cast<long>(c.frames.rows()), static_cast<long>(c.frames.cols()), c.k,
                c.dims, residual);
    EXPECT_LT(residual, c.tolerance);
  }

  static inline std::vector<Case>* cases_ = nullptr;
  static inline std::vector<Eigen::MatrixXf>* references_ = nullptr;
  static inline motiondb::testing::TempDir* dir_ = nullptr;
  static inline std::string skip_, failure_;
};

TEST_F(IsomapReference, NoisyHelix) { Compare(0); }
TEST_F(IsomapReference, SyntheticWalkRunFeatures) { Compare(1); }
TEST_F(IsomapReference, DisconnectedGraph) { Compare(2); }

}  // namespace
}  // namespace motiondb::segment
