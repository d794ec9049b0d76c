#!/usr/bin/env bash
# fuzz/run_all.sh [SECONDS]: builds the fuzz tree (clang++-14, libFuzzer +
# ASan + UBSan), writes the seed corpora with make_seeds, then runs every
# fuzz/*_fuzz.cc target for SECONDS (default 60) each, JOBS targets at a time.
# Fails (exit 1) if any target crashes, leaks, hits undefined behaviour, times
# out, runs out of memory or fails to build; prints the executions of every
# target. See fuzz/README.md.
#
# Environment: BUILD (default <repo>/build-fuzz), JOBS (default 2: build
# parallelism and targets run at once; each target is one process on one core).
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
# UBSAN_OPTIONS halt_on_error=1: the tree is built with recoverable UBSan
# checks, which only print; halting turns undefined behaviour into a crash that
# libFuzzer records as a finding.
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
# Debian's llvm-14 installs only llvm-symbolizer-14 on PATH (the unversioned
# name comes from the `llvm` package), and the sanitizers look for
# `llvm-symbolizer`: point them at it so findings carry symbolised stacks.
if [[ -z "${ASAN_SYMBOLIZER_PATH:-}" && -x /usr/lib/llvm-14/bin/llvm-symbolizer ]]; then
  export ASAN_SYMBOLIZER_PATH=/usr/lib/llvm-14/bin/llvm-symbolizer
fi
# Per-target -max_len: a little above the largest seed (make_seeds.cc keeps
# them to a few KB) so mutations can grow them; larger inputs only slow each
# execution, and size limits are tested in tests/reliability/resource_test.cc.
max_len_for() {
  case "$1" in
    bvh_fuzz | asf_amc_fuzz) echo 65536 ;;
    record_fuzz | frame_codec_fuzz) echo 65536 ;;
    mapping_fuzz) echo 16384 ;;
    # query_fuzz: a 27-byte header, then BVH text; its seeds are 2 s of a
    # 21-joint human (~29 KB), and the target refuses queries longer than that.
    query_fuzz) echo 65536 ;;
    # data_file_fuzz: whole data.mdb files; its seeds are small databases of
    # 40-90 KB (make_seeds.cc), and room to grow by a few pages.
    data_file_fuzz) echo 131072 ;;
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

# Runs target $1 for SECONDS_PER_TARGET and writes its one-line result to
# BUILD/findings/$1.result ("ok ..." or "FAILED ...").
run_target() {
  local t="$1"
  local corpus="$BUILD/corpus/$t" findings="$BUILD/findings/$t" log="$BUILD/findings/$t.log"
  mkdir -p "$corpus" "$findings"
  # libFuzzer writes new inputs to the first corpus directory, so the corpus
  # grows across runs; findings go to their own folder.
  local rc=0
  "$BUILD/fuzz/$t" "$corpus" -max_total_time="$SECONDS_PER_TARGET" -timeout=1 -rss_limit_mb=512 \
    -max_len="$(max_len_for "$t")" -artifact_prefix="$findings/" -print_final_stats=1 >"$log" 2>&1 || rc=$?
  local execs
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || true)
  if [[ $rc -ne 0 ]]; then
    local artifact why
    artifact=$(grep -o "Test unit written to [^ ]*" "$log" | tail -1 | sed 's/Test unit written to //' || true)
    why=$(grep -m1 -E "ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error|SUMMARY" "$log" || true)
    echo "$t: FAILED (exit $rc) after ${execs:-?} executions; input ${artifact:-none}; log $log; ${why}" \
      >"$BUILD/findings/$t.result"
  else
    echo "$t: ok, ${execs:-?} executions in ${SECONDS_PER_TARGET}s, corpus $(ls "$corpus" | wc -l) inputs" \
      >"$BUILD/findings/$t.result"
  fi
}

echo "== run ${#targets[@]} targets, ${SECONDS_PER_TARGET}s each, $JOBS at a time"
mkdir -p "$BUILD/findings"
running=0
for t in "${targets[@]}"; do
  rm -f "$BUILD/findings/$t.result"
  echo "   start $t"
  run_target "$t" &
  running=$((running + 1))
  if ((running >= JOBS)); then
    wait -n || true
    running=$((running - 1))
  fi
done
wait

echo "== summary"
failed=0
for t in "${targets[@]}"; do
  result="$BUILD/findings/$t.result"
  if [[ -f "$result" ]]; then cat "$result"; else echo "$t: FAILED (no result)"; fi
  [[ -f "$result" ]] && grep -q "^$t: ok" "$result" || failed=1
done
exit $failed
