# Tests mirror engine/ and format/: tests/<stage>/CMakeLists.txt calls motiondb_test().
# Real-data tests read MOTIONDB_DATA (default: ../shared/data beside the project).
set(MOTIONDB_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "The shared data folder")

add_library(motiondb_testing STATIC testing/test_env.cc)
target_include_directories(motiondb_testing PUBLIC ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR})
target_link_libraries(motiondb_testing PUBLIC motiondb_core GTest::gtest)
target_compile_definitions(motiondb_testing PRIVATE
  MOTIONDB_DEFAULT_DATA_DIR="${MOTIONDB_DATA_DIR}"
  MOTIONDB_DEFAULT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MOTIONDB_DEFAULT_BINARY_DIR="${PROJECT_BINARY_DIR}")

foreach(dir core format io body features segment pattern index query eval store tools view serve reliability package)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
