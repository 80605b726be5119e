#!/bin/bash
# Reproducibility across rank counts: the same scene on 1, 2 and 3 ranks (3 oversubscribed on 2
# cores) must give bit-identical /inputs and /samples (and /events when the scene stores them), and
# the same motion statistics (/summary/orbit_timeline, /summary/survival, settled counts).
#   usage: repro.sh TRIBOMC SCENE WORKDIR [RUN ARGS...]   (e.g. --set outputs.events=true)
set -euo pipefail
bin=$1 scene=$2 dir=$3
shift 3
mkdir -p "$dir" && cd "$dir" && rm -f r1.h5 r2.h5 r3.h5
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
"$bin" run "$scene" --out r1.h5 --quiet "$@"                           # singleton: a 1-rank MPI program
mpiexec -n 2 "$bin" run "$scene" --out r2.h5 --quiet --max-chunk 7 "$@"
mpiexec -n 3 --oversubscribe "$bin" run "$scene" --out r3.h5 --quiet --max-chunk 3 "$@"
here=$(dirname "$(readlink -f "${BASH_SOURCE[0]}")")
/usr/bin/python3 "$here/compare_h5.py" r1.h5 r2.h5 --expect-complete --expect-motion
/usr/bin/python3 "$here/compare_h5.py" r1.h5 r3.h5 --expect-complete --expect-motion
