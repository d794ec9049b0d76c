// QtGrowth: the greedy growth of one QT candidate (qt_cluster.h's rule), made
// resumable, abandonable and shareable, for the fast QT driver (qt_fast.cc).
//
// A growth from seed p is a state (members, alive): the points picked so far
// and the remaining points that could still join, each with its key (largest
// squared distance to a member). The next pick depends only on the member set
// (keys, the alive set and the tie-break by point index are functions of it),
// and the driver's exactness rests on three consequences:
//  * Removing from the pool a point that was never picked leaves every step up
//    to now unchanged (it was never the arg-min, and keys do not depend on other
//    alive points), so a stored state, with that point dropped from `alive`, is
//    exactly the state a restart would reach: Grow resumes instead of
//    restarting. A state that lost a picked member must be reset.
//  * members + alive only shrinks as the growth goes on, and bounds the final
//    size from above. Grow stops as soon as that bound can no longer beat the
//    key of a known exact candidate (`beat`), leaving the state to resume later.
//  * Two growths whose member sets coincide after k picks continue identically
//    and end in the same candidate. Grow reports when its set equals a set that
//    another live growth passed through (ShareTable), so the driver can drop one
//    of the two and let both seeds share the other's state.
// One shortcut skips greedy steps without changing the result: once every
// member and alive point lies within max_diameter / 2 of the seed (with a
// margin for rounding), every pair is within max_diameter, so every alive point
// joins; they are added at once.
//
// Ownership: a QtGrowth owns its vectors.
#pragma once

#include <cstdint>
#include <limits>
#include <unordered_map>
#include <utility>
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

struct Member {
  uint32_t point;
  uint32_t step;  // how many members were picked before it (the seed: 0)
};

struct QtGrowth {
  std::vector<Member> members;     // sorted by point whenever Grow returns
  std::vector<AlivePoint> alive;   // sorted by point; may hold points since taken
  uint32_t alive_in_pool = 0;      // entries of `alive` still in the pool
  uint64_t set_hash = 0;           // SetHash of the members
  float max_member_key = 0.0f;     // largest key a member had when picked
  uint32_t next_ball_check = 0;    // try the shortcut when alive shrinks to this
  bool started() const { return !members.empty(); }
  bool complete() const { return started() && alive_in_pool == 0; }
  uint32_t size() const { return static_cast<uint32_t>(members.size()); }
  uint32_t bound() const { return size() + alive_in_pool; }
  // The member `point`, or nullptr (binary search: members are sorted by point).
  const Member* Find(uint32_t point) const;
  bool Contains(uint32_t point) const { return Find(point) != nullptr; }
  void Reset() {
    std::vector<Member>().swap(members);
    std::vector<AlivePoint>().swap(alive);
    alive_in_pool = 0;
    set_hash = 0;
    max_member_key = 0.0f;
    next_ball_check = 0;
  }
};

// An order-independent hash of a set of points: the sum of a mixed hash of
// each (so it is updated in O(1) per pick). Equal sets hash equally; the driver
// confirms every match member by member (SamePrefix), so collisions cost only
// a comparison.
uint64_t PointHash(uint32_t point);

// The member sets that live growths passed through, by hash: where a growth was
// (its seed, its version when recorded) after `step` picks. Recorded after the
// first picks and then every kShareStride picks, to bound the table's size.
struct SharedSet {
  uint32_t owner;
  uint32_t version;
  uint32_t size;  // members at that moment
};
inline constexpr uint32_t kShareStride = 8;
inline bool SharedSize(uint32_t size) { return size <= kShareStride || size % kShareStride == 0; }
using ShareTable = std::unordered_map<uint64_t, SharedSet>;

// What a growth reads: the points, the threshold graph, the pool, and the
// shared sets with the owners' current versions (both read-only during Grow).
struct GrowContext {
  const PointSet* points;
  const NeighborGraph* graph;
  const std::vector<char>* pool;  // pool[p] != 0 while p is not in a cluster
  float threshold2;
  const ShareTable* shared;
  const std::vector<uint32_t>* version;
};

// What one Grow call found out besides its state.
struct GrowResult {
  uint64_t steps = 0;  // greedy picks made
  std::vector<std::pair<uint64_t, uint32_t>> passed;  // (set hash, size) to record
  bool met = false;    // stopped at a set `shared` holds for another live growth
  SharedSet other{};   // that growth, when met
};

// The entries of Grow's scratch row: a dense array with one float per point,
// all kNoEdge between calls (one per thread).
inline constexpr float kNoEdge = std::numeric_limits<float>::infinity();

// Starts (if *growth is empty) or resumes the growth of `seed` and runs it until
// it is complete, its bound no longer beats `beat` for `key_seed`, or it meets
// another live growth's set. Each call touches only *growth, *row and *result, so calls
// on distinct growths (and rows) may run concurrently while the pool and table
// do not change.
void Grow(const GrowContext& context, uint32_t seed, uint32_t key_seed, const QtKey& beat,
          QtGrowth* growth, std::vector<float>* row, GrowResult* result);

// True when the first `size` members picked by `a` are exactly the members of
// `b`, which has `size` members.
bool SamePrefix(const QtGrowth& a, const QtGrowth& b, uint32_t size);

}  // namespace motiondb::pattern::internal
