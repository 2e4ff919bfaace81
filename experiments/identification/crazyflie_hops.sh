#!/usr/bin/env bash
# The Crazyflie motor log (data/logs/crazyflie-motor_E8_log00.csv) holds two hops; this cuts it
# between them (the vehicle is on the ground from 21.6 s to 26.9 s) into two logs and identifies
# them with `identify.logs`, each hop on its own, printing the flight-to-flight spread:
#   experiments/identification/crazyflie_hops.sh [OUT_DIR]      (default out/crazyflie-hops)
# Uses $FLEMC, else build/apps/flemc. The config is data/configs/identify-crazyflie.yaml with
# `log` replaced by `logs: [hop-1.csv, hop-2.csv]`.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
flemc="${FLEMC:-$root/build/apps/flemc}"
out="${1:-$root/out/crazyflie-hops}"
log="$root/data/logs/crazyflie-motor_E8_log00.csv"
cut_s=24.2  # on the ground between the hops [s]
mkdir -p "$out"
# Column 1 is t_s; the header goes to both halves.
awk -F, -v cut="$cut_s" -v a="$out/hop-1.csv" -v b="$out/hop-2.csv" \
    'NR == 1 { print > a; print > b; next } { print > ($1 < cut ? a : b) }' "$log"
sed -e 's|^  log: .*|  logs: [hop-1.csv, hop-2.csv]|' "$root/data/configs/identify-crazyflie.yaml" > "$out/identify-hops.yaml"
"$flemc" identify "$out/identify-hops.yaml" -o "$out/identify"
