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

# Real PX4 logs: identify refuses each (exit 1) with its airborne time and rates.
px4_logs=("$root/data/logs/cubeorange-mc-hop.ulg" "$root/data/logs/f450-hop.ulg")
sitl="${FLEMC_SITL_LOG:-/work/shared/flight-logs/px4/sitl-x500-events.ulg}"  # 1.5 MB, not in the repository
[ -f "$sitl" ] && px4_logs+=("$sitl")
for log in "${px4_logs[@]}"; do
  echo; echo "== real PX4 log (expected: refused): $log"
  printf 'vehicle: iris\nidentify: {log: "%s"}\n' "$log" > "$out/px4.yaml"
  status=0
  "$flemc" identify "$out/px4.yaml" -o "$out/identify-px4" || status=$?
  echo "exit $status"
done

echo; echo "== synthetic 60 s at 200 Hz: accuracy, sigma, time; accuracy vs noise and log length"
FLEMC_BENCH_VERBOSE=1 "$bench" --benchmark_counters_tabular=true
