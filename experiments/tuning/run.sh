#!/usr/bin/env bash
# Runs the tuning experiment and checks its quality goals.
#   experiments/tuning/run.sh [OUT_DIR]      (default out/tuning)
# 1. train_validate.yaml: FL-EMC and SE(3) tuned from poor initial designs; tuned/initial cost
#    on the training (target <= 0.5) and held-out validation scenarios (target <= 0.6), and
#    tuned FL-EMC against tuned SE(3) on the validation scenarios.
#    simulate_tuned.yaml: flemc simulate with the tuned gains.yaml reproduces the summary.
# 2. convergence.yaml with each NLopt global algorithm (no local polish): best cost so far
#    against evaluations.
# Uses $FLEMC, else build/apps/flemc (build first: scripts/dev build). Exit 1 if a target fails.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
flemc="${FLEMC:-$root/build/apps/flemc}"
out="${1:-$root/out/tuning}"
mkdir -p "$out"

# Value at a dotted key path (a.b.c) of a block-style YAML file written by flemc tune.
yget() {
  awk -v path="$2" '
    BEGIN { n = split(path, want, ".") }
    {
      match($0, /^ */); depth = RLENGTH / 2; line = substr($0, RLENGTH + 1)
      if (line == "") next
      k = line; sub(/:.*/, "", k); gsub(/"/, "", k); key[depth] = k
      if (depth != n - 1) next
      for (i = 1; i <= n; i++) if (key[i - 1] != want[i]) next
      v = line; sub(/^[^:]*:[ ]*/, "", v); print v; exit
    }' "$1"
}
# The block of controller $2 in summary.yaml $1.
controller_block() { sed -n "/^  $2:\$/,/^  [a-z_0-9]*:\$/p" "$1"; }
# Tuned RMS position error of validation scenario $2 in a controller block on stdin.
tuned_rms() {
  awk -v v="      $1:" '$0 == v { on = 1; next } on && /rms_position_error_m/ {
    sub(/.*tuned: /, ""); sub(/}.*/, ""); print; exit }'
}
verdict() { awk -v x="$1" -v limit="$2" 'BEGIN { print (x <= limit ? "PASS" : "FAIL") }'; }
failed=0
check() {  # label value limit
  local v; v=$(verdict "$2" "$3")
  [ "$v" = PASS ] || failed=1
  printf '%-50s %8.4f (<= %s)  %s\n' "$1" "$2" "$3" "$v"
}

echo "== train_validate"
tv="$out/train_validate"
/usr/bin/time -f "wall %e s" "$flemc" tune "$here/train_validate.yaml" -o "$tv"
s="$tv/summary.yaml"
echo
echo "== targets (tuned cost / initial cost; the initial design must fly: no diverged run)"
for c in fl_emc se3; do
  controller_block "$s" "$c" | grep -q "diverged: {initial: true" &&
    { echo "$c: the initial design diverged in a validation scenario"; failed=1; }
  check "$c initial training cost (< cost.divergence 100)" \
    "$(yget "$s" "controllers.$c.initial.training_cost")" 99.99
  check "$c training" "$(yget "$s" "controllers.$c.tuned.training_ratio")" 0.5
  check "$c validation" "$(yget "$s" "controllers.$c.tuned.validation_ratio")" 0.6
done
echo
echo "== validation cost (mean over the validation scenarios)"
printf '| %-10s | %12s | %12s | %8s | %s |\n' controller initial tuned ratio evaluations
for c in fl_emc se3; do
  printf '| %-10s | %12.4f | %12.4f | %8.3f | %s |\n' "$c" \
    "$(yget "$s" "controllers.$c.initial.validation_cost")" \
    "$(yget "$s" "controllers.$c.tuned.validation_cost")" \
    "$(yget "$s" "controllers.$c.tuned.validation_ratio")" \
    "$(yget "$s" "controllers.$c.evaluations")"
done
echo
echo "== tuned FL-EMC vs tuned SE(3), RMS position error on the validation scenarios [m]"
printf '| %-14s | %12s | %12s | %8s |\n' scenario fl_emc se3 ratio
for v in $(awk '/^    validation_metrics:/ { on = 1; next } on && /^    [^ ]/ { exit }
                on && /^      [^ ]/ { k = $1; sub(/:$/, "", k); print k }' "$s" | sort -u); do
  a=$(controller_block "$s" fl_emc | tuned_rms "$v")
  b=$(controller_block "$s" se3 | tuned_rms "$v")
  printf '| %-14s | %12.5f | %12.5f | %8.3f |\n' "$v" "$a" "$b" \
    "$(awk -v a="$a" -v b="$b" 'BEGIN { print a / b }')"
done

echo
echo "== flemc simulate with the tuned gains.yaml reproduces the summary's validation errors"
st="$out/simulate_tuned.yaml"
sed "s#^controller: .*#controller: $tv/gains.yaml#" "$here/simulate_tuned.yaml" > "$st"
"$flemc" simulate "$st" -o "$out/simulate_tuned" > "$out/simulate_tuned.log"
m="$out/simulate_tuned/metrics.yaml"
for v in wind_west_v wind_south_v gusty_light_v; do
  for c in fl_emc se3; do
    simulated=$(awk -v s="  \"$v\":" -v c="    \"$c\":" '
      $0 == s { in_s = 1; next } /^  "/ { in_s = 0 }
      in_s && $0 == c { in_c = 1; next } /^    "/ { in_c = 0 }
      in_s && in_c && $1 == "rms_position_error_m:" { print $2; exit }' "$m")
    tuned=$(controller_block "$s" "$c" | tuned_rms "$v")
    if [ "$simulated" = "$tuned" ]; then r=PASS; else r=FAIL; failed=1; fi
    printf '%-14s %-7s simulate %-22s summary %-22s %s\n' "$v" "$c" "$simulated" "$tuned" "$r"
  done
done

echo
echo "== convergence: best cost after N evaluations (FL-EMC, training scenarios, no polish)"
checkpoints=(1 10 25 50 100 150)
header="| algorithm   |"
for n in "${checkpoints[@]}"; do header+=$(printf ' %8s |' "$n"); done
echo "$header  wall"
for a in GN_CRS2_LM GN_ISRES GN_DIRECT_L GN_ESCH; do
  cfg="$out/convergence_$a.yaml"
  sed "s/^  algorithm: .*/  algorithm: $a/" "$here/convergence.yaml" > "$cfg"
  start=$(date +%s.%N)
  "$flemc" tune "$cfg" -o "$out/convergence_$a" > "$out/convergence_$a.log"
  wall=$(awk -v s="$start" -v e="$(date +%s.%N)" 'BEGIN { printf "%.0f s", e - s }')
  row=$(printf '| %-11s |' "$a")
  for n in "${checkpoints[@]}"; do
    row+=$(awk -F, -v n="$n" 'NR > 1 && $1 == n - 1 { b = $NF } END {
             if (b == "") printf " %8s |", "-"; else printf " %8.4f |", b }' \
             "$out/convergence_$a/history.csv")
  done
  echo "$row  $wall"
done
[ "$failed" -eq 0 ] || { echo "a target failed"; exit 1; }
