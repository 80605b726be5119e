#!/bin/bash
# Kill and resume: a 2-rank run is killed with SIGKILL (every rank) mid-run; the file must be
# readable with complete = 0, some rows done and some not; --resume on 2 ranks then finishes it,
# and /inputs and /samples must be bit-identical to an uninterrupted run.
# With events on (RUN ARGS include --set outputs.events=true) the killed file's finished rows must
# have their event logs in part.h5.events/; the largest staging file is then cut to half its size
# (a torn last record and lost ones) before resuming: the finished rows that lose their record
# must be computed again, and /events must also be bit-identical to the uninterrupted run's.
#   usage: kill_resume.sh TRIBOMC SCENE WORKDIR [KILL_AFTER_SECONDS [RUN ARGS...]]
# (KILL_AFTER_SECONDS counts from the moment 5 % of the rows are done.)
set -euo pipefail
bin=$1 scene=$2 dir=$3 after=${4:-1.5}
shift $(( $# < 4 ? $# : 4 ))
mkdir -p "$dir" && cd "$dir" && rm -rf ref.h5 part.h5 ref.h5.events part.h5.events
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
here=$(dirname "$(readlink -f "${BASH_SOURCE[0]}")")
mpiexec -n 2 "$bin" run "$scene" --out ref.h5 --quiet "$@"

mpiexec -n 2 "$bin" run "$scene" --out part.h5 --quiet --max-chunk 16 "$@" &
launcher=$!
# Wait (one polling process, every 20 ms, at most 20 s) until 5 % of the rows are done, then
# KILL_AFTER_SECONDS more: the kill lands in the row phase however loaded the machine is.
/usr/bin/python3 - <<'PY' || true
import os, sys, time
import h5py
t_end = time.time() + 20
while time.time() < t_end:
    try:
        if os.path.exists("part.h5"):
            with h5py.File("part.h5", "r") as f:
                st = f["samples/status"][()]
                if (st >= 0).sum() >= 0.05 * st.size:
                    sys.exit(0)
    except (OSError, KeyError):
        pass  # the file is being created
    time.sleep(0.02)
sys.exit(1)
PY
sleep "$after"
ranks=$(pgrep -P "$launcher" -x tribomc || true)
if [ -z "$ranks" ]; then echo "FAIL: the run ended before it could be killed (make the scene bigger)"; exit 1; fi
echo "killing ranks $ranks with SIGKILL"
kill -KILL $ranks
wait "$launcher" || true

/usr/bin/python3 - <<'PY'
import h5py, sys
with h5py.File("part.h5", "r") as f:
    st = f["samples/status"][()]
    done, pending = int((st >= 0).sum()), int((st < 0).sum())
    print(f"killed file: complete = {int(f.attrs['complete'])}, {done} rows done, {pending} not run")
    if int(f.attrs["complete"]) != 0 or done == 0 or pending == 0:
        print("FAIL: expected a readable, incomplete file with some rows done"); sys.exit(1)
PY
events_on=0
if [ -d part.h5.events ]; then
  events_on=1
  /usr/bin/python3 - <<'PY'
import glob, os, sys
import h5py
with h5py.File("part.h5", "r") as f:
    done = int((f["samples/status"][()] >= 0).sum())
    has_flat = "offsets" in f["events"]
files = sorted(glob.glob("part.h5.events/run*.tev"))
size = sum(os.path.getsize(p) for p in files)
print(f"killed file: {len(files)} staging files, {size} bytes for {done} finished rows; /events/offsets present: {has_flat}")
if has_flat or not files or size == 0:
    print("FAIL: a killed run should have staged events and no assembled /events yet"); sys.exit(1)
# Lose the second half of the largest staging file, cutting through a record.
big = max(files, key=os.path.getsize)
os.truncate(big, os.path.getsize(big) // 2 + 3)
print(f"cut {big} to {os.path.getsize(big)} bytes")
PY
fi
# Without --resume or --force the file is left alone (exit 2).
sum_before=$(md5sum part.h5)
set +e; "$bin" run "$scene" --out part.h5 --quiet "$@" 2>/dev/null; rc=$?; set -e
[ "$rc" = 2 ] || { echo "FAIL: expected exit 2 for an existing file, got $rc"; exit 1; }
[ "$(md5sum part.h5)" = "$sum_before" ] || { echo "FAIL: the existing file was modified"; exit 1; }
mpiexec -n 2 "$bin" run "$scene" --out part.h5 --resume "$@" 2>resume.err
grep -v '^tribomc run: [0-9]*/' resume.err || true
if [ "$events_on" = 1 ] && ! grep -q 'without a staged event log' resume.err; then
  echo "FAIL: the resumed run did not recompute the rows whose staged events were cut"; exit 1
fi
if [ -d ref.h5.events ] || [ -d part.h5.events ]; then echo "FAIL: staging directories left after complete runs"; exit 1; fi
/usr/bin/python3 "$here/compare_h5.py" ref.h5 part.h5 --expect-complete --expect-motion
# --resume of the finished file computes nothing, keeps its /events and leaves no staging behind.
mpiexec -n 2 "$bin" run "$scene" --out part.h5 --resume --quiet "$@"
if [ -d part.h5.events ]; then echo "FAIL: a resume of a complete file left a staging directory"; exit 1; fi
/usr/bin/python3 "$here/compare_h5.py" ref.h5 part.h5 --expect-complete --expect-motion
