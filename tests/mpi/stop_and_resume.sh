#!/usr/bin/env bash
# MPI runs that end early stay resumable, with any rank count, to the result of one
# uninterrupted run alone:
#   1. a tune whose rank 1 is killed (SIGKILL) ends the job with a non-zero code, and
#      `--resume` with 3 ranks finishes it to the serial result;
#   2. a tune stopped by tune.max_wall_time (rank 0's clock) ends on every rank alike (exit 1,
#      one message) and resumes with 3 ranks to the serial result;
#   3. a campaign of 100 runs on 2 ranks, extended to 150 with --resume on 3 ranks, equals 150
#      runs alone;
#   4. a failure on rank 0 alone (its output folder is a file) does not leave the other ranks
#      waiting: the job aborts with rank 0's message.
#   tests/mpi/stop_and_resume.sh FLEMC WORK_DIR
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
flemc="$1" work="$2"
mpi="$here/mpirun.sh"
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
same() {  # same DIR_A DIR_B FILES...: the files are identical
  local a="$1" b="$2"
  shift 2
  for f in "$@"; do cmp -s "$a/$f" "$b/$f" || fail "$b/$f differs from $a/$f"; done
}

# Long enough (a few seconds) to be killed in the middle.
sed -e 's/duration: 2}/duration: 20}/' -e 's/max_evaluations: 14/max_evaluations: 80/' \
  "$here/tune.yaml" > long.yaml
"$flemc" tune long.yaml -o ref > ref.log 2>&1 || { cat ref.log; fail "serial tune"; }

# 1. Kill rank 1 once a checkpoint with a few evaluations is published.
"$mpi" 2 "$flemc" tune long.yaml -o killed > killed.log 2>&1 &
launcher=$!
for _ in $(seq 600); do
  [ -f killed/history.csv ] && [ "$(wc -l < killed/history.csv)" -ge 5 ] && break
  sleep 0.05
done
victim=""
for pid in $(pgrep -P "$launcher"); do
  tr '\0' '\n' < "/proc/$pid/environ" 2>/dev/null | grep -qx OMPI_COMM_WORLD_RANK=1 && victim=$pid
done
if [ -z "$victim" ]; then
  fail "rank 1 not found (the run ended before the kill?)"
  wait "$launcher"
else
  kill -KILL "$victim"
  wait "$launcher"
  code=$?
  [ $code -ne 0 ] || fail "mpirun exited with 0 after rank 1 was killed"
  grep -q "rank 1" killed.log || fail "no message names rank 1: $(cat killed.log)"
  "$mpi" 3 "$flemc" tune long.yaml --resume killed > resumed.log 2>&1 ||
    { cat resumed.log; fail "resume of the killed run"; }
  same ref killed gains.yaml history.csv
fi

# 2. Stopped by the wall clock: every rank ends with exit 1, rank 0 alone explains.
sed 's/  threads: 2/  threads: 2\n  max_wall_time: 0.3/' long.yaml > short.yaml
"$mpi" 2 "$flemc" tune short.yaml -o clock > clock.log 2>&1
code=$?
[ $code -eq 1 ] || fail "wall-time stop exited with $code, not 1: $(cat clock.log)"
[ "$(grep -c 'stopped by tune.max_wall_time' clock.log)" -eq 1 ] ||
  fail "the wall-time message is not printed exactly once: $(cat clock.log)"
grep -q "aborting" clock.log && fail "a wall-time stop aborted the job: $(cat clock.log)"
"$mpi" 3 "$flemc" tune long.yaml --resume clock > clock-resumed.log 2>&1 ||
  { cat clock-resumed.log; fail "resume of the wall-time stop"; }
same ref clock gains.yaml history.csv

# 3. A campaign extended with another rank count.
"$flemc" campaign "$here/campaign.yaml" -o campaign-ref > campaign-ref.log 2>&1 ||
  fail "serial campaign"
sed 's/runs: 150/runs: 100/' "$here/campaign.yaml" > hundred.yaml
"$mpi" 2 "$flemc" campaign hundred.yaml -o campaign > campaign.log 2>&1 ||
  { cat campaign.log; fail "campaign of 100 runs on 2 ranks"; }
"$mpi" 3 "$flemc" campaign "$here/campaign.yaml" --resume campaign > campaign-resumed.log 2>&1 ||
  { cat campaign-resumed.log; fail "campaign extended on 3 ranks"; }
same campaign-ref campaign runs.csv summary.yaml

# 4. Rank 0 alone fails; the others wait in a collective until it aborts the job.
touch not-a-folder
start=$SECONDS
"$mpi" 3 "$flemc" tune "$here/tune.yaml" -o not-a-folder > lone.log 2>&1
code=$?
[ $code -ne 0 ] || fail "a failure on rank 0 alone exited with 0"
grep -q "exists and is not a folder" lone.log || fail "rank 0's message is missing: $(cat lone.log)"
grep -q "rank 0 of 3 failed" lone.log || fail "the abort does not name rank 0: $(cat lone.log)"
[ $((SECONDS - start)) -lt 90 ] || fail "the job took $((SECONDS - start)) s to end"

[ $failures -eq 0 ] && echo "OK: killed, clock-stopped and extended MPI runs resume to the serial result"
exit $((failures > 0))
