#!/bin/bash
# Resume from the file alone (docs/result-file.md "Resuming"; issue 18 item 7):
#  1. a run with --set values and a non-default --events-cap is killed (SIGKILL, every rank) in its
#     row phase; `summary` of the killed file says how many rows remain and prints the command that
#     finishes it; that command, run as printed (no scene, no --set, no --events-cap), gives a file
#     bit-identical to an uninterrupted run's;
#  2. --resume with the scene file but a --set missing or changed exits 2 and names every
#     differing key with both values;
#  3. a run killed while creating its file leaves only OUT.h5.tmp: `run OUT.h5 --resume` takes the
#     scene stored there and finishes, bit-identical too.
#   usage: resume_from_file.sh TRIBOMC SCENE WORKDIR
set -euo pipefail
bin=$(readlink -f "$1") scene=$(readlink -f "$2") dir=$3
here=$(dirname "$(readlink -f "${BASH_SOURCE[0]}")")
mkdir -p "$dir" && cd "$dir" && rm -rf ref.h5* part.h5* born.h5*
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
sets=(--set model.eps=0.02 --set design.samples=3000 --set outputs.events=true)
fail() { echo "FAIL: $*"; exit 1; }

mpiexec -n 2 "$bin" run "$scene" --out ref.h5 --quiet --events-cap 40 "${sets[@]}"

# 1. Killed in the row phase (once 5 % of the rows are done).
mpiexec -n 2 "$bin" run "$scene" --out part.h5 --quiet --max-chunk 16 --events-cap 40 "${sets[@]}" &
launcher=$!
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
        pass
    time.sleep(0.02)
sys.exit(1)
PY
ranks=$(pgrep -P "$launcher" -x tribomc || true)
[ -n "$ranks" ] || fail "the run ended before it could be killed (make the scene bigger)"
kill -KILL $ranks
wait "$launcher" || true

out=$("$bin" summary part.h5)
echo "$out" | sed -n 1,6p
pending=$(/usr/bin/python3 -c "import h5py; print(int((h5py.File('part.h5','r')['samples/status'][()] < 0).sum()))")
[ "$pending" -gt 0 ] || fail "the killed file has no rows left to run"
echo "$out" | grep -q "INCOMPLETE: $pending of 3000 rows not yet run" || fail "summary does not say that $pending rows remain"
cmd=$(echo "$out" | grep -A1 "Finish the file" | tail -1 | sed 's/^ *//')
case "$cmd" in
  *"run part.h5 --resume") ;;
  *) fail "summary's command does not continue the file from itself: $cmd" ;;
esac
json=$("$bin" summary part.h5 --json)
/usr/bin/python3 -c "import json, sys; j = json.loads(sys.argv[1]); r = j['resume']; assert r['rows_remaining'] == $pending and r['command'] == sys.argv[2], r" \
  "$json" "$cmd" || fail "summary --json: resume.rows_remaining and resume.command"

# 2. The scene file with a --set left out and one changed: exit 2, every differing key named.
set +e
msg=$("$bin" run "$scene" --out part.h5 --resume --set model.eps=0.03 --set design.samples=3000 2>&1 >/dev/null)
rc=$?
set -e
echo "$msg"
[ "$rc" = 2 ] || fail "a mismatching scene must exit 2, got $rc"
[ "$(echo "$msg" | wc -l)" = 1 ] || fail "one line expected"
for want in "differs from the file's in 2 keys" "outputs.events = (not set) (file: true)" "model.eps = 0.03 (file: 0.02)" \
            "tribomc run part.h5 --resume"; do
  echo "$msg" | grep -qF -- "$want" || fail "the mismatch message lacks: $want"
done

echo "running the printed command: $cmd"
bash -c "$cmd --quiet"
[ ! -d part.h5.events ] || fail "staging left after the resumed run"
/usr/bin/python3 "$here/compare_h5.py" ref.h5 part.h5 --expect-complete
"$bin" summary part.h5 | grep -q INCOMPLETE && fail "the finished file is still reported incomplete"

# 3. Killed while creating the file: only born.h5.tmp exists; its stored scene is enough.
TRIBOMC_TEST_PAUSE_CREATE=30 mpiexec -n 2 "$bin" run "$scene" --out born.h5 --quiet --events-cap 40 "${sets[@]}" &
launcher=$!
for _ in $(seq 200); do [ -e born.h5.tmp ] && break; sleep 0.05; done
sleep 0.5
ranks=$(pgrep -P "$launcher" -x tribomc || true)
[ -n "$ranks" ] || fail "the creating run ended before it could be killed"
kill -KILL $ranks
wait "$launcher" || true
[ -e born.h5.tmp ] && [ ! -e born.h5 ] || fail "expected only born.h5.tmp after a kill during creation"
mpiexec -q -n 2 "$bin" run born.h5 --resume 2>born.err
cat born.err | grep -v '^tribomc run: [0-9]*/' | head -3
grep -q "killed while being created" born.err || fail "the restart from born.h5.tmp is not announced"
/usr/bin/python3 "$here/compare_h5.py" ref.h5 born.h5 --expect-complete
echo "resume from the file alone: ok"
