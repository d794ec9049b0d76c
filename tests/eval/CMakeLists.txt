# The evaluation's shared metric path and the brute-force DTW baseline, on
# motions built in code (tests/features/humanoid_rig) and synthetic datasets.
motiondb_test(eval_test
  SOURCES dtw_baseline_test.cc evaluate_test.cc
  DEPS motiondb_eval motiondb_synth motiondb_test_rig)

# Real captures (../shared/data/bandai): re-ranked retrieval against the DTW
# baseline on a slice of dataset-2. A measurement of quality, so Release only:
# in the unoptimised sanitizer build it took 433 s (9 s in Release), and every
# code path it runs (import, ingest, index build, re-ranked queries, the
# baseline) runs under the sanitizers in the io, index, query and eval tests.
if(NOT MOTIONDB_SANITIZE)
  motiondb_test(eval_data_test
    SOURCES bandai_retrieval_test.cc ingest_variants.cc
    DEPS motiondb_eval motiondb_io motiondb_variants)
  # ../shared/data/cmu: another studio's rigs and frame rates, as variants
  # with their own take hidden and as the real takes, against the baseline.
  motiondb_test(eval_cmu_test
    SOURCES cmu_retrieval_test.cc ingest_variants.cc
    DEPS motiondb_eval motiondb_io motiondb_variants)
  # tools/take_eval.py (AP per take, through the CLI) against `eval --json`
  # on 24 synthetic captures: ~6 s, all of it CLI processes.
  find_package(Python3 3.8 QUIET COMPONENTS Interpreter)
  if(Python3_FOUND)
    add_test(NAME take_eval_test
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/take_eval_test.py $<TARGET_FILE:motiondb>
              ${PROJECT_SOURCE_DIR})
  endif()
endif()
