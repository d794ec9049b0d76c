# motiondb_serve: the web server of `motiondb serve` (cpp-httplib) and its
# page. The page's files and three.js are compiled into the binary, so the
# server never reads a file a request names and needs nothing at run time.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)  # Debian's libcpp-httplib-dev (a compiled library)

# three.js, from npm at build time (never from a CDN at run time).
set(MOTIONDB_THREE_VERSION 0.187.0)
set(MOTIONDB_THREE_TARBALL "" CACHE FILEPATH "A local three-${MOTIONDB_THREE_VERSION}.tgz to use instead of npm")
find_program(MOTIONDB_NPM npm)
set(three_dir ${CMAKE_CURRENT_BINARY_DIR}/three)
set(three_files ${three_dir}/three.module.js ${three_dir}/three.core.js ${three_dir}/OrbitControls.js ${three_dir}/LICENSE)
if(MOTIONDB_NPM OR MOTIONDB_THREE_TARBALL)
  message(STATUS "motiondb serve: three.js ${MOTIONDB_THREE_VERSION} is fetched from npm at build time")
else()
  message(WARNING "motiondb serve: npm is missing, so three.js cannot be fetched: the web page will have no 3D "
                  "view and the browser test fails under CI=true (apt-get install npm, or set MOTIONDB_THREE_TARBALL)")
endif()
add_custom_command(OUTPUT ${three_files}
  COMMAND ${CMAKE_COMMAND} -DNPM=${MOTIONDB_NPM} -DVERSION=${MOTIONDB_THREE_VERSION} -DOUT=${three_dir}
          -DTARBALL=${MOTIONDB_THREE_TARBALL} -P ${PROJECT_SOURCE_DIR}/cmake/fetch_three.cmake
  DEPENDS ${PROJECT_SOURCE_DIR}/cmake/fetch_three.cmake
  COMMENT "Fetching three.js ${MOTIONDB_THREE_VERSION} from npm"
  VERBATIM)
add_custom_target(motiondb_three DEPENDS ${three_files})

# The JSON of query hits, shared with `motiondb query --json`: apart from the
# server so that the CLI does not link cpp-httplib (tools/motiondb/serve_options.h).
add_library(motiondb_query_json STATIC query_json.cc)
target_include_directories(motiondb_query_json PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${PROJECT_SOURCE_DIR}/engine/include)
target_link_libraries(motiondb_query_json PUBLIC motiondb_db nlohmann_json::nlohmann_json)

add_library(motiondb_serve STATIC server.cc)
include(${PROJECT_SOURCE_DIR}/cmake/motiondb_embed.cmake)
set(web ${CMAKE_CURRENT_SOURCE_DIR}/web)
motiondb_embed(motiondb_serve motiondb_serve_page FILES
  index.html ${web}/index.html  app.js ${web}/app.js  figure.js ${web}/figure.js  style.css ${web}/style.css)
motiondb_embed(motiondb_serve motiondb_serve_three FILES
  three/three.module.js ${three_dir}/three.module.js  three/three.core.js ${three_dir}/three.core.js
  three/addons/controls/OrbitControls.js ${three_dir}/OrbitControls.js  three/LICENSE ${three_dir}/LICENSE)
add_dependencies(motiondb_serve motiondb_three)
target_include_directories(motiondb_serve PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${PROJECT_SOURCE_DIR}/engine/include)
target_link_libraries(motiondb_serve PUBLIC motiondb_db nlohmann_json::nlohmann_json
                      PRIVATE motiondb_query_json motiondb_view motiondb_eval motiondb_io PkgConfig::HTTPLIB)
