motiondb_test(index_test SOURCES index_test.cc build_catch_up_test.cc build_threads_test.cc indexed_db.cc dump_index_test.cc params_test.cc posting_test.cc sequence_index_test.cc summary_block_test.cc build_memory_test.cc DEPS motiondb_db motiondb_synth)
motiondb_test(ingest_exact_test SOURCES ingest_exact_test.cc indexed_db.cc DEPS motiondb_db motiondb_synth motiondb_ingest)
