motiondb_test(query_test
  SOURCES kmp_test.cc similarity_test.cc soft_alignment_test.cc fusion_test.cc dtw_test.cc rerank_test.cc
  DEPS motiondb_query)
