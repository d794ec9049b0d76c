// Fast QT clustering with the exact result of the plain rule (qt_cluster.h).
//
// Each round's winner is the candidate with the largest key (size, then lowest
// seed) over the pool. The driver proves which one it is while building as few
// candidates as it can. Why each piece keeps the answer exact:
//  1. A candidate seeded at p lies inside p's radius-max_diameter neighbourhood
//     (the first point beyond it cannot fit with p) and is a clique of the
//     threshold graph (neighbor_graph.h), whose lists are already in the order
//     the rule offers points: nearest first, ties by index.
//  2. Upper bounds on a seed's candidate size that hold as points leave the
//     pool: its remaining neighbours + 1, and its core number + 1 (CoreNumbers:
//     a clique of size k sits in a (k-1)-core, and removing points never raises
//     a core number).
//  3. Candidates sit in a max-heap keyed by (bound or exact size, -seed). An
//     exact entry at the top is the true winner: every other entry's true key is
//     no larger than its heap key. Stale entries (seed taken or candidate reset)
//     are skipped; an entry whose bound has fallen since is pushed back lower.
//  4. A seed whose bound reaches the top is first probed (CandidateBuilder): a
//     pass that compares each new point with only a few members, the likeliest
//     to be too far, and so finds most misfits; the points before the first
//     one it finds bound the candidate. Only a probed seed that reaches the top
//     again is built in full. Where candidates are many and similar, most
//     seeds then fall below the winner for a fraction of a build.
//  5. A candidate reads only the pool points of its seed's list up to the first
//     that did not fit (its reach). Taking a point beyond the reach leaves it
//     exactly as it was, so it stays exact; taking one within the reach resets
//     it to the general bounds (its size may then grow or shrink). A probe's
//     bound holds while its misfit and that one's partner stay in the pool;
//     each point taken before the misfit lowers it by one.
//  6. Building a candidate checks a new point only against the members it could
//     be too far from: by the triangle inequality, members whose distance to the
//     seed plus the new point's stays below the diameter (less a margin for
//     rounding) are within it. The margin makes the shortcut prove only what the
//     plain comparison would find, so it saves work without changing a result.
//     The comparisons left read the threshold graph's adjacency bits when their
//     memory is within QtOptions' budget, else compute the distances.
// Seeds at the top of the heap are probed or built in batches across threads;
// every bound is valid and every exact size exact whatever the batch, so the
// thread count changes the work done, never the clusters.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>

#include "engine/core/parallel.h"
#include "engine/pattern/neighbor_graph.h"
#include "engine/pattern/qt_internal.h"

namespace motiondb::pattern {
namespace {

// The shortcut's rounding margin: canonical float squared distances err by less
// than dim * 2^-24 relative (under 3e-5 for the 400-odd coordinates of the
// largest descriptors), so a float sum of two distances at most 0.99 of the
// diameter proves the third distance within it in the floats the plain rule
// compares. Below kShortcutMinThreshold2 squared differences could underflow
// and the relative bound would not hold, so every member is checked there.
constexpr float kTriangleMargin = 0.99f;
constexpr float kShortcutMinThreshold2 = 1e-20f;

// Where a candidate stopped reading its seed's list: the first pool point that
// did not fit, by (squared distance to the seed, index); past the end when the
// whole list fitted.
struct Reach {
  float d2 = std::numeric_limits<float>::infinity();
  uint32_t point = std::numeric_limits<uint32_t>::max();
  bool Covers(float x_d2, uint32_t x) const { return x_d2 < d2 || (x_d2 == d2 && x <= point); }
};

// What reading a seed's list found: where the candidate stops and how large it
// is, or, for a probe that skipped comparisons, an upper bound on its size.
struct Scan {
  Reach reach;           // the first point found not to fit (end: none)
  uint32_t partner = 0;  // a member it is too far from (the seed when none)
  uint32_t size = 0;     // points before the reach, the seed included
  bool exact = true;     // every comparison the rule needs was made
};

// Builds the candidate of `seed` over the pool. Members come out in the order
// they joined, with their distances to the seed (ascending) beside them.
//
// A probe compares each new point with at most `max_checks` of the members the
// shortcut leaves, the farthest from the seed first (the likeliest to be too
// far). Its members are then the points before the first misfit it found, which
// the candidate cannot pass: their count bounds the candidate's size.
class CandidateBuilder {
 public:
  // `bits`, when given, answers the comparisons instead of distances.
  CandidateBuilder(const PointSet& points, const NeighborGraph& graph,
                   const AdjacencyBits* bits, const std::vector<char>& pool, float threshold2)
      : points_(points), graph_(graph), bits_(bits), pool_(pool), threshold2_(threshold2),
        safe_sum_(threshold2 >= kShortcutMinThreshold2
                      ? kTriangleMargin * std::sqrt(threshold2)
                      : -1.0f) {}

