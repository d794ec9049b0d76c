// Fast QT clustering with the exact result of the plain rule (qt_cluster.h).
//
// Each round's winner is the candidate with the largest key (size, then lowest
// seed) over the pool. The driver proves which one it is while growing as
// little as it can. Why each piece keeps the answer exact:
//  1. A candidate seeded at p lies inside p's radius-max_diameter neighbourhood
//     and is a clique of the threshold graph (neighbor_graph.h): every pair is
//     an edge. So growing uses edge lists only.
//  2. Upper bounds on a seed's candidate size: its remaining neighbours + 1, its
//     core number + 1 (CoreNumbers: a clique of size k sits in a (k-1)-core, and
//     removing points never raises a core number, so the first ones stay valid),
//     and members + alive of a partial growth (qt_growth.h), which stays valid
//     as unpicked points leave (each leaving alive point is counted off).
//  3. Candidates sit in a max-heap keyed by (bound or exact size, -seed). An
//     exact entry at the top is the true winner: every other entry's true key is
//     no larger than its heap key. Stale entries (seed taken, or its state reset)
//     are skipped; an entry whose bound has fallen since is pushed back lower.
//  4. A bound at the top is grown only until its bound can no longer beat the
//     best exact candidate known (a second lazy heap of exact entries): then it
//     cannot win this round, and it goes back with the tighter bound, its state
//     kept. Later it resumes where it stopped (qt_growth.h: removing unpicked
//     points leaves the growth so far unchanged), so no step is done twice while
//     the state holds.
//  5. Removing a point the growth never picked leaves it unchanged, so a state
//     (complete or partial) is reset only when one of its own members is taken.
//     (A reset candidate may then grow or shrink: greedy growth is not monotone,
//     which is why the general bounds, not the old size, go back into the heap.)
// Bounds at the top of the heap are grown in batches across threads against the
// best exact key known before the batch. Every bound is valid and every exact
// size is exact whatever the batch, so the thread count changes the work done,
// never the clusters.
#include <algorithm>
#include <chrono>
#include <queue>
#include <thread>

#include "engine/pattern/neighbor_graph.h"
#include "engine/pattern/qt_growth.h"
#include "engine/pattern/qt_internal.h"

namespace motiondb::pattern {
namespace {

using internal::QtGrowth;
using internal::QtKey;

struct Entry {
  uint32_t size;     // exact size or an upper bound
  uint32_t seed;
  uint32_t version;  // stale when != FastQt::version_[seed]
  bool exact;
  // Max-heap order: larger size first, then lower seed.
  bool operator<(const Entry& o) const { return size != o.size ? size < o.size : seed > o.seed; }
};

class FastQt {
 public:
  FastQt(const PointSet& points, const NeighborGraph& graph, float threshold2, int threads,
         QtStats* stats)
      : points_(points), graph_(graph), threads_(threads), stats_(stats), n_(points.size()),
        pool_(n_, 1), neighbour_bound_(n_), core_bound_(CoreNumbers(graph)), version_(n_, 0),
        growth_(n_),
        context_{&points_, &graph_, &pool_, threshold2} {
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
        remaining -= static_cast<uint32_t>(growth_[top.seed].members.size());
        out.push_back(Take(top.seed));
      } else if (Bound(top.seed) < top.size) {
        heap_.push({Bound(top.seed), top.seed, top.version, false});
      } else {
        Evaluate(CollectBatch(top));
      }
    }
    return out;
  }

 private:
  bool Stale(const Entry& e) const { return !pool_[e.seed] || e.version != version_[e.seed]; }

  // The tightest upper bound known on p's candidate size (its exact size once
  // its growth is complete).
  uint32_t Bound(uint32_t p) const {
    const uint32_t general = std::min(neighbour_bound_[p], core_bound_[p]);
    return growth_[p].started() ? std::min(general, growth_[p].bound()) : general;
  }

  // The key of the best exact candidate in the pool (size 0 when none).
  QtKey BestExact() {
    while (!exact_.empty() && Stale(exact_.top())) exact_.pop();
    if (exact_.empty()) return {};
    return {exact_.top().size, exact_.top().seed};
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

  // Grows the candidates of `batch` (in parallel) until each is complete or
  // cannot beat the best exact candidate, and queues them again.
  void Evaluate(const std::vector<uint32_t>& batch) {
    const QtKey beat = BestExact();
    std::vector<uint64_t> steps(batch.size(), 0);
    auto work = [&](size_t first, size_t stride) {
      for (size_t i = first; i < batch.size(); i += stride) {
        steps[i] = internal::Grow(context_, batch[i], beat, &growth_[batch[i]]);
      }
    };
    const size_t workers = std::min<size_t>(threads_, batch.size());
    std::vector<std::thread> threads;
    for (size_t t = 1; t < workers; ++t) threads.emplace_back(work, t, workers);
    work(0, workers);
    for (std::thread& th : threads) th.join();
    for (size_t i = 0; i < batch.size(); ++i) {
      const uint32_t s = batch[i];
      stats_->growth_steps += steps[i];
      const bool complete = growth_[s].complete();
      ++(complete ? stats_->evaluations : stats_->abandoned);
      const Entry entry{Bound(s), s, version_[s], complete};
      heap_.push(entry);
      if (complete) exact_.push(entry);
    }
  }

  // Emits the candidate of `seed` and takes its points out of the pool.
  Cluster Take(uint32_t seed) {
    Cluster cluster;
    cluster.members = std::move(growth_[seed].members);
    for (uint32_t x : cluster.members) pool_[x] = 0;
    std::vector<uint32_t> reset;
    for (uint32_t x : cluster.members) {
      growth_[x].Reset();
      for (uint32_t p : graph_.neighbors(x)) {
        if (!pool_[p]) continue;
        --neighbour_bound_[p];
        QtGrowth& g = growth_[p];
        if (!g.started()) continue;
        if (std::binary_search(g.members.begin(), g.members.end(), x)) {
          // A growth that picked x no longer holds: back to the general bounds.
          g.Reset();
          ++version_[p];
          ++stats_->invalidations;
          reset.push_back(p);
        } else if (std::binary_search(g.alive.begin(), g.alive.end(), x,
                                      [](const auto& a, const auto& b) {
                                        return Point(a) < Point(b);
                                      })) {
          --g.alive_in_pool;  // an unpicked point left: the growth so far holds
        }
      }
    }
    for (uint32_t p : reset) heap_.push({Bound(p), p, version_[p], false});
    internal::SetMedoid(points_, &cluster);
    return cluster;
  }

  static uint32_t Point(uint32_t p) { return p; }
  static uint32_t Point(const internal::AlivePoint& a) { return a.point; }

  const PointSet& points_;
  const NeighborGraph& graph_;
  const int threads_;
  QtStats* stats_;
  const uint32_t n_;
  std::vector<char> pool_;                // 1 while a point is not yet in a cluster
  std::vector<uint32_t> neighbour_bound_;  // remaining neighbours + 1
  std::vector<uint32_t> core_bound_;       // core number in the full graph + 1
  std::vector<uint32_t> version_;          // bumped when a seed's growth is reset
  std::vector<QtGrowth> growth_;           // each seed's stored growth
  internal::GrowContext context_;
  std::priority_queue<Entry> heap_;        // every seed in the pool, bound or exact
  std::priority_queue<Entry> exact_;       // the exact candidates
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
  *clusters = FastQt(points, graph, threshold2, threads, &stats).Run();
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
