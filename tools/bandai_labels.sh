#!/usr/bin/env bash
# The label files the README's bandai retrieval figures use, for a database
# made by `motiondb ingest DB ../shared/data/bandai/dataset-2` (names relative
# to that folder):
#   OUT/content.tsv   the dataset's content and style labels (L in the README)
#   OUT/left_arm.tsv  what the left arm does in each content (LA): wave, raise,
#                     still (the right hand acts), walk or run (it swings)
#   OUT/dataset-1.tsv the content and style labels of dataset-1, for a database
#                     made by `motiondb ingest DB ../shared/data/bandai/dataset-1`
# Usage: tools/bandai_labels.sh OUT [DATA]   (DATA: ../shared/data by default)
set -euo pipefail
out="${1:?usage: tools/bandai_labels.sh OUT [DATA]}"
data="${2:-$(dirname "$0")/../../shared/data}"
mkdir -p "$out"
# The rows of one dataset, named relative to its folder.
rows_of() {
  awk -F'\t' -v OFS='\t' -v prefix="$1/" \
    'NR == 1 { print; next } index($1, prefix) == 1 { $1 = substr($1, length(prefix) + 1); print }' \
    "$data/bandai/labels.tsv"
}
rows_of dataset-2 > "$out/content.tsv"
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
rows_of dataset-1 > "$out/dataset-1.tsv"
