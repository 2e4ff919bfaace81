#!/usr/bin/env bash
# mpirun for flemc's tests and experiments on one machine: R ranks over shared memory only
# (btl self,vader: no network at all), more ranks than cores allowed (--oversubscribe), no core
# binding (each rank runs a thread pool; binding would pin its threads to one core), and root
# allowed (CI containers run as root; Open MPI refuses root without the two variables).
#   tests/mpi/mpirun.sh R PROGRAM [ARGS...]
set -euo pipefail
ranks="$1"
shift
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
exec mpirun -n "$ranks" --oversubscribe --bind-to none --mca btl self,vader "$@"
