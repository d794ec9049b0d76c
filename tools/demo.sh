#!/usr/bin/env bash
# The main job: install, build, generate labelled synthetic captures, ingest and
# index them in an embedded database, query it, and evaluate retrieval.
# Usage: tools/demo.sh [WORKDIR]     (default: ./demo)
set -euo pipefail
cd "$(dirname "$0")/.."
./tools/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target motiondb
WORK=${1:-demo}
BIN=build/tools/motiondb/motiondb
rm -rf "$WORK"
$BIN synth "$WORK/captures" --count 64 --seed 1
$BIN init "$WORK/db"
$BIN ingest "$WORK/db" "$WORK/captures" --labels "$WORK/captures/labels.tsv"
$BIN index build "$WORK/db"
$BIN stat "$WORK/db"
echo
echo "== whole-body query: the stored walk synth_000000 (top 5)"
$BIN query "$WORK/db" --seq synth_000000_walk_asymmetric.bvh --top 5
echo
echo "== part query: a left-hand wave on the left arm chain, from the file (top 5)"
$BIN query "$WORK/db" "$WORK/captures/synth_000003_wave_left_crouched.bvh" --node left_arm_chain --top 5
echo
$BIN eval "$WORK/db" --labels "$WORK/captures/labels.tsv"
echo "== the same without DTW re-ranking (KMP + soft alignment alone), and the brute-force DTW baseline"
$BIN eval "$WORK/db" --labels "$WORK/captures/labels.tsv" --index-only | tail -3
$BIN eval "$WORK/db" --labels "$WORK/captures/labels.tsv" --baseline dtw | tail -3
