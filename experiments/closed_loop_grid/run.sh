#!/usr/bin/env bash
# FL-EMC vs INDI vs SE(3) on a grid of wind x model mismatch, and FL-EMC design variants (disturbance
# order, cancel_known_terms, measurement sets) on three scenarios. Writes every metrics.yaml
# under OUT_DIR and prints the two tables (also saved as OUT_DIR/tables.txt).
#   experiments/closed_loop_grid/run.sh [OUT_DIR]      (default out/closed_loop_grid)
# Uses $FLEMC, else build/apps/flemc (build first: scripts/dev build).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
flemc="${FLEMC:-$root/build/apps/flemc}"
out="${1:-$root/out/closed_loop_grid}"
mkdir -p "$out"

# <key> of <scenario> <controller> in a metrics.yaml written by flemc simulate.
metric() {
  awk -v s="  \"$2\":" -v c="    \"$3\":" -v k="$4:" '
    $0 == s { in_s = 1; next } /^  "/ { in_s = 0 }
    in_s && $0 == c { in_c = 1; next } /^    "/ { in_c = 0 }
    in_s && in_c && $1 == k { print $2; exit }' "$1"
}
# RMS position error in mm, or "div@T" when the run diverged at T s.
cell() {
  if [ "$(metric "$1" "$2" "$3" diverged)" = "true" ]; then
    printf 'div@%.1f' "$(metric "$1" "$2" "$3" diverged_at_s)"
  else
    awk -v x="$(metric "$1" "$2" "$3" rms_position_error_m)" 'BEGIN { printf "%.2f", 1e3 * x }'
  fi
}

"$flemc" simulate "$here/wind_mismatch.yaml" -o "$out/wind_mismatch" > "$out/wind_mismatch.txt"
# The three controllers tuned on three scenarios spread over the grid (other seeds), then the grid
# flown again with the tuned gains: tuned against tuned.
"$flemc" tune "$here/tune.yaml" -o "$out/tune" > "$out/tune.txt"
"$flemc" simulate "$here/wind_mismatch.yaml" --gains "$out/tune/gains.yaml" \
  -o "$out/wind_mismatch_tuned" > "$out/wind_mismatch_tuned.txt"
variants=(default order2 no_cancel no_cancel_order2 position_only position_acceleration_jerk
          yaw_angle_only)
for v in "${variants[@]}"; do
  "$flemc" simulate "$here/variants.yaml" --gains "$here/variants/$v.yaml" -o "$out/$v" \
    > "$out/$v.txt"
done

{
  for gains in default tuned; do
    m="$out/wind_mismatch/metrics.yaml"
    [ "$gains" = tuned ] && m="$out/wind_mismatch_tuned/metrics.yaml"
    echo "== FL-EMC / INDI / SE(3), $gains gains: RMS position error [mm] after 3 s (figure-eight, 2.5 m/s peak)"
    printf '%-12s' "wind \\ mism"
    for mm in 0 10 20 30; do printf '%-26s' "$mm %"; done
    echo
    cells=()
    for w in 0 2 4 6 8; do
      printf '%-12s' "$w m/s"
      for mm in 0 10 20 30; do
        s="wind${w}_mismatch${mm}"
        f="$(cell "$m" "$s" fl_emc)" i="$(cell "$m" "$s" indi)" e="$(cell "$m" "$s" se3)"
        printf '%-26s' "$f / $i / $e"
        cells+=("$f $i $e")
      done
      echo
    done
    # Over the 20 cells: INDI against SE(3) (the anchor's targets) and FL-EMC against INDI.
    printf '%s\n' "${cells[@]}" | awk '
      function div(x) { return x ~ /^div/ }
      { n++
        if (div($2) && !div($3)) indi_div_where_se3_holds++
        if (!div($2) && (div($3) || $2 < $3)) indi_beats_se3++
        if (!div($1) && !div($2)) { r[++k] = $1 / $2; if ($1 <= $2) fl_at_or_below++ } }
      END {
        for (a = 1; a <= k; a++) for (b = a + 1; b <= k; b++) if (r[b] < r[a]) { t = r[a]; r[a] = r[b]; r[b] = t }
        median = k % 2 ? r[(k + 1) / 2] : (r[k / 2] + r[k / 2 + 1]) / 2
        printf "INDI diverges where SE(3) holds: %d of %d cells; INDI below SE(3): %d of %d (%.0f %%)\n",
               indi_div_where_se3_holds, n, indi_beats_se3, n, 100 * indi_beats_se3 / n
        printf "FL-EMC / INDI: median ratio %.2f, FL-EMC at or below INDI in %d of %d cells\n",
               median, fl_at_or_below, k }'
    echo
  done
  echo
  echo "== FL-EMC design variants: RMS position error [mm] after 3 s"
  scenarios=(calm_noisy wind4_mismatch15 wind8_mismatch30)
  printf '%-28s' "variant"
  for s in "${scenarios[@]}"; do printf '%-18s' "$s"; done
  echo
  for v in "${variants[@]}"; do
    printf '%-28s' "$v"
    for s in "${scenarios[@]}"; do printf '%-18s' "$(cell "$out/$v/metrics.yaml" "$s" fl_emc)"; done
    echo
  done
  printf '%-28s' "se3 (default gains)"
  for s in "${scenarios[@]}"; do printf '%-18s' "$(cell "$out/default/metrics.yaml" "$s" se3)"; done
  echo
} | tee "$out/tables.txt"
