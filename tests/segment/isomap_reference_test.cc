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

// scikit-learn's embedding of `frames`, or an empty matrix with *skip set when
// the reference cannot run here.
Eigen::MatrixXf Reference(const Eigen::MatrixXf& frames, int k, int dims, std::string* skip) {
  if (!std::filesystem::exists(kPython)) {
    *skip = "/usr/bin/python3 is missing (apt-get install python3-sklearn)";
    return {};
  }
  motiondb::testing::TempDir dir;
  const auto in = dir.path() / "frames.txt", out = dir.path() / "embedding.txt";
  WriteFrames(frames, in);
  const std::string command = std::string(kPython) + " '" + Script() + "' '" + in.string() + "' '" +
                              out.string() + "' " + std::to_string(k) + " " + std::to_string(dims);
  const int rc = std::system(command.c_str());
  if (WIFEXITED(rc) && WEXITSTATUS(rc) == 3) {
    *skip = "numpy/scikit-learn missing for /usr/bin/python3 (apt-get install python3-sklearn)";
    return {};
  }
  EXPECT_EQ(rc, 0) << command;
  return ReadEmbedding(out, frames.rows(), dims);
}

void CompareWithReference(const Eigen::MatrixXf& frames, int k, int dims, double tolerance) {
  std::string skip;
  const Eigen::MatrixXf reference = Reference(frames, k, dims, &skip);
  if (!skip.empty()) GTEST_SKIP() << skip;
  ASSERT_EQ(reference.rows(), frames.rows());
  Eigen::MatrixXf ours;
  ASSERT_TRUE(Isomap(frames, k, dims, &ours).ok());
  const double residual = testing::ProcrustesResidual(ours, reference);
  std::printf("[ reference ] n=%ld dim=%ld k=%d dims=%d Procrustes residual vs sklearn: %.2e\n",
              static_cast<long>(frames.rows()), static_cast<long>(frames.cols()), k, dims, residual);
  EXPECT_LT(residual, tolerance);
}

TEST(IsomapReference, NoisyHelix) {
  Eigen::MatrixXf frames(300, 3);
  for (int i = 0; i < 300; ++i) {
    const double a = 6 * std::numbers::pi * i / 299;
    frames.row(i) << std::cos(a), std::sin(a), 0.4 * a;
  }
  frames += 0.02f * Eigen::MatrixXf::Random(300, 3);
  CompareWithReference(frames, 8, 2, 1e-4);
}

TEST(IsomapReference, SyntheticWalkRunFeatures) {
  const auto seq = testing::Synthesize({testing::Walk(5), testing::Run(5)}, 30, 7);
  CompareWithReference(seq.frames, 10, 3, 1e-3);
}

TEST(IsomapReference, DisconnectedGraph) {
  // Three well-separated clusters with k = 4: the graph has 3 components that
  // both implementations must join the same way.
  Eigen::MatrixXf frames = 0.05f * Eigen::MatrixXf::Random(90, 4);
  for (int i = 0; i < 90; ++i) frames(i, i % 3) += 10.0f;
  CompareWithReference(frames, 4, 2, 1e-3);
}

}  // namespace
}  // namespace motiondb::segment
