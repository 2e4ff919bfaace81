#!/usr/bin/env bash
# Monte Carlo campaigns of data/configs/campaign.yaml on every preset: FL-EMC, SE(3) and INDI at
# their default gains on 1000 draws each (mass, inertia, k_f, rotor lag, unstated latency,
# sensor noise, wind, initial error), along a fast figure-eight.
#   experiments/campaign/run.sh [OUT_DIR]      (default out/campaign)
# Uses $FLEMC, else build/apps/flemc (build first: scripts/dev build). Writes
# OUT_DIR/<preset>/ (runs.csv, summary.yaml, config.yaml, figures) and OUT_DIR/tables.txt.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
flemc="${FLEMC:-$root/build/apps/flemc}"
out="${1:-$root/out/campaign}"
mkdir -p "$out/configs"
: > "$out/tables.txt.tmp"
for preset in crazyflie hummingbird iris; do
  sed "s/^vehicle: hummingbird$/vehicle: $preset/" "$root/data/configs/campaign.yaml" \
    > "$out/configs/$preset.yaml"
  start=$(date +%s.%N)
  "$flemc" campaign "$out/configs/$preset.yaml" -o "$out/$preset" --plot > "$out/$preset.txt"
  wall=$(awk -v a="$(date +%s.%N)" -v b="$start" 'BEGIN{print a - b}')
  { echo "== $preset ($(printf '%.1f' "$wall") s wall)"; grep -v '^wrote\|^figures\|png$' "$out/$preset.txt"; echo; } \
    >> "$out/tables.txt.tmp"
done
mv "$out/tables.txt.tmp" "$out/tables.txt"
cat "$out/tables.txt"
