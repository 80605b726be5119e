#!/bin/bash
# Run the default ensemble on 2 ranks on this machine and print its summary.
#   jobs/local.sh [SCENE] [OUT.h5] [extra tribomc run options, e.g. --resume or --force]
#   jobs/local.sh OUT.h5 OUT.h5 --resume      # continue a killed run from the scene stored in OUT.h5
# The binary is $TRIBOMC, default build/tribomc of this checkout; RANKS (default 2) ranks, and
# MPIEXEC_FLAGS for more mpiexec options (e.g. --oversubscribe). Open MPI refuses to run as root
# unless told; the two OMPI_ALLOW_* variables tell it (harmless for other users).
#
# One line per error: tribomc prints an error that every rank meets once, and mpiexec runs with
# -q (Open MPI 4.1's quiet flag), which drops the two blocks mpiexec adds whenever a rank exits
# non-zero. -q also silences Open MPI's own failures, e.g. "not enough slots" (exit 1 with no
# text at all), so the slots are checked before starting, and a failure without any message is
# reported here with the command to rerun without -q. (orte_abort_on_non_zero_status=0 would also
# drop the blocks, but it makes mpiexec exit 0 on failure: never use it.)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
scene=${1:-$root/ensembles/default.toml}
out=${2:-default.h5}
shift $(( $# > 2 ? 2 : $# )) || true
tribomc=${TRIBOMC:-$root/build/tribomc}
ranks=${RANKS:-2}
read -r -a flags <<< "${MPIEXEC_FLAGS:-}"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
if ! [[ "$ranks" =~ ^[1-9][0-9]*$ ]]; then
  echo "error: RANKS = $ranks: not a number of ranks (allowed: an integer >= 1)" >&2
  exit 2
fi

# The slots Open MPI sees here (its allocation: cores, a hostfile, a batch system), unless told to
# oversubscribe. Without them mpiexec -q would fail silently.
oversubscribe=0
case " ${flags[*]:-} " in *" --oversubscribe "*) oversubscribe=1 ;; esac
case "${OMPI_MCA_rmaps_base_oversubscribe:-}" in 1|true|yes) oversubscribe=1 ;; esac
if [ "$oversubscribe" = 0 ]; then
  slots=$(mpiexec --display-allocation -n 1 true 2>/dev/null | sed -n 's/.* slots=\([0-9]*\) .*/\1/p' \
          | awk '{ s += $1 } END { if (NR) print s }') || slots=
  if [ -n "$slots" ] && [ "$ranks" -gt "$slots" ]; then
    echo "error: RANKS = $ranks: more ranks than the $slots slots Open MPI has here (allowed: RANKS <= $slots, or MPIEXEC_FLAGS=--oversubscribe to share cores)" >&2
    exit 2
  fi
fi

# Run, with stderr passed through and kept, to tell a silent failure from a reported one.
errlog=$(mktemp)
trap 'rm -f "$errlog"' EXIT
set +e
{ mpiexec -q -n "$ranks" ${flags[@]+"${flags[@]}"} "$tribomc" run "$scene" --out "$out" "$@" 2>&1 1>&3 3>&- \
    | tee "$errlog" >&2 3>&-; rc=${PIPESTATUS[0]}; } 3>&1
set -e
if [ "$rc" != 0 ] && [ ! -s "$errlog" ]; then
  again="mpiexec -n $ranks ${flags[*]:+${flags[*]} }$tribomc run $scene --out $out${*:+ $*}"
  echo "error: mpiexec exited with code $rc without a message (-q hides Open MPI's own errors); rerun without -q to see it: $again" >&2
fi
# 3 means: finished, some samples failed (they are in the file with their reasons).
if [ "$rc" != 0 ] && [ "$rc" != 3 ]; then exit "$rc"; fi
"$tribomc" summary "$out"
exit "$rc"
