motiondb_test(io_test
  SOURCES bvh_reader_test.cc bvh_writer_test.cc asf_amc_test.cc malformed_test.cc import_text_test.cc
          bvh_roundtrip_data_test.cc number_text_test.cc
  DEPS motiondb_io)
# glTF in and out: round trips through the store, files of other tools built
# in code, malformed input.
motiondb_test(gltf_test
  SOURCES gltf_roundtrip_test.cc gltf_reader_test.cc gltf_malformed_test.cc
  DEPS motiondb_db motiondb_synth motiondb_io TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)
