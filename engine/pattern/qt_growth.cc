#include "engine/pattern/qt_growth.h"

#include <algorithm>

namespace motiondb::pattern::internal {
namespace {

// Index in `alive` of the arg-min (key, point); alive is sorted by point, so a
// strict `<` keeps the lowest index among equal keys.
size_t ArgMin(const std::vector<AlivePoint>& alive) {
  size_t best = 0;
  for (size_t i = 1; i < alive.size(); ++i) {
    if (alive[i].key < alive[best].key) best = i;
  }
  return best;
}

// Keeps the alive points other than alive[picked] that are within the threshold
// of m (the others can no longer join), raising their keys; returns the index
// of the next arg-min. Two ways to find m's distances, equal bit for bit (the
// graph's are SquaredDistanceWithin values too, and the distance is symmetric):
// merging m's sorted edge list with the sorted alive list costs about deg(m)
// sequential compares, computing the distance to each alive point costs
// padded_dim / kLanes vector blocks; late in a growth few points are alive and
// computing is cheaper.
size_t AddMember(const GrowContext& c, uint32_t m, size_t picked,
                 std::vector<AlivePoint>* alive_list) {
  std::vector<AlivePoint>& alive = *alive_list;
  const auto nb = c.graph->neighbors(m);
  const int pd = c.points->padded_dim();
  size_t out = 0, next = 0;
  auto keep = [&](uint32_t q, float key) {
    if (out > 0 && key < alive[next].key) next = out;
    alive[out++] = AlivePoint{q, key};
  };
  if (alive.size() * size_t(pd / kLanes) < nb.size()) {
    const float* row_m = c.points->row(m);
    for (size_t i = 0; i < alive.size(); ++i) {
      float d2;
      if (i == picked ||
          !SquaredDistanceWithin(row_m, c.points->row(alive[i].point), pd, c.threshold2, &d2)) {
        continue;
      }
      keep(alive[i].point, std::max(alive[i].key, d2));
    }
  } else {
    // Both lists are sorted by point: walk m's edges alongside, jumping by
    // binary search when they are much longer than the alive list.
    const auto d2 = c.graph->squared_distances(m);
    const bool jump = nb.size() > 8 * alive.size();
    size_t j = 0;
    for (size_t i = 0; i < alive.size() && j < nb.size(); ++i) {
      const uint32_t q = alive[i].point;
      if (jump) {
        j = size_t(std::lower_bound(nb.begin() + j, nb.end(), q) - nb.begin());
      } else {
        while (j < nb.size() && nb[j] < q) ++j;
      }
      if (j == nb.size() || nb[j] != q || i == picked) continue;
      keep(q, std::max(alive[i].key, d2[j]));
    }
  }
  alive.resize(out);
  return next;
}

// Fresh state: the seed, and its neighbours in the pool keyed by their distance.
void Start(const GrowContext& c, uint32_t seed, QtGrowth* g) {
  g->members.assign(1, seed);
  g->alive.clear();
  const auto nb = c.graph->neighbors(seed);
  const auto d2 = c.graph->squared_distances(seed);
  for (size_t i = 0; i < nb.size(); ++i) {
    if ((*c.pool)[nb[i]]) g->alive.push_back({nb[i], d2[i]});
  }
}

// Drops the alive points taken since the state was stored (never picked, so
// the state is otherwise the one a restart would reach).
void DropTaken(const GrowContext& c, QtGrowth* g) {
  std::erase_if(g->alive, [&](const AlivePoint& a) { return !(*c.pool)[a.point]; });
}

}  // namespace

uint64_t Grow(const GrowContext& c, uint32_t seed, const QtKey& beat, QtGrowth* g) {
  if (g->started()) {
    DropTaken(c, g);
  } else {
    Start(c, seed, g);
  }
  const size_t sorted = g->members.size();
  uint64_t steps = 0;
  size_t best = g->alive.empty() ? 0 : ArgMin(g->alive);
  // members + alive is an upper bound of the final size that only shrinks:
  // stop once it cannot beat `beat` (the state is kept for a later resume).
  while (!g->alive.empty() &&
         Beats(static_cast<uint32_t>(g->members.size() + g->alive.size()), seed, beat)) {
    const uint32_t m = g->alive[best].point;
    g->members.push_back(m);
    best = AddMember(c, m, best, &g->alive);
    ++steps;
  }
  // Members come sorted up to `sorted` (the state stored before); merge the rest.
  std::sort(g->members.begin() + sorted, g->members.end());
  std::inplace_merge(g->members.begin(), g->members.begin() + sorted, g->members.end());
  g->alive_in_pool = static_cast<uint32_t>(g->alive.size());
  if (g->alive.empty()) std::vector<AlivePoint>().swap(g->alive);
  return steps;
}

}  // namespace motiondb::pattern::internal
