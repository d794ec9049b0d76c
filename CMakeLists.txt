cmake_minimum_required(VERSION 3.20)
project(motiondb VERSION 0.1.0 LANGUAGES C CXX)

# motiondb: an embedded database for human motion capture.
# One build makes the library (engine/ + format/), the `motiondb` CLI (tools/),
# the tests (tests/), the examples (examples/) and, with clang and
# MOTIONDB_FUZZ=ON, the fuzz targets (fuzz/). `cmake --install` installs the
# library as one archive with its headers, the CLI, a CMake package
# (find_package(motiondb) -> motiondb::motiondb) and motiondb.pc
# (cmake/motiondb_package.cmake). A parent project may add_subdirectory() this
# folder instead: it gets the same motiondb::motiondb, and none of the tests,
# benchmarks or fuzzers unless it asks for them.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Top level: this folder is the project being built, not a parent's subdirectory.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(MOTIONDB_TOP_LEVEL ON)
else()
  set(MOTIONDB_TOP_LEVEL OFF)
endif()
# A build type is the parent's choice when motiondb is a subproject.
if(MOTIONDB_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)  # FindLMDB, Findxxhash

# ccache, where installed, makes rebuilds of other trees of the same sources cheap.
find_program(MOTIONDB_CCACHE ccache)
if(MOTIONDB_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER ${MOTIONDB_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${MOTIONDB_CCACHE})
endif()

option(MOTIONDB_SANITIZE "Build everything with ASan + UBSan" OFF)
option(MOTIONDB_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang)" OFF)
# What a subproject does not need defaults to OFF there.
option(MOTIONDB_TESTS "Build the tests" ${MOTIONDB_TOP_LEVEL})
option(MOTIONDB_BENCH "Build the benchmarks in tools/bench (not run by ctest)" ${MOTIONDB_TOP_LEVEL})
option(MOTIONDB_CLI "Build the motiondb command-line tool" ${MOTIONDB_TOP_LEVEL})
option(MOTIONDB_EXAMPLES "Build the programs in examples/" ${MOTIONDB_TOP_LEVEL})
option(MOTIONDB_INSTALL "Generate the install rules (cmake --install)" ${MOTIONDB_TOP_LEVEL})
# The Python module (python/): ON, OFF, or AUTO (when pybind11 and Python's
# headers are found). Never in sanitizer or fuzz trees: the interpreter is not
# instrumented, so an instrumented module would need libasan preloaded into it.
set(MOTIONDB_PYTHON AUTO CACHE STRING "Build the Python module: ON, OFF or AUTO")

add_compile_options(-Wall -Wextra)
if(MOTIONDB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MOTIONDB_FUZZ)
  # Everything the fuzz targets link is instrumented for coverage.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# The library's dependencies; motiondbConfig.cmake.in finds the ones its users
# link the same way (keep the two lists in step).
find_package(PkgConfig REQUIRED)
find_package(LMDB REQUIRED)
find_package(xxhash REQUIRED)
find_package(FlatBuffers CONFIG REQUIRED)
find_package(Eigen3 3.4 CONFIG REQUIRED)
find_package(Spectra CONFIG REQUIRED)
find_package(zstd CONFIG REQUIRED)
if(MOTIONDB_CLI OR MOTIONDB_TESTS)
  find_package(CLI11 CONFIG REQUIRED)
endif()
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
find_package(Threads REQUIRED)
find_package(TinyGLTF CONFIG REQUIRED)

include(cmake/motiondb_helpers.cmake)

# motiondb/version.h, from the project version.
configure_file(engine/include/motiondb/version.h.in ${PROJECT_BINARY_DIR}/include/motiondb/version.h @ONLY)

add_subdirectory(fbs)
add_subdirectory(format)
add_subdirectory(engine)
include(cmake/motiondb_package.cmake)  # the one library, motiondb::motiondb, install rules
add_subdirectory(tools)

if(MOTIONDB_TESTS)
  find_package(GTest CONFIG REQUIRED)
  include(GoogleTest)
  enable_testing()
  add_subdirectory(tests)
endif()

if(MOTIONDB_EXAMPLES)
  add_subdirectory(examples)
endif()

if(NOT MOTIONDB_PYTHON STREQUAL "OFF" AND MOTIONDB_CLI AND NOT MOTIONDB_SANITIZE AND NOT MOTIONDB_FUZZ)
  add_subdirectory(python)
endif()

if(MOTIONDB_FUZZ)
  add_subdirectory(fuzz)
endif()
