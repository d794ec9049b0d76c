# The pictures (tools/view) and what they are drawn from (motiondb/positions.h).
find_package(GIF REQUIRED)
motiondb_test(view_test SOURCES view_test.cc DEPS motiondb_view GIF::GIF)
motiondb_test(positions_test SOURCES positions_test.cc DEPS motiondb_db motiondb_synth)
