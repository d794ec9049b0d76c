motiondb_test(store_test
  SOURCES database_test.cc corruption_test.cc env_test.cc concurrency_test.cc records_test.cc page_walk_test.cc
          readers_test.cc
  DEPS motiondb_db)
# Every public call on truncated and overwritten copies of an indexed database;
# rm, recover, backup and load.
motiondb_test(store_damage_test SOURCES damage_test.cc salvage_test.cc ../index/indexed_db.cc
  DEPS motiondb_db motiondb_synth)
# Injected failures of LMDB's writes, syncs and allocations, and of operator
# new: a binary of its own, since it interposes those functions.
motiondb_test(fault_test SOURCES fault_test.cc ../index/indexed_db.cc DEPS motiondb_db motiondb_synth ${CMAKE_DL_LIBS})
