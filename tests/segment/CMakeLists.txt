# ISOMAP segmentation: unit tests, synthetic-motion tests and the scikit-learn
# reference comparison (skips when /usr/bin/python3 has no sklearn).
motiondb_test(segment_test
  SOURCES cut_rule_test.cc curve_analysis_test.cc isomap_test.cc isomap_reference_test.cc segment_test.cc
          synthetic_motion.cc procrustes.cc
  DEPS motiondb_segment)
