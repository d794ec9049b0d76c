// qt_accuracy: clustering accuracy of QT (with the merge pass) against k-means,
// the comparison of the paper's Table 1 (QT 97.4 %, k-means 94.7 %).
//
//   qt_accuracy FILE.tsv [--diameter D] [--merge D] [--k K] [--seed S]
//   qt_accuracy --synthetic [--points N] [--dim D] [--clusters C] ...
//
// FILE.tsv: one segment per line, "label<TAB>v1<TAB>v2...", every line with the
// same number of values (e.g. SegmentDescriptor outputs); '#' lines are skipped.
// The diameter defaults to EstimateMaxDiameter of the data (threshold.h) — or,
// for synthetic data, twice the within-cluster RMS distance; k defaults to the
// number of distinct labels. Two measures are printed: purity (majority label
// per cluster) and matched accuracy (best one-to-one cluster-label matching by
// the Hungarian method, which penalises over-splitting too).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "engine/pattern/kmeans.h"
#include "engine/pattern/qt_cluster.h"
#include "engine/pattern/synthetic.h"
#include "engine/pattern/threshold.h"

namespace {

using motiondb::Status;
using namespace motiondb::pattern;

Status ReadTsv(const std::string& path, Eigen::MatrixXf* points, std::vector<int32_t>* labels) {
  std::ifstream in(path);
  if (!in) return Status::IOError(path + ": cannot open");
  std::map<std::string, int32_t> label_ids;
  std::vector<std::vector<float>> rows;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string label, value;
    std::getline(fields, label, '\t');
    std::vector<float> row;
    while (std::getline(fields, value, '\t')) {
      char* end = nullptr;
      const float v = std::strtof(value.c_str(), &end);
      if (end == value.c_str() || *end != '\0' || !std::isfinite(v)) {
        return Status::InvalidArgument(path + ":" + std::to_string(number) +
                                       ": not a finite number: '" + value + "'");
      }
      row.push_back(v);
    }
    if (!rows.empty() && row.size() != rows[0].size()) {
      return Status::InvalidArgument(path + ":" + std::to_string(number) + ": expected " +
                                     std::to_string(rows[0].size()) + " values, got " +
                                     std::to_string(row.size()));
    }
    if (row.empty()) {
      return Status::InvalidArgument(path + ":" + std::to_string(number) + ": no values");
    }
    labels->push_back(label_ids.emplace(label, int32_t(label_ids.size())).first->second);
    rows.push_back(std::move(row));
  }
  if (rows.size() < 2) return Status::InvalidArgument(path + ": fewer than 2 segments");
  points->resize(rows.size(), rows[0].size());
  for (size_t r = 0; r < rows.size(); ++r)
    for (size_t c = 0; c < rows[r].size(); ++c) (*points)(r, c) = rows[r][c];
  return Status::OK();
}

std::vector<uint32_t> Assignment(const std::vector<Cluster>& clusters, size_t n) {
  std::vector<uint32_t> a(n);
  for (size_t c = 0; c < clusters.size(); ++c)
    for (uint32_t m : clusters[c].members) a[m] = uint32_t(c);
  return a;
}

int Usage() {
  std::fprintf(stderr,
               "usage: qt_accuracy FILE.tsv|--synthetic [--diameter D] [--merge D] [--k K]\n"
               "       [--seed S] [--points N] [--dim D] [--clusters C]\n");
  return EXIT_FAILURE;
}

}  // namespace

int main(int argc, char** argv) {
  std::string path;
  bool synthetic = false;
  float diameter = -1, merge = -1;
  int k = 0;
  uint64_t seed = 1;
  SyntheticSpec spec;
  spec.points = 3000;
  spec.dim = 48;
  spec.clusters = 30;
  for (int i = 1; i < argc; ++i) {
    auto next = [&] { return i + 1 < argc ? argv[++i] : (char*)"0"; };
    if (!std::strcmp(argv[i], "--synthetic")) synthetic = true;
    else if (!std::strcmp(argv[i], "--diameter")) diameter = std::atof(next());
    else if (!std::strcmp(argv[i], "--merge")) merge = std::atof(next());
    else if (!std::strcmp(argv[i], "--k")) k = std::atoi(next());
    else if (!std::strcmp(argv[i], "--seed")) seed = std::strtoull(next(), nullptr, 10);
    else if (!std::strcmp(argv[i], "--points")) spec.points = std::atoi(next());
    else if (!std::strcmp(argv[i], "--dim")) spec.dim = std::atoi(next());
    else if (!std::strcmp(argv[i], "--clusters")) spec.clusters = std::atoi(next());
    else if (argv[i][0] != '-' && path.empty()) path = argv[i];
    else return Usage();
  }
  if (synthetic == !path.empty()) return Usage();

  Eigen::MatrixXf points;
  std::vector<int32_t> labels;
  if (synthetic) {
    spec.seed = seed;
    SyntheticData data = MakeSyntheticClusters(spec);
    points = std::move(data.points);
    labels = std::move(data.labels);
    if (diameter < 0) {
      const double var = spec.latent_factors * spec.latent_spread * spec.latent_spread +
                         spec.dim * spec.jitter * spec.jitter;
      diameter = float(2.0 * std::sqrt(2.0 * var));
    }
  } else {
    const Status s = ReadTsv(path, &points, &labels);
    if (!s.ok()) {
      std::fprintf(stderr, "qt_accuracy: %s\n", s.message().c_str());
      return EXIT_FAILURE;
    }
    if (diameter < 0) {
      const Status e = EstimateMaxDiameter(points, &diameter);
      if (!e.ok()) return std::fprintf(stderr, "qt_accuracy: %s\n", e.message().c_str()), 1;
    }
  }
  if (merge < 0) merge = DefaultMergeDiameter(diameter);
  if (k <= 0) k = int(std::set<int32_t>(labels.begin(), labels.end()).size());

  std::vector<Cluster> qt;
  Status s = QtPatterns(points, diameter, merge, &qt);
  KMeansResult km;
  if (s.ok()) s = KMeans(points, k, seed, &km);
  if (!s.ok()) {
    std::fprintf(stderr, "qt_accuracy: %s\n", s.message().c_str());
    return EXIT_FAILURE;
  }
  const std::vector<uint32_t> qt_assignment = Assignment(qt, points.rows());
  std::printf("segments %lld  dim %lld  labels %d  diameter %.4f  merge %.4f\n",
              (long long)points.rows(), (long long)points.cols(), k, diameter, merge);
  std::printf("%-8s %9s %8s %9s\n", "method", "clusters", "purity", "matched");
  std::printf("%-8s %9zu %7.1f%% %8.1f%%\n", "QT", qt.size(), 100 * Purity(labels, qt_assignment),
              100 * MatchedAccuracy(labels, qt_assignment));
  std::printf("%-8s %9d %7.1f%% %8.1f%%\n", "k-means", k, 100 * Purity(labels, km.assignment),
              100 * MatchedAccuracy(labels, km.assignment));
  return EXIT_SUCCESS;
}
