#!/usr/bin/env bash
# Times the demo's short tune: data/configs/demo.yaml's tune: section (every controller against
# the plan: section's trajectory); the goal is <= 60 s.
#   experiments/tuning/demo_time.sh [OUT_DIR]      (default out/tuning/demo)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
flemc="${FLEMC:-$root/build/apps/flemc}"
out="${1:-$root/out/tuning/demo}"
mkdir -p "$(dirname "$out")"

start=$(date +%s.%N)
"$flemc" tune "$root/data/configs/demo.yaml" -o "$out" > "$out.log"
end=$(date +%s.%N)
grep -E "^(fl_emc|se3|indi):" "$out.log"
awk -v s="$start" -v e="$end" \
  'BEGIN { printf "flemc tune wall time: %.1f s (target <= 60 s)\n", e - s }'
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
