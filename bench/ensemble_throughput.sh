#!/bin/bash
# Throughput of `tribomc run` on 1 and 2 ranks for a scene (default: ensembles/default.toml),
# I/O included (the whole run, file creation to post-pass), and the 2-rank/1-rank ratio.
# Also prints each run's I/O and communication shares (tribomc run's last stderr line).
#   bench/ensemble_throughput.sh [SCENE] [TRIBOMC]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
scene=${1:-$root/ensembles/default.toml}
tribomc=${2:-${TRIBOMC:-$root/build/tribomc}}
work=$(mktemp -d /tmp/tribomc-bench.XXXXXX)
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
declare -A rate
for n in 1 2; do
  t0=$(date +%s.%N)
  mpiexec -n $n "$tribomc" run "$scene" --out "$work/t$n.h5" 2> "$work/log$n" || [ $? = 3 ]
  t1=$(date +%s.%N)
  N=$(/usr/bin/python3 -c "import h5py; print(h5py.File('$work/t$n.h5','r').attrs['n_samples'])")
  rate[$n]=$(/usr/bin/python3 -c "print($N / ($t1 - $t0))")
  printf "%d rank(s): %d samples in %.2f s (launch included): %.1f samples/s\n" $n "$N" \
    "$(/usr/bin/python3 -c "print($t1 - $t0)")" "${rate[$n]}"
  tail -1 "$work/log$n"
done
/usr/bin/python3 -c "print('speed-up 2 ranks / 1 rank: %.3f' % (${rate[2]} / ${rate[1]}))"
rm -rf "$work"
