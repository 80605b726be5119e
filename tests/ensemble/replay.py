#!/usr/bin/python3
"""Replay check: `tribomc solve FILE.h5 --sample I --json` must give row I's scalars bit for bit,
its status and orbit class, and the event log stored in /events for sample I (the first `cap`
events of the full log, with /events/dropped counting the rest).

usage: replay.py TRIBOMC SCENE WORKDIR NAME [RUN ARGS...]
Runs `mpiexec -n 2 TRIBOMC run SCENE --out WORKDIR/NAME.h5 --force --quiet RUN ARGS...` (with
outputs.events on), then replays three samples: the first ok row, the row with the most events,
and the last row. Exit 0 when every check holds; the differing fields are printed otherwise."""
import json
import math
import os
import struct
import subprocess
import sys

import h5py
import numpy as np


def bits(x):
    """The IEEE bit pattern of a float, with JSON null standing for NaN (the writer prints NaN
    as null)."""
    if x is None:
        x = math.nan
    return struct.pack("<d", float(x))


def main(argv):
    binary, scene, workdir, name = argv[1:5]
    extra = argv[5:]
    os.makedirs(workdir, exist_ok=True)
    out = os.path.join(workdir, name + ".h5")
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    run = ["mpiexec", "-n", "2", binary, "run", scene, "--out", out, "--force", "--quiet",
           "--set", "outputs.events=true"] + extra
    rc = subprocess.run(run, env=env).returncode
    if rc not in (0, 3):
        print(f"FAIL: {' '.join(run)} exited {rc}")
        return 1

    bad = []
    with h5py.File(out, "r") as f:
        status = f["samples/status"][()]
        orbit_names = {v: k for k, v in h5py.check_enum_dtype(f["samples/orbit"].dtype).items()}
        kind_names = {v: k for k, v in h5py.check_enum_dtype(f["events/kind"].dtype).items()}
        offsets = f["events/offsets"][()]
        counts = np.diff(offsets) + f["events/dropped"][()]
        scalar_names = [s.decode() if isinstance(s, bytes) else s for s in f["run/scalars"][()]]
        n = status.size
        ok_rows = np.flatnonzero(status == 0)
        if ok_rows.size == 0:
            print("FAIL: no ok rows to replay")
            return 1
        picks = sorted({int(ok_rows[0]), int(np.argmax(counts)), n - 1})
        cap = int(f["events"].attrs["cap"])
        print(f"{out}: {n} rows, {int(offsets[-1])} events stored (cap {cap}), replaying samples {picks}")
        for i in picks:
            res = subprocess.run([binary, "solve", out, "--sample", str(i), "--json"], env=env,
                                 capture_output=True, text=True)
            if res.returncode not in (0, 3):
                bad.append(f"sample {i}: solve exited {res.returncode}: {res.stderr.strip()}")
                continue
            j = json.loads(res.stdout)
            want_status = "ok" if status[i] == 0 else "failed"
            if j["status"] != want_status:
                bad.append(f"sample {i}: status {j['status']} vs {want_status} in the file")
            cls = orbit_names[int(f["samples/orbit"][i])]
            if status[i] == 0 and j["orbit"]["class"] != cls:
                bad.append(f"sample {i}: orbit {j['orbit']['class']} vs {cls} in the file")
            for s in scalar_names:
                a, b = bits(j["scalars"][s]), bits(f["samples/" + s][i])
                if a != b:
                    bad.append(f"sample {i}: {s} = {j['scalars'][s]!r} replayed vs {float(f['samples/' + s][i])!r} stored")
            # Events: the stored ones are the first min(cap, total) of the replayed full log.
            ev = j["events"]
            lo, hi = int(offsets[i]), int(offsets[i + 1])
            stored = hi - lo
            dropped = int(f["events/dropped"][i])
            if len(ev) != stored + dropped:
                bad.append(f"sample {i}: {len(ev)} events replayed vs {stored} stored + {dropped} dropped")
            if stored != min(cap, len(ev)):
                bad.append(f"sample {i}: {stored} events stored, expected min(cap, {len(ev)})")
            tau = f["events/tau"][lo:hi]
            kind = f["events/kind"][lo:hi]
            stop = f["events/stop"][lo:hi]
            vb = f["events/v_before"][lo:hi]
            va = f["events/v_after"][lo:hi]
            for q in range(min(stored, len(ev))):
                e = ev[q]
                got = (bits(e["tau"]), e["kind"], e.get("stop", 0), bits(e.get("v_before")), bits(e.get("v_after")))
                want = (bits(tau[q]), kind_names[int(kind[q])], int(stop[q]), bits(vb[q]), bits(va[q]))
                if got != want:
                    bad.append(f"sample {i}: event {q} replayed {e} vs stored "
                               f"(tau {tau[q]!r}, {want[1]}, stop {want[2]}, {vb[q]!r}, {va[q]!r})")
                    break
            print(f"  sample {i}: {want_status}, {cls}, {len(ev)} events ({stored} stored), "
                  f"{len(scalar_names)} scalars compared")
    for line in bad:
        print("DIFF:", line)
    print("replay agrees with the file" if not bad else "REPLAY DISAGREES")
    return 0 if not bad else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
