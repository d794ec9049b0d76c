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
// of the next arg-min. Three ways to find m's distances, equal bit for bit (the
// graph's are SquaredDistanceWithin values too, and the distance is symmetric),
// chosen by cost:
//  * compute each alive point's distance (padded_dim / kLanes vector blocks
//    each): cheapest late in a growth, when few points are alive;
//  * binary-search each alive point in m's sorted edge list: when the list is
//    much longer than the alive list;
//  * otherwise scatter m's edges into `row` (a dense by-point array that holds
//    +inf except during this call) and read each alive point's entry: about
//    2 deg(m) + alive branch-free memory operations, where walking the two
//    sorted lists side by side mispredicted a branch on most elements.
size_t AddMember(const GrowContext& c, uint32_t m, size_t picked, std::vector<AlivePoint>* alive_list,
                 std::vector<float>* row) {
  std::vector<AlivePoint>& alive = *alive_list;
  const auto nb = c.graph->neighbors(m);
  const int pd = c.points->padded_dim();
  size_t out = 0, next = 0;
  auto keep = [&](uint32_t q, float key) {
    if (out > 0 && key < alive[next].key) next = out;
    alive[out++] = AlivePoint{q, key};
  };
  const auto d2 = c.graph->squared_distances(m);
  if (alive.size() * size_t(pd / kLanes) < nb.size()) {
    const float* row_m = c.points->row(m);
    for (size_t i = 0; i < alive.size(); ++i) {
      float d;
      if (i == picked ||
          !SquaredDistanceWithin(row_m, c.points->row(alive[i].point), pd, c.threshold2, &d)) {
        continue;
      }
      keep(alive[i].point, std::max(alive[i].key, d));
    }
  } else if (nb.size() > 8 * alive.size()) {
    size_t j = 0;
    for (size_t i = 0; i < alive.size() && j < nb.size(); ++i) {
      const uint32_t q = alive[i].point;
      j = size_t(std::lower_bound(nb.begin() + j, nb.end(), q) - nb.begin());
      if (j == nb.size() || nb[j] != q || i == picked) continue;
      keep(q, std::max(alive[i].key, d2[j]));
    }
  } else {
    // m is not in its own edge list, so its entry stays kNoEdge: it leaves alive.
    float* dense = row->data();
    for (size_t j = 0; j < nb.size(); ++j) dense[nb[j]] = d2[j];
    // keep() without branches: whether a point stays and whether it is the new
    // arg-min are data-dependent coin flips late in a growth, so both are
    // selects; every entry is written, and `out` only advances past kept ones.
    float best_key = kNoEdge;
    for (size_t i = 0; i < alive.size(); ++i) {
      const AlivePoint a = alive[i];
      const float d = dense[a.point];
      const float key = std::max(a.key, d);
      const bool stays = d <= c.threshold2;
      const bool better = stays & (key < best_key);  // strict: the lowest index wins ties
      next = better ? out : next;
      best_key = better ? key : best_key;
      alive[out] = AlivePoint{a.point, key};
      out += stays;
    }
    for (size_t j = 0; j < nb.size(); ++j) dense[nb[j]] = kNoEdge;
  }
  alive.resize(out);
  return next;
}

// Fresh state: the seed, and its neighbours in the pool keyed by their distance.
void Start(const GrowContext& c, uint32_t seed, QtGrowth* g) {
  g->members.assign(1, Member{seed, 0});
  g->set_hash = PointHash(seed);
  g->max_member_key = 0.0f;
  g->alive.clear();
  const auto nb = c.graph->neighbors(seed);
  const auto d2 = c.graph->squared_distances(seed);
  for (size_t i = 0; i < nb.size(); ++i) {
    if ((*c.pool)[nb[i]]) g->alive.push_back({nb[i], d2[i]});
  }
  g->next_ball_check = static_cast<uint32_t>(g->alive.size());
}

// Drops the alive points taken since the state was stored (never picked, so
// the state is otherwise the one a restart would reach).
void DropTaken(const GrowContext& c, QtGrowth* g) {
  std::erase_if(g->alive, [&](const AlivePoint& a) { return !(*c.pool)[a.point]; });
}

void AddToMembers(uint32_t point, QtGrowth* g) {
  g->members.push_back(Member{point, g->size()});
  g->set_hash += PointHash(point);
}

