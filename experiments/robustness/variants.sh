#!/usr/bin/env bash
# FL-EMC design variants (variants/*.yaml, controller keys) against the defaults: `flemc analyze`
# on each preset (margins and the uncertainty set's unstable points per group) and the
# robustness grid (run.sh with the variant as GAINS_FILE; the summary's rows per preset against
# SE(3) and against INDI).
#   experiments/robustness/variants.sh [OUT_DIR]     (default out/robustness_variants)
# Uses $FLEMC, else build/apps/flemc. About 25 s per variant (six in all) on the 2-core machine.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
flemc="${FLEMC:-$root/build/apps/flemc}"
out="${1:-$root/out/robustness_variants}"
mkdir -p "$out"
for variant in defaults "$here"/variants/*.yaml; do
  name="$(basename "$variant" .yaml)"
  echo "== $name"
  for preset in crazyflie hummingbird iris; do
    config="$out/analyze_${name}_$preset.yaml"
    echo "vehicle: $preset" > "$config"
    [ "$variant" = defaults ] || echo "controller: $variant" >> "$config"
    printf '%-12s ' "$preset"
    "$flemc" analyze "$config" -o "$out/analyze_${name}_$preset" | grep '^uncertainty' | cut -d';' -f1
  done
  gains=()
  [ "$variant" = defaults ] || gains=("$variant")
  FLEMC="$flemc" "$here/run.sh" "$out/grid_$name" "${gains[@]}" > "$out/grid_$name.log"
  echo "FL-EMC / SE(3):"
  grep -m 4 -E '^\| (all|crazyflie|hummingbird|iris) \|' "$out/grid_$name/summary.md"
  echo "FL-EMC / INDI:"
  grep -A 5 'FL-EMC holds | INDI holds' "$out/grid_$name/summary.md" | tail -n 4
done
