# The web server (tools/serve): every route over HTTP, and the page in a real browser.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
# One ctest test for the whole binary, so its database of synthetic captures
# is built once rather than once per case.
add_executable(server_test server_test.cc)
target_include_directories(server_test PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(server_test PRIVATE motiondb_serve motiondb_cli_runner PkgConfig::HTTPLIB GTest::gtest
                      GTest::gtest_main)
add_test(NAME server_test COMMAND server_test)
add_dependencies(server_test motiondb)

# The browser test: Release tree only (one run of Chromium is enough, and it
# takes ~30 s). playwright-core comes from npm at build time; Chromium from
# Debian (tools/setup.sh). Missing either fails the test under CI=true.
if(NOT MOTIONDB_SANITIZE)
  find_program(MOTIONDB_NODE node)
  find_program(MOTIONDB_NPM npm)
  set(node_dir ${CMAKE_CURRENT_BINARY_DIR}/browser/node)
  if(MOTIONDB_NODE AND MOTIONDB_NPM)
    add_custom_command(OUTPUT ${node_dir}/node_modules/playwright-core/package.json
      COMMAND ${CMAKE_COMMAND} -DNPM=${MOTIONDB_NPM} -DDIR=${node_dir} -DPACKAGE=playwright-core@1.64.1
              -P ${PROJECT_SOURCE_DIR}/cmake/npm_install.cmake
      DEPENDS ${PROJECT_SOURCE_DIR}/cmake/npm_install.cmake
      COMMENT "Fetching playwright-core from npm for the browser test"
      VERBATIM)
    add_custom_target(motiondb_playwright ALL DEPENDS ${node_dir}/node_modules/playwright-core/package.json)
    add_test(NAME browser_test COMMAND ${MOTIONDB_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.mjs
             $<TARGET_FILE:motiondb> ${CMAKE_CURRENT_BINARY_DIR}/browser)
    set_tests_properties(browser_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS browser)
  else()
    message(WARNING "motiondb: node or npm is missing: the browser test is not built")
  endif()
endif()
