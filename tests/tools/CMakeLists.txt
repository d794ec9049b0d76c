# Tests of the tools (one motiondb_test per tool library).
motiondb_test(synth_test SOURCES synth_test.cc DEPS motiondb_synth motiondb_body motiondb_io motiondb_core)
