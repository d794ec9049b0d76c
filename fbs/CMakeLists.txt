# FlatBuffers schemas of every stored record, compiled by flatc at build time
# (generated headers are never committed: they must match the installed flatc).
set(MOTIONDB_FBS_GEN ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(GLOB MOTIONDB_FBS_SCHEMAS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.fbs)
set(outputs)
foreach(schema ${MOTIONDB_FBS_SCHEMAS})
  get_filename_component(stem ${schema} NAME_WE)
  list(APPEND outputs ${MOTIONDB_FBS_GEN}/${stem}_generated.h)
  add_custom_command(OUTPUT ${MOTIONDB_FBS_GEN}/${stem}_generated.h
    COMMAND flatbuffers::flatc --cpp --scoped-enums -o ${MOTIONDB_FBS_GEN} ${schema}
    DEPENDS ${schema} flatbuffers::flatc VERBATIM)
endforeach()
add_custom_target(motiondb_fbs_gen DEPENDS ${outputs})
add_library(motiondb_fbs INTERFACE)
target_include_directories(motiondb_fbs SYSTEM INTERFACE ${MOTIONDB_FBS_GEN})
target_link_libraries(motiondb_fbs INTERFACE flatbuffers::flatbuffers)
add_dependencies(motiondb_fbs motiondb_fbs_gen)
