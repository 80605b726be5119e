#!/bin/bash
# Kill and resume at the moments kill_resume.sh (mid-run) does not cover (issue 6 item 2):
#   early  all ranks killed with SIGKILL as soon as the result file exists (rank 0 is held in its
#          first sample by TRIBOMC_TEST_SLOW_RANK0, so few or no rows are done);
#   final  all ranks killed in the final serial phase, halfway through it (TRIBOMC_TEST_PAUSE_FINISH
#          holds rank 0 after /samples/reason is written to OUT.finishing).
# Each time the killed OUT must be a readable file with complete = 0 (after `final`: every row
# done), and `--resume` on 2 ranks must finish it with /inputs and /samples bit-identical to an
# uninterrupted run (compare_h5.py) and no OUT.finishing left behind.
#   usage: kill_phases.sh TRIBOMC SCENE WORKDIR
set -euo pipefail
bin=$1 scene=$2 dir=$3
here=$(dirname "$(readlink -f "${BASH_SOURCE[0]}")")
mkdir -p "$dir" && cd "$dir" && rm -rf ref.h5* part.h5*
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mpiexec -n 2 "$bin" run "$scene" --out ref.h5 --quiet

wait_for() {  # PATH SECONDS: until PATH exists
  local t=0
  while [ ! -e "$1" ]; do sleep 0.02; t=$((t + 1)); [ "$t" -lt $(( $2 * 50 )) ] || return 1; done
}
kill_all() {  # LAUNCHER-PID
  local ranks
  ranks=$(pgrep -P "$1" -x tribomc || true)
  if [ -z "$ranks" ]; then echo "FAIL: the run ended before it could be killed"; exit 1; fi
  kill -KILL $ranks
  wait "$1" || true
}
check_killed() {  # MODE: the killed file is readable, incomplete; after 'final' every row is done
  /usr/bin/python3 - "$1" <<'PY'
import sys, h5py
mode = sys.argv[1]
with h5py.File("part.h5", "r") as f:
    st = f["samples/status"][()]
    done, complete = int((st >= 0).sum()), int(f.attrs["complete"])
print(f"{mode}: killed file readable, complete = {complete}, {done} of {st.size} rows done")
if complete != 0 or (mode == "final" and done != st.size) or (mode == "early" and done == st.size):
    print(f"FAIL: {mode}: expected complete = 0" + (" with every row done" if mode == "final" else " and rows left"))
    sys.exit(1)
PY
}
resume_and_compare() {  # MODE
  mpiexec -n 2 "$bin" run "$scene" --out part.h5 --resume --quiet
  [ ! -e part.h5.finishing ] || { echo "FAIL: $1: part.h5.finishing left after the resume"; exit 1; }
  /usr/bin/python3 "$here/compare_h5.py" ref.h5 part.h5 --expect-complete --expect-motion
  echo "ok: $1: --resume gives /inputs and /samples bit-identical to the uninterrupted run"
}

# early
TRIBOMC_TEST_SLOW_RANK0=5 mpiexec -n 2 -x TRIBOMC_TEST_SLOW_RANK0 "$bin" run "$scene" --out part.h5 --quiet &
launcher=$!
wait_for part.h5 30 || { echo "FAIL: early: no part.h5 after 30 s"; exit 1; }
sleep 0.5  # rank 1 has begun its first chunks; rank 0 is still in its first sample
kill_all "$launcher"
check_killed early
resume_and_compare early

# final
rm -rf part.h5 part.h5.*
TRIBOMC_TEST_PAUSE_FINISH=30 mpiexec -n 2 -x TRIBOMC_TEST_PAUSE_FINISH "$bin" run "$scene" --out part.h5 --quiet &
launcher=$!
wait_for part.h5.finishing 120 || { echo "FAIL: final: no part.h5.finishing after 120 s"; exit 1; }
sleep 1  # inside the pause: /samples/reason written to the copy, /summary not yet
kill_all "$launcher"
if [ -e part.h5.finishing ]; then
  # What the kill did to the copy (had the final phase written OUT itself, this would be OUT).
  /usr/bin/python3 -c "
import h5py
try:
    with h5py.File('part.h5.finishing', 'r') as f: print('final: the half-finished copy opens; complete =', int(f.attrs['complete']))
except Exception as e: print('final: the half-finished copy does not open:', str(e).splitlines()[0])
"
fi
check_killed final
resume_and_compare final
echo "kill_phases: all ok"
