// The input layout of fuzz/query_fuzz.cc, shared with the seed generator
// (fuzz/make_seeds.cc) so that seeds decode to the queries they were written
// for. All integers little-endian; the header is 27 bytes, and a short input
// reads as zeros past its end (so every input is a complete header).
//
//   flags:u8        bit 0: stored query (QueryStored), else a BVH query
//                   bit 1: index only (QueryOptions::exact = false), bit 2: exclude_self,
//                   bit 3: index scores of the hits (QueryOptions::index_scores)
//   node:u8         raw: values >= kNodeCount are out of range on purpose
//   top_k:u32  filter:u32  max_candidates:u32   0xffffffff means SIZE_MAX
//                   filter: 0 none, 1 a tag nothing has, 2 two contents at
//                   once (nothing matches), else content = the class of
//                   synth index filter (QueryOptions::where)
//   alpha:f32       raw bits: NaN, infinities and negatives reach the API
//   sequence:u8     < stored count: that stored sequence (in id order);
//                   otherwise used as the raw id (0, ids nothing has)
//   begin:u32  end:u32   the stored query's frame range, raw
//   rest            BVH query text (BVH queries only)
#pragma once

#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>

#include "motiondb/query.h"

namespace motiondb::fuzz {

// BVH queries longer than this are skipped by the target. Analysing a query
// (ISOMAP segmentation of every node the query reads) costs ~O(n^2 log n) in
// its analysis frames (segment.h): with the fuzz tree's instrumentation a
// whole-body query of 1 s (30 analysis frames) took 0.16 s of CPU and one of
// 2 s took 0.73 s; a lower-body query with re-ranking of 1 s took 0.22 s of
// CPU but 1.35 s of wall time (libFuzzer's timeout clock) on a loaded machine.
// Half a second (~4x cheaper) keeps every execution far inside the timeout
// even with two targets sharing a core. The cost of long queries is the
// method's, measured by tools/bench, not a robustness question; 0.5 s still
// holds a primitive or two (0.25-2 s each).
inline constexpr double kMaxQuerySeconds = 0.5;

inline constexpr uint8_t kStoredFlag = 1, kIndexOnlyFlag = 2, kExcludeSelfFlag = 4, kIndexScoresFlag = 8;
inline constexpr uint32_t kSizeMax = 0xffffffff;  // encodes SIZE_MAX

struct QueryInput {
  uint8_t flags = 0;
  uint8_t node = 0;
  // The library's defaults.
  uint32_t top_k = static_cast<uint32_t>(QueryOptions{}.top_k), filter = 0,
           max_candidates = static_cast<uint32_t>(QueryOptions{}.max_candidates);
  float alpha = kDefaultFusionAlpha;
  uint8_t sequence = 0;
  uint32_t begin = 0, end = 0xffffffff;
  std::string_view bvh;

  bool stored() const { return flags & kStoredFlag; }
  QueryOptions options() const {
    auto size = [](uint32_t v) { return v == kSizeMax ? std::numeric_limits<size_t>::max() : size_t{v}; };
    QueryOptions q;
    q.node = static_cast<Node>(node);
    q.top_k = size(top_k);
    q.max_candidates = size(max_candidates);
    q.alpha = alpha;
    q.exact = !(flags & kIndexOnlyFlag);
    q.exclude_self = flags & kExcludeSelfFlag;
    q.index_scores = flags & kIndexScoresFlag;
    return q;
  }
};

namespace query_input_detail {

struct Reader {
  std::string_view in;
  uint8_t U8() {
    if (in.empty()) return 0;
    const uint8_t v = static_cast<uint8_t>(in.front());
    in.remove_prefix(1);
    return v;
  }
  uint32_t U32() {
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= uint32_t{U8()} << (8 * i);
    return v;
  }
};

inline void PutU32(std::string* out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

}  // namespace query_input_detail

inline QueryInput DecodeQueryInput(std::string_view bytes) {
  query_input_detail::Reader r{bytes};
  QueryInput q;
  q.flags = r.U8();
  q.node = r.U8();
  q.top_k = r.U32();
  q.filter = r.U32();
  q.max_candidates = r.U32();
  const uint32_t bits = r.U32();
  std::memcpy(&q.alpha, &bits, sizeof bits);
  q.sequence = r.U8();
  q.begin = r.U32();
  q.end = r.U32();
  q.bvh = r.in;
  return q;
}

inline std::string EncodeQueryInput(const QueryInput& q) {
  using query_input_detail::PutU32;
  std::string out;
  out.push_back(static_cast<char>(q.flags));
  out.push_back(static_cast<char>(q.node));
  PutU32(&out, q.top_k);
  PutU32(&out, q.filter);
  PutU32(&out, q.max_candidates);
  uint32_t bits;
  std::memcpy(&bits, &q.alpha, sizeof bits);
  PutU32(&out, bits);
  out.push_back(static_cast<char>(q.sequence));
  PutU32(&out, q.begin);
  PutU32(&out, q.end);
  out.append(q.bvh);
  return out;
}

}  // namespace motiondb::fuzz
