# Fails when the CLI includes a header it should not: tools/motiondb may
# include the public headers (motiondb/...), its own files (tools/motiondb/...),
# the generators of `motiondb synth` and `motiondb variants` (tools/synth/...,
# tools beside the CLI, not the engine), the pictures' and the web server's
# interfaces (tools/view/pictures.h, tools/serve/server.h and query_json.h:
# tools built on the public headers alone) and system or third-party headers
# (<...>), nothing else of this project — so the CLI can do only what an
# embedder can.
#   cmake -DSOURCE_DIR=<project> -P cli_includes.cmake
file(GLOB files ${SOURCE_DIR}/tools/motiondb/*.cc ${SOURCE_DIR}/tools/motiondb/*.h)
set(bad "")
foreach(file IN LISTS files)
  file(STRINGS ${file} lines REGEX "^[ \t]*#[ \t]*include[ \t]*[\"<]")
  foreach(line IN LISTS lines)
    string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[\"<]([^\">]*)[\">].*" "\\1" header "${line}")
    if(line MATCHES "include[ \t]*<" AND NOT header MATCHES "^(engine|format|fbs|tests|tools)/")
      continue()  # a system or third-party header
    endif()
    if(NOT header MATCHES "^motiondb/[a-z_]+\\.h$"
       AND NOT header MATCHES "^tools/motiondb/[a-z_]+\\.h$"
       AND NOT header MATCHES "^tools/synth/[a-z_]+\\.h$"
       AND NOT header MATCHES "^tools/(view/pictures|serve/server|serve/query_json)\\.h$")
      file(RELATIVE_PATH where ${SOURCE_DIR} ${file})
      string(APPEND bad "\n  ${where}: #include \"${header}\"")
    endif()
  endforeach()
endforeach()
list(LENGTH files count)
if(count EQUAL 0)
  message(FATAL_ERROR "no CLI sources under ${SOURCE_DIR}/tools/motiondb")
endif()
if(bad)
  message(FATAL_ERROR "tools/motiondb includes internal headers (use engine/include/motiondb/ only):${bad}")
endif()
message(STATUS "${count} CLI files include public headers only")
