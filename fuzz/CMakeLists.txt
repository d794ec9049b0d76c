# libFuzzer targets, one per decoder: fuzz/<name>_fuzz.cc defines
# LLVMFuzzerTestOneInput. Built only with -DMOTIONDB_FUZZ=ON and clang++-14
# (see fuzz/README.md). Every target links the whole library.
file(GLOB MOTIONDB_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cc)
set(MOTIONDB_FUZZ_LIBS)
foreach(lib motiondb_ingest motiondb_db motiondb_query motiondb_index motiondb_store motiondb_pattern motiondb_segment
            motiondb_features motiondb_body motiondb_io motiondb_format motiondb_core motiondb_synth)
  if(TARGET ${lib})
    list(APPEND MOTIONDB_FUZZ_LIBS ${lib})
  endif()
endforeach()
foreach(src ${MOTIONDB_FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${MOTIONDB_FUZZ_LIBS})
endforeach()

# The seed generator (fuzz/make_seeds.cc, not a fuzz target): fuzz/run_all.sh
# runs it to write build-fuzz/corpus/<target>/.
add_executable(make_seeds make_seeds.cc)
target_include_directories(make_seeds PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(make_seeds PRIVATE ${MOTIONDB_FUZZ_LIBS} zstd::libzstd_shared)
