#!/usr/bin/env bash
# Robust tuning on every preset: experiments/robust_tuning/hummingbird.yaml with the vehicle line
# replaced, FL-EMC, SE(3) and INDI each tuned on 128 draws by their largest cost ratio to the
# defaults, then compared with their defaults on 128 held-out draws and 128 draws of the widened
# distribution.
#   experiments/robust_tuning/run.sh [--strict] [OUT_DIR]   (default out/robust_tuning)
# --strict: allowed_regression 0 and no strict_share, i.e. the largest ratio itself is the cost
# of every evaluation (no draw may get worse at all).
# Uses $FLEMC, else build/apps/flemc (build first: scripts/dev build). Writes OUT_DIR/<preset>/
# (gains.yaml, summary.yaml, history_*.csv), OUT_DIR/<preset>.txt and OUT_DIR/tables.txt.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
flemc="${FLEMC:-$root/build/apps/flemc}"
regression_line='  allowed_regression: 0.05'
strict_share_line='  strict_share: 0.5'
strict=0
if [ "${1:-}" = "--strict" ]; then strict=1; shift; fi
out="${1:-$root/out/robust_tuning}"
for line in "$regression_line" "$strict_share_line"; do
  grep -q "^$line" "$here/hummingbird.yaml" || { echo "hummingbird.yaml: no '$line'" >&2; exit 2; }
done
mkdir -p "$out/configs"
: > "$out/tables.txt.tmp"
for preset in crazyflie hummingbird iris; do
  strict_edit='s/^$/&/'  # none
  [ "$strict" = 1 ] && strict_edit="s/^$regression_line.*/  allowed_regression: 0  # run.sh --strict/;s/^$strict_share_line.*/  strict_share: 0  # run.sh --strict/"
  sed -e "s/^vehicle: hummingbird$/vehicle: $preset/" -e "$strict_edit" \
    "$here/hummingbird.yaml" > "$out/configs/$preset.yaml"
  start=$(date +%s.%N)
  "$flemc" tune "$out/configs/$preset.yaml" -o "$out/$preset" | grep -v '^tune .*eval ' > "$out/$preset.txt"
  wall=$(awk -v a="$(date +%s.%N)" -v b="$start" 'BEGIN{print a - b}')
  { echo "== $preset ($(printf '%.0f' "$wall") s wall)"; grep -v '^wrote\|^flemc tune' "$out/$preset.txt"; echo; } \
    >> "$out/tables.txt.tmp"
done
mv "$out/tables.txt.tmp" "$out/tables.txt"
cat "$out/tables.txt"
