#!/bin/bash
# Run the default ensemble on 2 ranks on this machine and print its summary.
#   jobs/local.sh [SCENE] [OUT.h5] [extra tribomc run options, e.g. --resume or --force]
# The binary is $TRIBOMC, default build/tribomc of this checkout. Open MPI refuses to run as root
# unless told; these two variables tell it (harmless for other users).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
scene=${1:-$root/ensembles/default.toml}
out=${2:-default.h5}
shift $(( $# > 2 ? 2 : $# )) || true
tribomc=${TRIBOMC:-$root/build/tribomc}
ranks=${RANKS:-2}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
set +e
mpiexec -n "$ranks" "$tribomc" run "$scene" --out "$out" "$@"
rc=$?
set -e
# 3 means: finished, some samples failed (they are in the file with their reasons).
if [ "$rc" != 0 ] && [ "$rc" != 3 ]; then exit "$rc"; fi
"$tribomc" summary "$out"
exit "$rc"
