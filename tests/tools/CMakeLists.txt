# Tests of the tools (one motiondb_test per tool library, and the CLI end to end).
motiondb_test(synth_test SOURCES synth_test.cc DEPS motiondb_synth motiondb_body motiondb_io motiondb_core)

add_library(motiondb_cli_runner STATIC cli_runner.cc)
target_link_libraries(motiondb_cli_runner PUBLIC motiondb_testing)
motiondb_test(cli_test SOURCES cli_test.cc cli_stdin_test.cc DEPS motiondb_cli_runner motiondb_io nlohmann_json::nlohmann_json)
motiondb_test(crash_test SOURCES crash_test.cc DEPS motiondb_cli_runner motiondb_db)
# The CLI tests run the motiondb binary: build it first.
add_dependencies(cli_test motiondb)
add_dependencies(crash_test motiondb)
motiondb_test(variants_test SOURCES variants_test.cc DEPS motiondb_variants motiondb_synth motiondb_io motiondb_core)
# One ctest test for the whole binary: its indexed database is built once.
add_executable(render_cli_test render_cli_test.cc)
target_include_directories(render_cli_test PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(render_cli_test PRIVATE motiondb_cli_runner GTest::gtest GTest::gtest_main)
add_test(NAME render_cli_test COMMAND render_cli_test)
add_dependencies(render_cli_test motiondb)
