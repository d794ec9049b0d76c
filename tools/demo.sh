#!/usr/bin/env bash
# The main job: install, build, generate synthetic captures, ingest them into an
# embedded database, print its stat. Usage: tools/demo.sh [WORKDIR]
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
$BIN stat "$WORK/db"
