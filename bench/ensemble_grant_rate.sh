#!/bin/bash
# Chunk grants per second of the ensemble scheduler (rank 0's server thread) at 2, 4 and 16
# ranks (16 oversubscribed on this machine). Goal: >= 1e4 grants/s at -n 16.
#   bench/ensemble_grant_rate.sh [BUILD_DIR] [N]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$root/build}
N=${2:-100000}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
for n in 2 4 16; do
  mpiexec -n $n --oversubscribe "$build/tests/ensemble/ensemble_grant_rate" "$N"
done
