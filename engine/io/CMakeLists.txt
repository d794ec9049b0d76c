# The importers: BVH and ASF/AMC text -> Motion, and Motion -> BVH / ASF / AMC.
motiondb_stage(motiondb_io
  SOURCES
    number_text.cc
    text_scanner.cc
    bvh_reader.cc
    bvh_writer.cc
    acclaim.cc
    asf_reader.cc
    amc_reader.cc
    amc_writer.cc
    asf_to_bvh.cc
    import_file.cc
  DEPS motiondb_core)
