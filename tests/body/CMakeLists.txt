# Body-model tests: skeletons built in code, plus the shared captures when
# the importers are there.
add_library(body_test_rigs STATIC human_rigs.cc)
target_include_directories(body_test_rigs PUBLIC ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR})
target_link_libraries(body_test_rigs PUBLIC motiondb_core)

motiondb_test(body_test
  SOURCES joint_names_test.cc name_tables_test.cc topology_test.cc refuse_test.cc mapping_file_test.cc
          scale_test.cc
  DEPS motiondb_body body_test_rigs)

if(TARGET motiondb_io)
  motiondb_test(body_data_test SOURCES real_data_test.cc DEPS motiondb_body motiondb_io)
endif()

# Captures of the synthetic performer on other rig conventions (tools/synth/rig_variant.h).
if(TARGET motiondb_synth)
  motiondb_test(rig_variants_test SOURCES rig_variants_test.cc
                DEPS motiondb_synth motiondb_db motiondb_features motiondb_body motiondb_io body_test_rigs)
  # Under the sanitizers each variant is checked on one of the three motions
  # (52 s for all three there, 3 s in Release, loaded machine).
  if(MOTIONDB_SANITIZE)
    target_compile_definitions(rig_variants_test PRIVATE MOTIONDB_SANITIZED=1)
  endif()
endif()