// Rounding margin of the shortcut: canonical float squared distances err by
// less than dim * 2^-24 relative (under 3e-5 for the 400-odd coordinates of the
// largest descriptors), far inside 2 %, so "within 0.98 * (d/2)^2 of the seed"
// in floats still proves every pair within d in the floats the greedy compares.
constexpr float kBallMargin = 0.98f;

// The shortcut of qt_growth.h: when every member and alive point is within
// max_diameter / 2 of the seed, all alive points join. A key is a largest
// distance to the members, the seed among them, so it bounds the distance to
// the seed from above. Returns whether it applied.
bool CompleteInBall(const GrowContext& c, QtGrowth* g) {
  const float limit = kBallMargin * c.threshold2 * 0.25f;
  if (g->max_member_key > limit) {
    g->next_ball_check = 0;  // members only gain keys: it can never apply
    return false;
  }
  for (const AlivePoint& a : g->alive) {
    if (a.key > limit) return false;
  }
  for (const AlivePoint& a : g->alive) AddToMembers(a.point, g);
  g->alive.clear();
  return true;
}

// The live growth `shared` holds for this set, if any.
bool MeetsOther(const GrowContext& c, uint32_t seed, const QtGrowth& g, SharedSet* other) {
  const auto it = c.shared->find(g.set_hash);
  if (it == c.shared->end()) return false;
  const SharedSet& s = it->second;
  if (s.owner == seed || s.size != g.size() || !(*c.pool)[s.owner] ||
      (*c.version)[s.owner] != s.version) {
    return false;
  }
  *other = s;
  return true;
}

}  // namespace

uint64_t PointHash(uint32_t point) {
  // splitmix64's finaliser: consecutive indices get unrelated 64-bit values.
  uint64_t x = point + 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

const Member* QtGrowth::Find(uint32_t point) const {
  const auto it = std::lower_bound(members.begin(), members.end(), point,
                                   [](const Member& m, uint32_t p) { return m.point < p; });
  return it != members.end() && it->point == point ? &*it : nullptr;
}

void Grow(const GrowContext& c, uint32_t seed, uint32_t key_seed, const QtKey& beat, QtGrowth* g,
          std::vector<float>* row, GrowResult* result) {
  if (g->started()) {
    DropTaken(c, g);
  } else {
    Start(c, seed, g);
  }
  const size_t sorted = g->members.size();
  size_t best = g->alive.empty() ? 0 : ArgMin(g->alive);
  // members + alive is an upper bound of the final size that only shrinks:
  // stop once it cannot beat `beat` (the state is kept for a later resume).
  while (!g->alive.empty() && Beats(g->size() + static_cast<uint32_t>(g->alive.size()), key_seed, beat)) {
    // Trying the shortcut each time alive has halved costs at most twice the
    // first alive list in all.
    if (g->alive.size() <= g->next_ball_check) {
      if (CompleteInBall(c, g)) break;
      g->next_ball_check = std::min(g->next_ball_check, static_cast<uint32_t>(g->alive.size() / 2));
    }
    const AlivePoint pick = g->alive[best];
    AddToMembers(pick.point, g);
    g->max_member_key = std::max(g->max_member_key, pick.key);
    best = AddMember(c, pick.point, best, &g->alive, row);
    ++result->steps;
    if (SharedSize(g->size())) {
      if (MeetsOther(c, seed, *g, &result->other)) {
        result->met = true;
        break;
      }
      result->passed.emplace_back(g->set_hash, g->size());
    }
  }
  // Members come sorted up to `sorted` (the state stored before); merge the rest.
  auto by_point = [](const Member& a, const Member& b) { return a.point < b.point; };
  std::sort(g->members.begin() + sorted, g->members.end(), by_point);
  std::inplace_merge(g->members.begin(), g->members.begin() + sorted, g->members.end(), by_point);
  g->alive_in_pool = static_cast<uint32_t>(g->alive.size());
  if (g->alive.empty()) std::vector<AlivePoint>().swap(g->alive);
}

bool SamePrefix(const QtGrowth& a, const QtGrowth& b, uint32_t size) {
  if (b.size() != size || a.size() < size) return false;
  // b's `size` distinct points all among a's first `size` picks: the same set.
  for (const Member& m : b.members) {
    const Member* in_a = a.Find(m.point);
    if (in_a == nullptr || in_a->step >= size) return false;
  }
  return true;
}

}  // namespace motiondb::pattern::internal
