#!/usr/bin/python3
"""Compare the /inputs, /samples and (where either file has it) /events groups of two tribomc
result files bit for bit, and the motion statistics of the post-pass (/summary/orbit counts and
settled_counts, /summary/orbit_timeline, /summary/survival: docs/classes.md §7).

usage: compare_h5.py A.h5 B.h5 [--expect-complete] [--expect-motion]
Exit 0 when every dataset under those groups has the same shape, type and bytes (NaN compared by
bit pattern) and /events has the same attributes, 1 otherwise (the differences are listed).
--expect-motion: both files must have the motion datasets (/samples/orbit_timeline, settled,
pattern and the /summary ones above), so that their comparison is not vacuous."""
import sys

import h5py
import numpy as np


def datasets(f, group):
    out = {}
    f[group].visititems(lambda name, obj: out.__setitem__(group + "/" + name, obj)
                        if isinstance(obj, h5py.Dataset) else None)
    return out


def as_bytes(ds):
    a = ds[()]
    if a.dtype.kind == "O":  # variable-length strings
        return [x if isinstance(x, bytes) else str(x).encode() for x in a.ravel()]
    return np.ascontiguousarray(a).tobytes()


def main(argv):
    a_path, b_path = argv[1], argv[2]
    expect_complete = "--expect-complete" in argv
    bad = []
    with h5py.File(a_path, "r") as a, h5py.File(b_path, "r") as b:
        if expect_complete:
            for f, p in ((a, a_path), (b, b_path)):
                if int(f.attrs["complete"]) != 1:
                    bad.append(f"{p}: complete = {int(f.attrs['complete'])}")
        groups = ["inputs", "samples"]
        if "events" in a or "events" in b:
            groups.append("events")
            if "events" not in a or "events" not in b:
                bad.append("events: only in one file")
                groups.pop()
            elif dict(a["events"].attrs) != dict(b["events"].attrs):
                bad.append(f"events: attributes {dict(a['events'].attrs)} vs {dict(b['events'].attrs)}")
        motion = [g for g in ("summary/orbit_timeline", "summary/survival") if g in a or g in b]
        if "--expect-motion" in argv:
            for f, p in ((a, a_path), (b, b_path)):
                for need in ("samples/orbit_timeline", "samples/settled", "samples/pattern", "summary/orbit/settled_counts",
                             "summary/orbit_timeline/probability", "summary/survival/contact_lost/probability"):
                    if need not in f:
                        bad.append(f"{p}: no /{need}")
        for name in ("summary/orbit/counts", "summary/orbit/settled_counts"):
            if (name in a) != (name in b):
                bad.append(f"{name}: only in one file")
            elif name in a and as_bytes(a[name]) != as_bytes(b[name]):
                bad.append(f"{name}: values differ")
        for group in groups + motion:
            if group not in a or group not in b:
                bad.append(f"{group}: only in one file")
                continue
            da, db = datasets(a, group), datasets(b, group)
            if sorted(da) != sorted(db):
                bad.append(f"{group}: members differ: {sorted(da)} vs {sorted(db)}")
                continue
            for name in sorted(da):
                x, y = da[name], db[name]
                if x.shape != y.shape or x.dtype != y.dtype:
                    bad.append(f"{name}: shape/type {x.shape} {x.dtype} vs {y.shape} {y.dtype}")
                elif as_bytes(x) != as_bytes(y):
                    bad.append(f"{name}: values differ")
        n = a["samples/status"].shape[0]
        st = a["samples/status"][()]
        print(f"compared {a_path} and {b_path} ({', '.join('/' + g for g in groups + motion)}): {n} rows, "
              f"{int((st == 0).sum())} ok, {int((st == 1).sum())} failed, {int((st < 0).sum())} not run"
              + (f", {int(a['events/offsets'][-1])} events" if "events" in groups and "offsets" in a["events"] else ""))
    for line in bad:
        print("DIFF:", line)
    print("identical" if not bad else "DIFFERENT")
    return 0 if not bad else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
