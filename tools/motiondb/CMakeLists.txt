# The `motiondb` command-line tool: thin subcommands over library calls. It uses
# the public headers only (engine/include/motiondb/), as any embedder would;
# tests/package/cli_includes.cmake checks that.
file(GLOB MOTIONDB_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(motiondb ${MOTIONDB_CLI_SOURCES})
target_include_directories(motiondb PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(motiondb PRIVATE motiondb_eval motiondb_ingest motiondb_db motiondb_body motiondb_synth motiondb_variants motiondb_view motiondb_serve CLI11::CLI11
                      nlohmann_json::nlohmann_json)
if(MOTIONDB_INSTALL AND MOTIONDB_CLI)
  install(TARGETS motiondb RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
