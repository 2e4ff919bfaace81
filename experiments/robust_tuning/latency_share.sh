#!/usr/bin/env bash
# How much of the robust-tuning error is the unstated latency: campaign.yaml (the distribution of
# hummingbird.yaml, 256 runs) flown as written, with the unstated latency fixed at 0, and with
# every controller stating 2 ms (measurement_latency of position and attitude: the middle of the
# drawn 0..5 ms, rounded to a 500 Hz control step). Prints the three campaigns' tables.
#   experiments/robust_tuning/latency_share.sh [OUT_DIR]      (default out/latency_share)
# Uses $FLEMC, else build/apps/flemc (build first: scripts/dev build).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
flemc="${FLEMC:-$root/build/apps/flemc}"
out="${1:-$root/out/latency_share}"
mkdir -p "$out"
latency_line='unstated_latency: {distribution: uniform, lower: 0.0, upper: 0.005}'
grep -qF "$latency_line" "$here/campaign.yaml" || { echo "campaign.yaml: no '$latency_line'" >&2; exit 2; }
# Copied out of this folder: beside hummingbird.yaml, "vehicle: hummingbird" would name that file.
cp "$here/campaign.yaml" "$out/as_drawn.yaml"
sed "s/$latency_line/unstated_latency: {distribution: fixed, value: 0.0}/" "$here/campaign.yaml" \
  > "$out/no_latency.yaml"
for controller in fl_emc se3 indi; do
  printf '%s:\n  measurement_latency: {position: 0.002, attitude: 0.002}\n' "$controller"
done > "$out/stated.yaml"
table() { grep -A4 '^ctrl' "$1" | grep -v '^wrote'; }
echo "== as drawn (unstated latency 0..5 ms)"
"$flemc" campaign "$out/as_drawn.yaml" -o "$out/as_drawn" > "$out/as_drawn.txt" 2>&1
table "$out/as_drawn.txt" 2>&1
echo "== no unstated latency"
"$flemc" campaign "$out/no_latency.yaml" -o "$out/no_latency" > "$out/no_latency.txt" 2>&1
table "$out/no_latency.txt" 2>&1
echo "== every controller states 2 ms (position and attitude)"
"$flemc" campaign "$out/as_drawn.yaml" --gains "$out/stated.yaml" -o "$out/stated" > "$out/stated.txt" 2>&1
table "$out/stated.txt" 2>&1
