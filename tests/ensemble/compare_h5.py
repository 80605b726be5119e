#!/usr/bin/python3
"""Compare the /inputs, /samples and (where either file has it) /events groups of two tribomc
result files bit for bit.

usage: compare_h5.py A.h5 B.h5 [--expect-complete]
Exit 0 when every dataset under those groups has the same shape, type and bytes (NaN compared by
bit pattern) and /events has the same attributes, 1 otherwise (the differences are listed)."""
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
        for group in groups:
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
        print(f"compared {a_path} and {b_path} ({', '.join('/' + g for g in groups)}): {n} rows, "
              f"{int((st == 0).sum())} ok, {int((st == 1).sum())} failed, {int((st < 0).sum())} not run"
              + (f", {int(a['events/offsets'][-1])} events" if "events" in groups and "offsets" in a["events"] else ""))
    for line in bad:
        print("DIFF:", line)
    print("identical" if not bad else "DIFFERENT")
    return 0 if not bad else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
