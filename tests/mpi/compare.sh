#!/usr/bin/env bash
# Runs one flemc command alone and with `mpirun -n R`, and checks that the output folders are
# the same bit for bit (only the wall-time lines of summary.yaml may differ).
#   tests/mpi/compare.sh FLEMC R WORK_DIR FILES -- flemc arguments (with OUT for the output folder)
# e.g. compare.sh build/apps/flemc 3 /tmp/t "gains.yaml history.csv summary.yaml" -- tune c.yaml -o OUT
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
flemc="$1" ranks="$2" work="$3" files="$4"
shift 4
[ "$1" = "--" ] && shift
rm -rf "$work" && mkdir -p "$work"
with_out() { local out="$1"; shift; for a in "$@"; do [ "$a" = OUT ] && echo "$out" || echo "$a"; done; }
mapfile -t serial_args < <(with_out "$work/serial" "$@")
mapfile -t mpi_args < <(with_out "$work/mpi" "$@")
"$flemc" "${serial_args[@]}" > "$work/serial.log" 2>&1 || { cat "$work/serial.log"; exit 1; }
"$here/mpirun.sh" "$ranks" "$flemc" "${mpi_args[@]}" > "$work/mpi.log" 2>&1 ||
  { cat "$work/mpi.log"; echo "FAIL: mpirun -n $ranks exited with $?"; exit 1; }
status=0
for f in $files; do
  if [ "$f" = summary.yaml ]; then
    # Wall times are the only fields that depend on the run, not on the inputs.
    cmp <(grep -v wall_time "$work/serial/$f") <(grep -v wall_time "$work/mpi/$f") ||
      { echo "FAIL: $f differs with $ranks ranks"; diff "$work/serial/$f" "$work/mpi/$f" | head; status=1; }
  else
    cmp "$work/serial/$f" "$work/mpi/$f" ||
      { echo "FAIL: $f differs with $ranks ranks"; status=1; }
  fi
done
[ $status -eq 0 ] && echo "OK: $files identical alone and with $ranks ranks"
exit $status