  Scan Build(uint32_t seed, size_t max_checks, std::vector<uint32_t>* members,
             uint64_t* checks) {
    members->clear();
    to_seed_.clear();
    rows_.clear();
    AddMember(seed, 0.0f, members);
    Scan scan;
    scan.partner = seed;
    const int pd = points_.padded_dim();
    const std::span<const uint32_t> near = graph_.neighbors(seed);
    const std::span<const float> near_d2 = graph_.squared_distances(seed);
    for (size_t i = 0; i < near.size(); ++i) {
      const uint32_t q = near[i];
      if (!pool_[q]) continue;
      const float dq = std::sqrt(near_d2[i]);
      // Members [0, safe) lie within safe_sum_ - dq of the seed: within the
      // diameter of q. The others are compared, the farthest first.
      const size_t safe = static_cast<size_t>(
          std::upper_bound(to_seed_.begin(), to_seed_.end(), safe_sum_ - dq) - to_seed_.begin());
      const size_t first = members->size() - std::min(members->size() - safe, max_checks);
      if (first > safe) scan.exact = false;
      const float* q_row = points_.row(q);
      for (size_t j = members->size(); j-- > first;) {
        ++*checks;
        float d2;
        if (bits_ != nullptr ? !bits_->Adjacent(q, (*members)[j])
                             : !SquaredDistanceWithin(q_row, &rows_[j * pd], pd, threshold2_, &d2)) {
          scan.reach = Reach{near_d2[i], q};
          scan.partner = (*members)[j];
          scan.size = static_cast<uint32_t>(members->size());
          return scan;
        }
      }
      AddMember(q, dq, members);
    }
    scan.size = static_cast<uint32_t>(members->size());
    return scan;
  }

 private:
  const PointSet& points_;
  const NeighborGraph& graph_;
  const AdjacencyBits* bits_;
  const std::vector<char>& pool_;
  const float threshold2_;
  // Members' rows are copied side by side so that comparing a new point with
  // them streams through memory instead of jumping across the whole set.
  void AddMember(uint32_t p, float to_seed, std::vector<uint32_t>* members) {
    members->push_back(p);
    to_seed_.push_back(to_seed);
    if (bits_ == nullptr) rows_.insert(rows_.end(), points_.row(p), points_.row(p) + points_.padded_dim());
  }

