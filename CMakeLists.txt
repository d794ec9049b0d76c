cmake_minimum_required(VERSION 3.20)
project(motiondb VERSION 0.1.0 LANGUAGES C CXX)

# motiondb: an embedded database for human motion capture.
# One build makes the library (engine/ + format/), the `motiondb` CLI (tools/),
# the tests (tests/) and, with clang and MOTIONDB_FUZZ=ON, the fuzz targets (fuzz/).

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# ccache, where installed, makes rebuilds of other trees of the same sources cheap.
find_program(MOTIONDB_CCACHE ccache)
if(MOTIONDB_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER ${MOTIONDB_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${MOTIONDB_CCACHE})
endif()

option(MOTIONDB_SANITIZE "Build everything with ASan + UBSan" OFF)
option(MOTIONDB_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang)" OFF)
option(MOTIONDB_TESTS "Build the tests" ON)
option(MOTIONDB_BENCH "Build the benchmarks in tools/bench (not run by ctest)" ON)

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

find_package(PkgConfig REQUIRED)
pkg_check_modules(LMDB REQUIRED IMPORTED_TARGET lmdb)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
find_package(FlatBuffers CONFIG REQUIRED)
find_package(Eigen3 3.4 CONFIG REQUIRED)
find_package(Spectra CONFIG REQUIRED)
find_package(zstd CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
find_package(Threads REQUIRED)

include(cmake/motiondb_helpers.cmake)

add_subdirectory(fbs)
add_subdirectory(format)
add_subdirectory(engine)
add_subdirectory(tools)

if(MOTIONDB_TESTS)
  find_package(GTest CONFIG REQUIRED)
  include(GoogleTest)
  enable_testing()
  add_subdirectory(tests)
endif()

if(MOTIONDB_FUZZ)
  add_subdirectory(fuzz)
endif()
