# Small narrated programs over the public API (README.md here says what each
# shows). Built two ways, both by CTest (tests/package/):
#   - standalone, against an installed motiondb:
#       cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<prefix>
#   - as part of a build that already has the motiondb::motiondb target (this
#     project's own build, or a parent that add_subdirectory()'d motiondb).
cmake_minimum_required(VERSION 3.20)
project(motiondb_examples LANGUAGES CXX)

if(NOT TARGET motiondb::motiondb)
  find_package(motiondb 0.1 REQUIRED)
endif()

set(MOTIONDB_EXAMPLES open_database ingest_file query_by_file read_frames)
foreach(example IN LISTS MOTIONDB_EXAMPLES)
  add_executable(example_${example} ${example}.cc)
  set_target_properties(example_${example} PROPERTIES OUTPUT_NAME ${example})
  target_link_libraries(example_${example} PRIVATE motiondb::motiondb)
endforeach()
