// qt_accuracy: clustering accuracy of QT (with the merge pass) against k-means,
// the comparison of the paper's Table 1 (QT 97.4 %, k-means 94.7 %).
//
//   qt_accuracy FILE.tsv [--diameter D] [--merge D] [--k K] [--seed S] [--show N]
//   qt_accuracy --synthetic [--points N] [--dim D] [--clusters C] ...
//
// FILE.tsv: one segment per line, "label<TAB>v1<TAB>v2...", every line with the
// same number of values (e.g. SegmentDescriptor outputs); other '#' lines are
// skipped. A header line "# key value key value ..." (segment_export writes
// one) may give "diameter", "merge" and "patterns" (the index's pattern count,
// printed for comparison). Without --diameter the diameter is the header's, else
// EstimateMaxDiameter of the data (threshold.h) — or, for synthetic data, twice
// the within-cluster RMS distance.
//
// k-means runs twice: with k = QT's cluster count (same k, so purity and NMI
// compare the two partitions at equal granularity) and with k = --k, default the
// number of distinct labels (the granularity matched accuracy is made for).
// Measures, each over all segments:
//   purity   share of segments whose label is their cluster's majority label
//            (rewards over-splitting: singletons are pure);
//   matched  share correctly clustered under the best one-to-one matching of
//            clusters to labels (Hungarian); clusters beyond the label count
//            match nothing, so over- and under-splitting both cost;
//   NMI      I(label; cluster) / mean(H(label), H(cluster)) (the arithmetic
//            normalisation), 0 for independent, 1 for identical partitions.
// Two reference rows: QT's clusters scored against a random permutation of the
// labels (what its cluster sizes alone earn; mean of kShuffles) and one cluster
// holding everything (purity = the majority label's share). --show N lists the
// label counts of QT's N largest clusters.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <random>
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

// Permutations averaged for the shuffled-label row: its standard error is then
// about 1/sqrt(10) of one permutation's spread, already small for thousands of
// segments.
constexpr int kShuffles = 10;

using Header = std::map<std::string, std::string>;

// "# k1 v1 k2 v2 ..." -> {k1: v1, ...}; a line with an odd word count adds nothing.
void ParseHeader(const std::string& line, Header* header) {
  std::istringstream words(line.substr(1));
  std::vector<std::string> w;
  for (std::string word; words >> word;) w.push_back(word);
  if (w.size() % 2) return;
  for (size_t i = 0; i < w.size(); i += 2) (*header)[w[i]] = w[i + 1];
}

