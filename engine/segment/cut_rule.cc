#include "engine/segment/cut_rule.h"

#include <algorithm>
#include <iterator>
#include <set>

namespace motiondb::segment {

namespace {

// True when `frame` is at least `gap` frames from every cut in `cuts`.
bool FarFromCuts(const std::set<uint32_t>& cuts, uint32_t frame, uint32_t gap) {
  auto after = cuts.lower_bound(frame);
  if (after != cuts.end() && *after - frame < gap) return false;
  if (after != cuts.begin() && frame - *std::prev(after) < gap) return false;
  return true;
}

bool MoreSalient(const KeyPoint& a, const KeyPoint& b) {
  return a.salience != b.salience ? a.salience > b.salience : a.frame < b.frame;
}

// Splits [begin, end) into ceil(length / max_frames) near-equal clips.
void SplitEvenly(uint32_t begin, uint32_t end, uint32_t max_frames, std::set<uint32_t>* cuts) {
  const uint64_t length = end - begin;
  const uint64_t pieces = (length + max_frames - 1) / max_frames;
  for (uint64_t i = 1; i < pieces; ++i) {
    cuts->insert(begin + static_cast<uint32_t>((length * i + pieces / 2) / pieces));
  }
}

// Step 3: every clip longer than max_frames is cut at its most salient interior
// candidate, or evenly when it has none. `by_frame` is sorted by frame.
void SplitLongClips(const std::vector<KeyPoint>& by_frame, const CutLimits& limits,
                    std::set<uint32_t>* cuts) {
  std::vector<std::pair<uint32_t, uint32_t>> pending;
  for (auto it = cuts->begin(); std::next(it) != cuts->end(); ++it) {
    pending.push_back({*it, *std::next(it)});
  }
  while (!pending.empty()) {
    const auto [begin, end] = pending.back();
    pending.pop_back();
    if (end - begin <= limits.max_frames) continue;
    const uint32_t lo = begin + limits.min_frames, hi = end - limits.min_frames;
    auto first = std::lower_bound(by_frame.begin(), by_frame.end(), lo,
                                  [](const KeyPoint& k, uint32_t f) { return k.frame < f; });
    const KeyPoint* best = nullptr;
    for (auto it = first; it != by_frame.end() && it->frame <= hi; ++it) {
      if (best == nullptr || MoreSalient(*it, *best)) best = &*it;
    }
    if (best == nullptr) {
      SplitEvenly(begin, end, limits.max_frames, cuts);
      continue;
    }
    cuts->insert(best->frame);
    pending.push_back({begin, best->frame});
    pending.push_back({best->frame, end});
  }
}

}  // namespace

std::vector<uint32_t> AssembleCuts(uint32_t frames, const std::vector<uint32_t>& forced,
                                   const std::vector<KeyPoint>& candidates,
                                   const CutLimits& limits) {
  if (frames == 0) return {0};
  std::set<uint32_t> cuts = {0, frames};
  // Step 1: forced cuts, strongest first.
  for (uint32_t frame : forced) {
    if (frame < frames && FarFromCuts(cuts, frame, limits.min_frames)) cuts.insert(frame);
  }
  // Step 2: salient key points, most salient first.
  std::vector<KeyPoint> ranked;
  for (const KeyPoint& k : candidates) {
    if (k.frame > 0 && k.frame < frames) ranked.push_back(k);
  }
  std::sort(ranked.begin(), ranked.end(), MoreSalient);
  for (const KeyPoint& k : ranked) {
    if (k.salience < limits.min_salience) break;
    if (FarFromCuts(cuts, k.frame, limits.min_frames)) cuts.insert(k.frame);
  }
  // Step 3: no clip longer than max_frames.
  std::vector<KeyPoint> by_frame = ranked;
  std::sort(by_frame.begin(), by_frame.end(),
            [](const KeyPoint& a, const KeyPoint& b) { return a.frame < b.frame; });
  SplitLongClips(by_frame, limits, &cuts);
  return {cuts.begin(), cuts.end()};
}

}  // namespace motiondb::segment
