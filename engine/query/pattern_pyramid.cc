#include "engine/query/pattern_pyramid.h"

#include <algorithm>
#include <cmath>

namespace motiondb::query {

void PyramidOf(PatternListView list, const pattern::PatternLibrary& library, FrameRange within,
               std::vector<float>* out) {
  out->clear();
  const size_t dim = static_cast<size_t>(library.descriptor_dim());
  uint32_t first = UINT32_MAX, last = 0;
  for (size_t i = 0; i < list.size(); ++i) {
    first = std::min(first, list.ranges[i].begin);
    last = std::max(last, list.ranges[i].end);
  }
  if (!within.empty()) first = std::max(first, within.begin), last = std::min(last, within.end);
  if (first >= last) return;
  const uint32_t middle = first + (last - first) / 2;
  const FrameRange parts[kPyramidParts] = {{first, last}, {first, middle}, {middle, last}};
  std::vector<float>& pyramid = *out;
  pyramid.assign(kPyramidParts * dim, 0.0f);
  float weight[kPyramidParts] = {};
  for (size_t i = 0; i < list.size(); ++i) {
    if (list.symbols[i] >= library.size()) continue;
    const Eigen::VectorXf& r = library.pattern(list.symbols[i]).representative;
    for (int k = 0; k < kPyramidParts; ++k) {
      const uint32_t b = std::max(parts[k].begin, list.ranges[i].begin), e = std::min(parts[k].end, list.ranges[i].end);
      if (b >= e) continue;
      const float w = static_cast<float>(e - b);
      weight[k] += w;
      float* sum = pyramid.data() + size_t(k) * dim;
      for (size_t d = 0; d < dim; ++d) sum[d] += w * r[Eigen::Index(d)];
    }
  }
  if (weight[0] == 0) {
    pyramid.clear();
    return;
  }
  for (int k = 0; k < kPyramidParts; ++k) {
    float* part = pyramid.data() + size_t(k) * dim;
    if (weight[k] > 0) {
      const float inverse = 1.0f / weight[k];
      for (size_t d = 0; d < dim; ++d) part[d] *= inverse;
    } else {  // a half no symbol reaches (a list of one frame) takes the whole's mean
      std::copy(pyramid.begin(), pyramid.begin() + std::ptrdiff_t(dim), part);
    }
  }
}

std::vector<float> PyramidOf(PatternListView list, const pattern::PatternLibrary& library, FrameRange within) {
  std::vector<float> pyramid;
  PyramidOf(list, library, within, &pyramid);
  return pyramid;
}

float PyramidSimilarity(const std::vector<float>& a, const std::vector<float>& b, float diameter) {
  if (a.empty() || b.empty() || a.size() != b.size()) return 0.0f;
  float d2 = 0;
  for (size_t i = 0; i < a.size(); ++i) d2 += (a[i] - b[i]) * (a[i] - b[i]);
  return std::exp(-d2 / (kPyramidParts * diameter * diameter));
}

}  // namespace motiondb::query
