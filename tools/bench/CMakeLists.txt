# Benchmarks: stand-alone programs, not run by ctest. Each prints a table of
# measured numbers for the data folder it is given. One add_executable per
# benchmark; add yours below.

add_executable(codec_bench codec_bench.cc)
target_include_directories(codec_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(codec_bench PRIVATE MOTIONDB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(codec_bench PRIVATE motiondb_format motiondb_io CLI11::CLI11 zstd::libzstd_shared)

# QT clustering speed (qt_bench) and clustering accuracy against k-means (qt_accuracy).
add_executable(qt_bench qt_bench.cc)
target_include_directories(qt_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(qt_bench PRIVATE motiondb_pattern)
add_executable(qt_accuracy qt_accuracy.cc)
target_include_directories(qt_accuracy PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(qt_accuracy PRIVATE motiondb_pattern)
# The labelled segments of one node of an indexed database, qt_accuracy's input.
add_executable(segment_export segment_export.cc)
target_include_directories(segment_export PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(segment_export PRIVATE motiondb_index motiondb_ingest)

# ISOMAP segmentation time per node by sequence length (synthetic input).
add_executable(segment_bench segment_bench.cc)
target_include_directories(segment_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(segment_bench PRIVATE motiondb_segment)

# Feature extraction speed in source frames per second (real captures, and the
# same padded to a 170-joint rig).
add_executable(features_bench features_bench.cc)
target_include_directories(features_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(features_bench PRIVATE MOTIONDB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(features_bench PRIVATE motiondb_features motiondb_io motiondb_body)

# Query scoring primitives: ns per KMP similarity, DTW, LB_Keogh and fusion call.
add_executable(query_primitives_bench query_primitives_bench.cc)
target_include_directories(query_primitives_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(query_primitives_bench PRIVATE motiondb_query)

# How tight each lower bound of the exact stage's distance is on a database.
add_executable(bound_bench bound_bench.cc)
target_include_directories(bound_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(bound_bench PRIVATE motiondb_query)

# Ingest throughput (frames/s, MB/s of BVH) and storage ratios of a folder.
add_executable(ingest_bench ingest_bench.cc)
target_include_directories(ingest_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(ingest_bench PRIVATE MOTIONDB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(ingest_bench PRIVATE motiondb_ingest)

# Scale: ingest, index build (wall, CPU, peak RSS), incremental ingest and query
# latency against database size, with brute-force DTW k-NN in the same run.
add_executable(scale_bench scale_bench.cc scale_corpus.cc)
target_include_directories(scale_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(scale_bench PRIVATE MOTIONDB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(scale_bench PRIVATE motiondb_eval motiondb_db motiondb_ingest motiondb_synth CLI11::CLI11)

# Default queries against brute-force DTW k-NN over the same captures: median
# and p99 latency, their ratio, and each stage's time and counts.
add_executable(query_bench query_bench.cc)
target_include_directories(query_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(query_bench PRIVATE motiondb_eval motiondb_db CLI11::CLI11)

# The index build's per-node analysis alone, over an indexed database's
# captures: CPU per step, and whether the cuts are still the stored ones.
add_executable(segment_corpus_bench segment_corpus_bench.cc)
target_include_directories(segment_corpus_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(segment_corpus_bench PRIVATE motiondb_index)
