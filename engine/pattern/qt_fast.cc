// Fast QT clustering with the exact result of the plain rule (qt_cluster.h).
//
// Three facts make it fast without changing the answer:
//  1. A candidate seeded at p lies inside p's radius-max_diameter neighbourhood
//     and all its pairs are edges of the threshold graph (neighbor_graph.h), so
//     growing a candidate is set intersection over sorted edge lists.
//  2. The remaining neighbourhood size + 1 bounds a candidate's size from above
//     and only shrinks. Candidates sit in a max-heap keyed by (size, -seed) that
//     holds either such a bound or the exact size; a bound that reaches the top
//     is made exact, and an exact entry at the top is the true winner, since
//     every other entry's true key is no larger than its heap key.
//  3. Removing a point the greedy growth never picked leaves the growth
//     unchanged (it was never the arg-min, so every step picks the same point).
//     So an exact candidate stays valid until one of its own members is taken;
//     only then is it put back as a bound. (Its size may then grow or shrink:
//     greedy growth is not monotone, which is why a bound, not the old size, goes
//     back into the heap.)
// Bounds at the top of the heap are made exact in batches across threads; each
// is a pure function of the pool, so the batch size changes work, not results.
#include <algorithm>
#include <chrono>
#include <queue>
#include <thread>

#include "engine/pattern/neighbor_graph.h"
#include "engine/pattern/qt_internal.h"

namespace motiondb::pattern {
namespace {

struct Alive {
  uint32_t point;
  float key;  // largest squared distance to a member so far
};

// Per-thread scratch of GrowCandidate: the alive list and a stamped copy of
// the newest member's edges (so each alive point finds its edge in O(1)).
struct GrowScratch {
  std::vector<Alive> alive;
  std::vector<uint32_t> stamp;
  std::vector<float> edge_d2;
  uint32_t clock = 0;
};

// Grows the candidate of `seed` over the points with pool[p] != 0 into
// *members (ascending).
void GrowCandidate(const NeighborGraph& graph, const std::vector<char>& pool, uint32_t seed,
                   GrowScratch* scratch, std::vector<uint32_t>* members) {
  std::vector<Alive>& alive = scratch->alive;
  if (scratch->stamp.size() != pool.size()) {
    scratch->stamp.assign(pool.size(), 0);
    scratch->edge_d2.assign(pool.size(), 0.0f);
    scratch->clock = 0;
  }
  alive.clear();
  {
    const auto nb = graph.neighbors(seed);
    const auto d2 = graph.squared_distances(seed);
    for (size_t i = 0; i < nb.size(); ++i) {
      if (pool[nb[i]]) alive.push_back({nb[i], d2[i]});
    }
  }
  members->assign(1, seed);
  // Index in alive of the arg-min (key, point); alive is sorted by point, so a
  // strict `<` keeps the lowest index among equal keys.
  size_t best = 0;
  for (size_t i = 1; i < alive.size(); ++i) {
    if (alive[i].key < alive[best].key) best = i;
  }
  while (!alive.empty()) {
    const uint32_t m = alive[best].point;
    members->push_back(m);
    if (++scratch->clock == 0) {  // wrapped: clear the stamps once
      std::fill(scratch->stamp.begin(), scratch->stamp.end(), 0);
      scratch->clock = 1;
    }
    const uint32_t now = scratch->clock;
    const auto nb = graph.neighbors(m);
    const auto d2 = graph.squared_distances(m);
    for (size_t j = 0; j < nb.size(); ++j) {
      scratch->stamp[nb[j]] = now;
      scratch->edge_d2[nb[j]] = d2[j];
    }
    // Keep the alive points adjacent to m (the others are farther than
    // max_diameter from it), raising their keys; find the next arg-min on the way.
    size_t out = 0, next = 0;
    for (size_t i = 0; i < alive.size(); ++i) {
      const uint32_t q = alive[i].point;
      if (i == best || scratch->stamp[q] != now) continue;
      const Alive kept{q, std::max(alive[i].key, scratch->edge_d2[q])};
      if (out > 0 && kept.key < alive[next].key) next = out;
      alive[out++] = kept;
    }
    alive.resize(out);
    best = next;
  }
  std::sort(members->begin(), members->end());
}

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
  FastQt(const PointSet& points, const NeighborGraph& graph, int threads, QtStats* stats)
      : points_(points), graph_(graph), threads_(threads), stats_(stats), n_(points.size()),
        pool_(n_, 1), bound_(n_), version_(n_, 0), path_(n_, 0), candidate_(n_),
        scratch_(threads) {
    for (uint32_t p = 0; p < n_; ++p) {
      bound_[p] = static_cast<uint32_t>(graph.neighbors(p).size()) + 1;
      heap_.push({bound_[p], p, 0, false});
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
        remaining -= static_cast<uint32_t>(candidate_[top.seed].size());
        out.push_back(Take(top.seed));
      } else if (bound_[top.seed] < top.size) {
        heap_.push({bound_[top.seed], top.seed, top.version, false});
      } else {
        Evaluate(CollectBatch(top));
      }
    }
    return out;
  }

