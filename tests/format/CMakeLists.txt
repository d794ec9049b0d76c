# The frame codec and its helpers; the real-data round trip needs the BVH
# reader (engine/io), so it joins the binary once that stage exists.
set(MOTIONDB_FORMAT_TEST_SOURCES varint_test.cc decimal_model_test.cc frame_codec_test.cc)
set(MOTIONDB_FORMAT_TEST_DEPS motiondb_format)
if(TARGET motiondb_io)
  list(APPEND MOTIONDB_FORMAT_TEST_SOURCES frame_codec_data_test.cc)
  list(APPEND MOTIONDB_FORMAT_TEST_DEPS motiondb_io)
endif()
motiondb_test(format_test SOURCES ${MOTIONDB_FORMAT_TEST_SOURCES} DEPS ${MOTIONDB_FORMAT_TEST_DEPS})
