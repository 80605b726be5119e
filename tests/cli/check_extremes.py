"""Extremes and events (issue 18 item 6), against numpy on the file's own columns:
- `summary FILE --top OUTPUT N` (text and --json): the N ok rows with the largest OUTPUT, ties to
  the lower index (checked on `impacts`, an integer count with many ties), with their inputs;
- `solve FILE --sample argmax:OUTPUT` / `argmin:` replays exactly that row (its scalars equal the
  stored ones);
- text `solve` says how to see the whole event log, and `--events all` prints every event.

Usage: check_extremes.py TRIBOMC SCENE WORKDIR
"""
import json
import os
import subprocess
import sys

import h5py
import numpy as np

ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def tribomc(*args):
    r = subprocess.run([BIN, *args], env=ENV, capture_output=True, text=True, timeout=300)
    if r.returncode not in (0, 3):
        print(r.stdout, r.stderr)
        raise SystemExit(f"tribomc {' '.join(args)} exited {r.returncode}")
    return r.stdout


def expected_top(f, name, n, largest=True):
    """numpy: ok rows with a value, sorted by value (largest first) then by index."""
    y = f["samples/" + name][()]
    ok = (f["samples/status"][()] == 0) & ~np.isnan(y)
    idx = np.flatnonzero(ok)
    key = -y[idx] if largest else y[idx]
    order = np.lexsort((idx, key))  # primary: the value, then the lower index
    return idx[order][:n]


def main():
    global BIN
    BIN, scene, work = sys.argv[1], sys.argv[2], sys.argv[3]
    os.makedirs(work, exist_ok=True)
    h5 = os.path.join(work, "extremes.h5")
    subprocess.run(["mpiexec", "-n", "2", BIN, "run", scene, "--out", h5, "--force", "--quiet",
                    "--set", "design.samples=60"], env=ENV, check=True, timeout=300)
    with h5py.File(h5, "r") as f:
        names = [n.decode() if isinstance(n, bytes) else n for n in f["inputs/names"][()]]
        x = f["inputs/values"][()]
        for name, n in (("p_max", 5), ("impacts", 12), ("v_impact_max", 60)):
            want = expected_top(f, name, n)
            j = json.loads(tribomc("summary", h5, "--top", name, str(n), "--json"))["top"]
            got = [r["index"] for r in j["rows"]]
            check(got == list(want), f"--top {name} {n}: rows {got[:6]}... = numpy's order {list(want[:6])}...")
            check(all(r["value"] == f["samples/" + name][r["index"]] and
                      [r["inputs"][k] for k in names] == list(x[r["index"]]) for r in j["rows"]),
                  f"--top {name}: each row's value and inputs are the file's")
        y = f["samples/impacts"][()]
        ties = len(y) - len(np.unique(y))
        check(ties > 10, f"impacts has {ties} tied values (so the tie order is tested)")
        text = tribomc("summary", h5, "--top", "p_max", "3")
        lines = [ln for ln in text.splitlines() if ln.strip().split(" ")[0].isdigit()]
        want = expected_top(f, "p_max", 3)
        check(len(lines) == 3 and [int(ln.split()[1]) for ln in lines] == list(want),
              f"text --top p_max 3: sample column {[ln.split()[1] for ln in lines]}")
        check(f"--sample argmax:p_max   (= --sample {want[0]}" in text, "text --top says how to replay the first")

        for how, name in (("argmax", "p_max"), ("argmin", "impacts"), ("argmax", "impacts")):
            i = int(expected_top(f, name, 1, how == "argmax")[0])
            j = json.loads(tribomc("solve", h5, "--sample", f"{how}:{name}", "--json"))
            s = {k: f["samples/" + k][i] for k in ("p_max", "impacts", "wear_final")}
            check(all(j["scalars"][k] == v for k, v in s.items()),
                  f"solve --sample {how}:{name} replays row {i} (its stored scalars)")
            head = tribomc("solve", h5, "--sample", f"{how}:{name}").splitlines()[0]
            check(f"sample {i} ({how}:{name} = " in head, f"text replay names the row: {head[:90]}")

    # The event log: default short with the hint, --events all every event, --events 3.
    j = json.loads(tribomc("solve", h5, "--sample", "argmax:impacts", "--json"))
    n_events = len(j["events"])
    short = tribomc("solve", h5, "--sample", "argmax:impacts")
    full = tribomc("solve", h5, "--sample", "argmax:impacts", "--events", "all")
    three = tribomc("solve", h5, "--sample", "argmax:impacts", "--events", "3")

    def event_lines(t):
        return [ln for ln in t.splitlines() if ln.startswith("  ") and ln.split()[0].replace(".", "", 1).replace("e-", "").isdigit()
                and len(ln.split()) == 5]
    check(len(event_lines(short)) == min(n_events, 40) and (n_events <= 40 or "--events all" in short),
          f"default text: the first and last 20 of {n_events} events, and the hint --events all when cut")
    check(len(event_lines(full)) == n_events and "more" not in full, f"--events all: all {n_events} events")
    check(n_events > 6 and len(event_lines(three)) == 6 and "--events all prints" in three,
          "--events 3: the first and last 3, and how to see the rest")
    r = subprocess.run([BIN, "solve", h5, "--sample", "1", "--events", "some"], env=ENV, capture_output=True, text=True)
    check(r.returncode == 2 and "--events = some" in r.stderr, "--events some: exit 2 naming --events")
    r = subprocess.run([BIN, "solve", h5, "--sample", "argmax:nope"], env=ENV, capture_output=True, text=True)
    check(r.returncode == 2 and "--sample = argmax:nope" in r.stderr and "p_max" in r.stderr,
          "argmax of an unknown output: exit 2, the file's outputs listed")
    if failures:
        print(f"{len(failures)} check(s) failed")
        sys.exit(1)
    print("all checks passed")


if __name__ == "__main__":
    main()
