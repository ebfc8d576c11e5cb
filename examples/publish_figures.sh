#!/usr/bin/env bash
# Copies the figures of finished full runs into docs/figures for docs/RESULTS.md.
#   examples/publish_figures.sh STUDY_DIR
# STUDY_DIR holds the pipelines' output directories (validation_2d, angle_sweep, ...); a figure F of
# directory D becomes docs/figures/D_F. PNG for every figure; SVG for the line plots only (the
# concentration maps are thousands of rectangles, too big as SVG for the repository).
set -euo pipefail
study=${1:?usage: publish_figures.sh STUDY_DIR}
docs=$(cd "$(dirname "$0")/.." && pwd)/docs/figures
mkdir -p "$docs"
shopt -s nullglob
for dir in "$study"/*/figures; do
  run=$(basename "$(dirname "$dir")")  # e.g. angle_sweep: the prefix of its figures in docs
  for f in "$dir"/*.png; do cp "$f" "$docs/${run}_$(basename "$f")"; done
  for f in "$dir"/fig*.svg "$dir"/resolution*.svg "$dir"/converge*.svg; do cp "$f" "$docs/${run}_$(basename "$f")"; done
done
du -ch "$docs" | tail -1
