motiondb_test(store_test
  SOURCES database_test.cc corruption_test.cc env_test.cc concurrency_test.cc records_test.cc
  DEPS motiondb_db)
