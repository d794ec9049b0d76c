# Reliability: resource bounds on hostile input, and refused input leaving a
# database untouched. The probe (allocation_probe.cc) replaces operator new in
# resource_test only; see bounded_run.h.
motiondb_test(resource_test
  SOURCES resource_test.cc bounded_run.cc allocation_probe.cc
  DEPS motiondb_io motiondb_body motiondb_synth motiondb_core)
motiondb_test(bad_input_ingest_test
  SOURCES bad_input_ingest_test.cc
  DEPS motiondb_cli_runner motiondb_db motiondb_synth motiondb_io motiondb_core)
# Runs the motiondb binary: build it first.
add_dependencies(bad_input_ingest_test motiondb)
motiondb_test(index_build_crash_test
  SOURCES index_build_crash_test.cc
  DEPS motiondb_db motiondb_synth motiondb_core)