  const float safe_sum_;        // negative: the shortcut is off
  std::vector<float> to_seed_;  // distance of each member to the seed
  std::vector<float> rows_;     // each member's padded row, in joining order
};

// Comparisons per new point in a probe. On qt_bench's 100k points, 4 / 8 / 16
// left 15.2k / 9.3k / 5.6k seeds to build in full, for 185 / 207 / 303 M
// comparisons in all, and clustering after the graph took 5.1 / 4.1 / 4.5 s;
// without probes, 5.5 G comparisons and 28 s. 4,000 crowded head segments
// take 2.5-2.6 s with any of them.
constexpr size_t kProbeChecks = 8;

struct Entry {
  uint32_t size;     // exact size or an upper bound
  uint32_t seed;
  uint32_t version;  // stale when != FastQt::version_[seed]
  bool exact;
  // Max-heap order: larger size first, then lower seed.
  bool operator<(const Entry& o) const { return size != o.size ? size < o.size : seed > o.seed; }
};

// What the driver knows of a seed's candidate beyond the general bounds.
enum class Known : uint8_t { kBounds, kProbed, kExact };

class FastQt {
 public:
  FastQt(const PointSet& points, const NeighborGraph& graph, float threshold2, int threads,
         uint64_t bits_budget, QtStats* stats)
      : points_(points), graph_(graph), threshold2_(threshold2), threads_(threads),
        stats_(stats), n_(points.size()), pool_(n_, 1), neighbour_bound_(n_),
        core_bound_(CoreNumbers(graph)), version_(n_, 0), known_(n_, Known::kBounds),
        scan_(n_), bits_(graph, bits_budget) {
    for (int t = 0; t < threads_; ++t) {
      builders_.emplace_back(points_, graph_, Bits(), pool_, threshold2_);
    }
    members_.resize(threads_);
    for (uint32_t p = 0; p < n_; ++p) {
      neighbour_bound_[p] = static_cast<uint32_t>(graph.neighbors(p).size()) + 1;
      ++core_bound_[p];
      heap_.push({Bound(p), p, 0, false});
    }
  }

  std::vector<Cluster> Run() {
    std::vector<Cluster> out;
    uint32_t remaining = n_;
    while (remaining > 0) {
      const Entry top = heap_.top();
      heap_.pop();
      if (Stale(top)) continue;
      if (top.exact) {
        out.push_back(Take(top.seed));
        remaining -= static_cast<uint32_t>(out.back().members.size());
      } else if (Bound(top.seed) < top.size) {
        heap_.push({Bound(top.seed), top.seed, top.version, false});
      } else {
        Evaluate(CollectBatch(top));
      }
    }
    return out;
  }

 private:
  const AdjacencyBits* Bits() const { return bits_.available() ? &bits_ : nullptr; }

  bool Stale(const Entry& e) const { return !pool_[e.seed] || e.version != version_[e.seed]; }

  // The tightest upper bound known on p's candidate size (its size when exact).
  uint32_t Bound(uint32_t p) const {
    const uint32_t general = std::min(neighbour_bound_[p], core_bound_[p]);
    return known_[p] == Known::kBounds ? general : std::min(general, scan_[p].size);
  }

  // `first` and the next current bounds at the top of the heap, up to a batch
  // that keeps every thread busy.
  std::vector<uint32_t> CollectBatch(const Entry& first) {
    // 16 seeds per thread amortise starting the threads; with one thread the
    // batch is one seed, exactly the sequential order.
    const size_t limit = threads_ > 1 ? size_t(16) * threads_ : 1;
    std::vector<uint32_t> batch = {first.seed};
    while (batch.size() < limit && !heap_.empty()) {
      const Entry e = heap_.top();
      if (!Stale(e) && e.exact) break;
      heap_.pop();
      if (Stale(e)) continue;
      if (Bound(e.seed) < e.size) {
        heap_.push({Bound(e.seed), e.seed, e.version, false});
      } else {
        batch.push_back(e.seed);
      }
    }
    return batch;
  }

  // Probes the seeds of `batch` known only by bounds and builds the probed
  // ones, in parallel, and queues each with what it now knows.
  void Evaluate(const std::vector<uint32_t>& batch) {
    const size_t workers = std::min<size_t>(threads_, batch.size());
    std::vector<uint64_t> checks(workers, 0);
    auto work = [&](size_t first) {
      for (size_t i = first; i < batch.size(); i += workers) {
        const uint32_t s = batch[i];
        const size_t cap = known_[s] == Known::kBounds ? kProbeChecks : SIZE_MAX;
        scan_[s] = builders_[first].Build(s, cap, &members_[first], &checks[first]);
      }
    };
    RunOnThreads(workers, work);
    for (uint32_t s : batch) {
      ++(known_[s] == Known::kBounds ? stats_->probes : stats_->evaluations);
      known_[s] = scan_[s].exact ? Known::kExact : Known::kProbed;
      heap_.push({Bound(s), s, version_[s], scan_[s].exact});
    }
    for (uint64_t c : checks) stats_->checks += c;
  }

