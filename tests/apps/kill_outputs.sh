#!/usr/bin/env bash
# Kills flemc commands at random moments and checks that the output folder always holds one
# complete result: the previous one or the new one, never a mix of two runs, never a partial
# one. Each command alternates between two configs A and B whose outputs differ in every file,
# so a folder's files tell which run wrote them.
#   tests/apps/kill_outputs.sh FLEMC [KILLS_PER_COMMAND] [COMMAND...]
# FLEMC: the flemc program; KILLS_PER_COMMAND (default 20); commands: plan simulate identify
# tune campaign (default all). The signal is SIGKILL, SIGTERM or SIGINT at random, at a random moment
# within 1.2 x the command's own run time. Exits 1 on the first folder that is not whole.
set -euo pipefail
flemc="$(realpath "$1")"
kills="${2:-20}"
shift $(( $# >= 2 ? 2 : 1 ))
commands=("$@")
[ ${#commands[@]} -eq 0 ] && commands=(plan simulate identify tune campaign)
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# ---------------------------------------------------------------- the two configs per command
hover_sim() {  # $1: seed
  cat <<YAML
vehicle: hummingbird
simulation:
  controllers: [fl_emc, se3]
  hover: {position: [0, 0, 1], duration: 3}
  scenarios:
    - {name: wind, wind: {mean: [2, 0, 0], turbulence: {intensity: [0.3, 0.3, 0.1]}}, seed: $1}
    - {name: heavy, mismatch: {mass_scale: 1.1}, seed: $(( $1 + 1 ))}
YAML
}
plan_config() {  # $1: x of the far waypoint
  printf 'vehicle: hummingbird\nplan:\n  waypoints: [[0, 0, 1], [%s, 0, 1.5], [%s, 2, 1], [0, 2, 1]]\n  time_allocation: {method: heuristic}\n' "$1" "$1"
}
tune_config() {  # $1: seed
  cat <<YAML
vehicle: hummingbird
simulation:
  hover: {position: [0, 0, 1], yaw: 0.1, duration: 2}
tune:
  controllers: [fl_emc]
  max_evaluations: 60
  checkpoint_every: 5
  seed: $1
  training:
    - {name: wind, initial_error: {position: [0.2, -0.1, 0.1]}, wind: {mean: [2, 0, 0]}, seed: 11}
YAML
}
campaign_config() {  # $1: seed
  cat <<YAML
vehicle: hummingbird
simulation:
  controllers: [fl_emc, se3]
  hover: {position: [0, 0, 1], duration: 2}
campaign:
  runs: 512
  seed: $1
  checkpoint_every: 64
  uncertainty:
    mass_scale: {distribution: uniform, lower: 0.8, upper: 1.2}
    wind_speed: {distribution: uniform, lower: 0, upper: 4}
YAML
}
mkdir -p "$work/configs"
plan_config 3 >"$work/configs/plan_A.yaml"
plan_config 5 >"$work/configs/plan_B.yaml"
hover_sim 1 >"$work/configs/simulate_A.yaml"
hover_sim 7 >"$work/configs/simulate_B.yaml"
cp "$repo/data/configs/identify-iris.yaml" "$work/configs/identify_A.yaml"
cp "$repo/data/configs/identify-crazyflie.yaml" "$work/configs/identify_B.yaml"
sed -i "s|log: \.\./logs/|log: $repo/data/logs/|" "$work/configs/identify_A.yaml" "$work/configs/identify_B.yaml"
tune_config 1 >"$work/configs/tune_A.yaml"
tune_config 2 >"$work/configs/tune_B.yaml"
campaign_config 1 >"$work/configs/campaign_A.yaml"
campaign_config 2 >"$work/configs/campaign_B.yaml"

run() {  # $1 command, $2 A|B, $3 output folder: flemc's exit code
  "$flemc" "$1" "$work/configs/$1_$2.yaml" -o "$3" >/dev/null 2>&1
}

# A file without what differs between identical runs: lines naming a time (YAML), and the last
# column of metrics.csv (wall_time_s).
normalized() {
  case "$1" in
    *metrics.csv) sed -E 's/,[^,]*$//' "$1" ;;
    *) grep -v -E 'time|wall' "$1" || true ;;
  esac
}

files_of() { (cd "$1" && find . -type f ! -name .flemc-output | sort); }

# Which reference (A or B) a folder's files all come from; "mixed" or "partial" otherwise. A
# file both runs write alike (a scenario without randomness) fits either.
classify() {  # $1 command, $2 folder
  local dir="$2" candidates="A B" f ref
  [ -f "$dir/.flemc-output" ] || { echo "partial (no marker)"; return; }
  if [ "$1" = tune ]; then classify_tune "$dir"; return; fi
  if [ "$1" = campaign ]; then classify_campaign "$dir"; return; fi
  local files; files=$(files_of "$dir")
  [ -n "$files" ] || { echo "partial (empty)"; return; }
  for f in $files; do
    local fits=""
    for ref in A B; do
      if [ -f "$work/ref_$1_$ref/$f" ] && cmp -s <(normalized "$dir/$f") <(normalized "$work/ref_$1_$ref/$f"); then
        fits="$fits $ref"
      fi
    done
    [ -n "$fits" ] || { echo "partial ($f matches no complete run)"; return; }
    local kept=""
    for ref in $candidates; do [[ " $fits " == *" $ref "* ]] && kept="$kept $ref"; done
    [ -n "$kept" ] || { echo "mixed ($f from$fits, earlier files from $candidates)"; return; }
    candidates="${kept# }"
  done
  for ref in $candidates; do
    if cmp -s <(files_of "$dir") <(files_of "$work/ref_$1_$ref"); then echo "$ref"; return; fi
  done
  echo "partial (files missing)"
}

# A tune checkpoint is whole when its history is a prefix of its config's full history (the
# tuner is deterministic), its summary counts exactly those rows and every file is present.
classify_tune() {
  local dir="$1" label=""
  for ref in A B; do cmp -s "$dir/config.yaml" "$work/ref_tune_$ref/config.yaml" && label=$ref; done
  [ -n "$label" ] || { echo "partial (config.yaml of no run)"; return; }
  for f in gains.yaml summary.yaml history.csv; do
    [ -f "$dir/$f" ] || { echo "partial ($f missing)"; return; }
  done
  local size; size=$(stat -c %s "$dir/history.csv")
  cmp -s "$dir/history.csv" <(head -c "$size" "$work/ref_tune_$label/history.csv") ||
    { echo "mixed (history.csv is not $label's)"; return; }
  local rows evaluations
  rows=$(( $(wc -l <"$dir/history.csv") - 1 ))
  evaluations=$(grep -m1 -E '^ +evaluations:' "$dir/summary.yaml" | awk '{print $2}')
  [ "$rows" = "$evaluations" ] || { echo "mixed (history has $rows rows, summary $evaluations)"; return; }
  echo "$label"
}

# A campaign checkpoint is whole when its runs.csv is a prefix of its config's full runs.csv
# (run K depends only on the seed and K), its summary counts exactly those rows and every file
# is present.
classify_campaign() {
  local dir="$1" label=""
  for ref in A B; do cmp -s "$dir/config.yaml" "$work/ref_campaign_$ref/config.yaml" && label=$ref; done
  [ -n "$label" ] || { echo "partial (config.yaml of no run)"; return; }
  for f in runs.csv summary.yaml; do
    [ -f "$dir/$f" ] || { echo "partial ($f missing)"; return; }
  done
  local size; size=$(stat -c %s "$dir/runs.csv")
  cmp -s "$dir/runs.csv" <(head -c "$size" "$work/ref_campaign_$label/runs.csv") ||
    { echo "mixed (runs.csv is not $label's)"; return; }
  local rows runs
  rows=$(( $(wc -l <"$dir/runs.csv") - 1 ))
  runs=$(grep -m1 -E '^runs:' "$dir/summary.yaml" | awk '{print $2}')
  [ "$rows" = "$runs" ] || { echo "mixed (runs.csv has $rows rows, summary $runs)"; return; }
  echo "$label"
}

failures=0
for cmd in "${commands[@]}"; do
  start=$(date +%s.%N)
  run "$cmd" A "$work/ref_${cmd}_A" || { echo "$cmd: reference run A failed"; exit 1; }
  end=$(date +%s.%N)
  run "$cmd" B "$work/ref_${cmd}_B" || { echo "$cmd: reference run B failed"; exit 1; }
  seconds=$(awk "BEGIN{print $end - $start}")
  target="$work/out_$cmd"
  run "$cmd" A "$target"
  for i in $(seq 1 "$kills"); do
    config=$([ $((i % 2)) -eq 1 ] && echo B || echo A)
    signal=$(shuf -n1 -e KILL TERM INT)
    delay=$(awk -v s="$RANDOM" -v t="$seconds" 'BEGIN{srand(s); printf "%.3f", rand() * 1.2 * t}')
    "$flemc" "$cmd" "$work/configs/${cmd}_$config.yaml" -o "$target" >/dev/null 2>&1 &
    pid=$!
    sleep "$delay"
    kill -s "$signal" "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
    verdict=$(classify "$cmd" "$target")
    printf '%-8s kill %2d: %-4s after %6ss (run %s) -> %s\n' "$cmd" "$i" "$signal" "$delay" "$config" "$verdict"
    case "$verdict" in A|B) ;; *) failures=$((failures + 1)) ;; esac
  done
  # A complete run afterwards leaves nothing beside the folder.
  run "$cmd" A "$target"
  leftovers=$(find "$work" -maxdepth 1 -name ".out_$cmd.*" | wc -l)
  [ "$leftovers" -eq 0 ] || { echo "$cmd: $leftovers staging or lock files left"; failures=$((failures + 1)); }
done
echo "$(( ${#commands[@]} * kills - failures )) passed, $failures failed"
[ "$failures" -eq 0 ]
