#!/usr/bin/env bash
# Runs the three closed-loop experiments and checks their quality goals (the
# verdicts are printed, not enforced: a FAIL is a measured result to report).
#   experiments/closed_loop/run.sh [OUT_DIR]      (default out/closed_loop)
# Uses $FLEMC, else build/apps/flemc (build first: scripts/dev build).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
flemc="${FLEMC:-$root/build/apps/flemc}"
out="${1:-$root/out/closed_loop}"

echo "== plan (the demo trajectory: data/configs/demo.yaml's plan: section)"
"$flemc" plan "$root/data/configs/demo.yaml" -o "$out/plan"
echo "== nominal"
"$flemc" simulate "$here/nominal.yaml" --trajectory "$out/plan/trajectory.yaml" \
  -o "$out/nominal"
for experiment in hover_wind figure_eight; do
  echo "== $experiment"
  "$flemc" simulate "$here/$experiment.yaml" -o "$out/$experiment"
done
echo "== figure_eight with margin_gains.yaml (FL-EMC gains with more margin; SE(3) unchanged)"
"$flemc" simulate "$here/figure_eight.yaml" --gains "$here/margin_gains.yaml" \
  -o "$out/figure_eight_margin"

# rms_position_error_m of <scenario> <controller> in a metrics.yaml written by flemc simulate.
rms() {
  awk -v s="  \"$2\":" -v c="    \"$3\":" '
    $0 == s { in_s = 1; next } /^  "/ { in_s = 0 }
    in_s && $0 == c { in_c = 1; next } /^    "/ { in_c = 0 }
    in_s && in_c && $1 == "rms_position_error_m:" { print $2; exit }' "$1"
}
verdict() { awk -v x="$1" -v limit="$2" 'BEGIN { print (x <= limit ? "PASS" : "FAIL") }'; }

echo
echo "== targets (RMS position error)"
n="$out/nominal/metrics.yaml"
x=$(rms "$n" nominal fl_emc)
echo "nominal, FL-EMC < 1 mm:                    $x m  $(verdict "$x" 0.001)"
echo "nominal with motor lag, FL-EMC (reported):  $(rms "$n" nominal_motor_lag fl_emc) m"
echo "nominal, INDI / with motor lag (reported):  $(rms "$n" nominal indi) m / $(rms "$n" nominal_motor_lag indi) m"
h="$out/hover_wind/metrics.yaml"
for s in heavy_wind heavy_wind_noise light_wind_noise; do
  x=$(rms "$h" "$s" fl_emc)
  echo "hover $s, FL-EMC < 1 cm after 5 s:  $x m  $(verdict "$x" 0.01)"
  echo "hover $s, INDI (reported):          $(rms "$h" "$s" indi) m"
done
for run in figure_eight figure_eight_margin; do
  f="$out/$run/metrics.yaml"
  for s in windy_seed1 windy_seed2 windy_seed3; do
    a=$(rms "$f" "$s" fl_emc)
    b=$(rms "$f" "$s" se3)
    ratio=$(awk -v a="$a" -v b="$b" 'BEGIN { printf "%.3f", a / b }')
    echo "$run $s, FL-EMC / SE(3) <= 0.5:  $a / $b = $ratio  $(verdict "$ratio" 0.5)"
    i=$(rms "$f" "$s" indi)
    echo "$run $s, FL-EMC / INDI (reported):  $a / $i = $(awk -v a="$a" -v b="$i" 'BEGIN { printf "%.3f", a / b }')"
  done
done
