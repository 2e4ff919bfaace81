#!/usr/bin/env bash
# Runs every identification study of this folder's README and prints what each identify found:
#   experiments/identification/run.sh [OUT_DIR]      (default out/identification)
# Uses $FLEMC, else build/apps/flemc, and build/bench/flemc_bench_identification (build first:
# scripts/dev build). The real and third-party logs are the copies in data/logs/ (see its README).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
flemc="${FLEMC:-$root/build/apps/flemc}"
bench="$root/build/bench/flemc_bench_identification"
out="${1:-$root/out/identification}"
mkdir -p "$out"

echo "== 60 s figure-eight from flemc simulate (truth differs from the prior)"
"$flemc" simulate "$here/simulate-figure-eight.yaml" -o "$out/sim-eight" > /dev/null
"$flemc" identify "$here/identify-figure-eight.yaml" --log "$out/sim-eight/eight/fl_emc/log.csv" \
    -o "$out/identify-eight" --plot

echo; echo "== hover in wind from flemc simulate"
"$flemc" simulate "$here/simulate-hover-wind.yaml" -o "$out/sim-hover" > /dev/null
"$flemc" identify "$here/identify-simulated.yaml" --log "$out/sim-hover/excite/fl_emc/log.csv" \
    -o "$out/identify-hover" --plot

echo; echo "== the demo's identify: section on a windy, turbulent, mass-mismatched log"
"$flemc" simulate "$here/simulate-demo-check.yaml" -o "$out/demo-check" > /dev/null
"$flemc" identify "$root/data/configs/demo.yaml" --log "$out/demo-check/windy/fl_emc/log.csv" \
    -o "$out/demo-check/identify" --plot

for log in iris crazyflie; do
  echo; echo "== real/third-party log: data/configs/identify-$log.yaml"
  "$flemc" identify "$root/data/configs/identify-$log.yaml" -o "$out/identify-$log" --plot
done

echo; echo "== synthetic 60 s at 200 Hz: accuracy, sigma, time; accuracy vs noise and log length"
FLEMC_BENCH_VERBOSE=1 "$bench" --benchmark_counters_tabular=true
