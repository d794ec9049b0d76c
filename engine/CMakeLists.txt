# The library, one static target per pipeline stage (docs/design.md#the-pipeline):
#   core -> io -> body -> features -> segment -> pattern -> store -> index -> query -> db -> ingest
# Each stage folder has its own CMakeLists.txt calling motiondb_stage().
motiondb_stage(motiondb_core
  SOURCES core/status.cc core/motion.cc core/rotation.cc core/kinematics.cc core/tags.cc core/printable.cc
          core/halves.cc
  DEPS Eigen3::Eigen)

foreach(stage io body features segment pattern store index query db ingest eval)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
  endif()
endforeach()
