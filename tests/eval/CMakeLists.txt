# The evaluation's shared metric path and the brute-force DTW baseline, on
# motions built in code (tests/features/humanoid_rig) and synthetic datasets.
motiondb_test(eval_test
  SOURCES dtw_baseline_test.cc evaluate_test.cc ../features/humanoid_rig.cc
  DEPS motiondb_eval motiondb_synth)
