# The `motiondb` command-line tool: thin subcommands over library calls. It uses
# the public headers only (engine/include/motiondb/), as any embedder would;
# tests/package/cli_includes.cmake checks that.
file(GLOB MOTIONDB_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(motiondb ${MOTIONDB_CLI_SOURCES})
target_include_directories(motiondb PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(motiondb PRIVATE motiondb_eval motiondb_ingest motiondb_db motiondb_body motiondb_synth motiondb_variants motiondb_view motiondb_query_json CLI11::CLI11
                      nlohmann_json::nlohmann_json)

# The web server of `motiondb serve`, a program of its own beside `motiondb`
# (serve_options.h says why), which `motiondb serve` runs in its place.
add_executable(motiondb-serve ${PROJECT_SOURCE_DIR}/tools/serve/serve_main.cc serve_options.cc cli.cc cli_args.cc)
target_include_directories(motiondb-serve PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(motiondb-serve PRIVATE motiondb_serve motiondb_db CLI11::CLI11 nlohmann_json::nlohmann_json)
add_dependencies(motiondb motiondb-serve)  # whoever runs motiondb may serve

if(MOTIONDB_INSTALL AND MOTIONDB_CLI)
  install(TARGETS motiondb motiondb-serve RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
