motiondb_test(io_test
  SOURCES bvh_reader_test.cc bvh_writer_test.cc asf_amc_test.cc malformed_test.cc import_text_test.cc
          bvh_roundtrip_data_test.cc
  DEPS motiondb_io)