Status ReadTsv(const std::string& path, Eigen::MatrixXf* points, std::vector<int32_t>* labels,
               std::vector<std::string>* label_names, Header* header) {
  std::ifstream in(path);
  if (!in) return Status::IOError(path + ": cannot open");
  std::map<std::string, int32_t> label_ids;
  std::vector<std::vector<float>> rows;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (!line.empty() && line[0] == '#') ParseHeader(line, header);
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
    const auto [it, added] = label_ids.emplace(label, int32_t(label_ids.size()));
    if (added) label_names->push_back(label);
    labels->push_back(it->second);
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

// Mutual information over the mean entropy (natural logs; the base cancels).
double Nmi(const std::vector<int32_t>& labels, const std::vector<uint32_t>& assignment) {
  const double n = double(labels.size());
  std::map<int32_t, double> by_label;
  std::map<uint32_t, double> by_cluster;
  std::map<std::pair<int32_t, uint32_t>, double> joint;
  for (size_t i = 0; i < labels.size(); ++i) {
    ++by_label[labels[i]];
    ++by_cluster[assignment[i]];
    ++joint[{labels[i], assignment[i]}];
  }
  auto entropy = [n](const auto& counts) {
    double h = 0;
    for (const auto& [key, c] : counts) h -= c / n * std::log(c / n);
    return h;
  };
  double mi = 0;
  for (const auto& [key, c] : joint)
    mi += c / n * std::log(c * n / (by_label[key.first] * by_cluster[key.second]));
  const double mean_h = 0.5 * (entropy(by_label) + entropy(by_cluster));
  return mean_h > 0 ? mi / mean_h : 1.0;
}

struct Scores {
  double purity = 0, matched = 0, nmi = 0;
};

Scores Score(const std::vector<int32_t>& labels, const std::vector<uint32_t>& assignment) {
  return {Purity(labels, assignment), MatchedAccuracy(labels, assignment), Nmi(labels, assignment)};
}

// Mean scores of `assignment` against random permutations of `labels`
// (Fisher-Yates on mt19937_64 by hand: the standard's distributions are
// implementation-defined, so the numbers would differ between libraries).
Scores ShuffledScores(std::vector<int32_t> labels, const std::vector<uint32_t>& assignment, uint64_t seed) {
  std::mt19937_64 rng(seed);
  Scores mean;
  for (int s = 0; s < kShuffles; ++s) {
    for (size_t i = labels.size(); i > 1; --i) std::swap(labels[i - 1], labels[rng() % i]);
    const Scores one = Score(labels, assignment);
    mean.purity += one.purity / kShuffles;
    mean.matched += one.matched / kShuffles;
    mean.nmi += one.nmi / kShuffles;
  }
  return mean;
}

void PrintRow(const char* method, size_t clusters, const Scores& s) {
  std::printf("%-22s %9zu %7.1f%% %8.1f%% %6.3f\n", method, clusters, 100 * s.purity, 100 * s.matched, s.nmi);
}

// The label counts of the `count` largest clusters, one line each.
void ShowClusters(const std::vector<Cluster>& clusters, const std::vector<int32_t>& labels,
                  const std::vector<std::string>& names, size_t count) {
  for (size_t c = 0; c < std::min(count, clusters.size()); ++c) {
    std::map<int32_t, int> counts;
    for (uint32_t m : clusters[c].members) ++counts[labels[m]];
    std::printf("  QT cluster %zu (%zu):", c, clusters[c].members.size());
    for (const auto& [label, n] : counts)
      std::printf(" %s %d", label < int32_t(names.size()) ? names[size_t(label)].c_str() : "?", n);
    std::printf("\n");
  }
}

// QT (with the merge pass) and k-means at QT's k and at `k`, scored against
// `labels`, as a table on stdout; the `show` largest QT clusters' labels after.
Status Compare(const Eigen::MatrixXf& points, const std::vector<int32_t>& labels,
               const std::vector<std::string>& names, float diameter, float merge, int k, uint64_t seed,
               size_t show) {
  std::vector<Cluster> qt;
  MOTIONDB_RETURN_IF_ERROR(QtPatterns(points, diameter, merge, &qt));
  const std::vector<uint32_t> qt_assignment = Assignment(qt, points.rows());
  KMeansResult same_k, label_k;
  MOTIONDB_RETURN_IF_ERROR(KMeans(points, int(qt.size()), seed, &same_k));
  MOTIONDB_RETURN_IF_ERROR(KMeans(points, k, seed, &label_k));
  // QT takes the largest clusters first, so its sizes are skewed; k-means' are
  // not. Printed because purity at equal k depends on it.
  size_t singletons = 0;
  for (const Cluster& c : qt) singletons += c.members.size() == 1;
  std::printf("QT sizes: largest %zu (%.1f%%), singletons %zu\n", qt[0].members.size(),
              100.0 * double(qt[0].members.size()) / double(points.rows()), singletons);
  std::printf("%-22s %9s %8s %9s %6s\n", "method", "clusters", "purity", "matched", "NMI");
  PrintRow("QT", qt.size(), Score(labels, qt_assignment));
  PrintRow("k-means (QT's k)", qt.size(), Score(labels, same_k.assignment));
  PrintRow("k-means", size_t(k), Score(labels, label_k.assignment));
  PrintRow("QT, labels shuffled", qt.size(), ShuffledScores(labels, qt_assignment, seed));
  PrintRow("one cluster", 1, Score(labels, std::vector<uint32_t>(labels.size(), 0)));
  ShowClusters(qt, labels, names, show);
  return Status::OK();
}

int Usage() {
  std::fprintf(stderr,
               "usage: qt_accuracy FILE.tsv|--synthetic [--diameter D] [--merge D] [--k K]\n"
               "       [--seed S] [--show N] [--points N] [--dim D] [--clusters C]\n");
  return EXIT_FAILURE;
}

}  // namespace

int main(int argc, char** argv) {
  std::string path;
  bool synthetic = false;
  float diameter = -1, merge = -1;
  int k = 0;
  uint64_t seed = 1;
  size_t show = 0;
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
    else if (!std::strcmp(argv[i], "--show")) show = size_t(std::atoi(next()));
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
  Header header;
  std::vector<std::string> label_names;
  if (synthetic) {
    spec.seed = seed;
    SyntheticData data = MakeSyntheticClusters(spec);
    points = std::move(data.points);
    labels = std::move(data.labels);
    for (int c = 0; c < spec.clusters; ++c) label_names.push_back(std::to_string(c));
    if (diameter < 0) {
      const double var = spec.latent_factors * spec.latent_spread * spec.latent_spread +
                         spec.dim * spec.jitter * spec.jitter;
      diameter = float(2.0 * std::sqrt(2.0 * var));
    }
  } else {
    const Status s = ReadTsv(path, &points, &labels, &label_names, &header);
    if (!s.ok()) {
      std::fprintf(stderr, "qt_accuracy: %s\n", s.message().c_str());
      return EXIT_FAILURE;
    }
    if (diameter < 0 && header.count("diameter")) diameter = std::strtof(header["diameter"].c_str(), nullptr);
    if (merge < 0 && header.count("merge")) merge = std::strtof(header["merge"].c_str(), nullptr);
    if (diameter < 0) {
      const Status e = EstimateMaxDiameter(points, &diameter);
      if (!e.ok()) return std::fprintf(stderr, "qt_accuracy: %s\n", e.message().c_str()), 1;
    }
  }
  if (merge < 0) merge = DefaultMergeDiameter(diameter);
  const int label_count = int(std::set<int32_t>(labels.begin(), labels.end()).size());
  if (k <= 0) k = label_count;
  std::printf("segments %lld  dim %lld  labels %d  diameter %.4f  merge %.4f", (long long)points.rows(),
              (long long)points.cols(), label_count, diameter, merge);
  if (header.count("patterns")) std::printf("  index patterns %s", header["patterns"].c_str());
  std::printf("\n");
  const Status s = Compare(points, labels, label_names, diameter, merge, k, seed, show);
  if (!s.ok()) {
    std::fprintf(stderr, "qt_accuracy: %s\n", s.message().c_str());
    return EXIT_FAILURE;
  }
  return EXIT_SUCCESS;
}
