#!/usr/bin/env bash
# The designed excitation against the figure-eight, per preset (README.md):
#   experiments/excitation/run.sh [OUT_DIR]          (default out/excitation)
# For each preset: flemc plan designs 30 s of excitation, flemc simulate flies it and 60 s of the
# figure-eight in the same conditions (wind, truth mismatch, sensor noise), flemc identify fits
# both logs, compare.py prints the table of errors and sigmas. Uses $FLEMC, else
# build/apps/flemc (build first: scripts/dev build).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
flemc="${FLEMC:-$root/build/apps/flemc}"
out="${1:-$root/out/excitation}"

for vehicle in hummingbird crazyflie; do
  o="$out/$vehicle"
  mkdir -p "$o"
  echo "== $vehicle"
  "$flemc" plan "$here/plan-$vehicle.yaml" -o "$o/plan"
  for f in simulate-excite simulate-eight identify; do
    sed "s/^vehicle: hummingbird$/vehicle: $vehicle/" "$here/$f.yaml" > "$o/$f.yaml"
  done
  "$flemc" simulate "$o/simulate-excite.yaml" --trajectory "$o/plan/trajectory.yaml" -o "$o/sim-excite"
  "$flemc" simulate "$o/simulate-eight.yaml" -o "$o/sim-eight"
  "$flemc" identify "$o/identify.yaml" --log "$o/sim-excite/excite/fl_emc/log.csv" -o "$o/identify-excite" > "$o/identify-excite.txt"
  "$flemc" identify "$o/identify.yaml" --log "$o/sim-eight/eight/fl_emc/log.csv" -o "$o/identify-eight" > "$o/identify-eight.txt"
  echo
  python3 "$here/compare.py" "$root/data/vehicles/$vehicle.yaml" \
      "$o/identify-eight/identification.yaml" "$o/identify-excite/identification.yaml" | tee "$o/table.md"
  echo
done
