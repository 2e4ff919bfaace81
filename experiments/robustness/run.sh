#!/usr/bin/env bash
# The robustness grid: every preset x truth mass and inertia x rotor lag x wind x unstated
# latency, on a planned path, a fast figure-eight and a hover, FL-EMC, SE(3) and INDI at their default
# gains (generate.py says what each axis holds). Measured, not tuned to.
#   experiments/robustness/run.sh [--held-out] [--metrics-start S] [OUT_DIR [GAINS_FILE]]
#   (default out/robustness)
# --held-out: the second grid of generate.py (other axis values, seeds and references).
# --metrics-start S: the errors count from S seconds on (after the start transient).
# GAINS_FILE (a gains.yaml, or any file with a controller section's keys) replaces the default
# gains of both controllers, to measure a variant on the same grid.
# Uses $FLEMC, else build/apps/flemc (build first: scripts/dev build). Writes OUT_DIR/cells.csv
# (one row per cell), OUT_DIR/summary.md and OUT_DIR/heatmap_<preset>.png.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
flemc="${FLEMC:-$root/build/apps/flemc}"
grid=()
if [ "${1:-}" = "--held-out" ]; then
  grid=(--held-out)
  shift
fi
metrics_start=()
if [ "${1:-}" = "--metrics-start" ]; then
  metrics_start=(--metrics-start "${2:?--metrics-start needs seconds}")
  shift 2
fi
out="${1:-$root/out/robustness}"
gains=()
[ -n "${2:-}" ] && gains=(--gains "$2")

python3 "$here/generate.py" "${grid[@]}" "${metrics_start[@]}" "$out/configs" "$out/plan"
for preset in crazyflie hummingbird iris; do
  echo "== plan for $preset"
  "$flemc" plan "$out/configs/plan_$preset.yaml" -o "$out/plan/$preset" > /dev/null
  for reference in plan figure_eight hover; do
    echo "== $preset $reference"
    "$flemc" simulate "$out/configs/${preset}_$reference.yaml" -o "$out/${preset}_$reference" \
      "${gains[@]}" > /dev/null
  done
done
python3 "$here/summarize.py" "${grid[@]}" "$out"
