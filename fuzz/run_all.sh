#!/usr/bin/env bash
# fuzz/run_all.sh [SECONDS]: builds the fuzz tree (clang++-14, libFuzzer +
# ASan + UBSan), writes the seed corpora with make_seeds, then runs every
# fuzz/*_fuzz.cc target for SECONDS (default 60) each. Fails (exit 1) if any
# target crashes, leaks, times out, runs out of memory or fails to build;
# prints the executions of every target. See fuzz/README.md.
#
# Environment: BUILD (default <repo>/build-fuzz), JOBS (default 2).
# A finding is left as BUILD/findings/<target>/crash-* (or leak-, timeout-,
# oom-); reproduce with BUILD/fuzz/<target> BUILD/findings/<target>/<file>.
set -euo pipefail

SECONDS_PER_TARGET="${1:-60}"
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${BUILD:-$ROOT/build-fuzz}"
JOBS="${JOBS:-2}"

# -timeout=1: every input is parsed in linear time; a second is ~1000x a
# typical execution, so anything slower is a hang or a quadratic path.
# -rss_limit_mb=512: the readers' own limits (ImportLimits, set small by the
# targets) keep a run to a few MB; 512 MB catches allocations sized from
# untrusted counts long before the machine suffers.
# Per-target -max_len: a little above the largest seed (make_seeds.cc keeps
# them to a few KB) so mutations can grow them; larger inputs only slow each
# execution, and size limits are tested in tests/reliability/resource_test.cc.
max_len_for() {
  case "$1" in
    bvh_fuzz | asf_amc_fuzz) echo 65536 ;;
    record_fuzz | frame_codec_fuzz) echo 65536 ;;
    mapping_fuzz) echo 16384 ;;
    *) echo 65536 ;;
  esac
}

targets=()
for src in "$ROOT"/fuzz/*_fuzz.cc; do
  targets+=("$(basename "$src" .cc)")
done

echo "== configure and build ($BUILD)"
CXX=clang++-14 cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DMOTIONDB_FUZZ=ON -DMOTIONDB_TESTS=OFF >/dev/null
ninja -C "$BUILD" -j"$JOBS" make_seeds "${targets[@]}"

echo "== seeds ($BUILD/corpus)"
"$BUILD/fuzz/make_seeds" "$BUILD/corpus"

failed=0
summary=()
for t in "${targets[@]}"; do
  corpus="$BUILD/corpus/$t"
  findings="$BUILD/findings/$t"
  log="$BUILD/findings/$t.log"
  mkdir -p "$corpus" "$findings"
  echo "== $t: ${SECONDS_PER_TARGET}s"
  # libFuzzer writes new inputs to the first corpus directory, so the corpus
  # grows across runs; findings go to their own folder.
  set +e
  "$BUILD/fuzz/$t" "$corpus" -max_total_time="$SECONDS_PER_TARGET" -timeout=1 -rss_limit_mb=512 \
    -max_len="$(max_len_for "$t")" -artifact_prefix="$findings/" -print_final_stats=1 >"$log" 2>&1
  rc=$?
  set -e
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || true)
  if [[ $rc -ne 0 ]]; then
    failed=1
    artifact=$(grep -o "Test unit written to [^ ]*" "$log" | tail -1 | sed 's/Test unit written to //' || true)
    summary+=("$t: FAILED (exit $rc) after ${execs:-?} executions; input ${artifact:-none}; log $log")
    grep -m1 -E "ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error|SUMMARY" "$log" || true
  else
    summary+=("$t: ok, ${execs:-?} executions in ${SECONDS_PER_TARGET}s, corpus $(ls "$corpus" | wc -l) inputs")
  fi
done

echo "== summary"
printf '%s\n' "${summary[@]}"
exit $failed
