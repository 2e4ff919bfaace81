#!/usr/bin/env bash
# Speed-up of `mpirun -n R flemc tune` at R = 1, 2, 4 ranks of one thread each: a robust tune
# whose 6 candidates fly 1024 draws each (scaling.yaml). Reports the scenario time, the cost of
# one 1024-scenario evaluation and the time inside the MPI collectives per evaluation (from
# FLEMC_MPI_TIMING), checks the target  evaluation <= 1.1 x scenario x 1024 / R + 1 ms  for
# R <= 2, and evaluates the speed-up model of README.md at 64..1024 ranks from these figures.
#   experiments/mpi_scaling/run.sh [OUT_DIR]      (default out/mpi_scaling)
# Uses $FLEMC, else build/apps/flemc (built with FLEMC_WITH_MPI). On a 2-core machine R = 4 is
# oversubscribed (two ranks per core): its figure measures time sharing, not scaling.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
flemc="${FLEMC:-$root/build/apps/flemc}"
out="${1:-$root/out/mpi_scaling}"
rm -rf "$out" && mkdir -p "$out"
now() { date +%s.%N; }

{
  echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
  echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
} > "$out/results.txt"

start=$(now)
"$flemc" tune "$here/scaling.yaml" -o "$out/alone" > "$out/alone.log" 2>&1
echo "alone (no mpirun): $(awk -v a="$(now)" -v b="$start" 'BEGIN{printf "%.2f", a - b}') s wall" \
  >> "$out/results.txt"

for ranks in 1 2 4; do
  start=$(now)
  FLEMC_MPI_TIMING=1 "$root/tests/mpi/mpirun.sh" "$ranks" "$flemc" tune "$here/scaling.yaml" \
    -o "$out/r$ranks" > "$out/r$ranks.log" 2>&1
  wall=$(awk -v a="$(now)" -v b="$start" 'BEGIN{printf "%.3f", a - b}')
  echo "wall $ranks $wall" >> "$out/timing.txt"
  grep '^flemc: rank' "$out/r$ranks.log" | sed "s/^/timing $ranks /" >> "$out/timing.txt"
  cmp -s "$out/alone/gains.yaml" "$out/r$ranks/gains.yaml" &&
    cmp -s "$out/alone/history.csv" "$out/r$ranks/history.csv" ||
    { echo "FAIL: $ranks ranks tuned other gains than one process" | tee -a "$out/results.txt"; exit 1; }
done
echo "gains.yaml and history.csv identical alone and with 1, 2 and 4 ranks" >> "$out/results.txt"
# The collectives alone (no scenario): the communication floor of one evaluation.
collectives="$(dirname "$flemc")/../bench/flemc_mpi_collectives"
for ranks in 2 4; do
  "$root/tests/mpi/mpirun.sh" "$ranks" "$collectives" 1024 2000 | tee -a "$out/results.txt" |
    awk -v r="$ranks" '{print "collectives", r, $(NF-1)}' >> "$out/timing.txt"
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)" >> "$out/results.txt"

# timing lines: timing R flemc: rank K of R: C computations of N results, compute X s,
#               all-gather G s, B broadcasts Y s
awk -v cores="$(nproc)" '
  $1 == "wall" { wall[$2] = $3; next }
  $1 == "collectives" { median_us[$2] = $3; next }
  $1 == "timing" {
    r = $2; k = $5 + 0
    calls = $8; results = $11; compute = $14; gather = $17; bcasts = $19; bcast = $21
    if (k == 0) { c0[r] = compute; g0[r] = gather; calls0[r] = calls; n0[r] = results
                  b0[r] = bcast; nb[r] = bcasts }
    comm = (gather + bcast) / calls
    if (!(r in mincomm) || comm < mincomm[r]) mincomm[r] = comm
    next
  }
  END {
    # Scenario time: one rank, one thread, every scenario of the run.
    ts = c0[1] / n0[1]
    printf "scenario time (R = 1): %.3f ms (%d scenarios, %.2f s)\n", 1e3 * ts, n0[1], c0[1]
    # The 2 validation computations (4 scenarios together) are counted with the evaluations:
    # they add < 0.1 %% to the per-evaluation figure.
    printf "%-3s %9s %8s %16s %13s %15s %15s %7s\n", "R", "wall [s]", "speed-up", \
      "eval 1024 [ms]", "target [ms]", "comm/eval [ms]", "rank0 wait [ms]", "target"
    for (r = 1; r <= 4; r *= 2) {
      evals = calls0[r] - 2
      per_eval = (c0[r] + g0[r] + b0[r]) / evals
      target = 1.1 * ts * 1024 / r + 1e-3
      verdict = r <= 2 ? (per_eval <= target ? "met" : "NOT met") : "n/a"
      if (r > cores) verdict = verdict " (oversubscribed: " r " ranks on " cores " cores)"
      printf "%-3d %9.2f %8.2f %16.1f %13.1f %15.3f %15.3f  %s\n", r, wall[r], wall[1] / wall[r], \
        1e3 * per_eval, 1e3 * target, 1e3 * mincomm[r], 1e3 * (g0[r] + b0[r]) / calls0[r], verdict
    }
    # Model (README.md): T(R) = ts ceil(1024 / R) + 2 alpha log2 R + 8 KiB / beta, for two
    # interconnects; the serial part per evaluation (NLopt, aggregate) is below 0.1 ms and left out.
    printf "\nmodel, 1024 scenarios of %.3f ms: speed-up T(1) / T(R)\n", 1e3 * ts
    # alpha measured here: half the median of the R = 2 collectives (one all-gather and one
    # broadcast, one step each) over shared memory, the floor no network reaches.
    alpha_here = median_us[2] / 2 * 1e-6
    printf "%-6s %22s %22s %26s\n", "R", "alpha 2 us, 10 GB/s", "alpha 50 us, 1 GB/s", \
      sprintf("alpha %.1f us (here), 10 GB/s", 1e6 * alpha_here)
    split("64 128 256 512 1024", rs, " ")
    for (i = 1; i <= 5; ++i) {
      r = rs[i]; share = int((1024 + r - 1) / r)
      t1 = ts * 1024
      fast = ts * share + 2 * 2e-6 * log(r) / log(2) + 8192 / 10e9
      slow = ts * share + 2 * 50e-6 * log(r) / log(2) + 8192 / 1e9
      here = ts * share + 2 * alpha_here * log(r) / log(2) + 8192 / 10e9
      printf "%-6d %22.0f %22.0f %26.0f\n", r, t1 / fast, t1 / slow, t1 / here
    }
  }' "$out/timing.txt" >> "$out/results.txt"
cat "$out/results.txt"
