#!/usr/bin/env bash
# The identified disturbance model reaching the FL-EMC design, end to end:
#   experiments/disturbance_design/run.sh [OUT_DIR]      (default out/disturbance_design)
# 1. simulate the windy training hover (train.yaml), 2. identify it (identify.yaml),
# 3. fly the held-out scenarios of flights.yaml with the default design and with
# controller.fl_emc.disturbance_model naming the identification, 4. print the RMS position
# error per condition (mean and worst over its seeds). Uses $FLEMC, else build/apps/flemc.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
flemc="${FLEMC:-$root/build/apps/flemc}"
out="${1:-$root/out/disturbance_design}"
mkdir -p "$out"

echo "== training flight and its identification"
"$flemc" simulate "$here/train.yaml" -o "$out/train" > /dev/null
"$flemc" identify "$here/identify.yaml" --log "$out/train/train/fl_emc/log.csv" \
    -o "$out/identify" > "$out/identify.txt"
sed -n '/^disturbance:/,/^[a-z_]*:$/p' "$out/identify/identification.yaml" | grep -v '^warnings' \
    | sed -E 's/, (unit|sigma|white_noise_sigma|step_s|discrete_pole|discrete_noise_variance|increment_correlation): [^,}]*//g'

# The two designs fly the same scenarios; the identified one names the identification
# relative to its own folder.
cp "$here/flights.yaml" "$out/default.yaml"
{ cat "$here/flights.yaml"
  printf 'controller:\n  fl_emc:\n    disturbance_model: {file: identify/identification.yaml}\n'
} > "$out/identified.yaml"
for design in default identified; do
  echo; echo "== $design design"
  "$flemc" config --check "$out/$design.yaml" | grep -E "^#   fl_emc" || true
  "$flemc" simulate "$out/$design.yaml" -o "$out/$design" > /dev/null
done

echo; echo "== RMS position error [mm] per condition over its seeds (metrics from 5 s on)"
python3 "$here/summarize.py" "$out/default/metrics.csv" "$out/identified/metrics.csv"
