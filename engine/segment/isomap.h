// ISOMAP: a low-dimensional embedding of a sequence of frames that keeps the
// geodesic (along-the-data) distances between them (Tenenbaum, de Silva &
// Langford 2000), and its landmark variant for long sequences (L-ISOMAP, de Silva
// & Tenenbaum 2003). This is the segmentation step of docs/design.md: the curve it produces is what
// the segmenter cuts.
//
// Input: `frames` is frames x dim (one row per frame), any finite values.
// Output: *embedding is frames x dims, centred on the mean of the frames, axes in
// decreasing order of variance, each axis' sign fixed so that its entry of
// largest magnitude is positive. Axes the data cannot fill (fewer frames than
// dims, a non-Euclidean geodesic metric giving negative eigenvalues, a
// sequence that does not move) are zero columns. The output never holds an
// infinity or a NaN: disconnected neighbour graphs are joined first (see
// neighbor_graph.h).
//
// Errors (InvalidArgument, *embedding untouched): neighbors < 1, dims < 1,
// landmarks < 1, or a non-finite input value ("isomap: frame 12, value 3 is not
// finite"). Zero frames give a 0 x dims embedding.
//
// Determinism: the same input gives bit-identical output (fixed tie-breaking,
// fixed landmark choice, Spectra's fixed starting vector).
//
// Cost, n frames of dim values, k neighbours: the neighbour search is
// O(n^2 dim) by matrix products. Isomap() then takes every geodesic at once by
// Floyd-Warshall, O(n^3) in vectorised column loops (faster than n Dijkstras
// at the sizes it serves, SegmentOptions::landmark_threshold), and needs an
// n x n matrix (n = 600: 2.9 MB); LandmarkIsomap() runs Dijkstra from m
// landmarks only, O(m n k log n), with O(m n) memory.
#pragma once

#include <Eigen/Core>

#include "engine/segment/timings.h"
#include "motiondb/status.h"

namespace motiondb::segment {

// Both add their CPU time per step to *timings when it is given.

// Full ISOMAP: geodesics between all pairs, classical MDS (double centring), the
// top `dims` eigenpairs by Spectra's Lanczos solver (dense for tiny inputs).
Status Isomap(const Eigen::MatrixXf& frames, int neighbors, int dims, Eigen::MatrixXf* embedding,
              SegmentTimings* timings = nullptr);

// Landmark ISOMAP: `landmarks` frames chosen by farthest-point sampling of the
// geodesic metric, starting at frame 0 (each next landmark is the frame farthest
// from all chosen ones; ties to the lower index). The landmarks are embedded by
// classical MDS and every frame is placed by distance-based triangulation from its
// geodesic distances to them; a final PCA aligns the axes as Isomap() does. With
// landmarks >= frames it equals Isomap() up to rounding. Accuracy needs
// landmarks > dims; more than a few times dims adds little.
Status LandmarkIsomap(const Eigen::MatrixXf& frames, int neighbors, int dims, int landmarks,
                      Eigen::MatrixXf* embedding, SegmentTimings* timings = nullptr);

}  // namespace motiondb::segment
