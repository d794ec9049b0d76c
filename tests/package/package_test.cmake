# The two ways a user builds against motiondb, each building examples/ and
# running it (run_examples.cmake):
#   MODE=install     `cmake --install BUILD --prefix WORK/prefix`, then the
#                    examples as a project of their own with find_package
#                    (CMAKE_PREFIX_PATH=WORK/prefix); one example also by
#                    pkg-config (motiondb.pc) alone; the installed CLI runs.
#   MODE=subproject  a parent project that add_subdirectory()s motiondb
#                    (parent/CMakeLists.txt checks what it must and must not
#                    get), built with the examples.
#   cmake -DMODE=... -DSOURCE_DIR=<project> -DBUILD_DIR=<its build> -DWORK=<dir>
#         -DGENERATOR=... -DCXX=<compiler> [-DCXX_FLAGS=...] -P package_test.cmake
include(${CMAKE_CURRENT_LIST_DIR}/run_examples.cmake)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " command "${ARGN}")
    message(FATAL_ERROR "${command} failed (${rc}):\n${out}${err}")
  endif()
endfunction()

file(REMOVE_RECURSE ${WORK})
set(configure_flags -G ${GENERATOR} -DCMAKE_CXX_COMPILER=${CXX} "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}")

if(MODE STREQUAL "install")
  set(prefix ${WORK}/prefix)
  run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
  foreach(installed include/motiondb/database.h include/motiondb/version.h bin/motiondb bin/motiondb-serve)
    if(NOT EXISTS ${prefix}/${installed})
      message(FATAL_ERROR "cmake --install did not install ${installed}")
    endif()
  endforeach()
  file(GLOB_RECURSE archives ${prefix}/lib*/libmotiondb*)
  list(LENGTH archives count)
  if(NOT count EQUAL 1)
    message(FATAL_ERROR "expected one library, installed: ${archives}")
  endif()
  run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples -B ${WORK}/build ${configure_flags}
      -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix})
  run(${CMAKE_COMMAND} --build ${WORK}/build)
  run_examples(${WORK}/build ${prefix}/bin/motiondb ${WORK}/run)

  # pkg-config alone, as a Makefile would: c++ x.cc $(pkg-config --cflags --libs motiondb)
  file(GLOB_RECURSE pc_files ${prefix}/*/motiondb.pc)
  get_filename_component(pc_dir "${pc_files}" DIRECTORY)
  find_program(PKG_CONFIG pkg-config REQUIRED)
  set(ENV{PKG_CONFIG_PATH} ${pc_dir})
  execute_process(COMMAND ${PKG_CONFIG} --cflags --libs motiondb RESULT_VARIABLE rc OUTPUT_VARIABLE flags
                  ERROR_VARIABLE err OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "pkg-config motiondb failed: ${err}")
  endif()
  separate_arguments(flags UNIX_COMMAND "${flags}")
  separate_arguments(cxx_flags UNIX_COMMAND "${CXX_FLAGS}")
  run(${CXX} -std=c++20 ${cxx_flags} ${SOURCE_DIR}/examples/open_database.cc -o ${WORK}/open_database_pc ${flags})
  run_example("0 sequences" ${WORK}/open_database_pc ${WORK}/pc_db)
elseif(MODE STREQUAL "subproject")
  # Configuring the parent checks what a subproject must do (parent/CMakeLists.txt).
  # Building it compiles the whole library a second time (minutes on 2 cores),
  # so CI stops at the generated build; MOTIONDB_SUBPROJECT_BUILD=1 in the
  # environment builds the examples through add_subdirectory and runs them.
  run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/package/parent -B ${WORK}/build ${configure_flags}
      -DMOTIONDB_SOURCE_DIR=${SOURCE_DIR})
  if("$ENV{MOTIONDB_SUBPROJECT_BUILD}" STREQUAL "1")
    run(${CMAKE_COMMAND} --build ${WORK}/build)
    run_examples(${WORK}/build/examples ${BUILD_DIR}/tools/motiondb/motiondb ${WORK}/run)
  else()
    # The examples' link line in the generated build is the subproject's one archive.
    file(GLOB_RECURSE build_files ${WORK}/build/build.ninja ${WORK}/build/link.txt)
    set(found FALSE)
    foreach(f IN LISTS build_files)
      file(STRINGS ${f} hits REGEX "motiondb/libmotiondb\\.a")
      if(hits)
        set(found TRUE)
      endif()
    endforeach()
    if(NOT found)
      message(FATAL_ERROR "the parent's examples do not link the subproject's libmotiondb.a")
    endif()
  endif()
else()
  message(FATAL_ERROR "MODE must be install or subproject, not '${MODE}'")
endif()
# Passed: what it installed and built goes (in a sanitizer tree, 1.4 GB of
# copies of the library and programs). A failure above leaves it to look at.
file(REMOVE_RECURSE ${WORK})