  // Emits the candidate of `seed` and takes its points out of the pool.
  Cluster Take(uint32_t seed) {
    Cluster cluster;
    builders_[0].Build(seed, SIZE_MAX, &cluster.members, &stats_->checks);
    for (uint32_t x : cluster.members) pool_[x] = 0;
    std::vector<uint32_t> reset;
    for (uint32_t x : cluster.members) {
      const std::span<const uint32_t> near = graph_.neighbors(x);
      const std::span<const float> near_d2 = graph_.squared_distances(x);
      for (size_t i = 0; i < near.size(); ++i) {
        const uint32_t p = near[i];
        if (!pool_[p]) continue;
        --neighbour_bound_[p];
        if (known_[p] == Known::kBounds) continue;
        // Distances are symmetric bit for bit, so x's distance to p is p's to x.
        Scan& scan = scan_[p];
        if (!scan.reach.Covers(near_d2[i], x)) continue;  // beyond what p read
        if (known_[p] == Known::kProbed && x != scan.reach.point && x != scan.partner) {
          --scan.size;  // one point fewer before the misfit, which still stops it
          continue;
        }
        known_[p] = Known::kBounds;
        ++version_[p];
        reset.push_back(p);
        ++stats_->invalidations;
      }
    }
    for (uint32_t p : reset) heap_.push({Bound(p), p, version_[p], false});
    std::sort(cluster.members.begin(), cluster.members.end());
    internal::SetMedoid(points_, &cluster);
    return cluster;
  }

  const PointSet& points_;
  const NeighborGraph& graph_;
  const float threshold2_;
  const int threads_;
  QtStats* stats_;
  const uint32_t n_;
  std::vector<char> pool_;                 // 1 while a point is not yet in a cluster
  std::vector<uint32_t> neighbour_bound_;  // remaining neighbours + 1
  std::vector<uint32_t> core_bound_;       // core number in the full graph + 1
  std::vector<uint32_t> version_;          // bumped when a seed's candidate is reset
  std::vector<Known> known_;
  std::vector<Scan> scan_;                 // the last probe or build of each seed
  std::priority_queue<Entry> heap_;        // every seed in the pool, bound or exact
  const AdjacencyBits bits_;
  // One builder and member list per worker, kept so that their buffers are
  // allocated once rather than for every seed.
  std::vector<CandidateBuilder> builders_;
  std::vector<std::vector<uint32_t>> members_;
};

}  // namespace

Status QtCluster(const Eigen::MatrixXf& matrix, float max_diameter,
                 std::vector<Cluster>* clusters, const QtOptions& options) {
  MOTIONDB_RETURN_IF_ERROR(internal::CheckQtInput(matrix, max_diameter));
  const PointSet points(matrix);
  const int threads = internal::ThreadCount(options);
  const auto start = std::chrono::steady_clock::now();
  const float threshold2 = internal::SquaredThreshold(max_diameter);
  const NeighborGraph graph(points, threshold2, threads);
  const auto graph_done = std::chrono::steady_clock::now();
  QtStats stats;
  // The default budget lets the bits take as much memory as the lists at most,
  // for comparisons that read one bit instead of two rows of coordinates.
  const uint64_t bits_budget = uint64_t{options.adjacency_bits_per_edge} * graph.edge_count() / 8;
  *clusters = FastQt(points, graph, threshold2, threads, bits_budget, &stats).Run();
  if (options.stats != nullptr) {
    stats.edges = graph.edge_count();
    stats.graph_seconds = std::chrono::duration<double>(graph_done - start).count();
    stats.cluster_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - graph_done).count();
    *options.stats = stats;
  }
  return Status::OK();
}

}  // namespace motiondb::pattern
