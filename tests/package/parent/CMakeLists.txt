# A parent project that uses motiondb by add_subdirectory(), as an application
# vendoring it would (tests/package/package_test.cmake MODE=subproject). Its
# configure step fails unless motiondb behaves as a subproject must: it gives
# the motiondb::motiondb alias, leaves the parent's build type alone, and
# builds none of its tests, benchmarks, fuzzers or tools.
cmake_minimum_required(VERSION 3.20)
project(motiondb_parent LANGUAGES C CXX)

add_subdirectory(${MOTIONDB_SOURCE_DIR} motiondb)

if(NOT TARGET motiondb::motiondb)
  message(FATAL_ERROR "add_subdirectory(motiondb) defined no motiondb::motiondb")
endif()
if(CMAKE_BUILD_TYPE)
  message(FATAL_ERROR "motiondb set the parent's build type to '${CMAKE_BUILD_TYPE}'")
endif()
foreach(target motiondb_testing cli_test motiondb motiondb_synth codec_bench bvh_fuzz example_open_database)
  if(TARGET ${target})
    message(FATAL_ERROR "a subproject motiondb defines ${target}: its tests, tools or examples are on")
  endif()
endforeach()

add_subdirectory(${MOTIONDB_SOURCE_DIR}/examples examples)
