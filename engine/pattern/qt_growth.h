// QtGrowth: the greedy growth of one QT candidate (qt_cluster.h's rule), made
// resumable and abandonable, for the fast QT driver (qt_fast.cc).
//
// A growth from seed p is a state (members, alive): the points picked so far
// and the remaining points that could still join, each with its key (largest
// squared distance to a member). The next pick depends only on that state, and
// the state depends only on which points were picked. Two facts follow, and the
// driver's exactness rests on them:
//  * Removing from the pool a point that was never picked leaves every step up
//    to now unchanged (it was never the arg-min, and keys do not depend on other
//    alive points), so a stored state, with that point dropped from `alive`, is
//    exactly the state a restart would reach: Grow resumes instead of
//    restarting. A state that lost a picked member must be reset.
//  * members + alive only shrinks as the growth goes on, and bounds the final
//    size from above. Grow stops as soon as that bound can no longer beat the
//    key of a known exact candidate (`beat`), leaving the state to resume later.
//
// Ownership: a QtGrowth owns its vectors.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/pattern/neighbor_graph.h"
#include "engine/pattern/point_set.h"

namespace motiondb::pattern::internal {

// A candidate's place in QT's order: larger size first, then lower seed.
struct QtKey {
  uint32_t size = 0;  // 0: no candidate (everything beats it)
  uint32_t seed = 0;
};
inline bool Beats(uint32_t size, uint32_t seed, const QtKey& k) {
  return size > k.size || (size == k.size && seed < k.seed);
}

struct AlivePoint {
  uint32_t point;
  float key;  // largest squared distance to a member so far
};

struct QtGrowth {
  std::vector<uint32_t> members;   // sorted ascending whenever Grow returns
  std::vector<AlivePoint> alive;   // sorted by point; may hold points since taken
  uint32_t alive_in_pool = 0;      // entries of `alive` still in the pool
  bool started() const { return !members.empty(); }
  bool complete() const { return started() && alive_in_pool == 0; }
  uint32_t bound() const { return static_cast<uint32_t>(members.size()) + alive_in_pool; }
  void Reset() {
    std::vector<uint32_t>().swap(members);
    std::vector<AlivePoint>().swap(alive);
    alive_in_pool = 0;
  }
};

// What a growth reads: the points, the threshold graph and the pool.
struct GrowContext {
  const PointSet* points;
  const NeighborGraph* graph;
  const std::vector<char>* pool;  // pool[p] != 0 while p is not in a cluster
  float threshold2;
};

// Starts (if *growth is empty) or resumes the growth of `seed` and runs it until
// it is complete or its bound no longer beats `beat`. Returns the greedy steps
// taken (each the pick of one member).
// Each call touches only *growth, so calls on distinct growths may run
// concurrently while the pool does not change.
uint64_t Grow(const GrowContext& context, uint32_t seed, const QtKey& beat, QtGrowth* growth);

}  // namespace motiondb::pattern::internal
