# Tests of the tools (one motiondb_test per tool library, and the CLI end to end).
motiondb_test(synth_test SOURCES synth_test.cc DEPS motiondb_synth motiondb_body motiondb_io motiondb_core)

add_library(motiondb_cli_runner STATIC cli_runner.cc)
target_link_libraries(motiondb_cli_runner PUBLIC motiondb_testing)
motiondb_test(cli_test SOURCES cli_test.cc cli_stdin_test.cc DEPS motiondb_cli_runner motiondb_io nlohmann_json::nlohmann_json)
motiondb_test(crash_test SOURCES crash_test.cc DEPS motiondb_cli_runner motiondb_db motiondb_ingest)
motiondb_test(damage_cli_test SOURCES damage_cli_test.cc DEPS motiondb_cli_runner motiondb_store)
motiondb_test(read_only_test SOURCES read_only_test.cc DEPS motiondb_cli_runner)
motiondb_test(maintenance_cli_test SOURCES maintenance_cli_test.cc DEPS motiondb_cli_runner)
motiondb_test(full_disk_test SOURCES full_disk_test.cc DEPS motiondb_cli_runner nlohmann_json::nlohmann_json)
# The CLI tests run the motiondb binary: build it first.
add_dependencies(cli_test motiondb)
add_dependencies(crash_test motiondb)
add_dependencies(damage_cli_test motiondb)
add_dependencies(read_only_test motiondb)
add_dependencies(maintenance_cli_test motiondb)
add_dependencies(full_disk_test motiondb)
motiondb_test(variants_test SOURCES variants_test.cc DEPS motiondb_variants motiondb_synth motiondb_io motiondb_core)
# One ctest test for the whole binary: its indexed database is built once.
add_executable(render_cli_test render_cli_test.cc)
target_include_directories(render_cli_test PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(render_cli_test PRIVATE motiondb_cli_runner GTest::gtest GTest::gtest_main)
add_test(NAME render_cli_test COMMAND render_cli_test)
add_dependencies(render_cli_test motiondb)
# The arguments and output of every command (issue 21 item 4): one ctest test
# for the binary, so its database is made once. Each case runs the binary,
# which costs ~2 s under the sanitizers on a loaded machine: that tree runs the
# cases whose code handles bytes (escaping names, cutting frame ranges, the
# readers' warnings); the range checks are plain comparisons, Release only.
add_executable(cli_args_test cli_args_test.cc)
target_include_directories(cli_args_test PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(cli_args_test PRIVATE motiondb_cli_runner nlohmann_json::nlohmann_json GTest::gtest
                                            GTest::gtest_main)
if(MOTIONDB_SANITIZE)
  add_test(NAME cli_args_test COMMAND cli_args_test
           --gtest_filter=CliArgs.NamesAreEscaped*:CliArgs.AFrameRangePastTheEnd*:CliArgs.IngestPrintsTheLines*)
else()
  add_test(NAME cli_args_test COMMAND cli_args_test)
endif()
add_dependencies(cli_args_test motiondb)
# Release only: 8.7 s there, 121 s in the sanitizer tree (loaded machine); the
# code it runs (mapping every rig variant, ingest, index, query) runs under
# the sanitizers in rig_variants_test and the db, index and query tests.
if(NOT MOTIONDB_SANITIZE)
  motiondb_test(rig_retrieval_test SOURCES rig_retrieval_test.cc DEPS motiondb_synth motiondb_db motiondb_testing)
endif()
