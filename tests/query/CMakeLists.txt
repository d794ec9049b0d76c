motiondb_test(query_test
  SOURCES kmp_test.cc similarity_test.cc soft_alignment_test.cc pattern_pyramid_test.cc fusion_test.cc dtw_test.cc
    travel_test.cc
    motion_distance_test.cc
    visit_queue_test.cc
  DEPS motiondb_query)

# Real captures (../shared/data/bandai): the travel signature of walks, runs,
# turning, backward and sideways walks and standing takes. Release only: it
# takes 0.5 s there and 29 s in the sanitizer build, and the code it runs
# (import, body map, features, TravelOf) runs under the sanitizers in the
# io, features and query tests.
if(NOT MOTIONDB_SANITIZE)
  motiondb_test(query_data_test
    SOURCES travel_data_test.cc
    DEPS motiondb_query motiondb_features motiondb_io motiondb_body)
endif()
