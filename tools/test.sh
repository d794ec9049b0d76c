#!/usr/bin/env bash
# Builds motiondb (Release) and runs the whole test suite with ctest; then the
# same suite under ASan + UBSan. Usage: tools/test.sh [--no-sanitizers]
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=$(nproc)

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$JOBS"
ctest --test-dir build --output-on-failure -j "$JOBS"

if [ "${1:-}" != "--no-sanitizers" ]; then
  # The benchmarks are not tests and already compiled warning-free above: the
  # sanitizer tree skips them (a minute of its build).
  # -Og -g1: ASan reports name file and line from line tables alone, and -O0's
  # code with full debug information made the tree 6.8 GB (the test binaries
  # each carry the whole library), more than CI's disk could hold.
  cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DMOTIONDB_SANITIZE=ON \
    -DMOTIONDB_BENCH=OFF "-DCMAKE_CXX_FLAGS_DEBUG=-Og -g1" >/dev/null
  cmake --build build-asan -j "$JOBS"
  # The crash harness's 12 kills ran in the Release suite above; under the
  # sanitizers each kill cycle costs ~20 s (an indexing ingest and the index
  # checks at ASan speed), so 4 kills cover its code paths in a third of the time.
  MOTIONDB_CRASH_KILLS="${MOTIONDB_CRASH_KILLS:-4}" \
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan --output-on-failure -j "$JOBS"
fi
