# The package as users meet it (cmake/motiondb_package.cmake): the public API
# is the whole API, and the three ways to build against the library work.
#   cli_public_includes  the CLI includes public headers only (cli_includes.cmake)
#   docs_anchors         links into docs/*.md name sections that exist (docs_anchors.cmake)
#   examples_in_tree     the examples, built in this tree against motiondb::motiondb, run
#   package_install      install, then the examples by find_package and by pkg-config
#   package_subproject   a parent project that add_subdirectory()s motiondb
add_test(NAME cli_public_includes
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_includes.cmake)

add_test(NAME docs_anchors
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/docs_anchors.cmake)

if(MOTIONDB_EXAMPLES)
  add_test(NAME examples_in_tree
    COMMAND ${CMAKE_COMMAND} -DEXAMPLES=${PROJECT_BINARY_DIR}/examples -DMOTIONDB=$<TARGET_FILE:motiondb>
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/examples_in_tree -P ${CMAKE_CURRENT_SOURCE_DIR}/run_examples.cmake)
endif()

# The flags the library was compiled with (the sanitizers' among them), so the
# examples link against it.
set(flags "${CMAKE_CXX_FLAGS}")
if(MOTIONDB_SANITIZE)
  string(APPEND flags " -fsanitize=address,undefined")
endif()
foreach(mode install subproject)
  add_test(NAME package_${mode}
    COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBUILD_DIR=${PROJECT_BINARY_DIR}
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/package_${mode} -DGENERATOR=${CMAKE_GENERATOR}
            -DCXX=${CMAKE_CXX_COMPILER} "-DCXX_FLAGS=${flags}" -P ${CMAKE_CURRENT_SOURCE_DIR}/package_test.cmake)
endforeach()
