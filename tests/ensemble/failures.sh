#!/bin/bash
# Failures are outcomes: with an event cap many samples fail; the run finishes with exit 3, the
# failed rows have status 1, orbit `failed` and their reason, and /summary counts them as `failed`
# and leaves them out of n_valid.   usage: failures.sh TRIBOMC SCENE WORKDIR
set -uo pipefail
bin=$1 scene=$2 dir=$3
mkdir -p "$dir" && cd "$dir" && rm -f f.h5
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mpiexec -n 2 "$bin" run "$scene" --set solver.max_events=30 --out f.h5 --quiet 2>/dev/null
rc=$?
[ "$rc" = 3 ] || { echo "FAIL: exit code $rc, expected 3"; exit 1; }
/usr/bin/python3 - <<'PY'
import h5py, sys
with h5py.File("f.h5", "r") as f:
    st = f["samples/status"][()]
    orbit = f["samples/orbit"][()]
    reason = f["samples/reason"][()]
    n_failed, n_ok = int((st == 1).sum()), int((st == 0).sum())
    failed_code = h5py.check_enum_dtype(f["samples/orbit"].dtype)["failed"]
    counts = f["summary/orbit/counts"][()]
    checks = {
        "some samples failed and some did not": n_failed > 0 and n_ok > 0,
        "every row finished": n_failed + n_ok == st.size,
        "failed rows have orbit failed": bool((orbit[st == 1] == failed_code).all()),
        "failed rows have an event_cap reason": all(r.decode().startswith("event_cap") for r in reason[st == 1]),
        "ok rows have an empty reason": all(r == b"" for r in reason[st == 0]),
        "summary counts them as failed": int(counts[failed_code]) == n_failed,
        "n_valid counts the ok rows only": int(f["summary/p_max/n_valid"][()]) == n_ok,
    }
    print(f"{n_failed} failed, {n_ok} ok")
    for k, v in checks.items():
        print(("ok   " if v else "FAIL ") + k)
    sys.exit(0 if all(checks.values()) else 1)
PY
