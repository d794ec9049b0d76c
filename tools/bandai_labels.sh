#!/usr/bin/env bash
# The label files the README's bandai retrieval figures use, for a database
# made by `motiondb ingest DB ../shared/data/bandai/dataset-2` (names relative
# to that folder):
#   OUT/content.tsv   the dataset's content and style labels (L in the README)
#   OUT/left_arm.tsv  what the left arm does in each content (LA): wave, raise,
#                     still (the right hand acts), walk or run (it swings)
# Usage: tools/bandai_labels.sh OUT [DATA]   (DATA: ../shared/data by default)
set -euo pipefail
out="${1:?usage: tools/bandai_labels.sh OUT [DATA]}"
data="${2:-$(dirname "$0")/../../shared/data}"
mkdir -p "$out"
awk -F'\t' -v OFS='\t' 'NR == 1 { print; next } sub(/^dataset-2\//, "", $1) { print }' \
  "$data/bandai/labels.tsv" > "$out/content.tsv"
awk -F'\t' -v OFS='\t' '
  NR == 1 { print "file", "left_arm", "style"; next }
  {
    a = $2
    if (a ~ /^wave-(left|both)/) a = "wave"
    else if (a ~ /^raise-up-(left|both)/) a = "raise"
    else if (a ~ /right-hand$/) a = "still"
    else if (a ~ /^walk/) a = "walk"
    print $1, a, $3
  }' "$out/content.tsv" > "$out/left_arm.tsv"
