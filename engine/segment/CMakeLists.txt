# ISOMAP segmentation (docs/design.md#segmentation). Spectra is confined to isomap.cc.
motiondb_stage(motiondb_segment
  SOURCES neighbor_graph.cc isomap.cc curve_analysis.cc cut_rule.cc segment.cc
  DEPS motiondb_core Eigen3::Eigen Spectra::Spectra)
