# Small helpers shared by every folder's CMakeLists.txt.

# motiondb_stage(NAME SOURCES ... DEPS ...)
# One static library per pipeline stage (engine/io, engine/body, ...). A stage links
# only the stages before it, so the dependency direction is enforced by the linker.
# Every stage under engine/ and format/ is also part of the one library that is
# installed (cmake/motiondb_package.cmake collects them from the global property
# MOTIONDB_LIBRARY_STAGES); a stage under tools/ (the synthetic generator) is not.
function(motiondb_stage name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name}
    PUBLIC ${PROJECT_SOURCE_DIR}/engine/include ${PROJECT_BINARY_DIR}/include
    PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
  file(RELATIVE_PATH where ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  if(where MATCHES "^(engine|format)(/|$)")
    set_property(GLOBAL APPEND PROPERTY MOTIONDB_LIBRARY_STAGES ${name})
  endif()
endfunction()

# motiondb_test(NAME SOURCES ... DEPS ...)
# One GoogleTest binary, discovered into CTest. Tests see the internal headers
# (by path from the project root, e.g. "engine/io/bvh_reader.h").
# Where tests find the data, source and build folders is compiled into
# motiondb_testing (tests/CMakeLists.txt); environment variables override it.
function(motiondb_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} motiondb_testing GTest::gtest GTest::gmock GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()
