# The tools: the synthetic generator (tools/synth, used by the CLI, the tests and
# the benchmarks), the pictures (tools/view), the web server (tools/serve), the `motiondb` CLI and the benchmarks. The tests run the CLI,
# so MOTIONDB_TESTS builds it whatever MOTIONDB_CLI says.
if(NOT (MOTIONDB_CLI OR MOTIONDB_TESTS OR MOTIONDB_BENCH))
  return()
endif()
foreach(tool synth view serve motiondb bench)
  if(tool MATCHES "^(view|serve|motiondb)$" AND NOT (MOTIONDB_CLI OR MOTIONDB_TESTS))
    continue()
  endif()
  if(tool STREQUAL "bench" AND NOT MOTIONDB_BENCH)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${tool}/CMakeLists.txt)
    add_subdirectory(${tool})
  endif()
endforeach()
