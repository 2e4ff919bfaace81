#!/usr/bin/env bash
# Robust tuning on every preset: experiments/robust_tuning/hummingbird.yaml with the vehicle line
# replaced, FL-EMC, SE(3) and INDI each tuned on 128 draws by their largest cost ratio to the
# defaults, then compared with their defaults on 128 held-out draws and 128 draws of the widened
# distribution.
#   experiments/robust_tuning/run.sh [OUT_DIR]      (default out/robust_tuning)
# Uses $FLEMC, else build/apps/flemc (build first: scripts/dev build). Writes OUT_DIR/<preset>/
# (gains.yaml, summary.yaml, history_*.csv), OUT_DIR/<preset>.txt and OUT_DIR/tables.txt.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
flemc="${FLEMC:-$root/build/apps/flemc}"
out="${1:-$root/out/robust_tuning}"
mkdir -p "$out/configs"
: > "$out/tables.txt.tmp"
for preset in crazyflie hummingbird iris; do
  sed "s/^vehicle: hummingbird$/vehicle: $preset/" "$here/hummingbird.yaml" > "$out/configs/$preset.yaml"
  start=$(date +%s.%N)
  "$flemc" tune "$out/configs/$preset.yaml" -o "$out/$preset" | grep -v '^tune .*eval ' > "$out/$preset.txt"
  wall=$(awk -v a="$(date +%s.%N)" -v b="$start" 'BEGIN{print a - b}')
  { echo "== $preset ($(printf '%.0f' "$wall") s wall)"; grep -v '^wrote\|^flemc tune' "$out/$preset.txt"; echo; } \
    >> "$out/tables.txt.tmp"
done
mv "$out/tables.txt.tmp" "$out/tables.txt"
cat "$out/tables.txt"
