#!/usr/bin/env bash
# Draws the README's picture of a query and its hits from synthetic captures:
#   tools/readme_picture.sh [BUILD_DIR]   (default build) -> docs/images/query.png
# 64 captures of `motiondb synth` (seed 1), indexed; the example is a left-hand
# wave matched on the left arm chain, and the picture shows its top 3 hits.
set -euo pipefail
cd "$(dirname "$0")/.."
B="${1:-build}/tools/motiondb/motiondb"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$B" synth "$work/captures" --count 64 --seed 1 >/dev/null
"$B" init "$work/db"
"$B" ingest "$work/db" "$work/captures" --labels "$work/captures/labels.tsv" >/dev/null
"$B" index build "$work/db" >/dev/null
"$B" query "$work/db" --seq synth_000003_wave_left_crouched.bvh --frames 0:120 --node left_arm_chain --top 3 \
  --render docs/images/query.png
