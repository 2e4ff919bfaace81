#!/usr/bin/env bash
# Times the demo's short tune (data/configs/demo.yaml's tune: section; issue 5: <= 60 s).
#   experiments/tuning/demo_time.sh [OUT_DIR]      (default out/tuning/demo)
# Until `flemc tune` takes its reference from the plan: section (apps/simulation_setup.cpp), a
# config without a simulation reference is refused; the script then times the same tune: section
# against a stand-in figure-eight of the plan's 9.4 s (flemc plan data/configs/demo.yaml) and says so.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
flemc="${FLEMC:-$root/build/apps/flemc}"
out="${1:-$root/out/tuning/demo}"
config="$root/data/configs/demo.yaml"
mkdir -p "$out"

run() {
  local start end
  start=$(date +%s.%N)
  "$flemc" tune "$1" -o "$out" > "$out.log" 2> "$out.err" || return $?
  end=$(date +%s.%N)
  grep -E "^(fl_emc|se3):" "$out.log"
  awk -v s="$start" -v e="$end" 'BEGIN { printf "flemc tune wall time: %.1f s (target <= 60 s)\n", e - s }'
}

status=0
run "$config" || status=$?
if [ "$status" -eq 2 ] && grep -q "no reference" "$out.err"; then
  echo "demo.yaml has no reference for flemc tune yet; timing against a stand-in figure-eight"
  standin="$out.standin.yaml"
  { cat "$config"
    printf 'simulation:\n  figure_eight: {center: [0, 0, 1.5], amplitude: [2.5, 1.2, 0], '
    printf 'period: 5, duration: 9.4}\n'; } > "$standin"
  run "$standin"
elif [ "$status" -ne 0 ]; then
  cat "$out.err"
  exit "$status"
fi
