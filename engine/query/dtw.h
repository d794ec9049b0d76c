// Exact re-ranking: multivariate dynamic time warping between feature matrices
// (rows = frames, columns = feature dimensions, as engine/features produces).
//
// The query path itself never runs DTW (DESIGN.md step 6); the re-ranker may
// re-score the top KMP candidates exactly with these functions:
//   DtwDistance     whole-to-whole DTW inside a Sakoe-Chiba band, with early
//                   abandoning against a best-so-far;
//   KeoghEnvelope + LbKeogh   the LB_Keogh lower bound (Keogh 2002) to skip
//                   candidates before running DTW at all;
//   SubsequenceDtw  the best match of a short query anywhere inside a longer
//                   sequence, with its frame range (to refine a hit's range).
//
// Cost: the sum, along the warping path, of squared Euclidean distances between
// the aligned frames (the UCR-suite convention; LbKeogh is on the same scale, so
// the two compare directly). Steps are (1,0), (0,1) and (1,1).
//
// Band: cell (i, j) of an n×m alignment is allowed when j is within `radius` of
// the scaled diagonal i·(m−1)/(n−1); radius = BandRadius(n, m, band). For n == m
// this is the classic |i − j| <= radius, the band LbKeogh assumes.
//
// Failure: every function returns +infinity (never NaN, never throws) when no
// alignment exists: an empty matrix, different column counts, or an alignment
// abandoned because it cannot beat `abandon_above`. Inputs are not modified.
// Thread safety: pure functions.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <limits>

namespace motiondb::query {

inline constexpr float kNoAlignment = std::numeric_limits<float>::infinity();

// Default Sakoe-Chiba band: 10 % of the longer length. This is Sakoe & Chiba's
// (1978) original setting, and Ratanamahatana & Keogh (2004) found DTW accuracy
// to peak at or below it on most data; two renditions of one movement drift in
// tempo by a fraction of its length, not by a multiple of it.
inline constexpr float kDefaultDtwBand = 0.1f;

struct DtwOptions {
  float band = kDefaultDtwBand;  // fraction of max(n, m); >= 1 means unconstrained
};

// The band radius in frames for an n×m alignment: ceil(band·max(n, m)), but at
// least the slope ceil(max/min) of the diagonal so that the band stays connected
// (a path exists) for very unequal lengths, and at least 1.
size_t BandRadius(size_t n, size_t m, float band);

// Whether cell (i, j) lies in the band of an n×m alignment with `radius`.
bool InBand(size_t i, size_t j, size_t n, size_t m, size_t radius);

// DTW cost of aligning a to b in the band. Abandons (returns +inf) as soon as
// every cell of a row costs at least `abandon_above`, so with a best-so-far
// the result is exact whenever it is below it.
float DtwDistance(const Eigen::MatrixXf& a, const Eigen::MatrixXf& b,
                  const DtwOptions& options = {}, float abandon_above = kNoAlignment);

// Upper and lower envelopes of a query: upper(i, d) = max of query(j, d) over
// |i − j| <= radius (lower likewise with min).
struct KeoghEnvelope {
  Eigen::MatrixXf upper;
  Eigen::MatrixXf lower;
  size_t radius = 0;
};
KeoghEnvelope MakeKeoghEnvelope(const Eigen::MatrixXf& query, size_t radius);

// LB_Keogh: sum over candidate frames and dimensions of the squared excursion
// outside the query's envelope. For candidate.rows() == query.rows() it is a
// lower bound of DtwDistance(query, candidate) in a band of envelope.radius.
// Stops summing (returns a value >= abandon_above) once the bound reaches it.
// +inf when the shapes differ from the envelope's.
float LbKeogh(const KeoghEnvelope& envelope, const Eigen::MatrixXf& candidate,
              float abandon_above = kNoAlignment);

// Best alignment of the whole query to any contiguous part of the sequence:
// the start and end of the sequence part are free, the query is fully used.
struct SubsequenceMatch {
  float cost = kNoAlignment;
  uint32_t begin = 0;  // sequence frames [begin, end) matched by the query
  uint32_t end = 0;
};
// Unconstrained steps (a band is undefined with a free start). O(n·m) time,
// O(query rows) memory. Ties go to the earliest end, then the latest start.
SubsequenceMatch SubsequenceDtw(const Eigen::MatrixXf& query, const Eigen::MatrixXf& sequence);

}  // namespace motiondb::query
