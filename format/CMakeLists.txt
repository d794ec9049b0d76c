# How bytes look on disk: keys, record envelope and checksums, the frame codec.
# Specified in format/FORMAT.md.
file(GLOB MOTIONDB_FORMAT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
motiondb_stage(motiondb_format
  SOURCES ${MOTIONDB_FORMAT_SOURCES}
  DEPS motiondb_core motiondb_fbs zstd::libzstd_shared xxhash::xxhash)
