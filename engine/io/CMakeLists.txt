# The importers: BVH, ASF/AMC and glTF -> Motion, and Motion -> BVH / ASF / AMC / glTF.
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
    gltf_model.cc
    gltf_tracks.cc
    gltf_reader.cc
    gltf_writer.cc
    import_file.cc
  DEPS motiondb_core)
# tinygltf (Debian's libtinygltf, a shared library) parses and writes glTF;
# only engine/io sees it.
target_link_libraries(motiondb_io PRIVATE TinyGLTF::TinyGLTF)