 private:
  bool Stale(const Entry& e) const { return !pool_[e.seed] || e.version != version_[e.seed]; }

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
      if (bound_[e.seed] < e.size) {
        heap_.push({bound_[e.seed], e.seed, e.version, false});
      } else {
        batch.push_back(e.seed);
      }
    }
    return batch;
  }

  // Grows the candidates of `batch` (in parallel) and queues them as exact.
  void Evaluate(const std::vector<uint32_t>& batch) {
    auto work = [&](size_t t, size_t stride) {
      for (size_t i = t; i < batch.size(); i += stride) {
        GrowCandidate(graph_, pool_, batch[i], &scratch_[t], &candidate_[batch[i]]);
      }
    };
    const size_t workers = std::min<size_t>(threads_, batch.size());
    std::vector<std::thread> threads;
    for (size_t t = 1; t < workers; ++t) threads.emplace_back(work, t, workers);
    work(0, workers);
    for (std::thread& th : threads) th.join();
    stats_->evaluations += batch.size();
    for (uint32_t s : batch) {
      path_[s] = 1;
      heap_.push({static_cast<uint32_t>(candidate_[s].size()), s, version_[s], true});
    }
  }

  // Emits the candidate of `seed` and takes its points out of the pool.
  Cluster Take(uint32_t seed) {
    Cluster cluster;
    cluster.members = std::move(candidate_[seed]);
    for (uint32_t x : cluster.members) pool_[x] = 0;
    std::vector<uint32_t> invalidated;
    for (uint32_t x : cluster.members) {
      std::vector<uint32_t>().swap(candidate_[x]);
      for (uint32_t p : graph_.neighbors(x)) {
        if (!pool_[p]) continue;
        --bound_[p];
        // A grown candidate that loses a member no longer holds:
        // back to the neighbourhood bound.
        if (path_[p] && std::binary_search(candidate_[p].begin(), candidate_[p].end(), x)) {
          path_[p] = 0;
          ++version_[p];
          ++stats_->invalidations;
          std::vector<uint32_t>().swap(candidate_[p]);
          invalidated.push_back(p);
        }
      }
    }
    for (uint32_t p : invalidated) heap_.push({bound_[p], p, version_[p], false});
    internal::SetMedoid(points_, &cluster);
    return cluster;
  }

  const PointSet& points_;
  const NeighborGraph& graph_;
  const int threads_;
  QtStats* stats_;
  const uint32_t n_;
  std::vector<char> pool_;         // 1 while a point is not yet in a cluster
  std::vector<uint32_t> bound_;    // remaining neighbours + 1
  std::vector<uint32_t> version_;  // bumped when a seed's candidate dies
  std::vector<char> path_;         // candidate_[p] holds p's current candidate
  std::vector<std::vector<uint32_t>> candidate_;
  std::vector<GrowScratch> scratch_;  // one per worker
  std::priority_queue<Entry> heap_;
};

}  // namespace

Status QtCluster(const Eigen::MatrixXf& matrix, float max_diameter,
                 std::vector<Cluster>* clusters, const QtOptions& options) {
  MOTIONDB_RETURN_IF_ERROR(internal::CheckQtInput(matrix, max_diameter));
  const PointSet points(matrix);
  const int threads = internal::ThreadCount(options);
  const auto start = std::chrono::steady_clock::now();
  const NeighborGraph graph(points, internal::SquaredThreshold(max_diameter), threads);
  const auto graph_done = std::chrono::steady_clock::now();
  QtStats stats;
  *clusters = FastQt(points, graph, threads, &stats).Run();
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
