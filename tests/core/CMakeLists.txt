motiondb_test(core_test SOURCES motion_test.cc rotation_test.cc halves_test.cc DEPS motiondb_core)
