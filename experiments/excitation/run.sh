#!/usr/bin/env bash
# The designed excitation against the figure-eight, per preset (README.md):
#   experiments/excitation/run.sh [OUT_DIR]          (default out/excitation)
# For each preset: flemc plan designs 30 s of excitation, flemc simulate flies it and 60 s of the
# figure-eight in the same conditions (wind, truth mismatch, sensor noise), flemc identify fits
# both logs, compare.py prints the table of errors and sigmas. Each design is run twice: with the
# band of plan-<preset>.yaml (to 1 Hz) and with max_frequency 0.5 Hz. Uses $FLEMC, else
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
  for f in simulate-excite simulate-eight identify; do
    sed "s/^vehicle: hummingbird$/vehicle: $vehicle/" "$here/$f.yaml" > "$o/$f.yaml"
  done
  "$flemc" simulate "$o/simulate-eight.yaml" -o "$o/sim-eight"
  "$flemc" identify "$o/identify.yaml" --log "$o/sim-eight/eight/fl_emc/log.csv" -o "$o/identify-eight" > "$o/identify-eight.txt"
  for band in 1.0 0.5; do
    b="$o/band-$band"
    mkdir -p "$b"
    sed "s/^    max_frequency: .*/    max_frequency: $band/" "$here/plan-$vehicle.yaml" > "$b/plan.yaml"
    "$flemc" plan "$b/plan.yaml" -o "$b/plan"
    "$flemc" simulate "$o/simulate-excite.yaml" --trajectory "$b/plan/trajectory.yaml" -o "$b/sim-excite"
    "$flemc" identify "$o/identify.yaml" --log "$b/sim-excite/excite/fl_emc/log.csv" -o "$b/identify-excite" > "$b/identify-excite.txt"
    echo; echo "-- $vehicle, band to $band Hz"
    python3 "$here/compare.py" "$root/data/vehicles/$vehicle.yaml" \
        "$o/identify-eight/identification.yaml" "$b/identify-excite/identification.yaml" | tee "$b/table.md"
    echo
  done
done
