# ISOMAP segmentation (docs/design.md#segmentation). Spectra is confined to isomap.cc.
motiondb_stage(motiondb_segment
  SOURCES neighbor_graph.cc isomap.cc curve_analysis.cc cut_rule.cc segment.cc
  DEPS motiondb_core Eigen3::Eigen Spectra::Spectra)
# No fused multiply-adds: every vector clone of a loop (simd.h), AVX-512
# included, then rounds each product and sum as the baseline loop does, so
# the segments are the same bits on every CPU.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(motiondb_segment PRIVATE -ffp-contract=off)
endif()
