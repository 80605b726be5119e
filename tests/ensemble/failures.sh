#!/bin/bash
# Failures are outcomes: with an event cap many samples fail; the run finishes with exit 3, the
# failed rows have status 1, orbit `failed` and their reason, and /summary counts them as `failed`
# and leaves them out of n_valid; in /samples/orbit_timeline they are `failed` from the window they
# failed in.   usage: failures.sh TRIBOMC SCENE WORKDIR
set -uo pipefail
bin=$1 scene=$2 dir=$3
mkdir -p "$dir" && cd "$dir" && rm -f f.h5
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mpiexec -n 2 "$bin" run "$scene" --set solver.max_events=30 --out f.h5 --quiet 2>/dev/null
rc=$?
[ "$rc" = 3 ] || { echo "FAIL: exit code $rc, expected 3"; exit 1; }
/usr/bin/python3 - <<'PY'
import h5py, numpy as np, sys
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
    # The timeline (docs/classes.md §5): `failed` from the window a sample failed in to the end,
    # the motion before it kept; the last window's P(failed) is the failed fraction.
    tl = f["samples/orbit_timeline"][()]
    fw = tl[st == 1] == failed_code
    checks["a failed row is failed in its last window and stays failed once it is"] = bool(
        fw[:, -1].all() and (np.diff(fw.astype(int), axis=1) >= 0).all())
    checks["some failed rows keep the motion of their windows before the failure"] = bool((~fw[:, 0]).any())
    checks["ok rows are never failed in the timeline"] = bool((tl[st == 0] != failed_code).all())
    p_last = f["summary/orbit_timeline/probability"][()][-1, failed_code]
    checks["the last window's P(failed) is the failed fraction"] = abs(p_last - n_failed / st.size) < 1e-15
    print(f"{n_failed} failed, {n_ok} ok")
    for k, v in checks.items():
        print(("ok   " if v else "FAIL ") + k)
    sys.exit(0 if all(checks.values()) else 1)
PY
