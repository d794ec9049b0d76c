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
//  6. Seeds whose growths reach the same member set share one state from then
//     on (qt_growth.h): the later one becomes a follower of the earlier, with
//     its own heap entry (its key differs only in the seed) but the leader's
//     state and bound. Every follower's set is a prefix of the leader's, so a
//     take that resets the leader also concerns the followers, which are reset
//     with it; when the leader's candidate is taken, they leave with it.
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
        leader_(n_), followers_(n_), growth_(n_),
        context_{&points_, &graph_, &pool_, threshold2, &shared_, &version_} {
    for (uint32_t p = 0; p < n_; ++p) {
      neighbour_bound_[p] = static_cast<uint32_t>(graph.neighbors(p).size()) + 1;
      ++core_bound_[p];
      leader_[p] = p;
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
        remaining -= State(top.seed).size();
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

  // The growth state p's candidate is computed in: its own or its leader's.
  QtGrowth& State(uint32_t p) { return growth_[leader_[p]]; }
  const QtGrowth& State(uint32_t p) const { return growth_[leader_[p]]; }

  // The tightest upper bound known on p's candidate size (its exact size once
  // its growth is complete).
  uint32_t Bound(uint32_t p) const {
    const uint32_t general = std::min(neighbour_bound_[p], core_bound_[p]);
    const QtGrowth& g = State(p);
    return g.started() ? std::min(general, g.bound()) : general;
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

  // One growth to run for a batch: a state and the lowest seed that uses it
  // (the most permissive key to grow it for).
  struct Job {
    uint32_t leader;
    uint32_t key_seed;
    internal::GrowResult result;
  };

  // Grows the states of `batch` (in parallel, each once) until each is complete,
  // cannot beat the best exact candidate, or meets another growth's set; then
  // joins the ones that met, records the sets passed, and queues every seed again.
  void Evaluate(const std::vector<uint32_t>& batch) {
    const QtKey beat = BestExact();
    std::vector<Job> jobs;
    for (uint32_t s : batch) {
      const uint32_t l = leader_[s];
      auto it = std::find_if(jobs.begin(), jobs.end(), [&](const Job& j) { return j.leader == l; });
      if (it == jobs.end()) jobs.push_back({l, s, {}});
      else it->key_seed = std::min(it->key_seed, s);
    }
    const size_t workers = std::min<size_t>(threads_, jobs.size());
    if (rows_.size() < workers) rows_.resize(workers, std::vector<float>(n_, internal::kNoEdge));
    auto work = [&](size_t first, size_t stride) {
      for (size_t i = first; i < jobs.size(); i += stride) {
        internal::Grow(context_, jobs[i].leader, jobs[i].key_seed, beat, &growth_[jobs[i].leader],
                       &rows_[first], &jobs[i].result);
      }
    };
    std::vector<std::thread> threads;
    for (size_t t = 1; t < workers; ++t) threads.emplace_back(work, t, workers);
    work(0, workers);
    for (std::thread& th : threads) th.join();
    for (Job& job : jobs) {
      stats_->growth_steps += job.result.steps;
      if (job.result.met && Join(job.leader, job.result.other)) continue;
      for (const auto& [hash, size] : job.result.passed) {
        shared_[hash] = internal::SharedSet{job.leader, version_[job.leader], size};
      }
    }
    for (uint32_t s : batch) {
      const bool complete = State(s).complete();
      ++(complete ? stats_->evaluations : stats_->abandoned);
      const Entry entry{Bound(s), s, version_[s], complete};
      heap_.push(entry);
      if (complete) exact_.push(entry);
    }
  }

  // Makes `leader` and its followers followers of `other.owner` when the
  // owner's first other.size picks are exactly leader's members (a hash match
  // is only a hint). Returns whether it did.
  bool Join(uint32_t leader, const internal::SharedSet& other) {
    const uint32_t owner = other.owner;
    if (!pool_[owner] || version_[owner] != other.version || leader_[owner] != owner ||
        !internal::SamePrefix(growth_[owner], growth_[leader], other.size)) {
      return false;
    }
    ++stats_->shared;
    growth_[leader].Reset();
    ++version_[leader];  // its table entries and heap entries described its own state
    for (uint32_t f : followers_[leader]) {
      leader_[f] = owner;
      followers_[owner].push_back(f);
    }
    std::vector<uint32_t>().swap(followers_[leader]);
    leader_[leader] = owner;
    followers_[owner].push_back(leader);
    return true;
  }

  // Back to its own (empty) state and the general bounds, in the heap again.
  void Detach(uint32_t p, std::vector<uint32_t>* reset) {
    leader_[p] = p;
    ++version_[p];
    reset->push_back(p);
  }

  // Emits the candidate of `seed` and takes its points out of the pool.
  Cluster Take(uint32_t seed) {
    Cluster cluster;
    const uint32_t leader = leader_[seed];
    for (const internal::Member& m : growth_[leader].members) cluster.members.push_back(m.point);
    for (uint32_t x : cluster.members) pool_[x] = 0;
    std::vector<uint32_t> reset;
    for (uint32_t x : cluster.members) {
      // x's state is gone; its followers outside the cluster lose it too.
      growth_[x].Reset();
      leader_[x] = x;
      for (uint32_t f : followers_[x]) {
        if (pool_[f]) Detach(f, &reset);
      }
      std::vector<uint32_t>().swap(followers_[x]);
      for (uint32_t p : graph_.neighbors(x)) {
        if (!pool_[p]) continue;
        --neighbour_bound_[p];
        QtGrowth& g = growth_[p];
        if (!g.started()) continue;
        if (g.Contains(x)) {
          // A growth that picked x no longer holds, for its followers neither:
          // back to the general bounds.
          g.Reset();
          Detach(p, &reset);
          for (uint32_t f : followers_[p]) {
            if (pool_[f]) Detach(f, &reset);
          }
          std::vector<uint32_t>().swap(followers_[p]);
          ++stats_->invalidations;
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
  std::vector<uint32_t> version_;          // bumped when a seed's state is reset or handed over
  std::vector<uint32_t> leader_;           // whose state a seed's candidate is grown in
  std::vector<std::vector<uint32_t>> followers_;  // of each leader
  std::vector<QtGrowth> growth_;           // each leader's stored growth
  internal::ShareTable shared_;            // member sets passed by live growths
  std::vector<std::vector<float>> rows_;   // Grow's scratch row, one per worker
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
