#!/bin/bash
# Peak memory per rank against N: the cheap scalar-only scene at N = 10^4 and 10^6 on 2 ranks.
# tribomc run reports the peak RSS (max over ranks) at the end of the row phase and after the
# post-pass (which holds one column of N doubles at a time); /usr/bin/time gives each process's.
#   bench/ensemble_memory.sh [TRIBOMC] [N1 N2 ...]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
tribomc=${1:-${TRIBOMC:-$root/build/tribomc}}
shift || true
sizes=${*:-10000 1000000}
work=$(mktemp -d /tmp/tribomc-mem.XXXXXX)
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
for N in $sizes; do
  mpiexec -n 2 /usr/bin/time -f "  process max RSS %M kB, %e s" "$tribomc" run "$root/bench/ensemble_cheap.toml" \
    --set design.samples=$N --out "$work/m.h5" --force 2> "$work/log" || true
  echo "N = $N: $(grep 'samples (' "$work/log" | tail -1 | sed 's/^tribomc run: //')"
  grep -E "rank-seconds|process max RSS" "$work/log" | sed 's/^tribomc run: /  /'
  ls -l "$work/m.h5" | awk '{printf "  file size %.1f MB\n", $5/1e6}'
done
rm -rf "$work"
