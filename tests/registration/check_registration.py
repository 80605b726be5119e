#!/usr/bin/python3
"""The CTest registration of the Catch tests (issue 17, defect 4), read back from CTest itself.

usage: check_registration.py CTEST BUILD_DIR EXE...

* every Catch test (one per TEST_CASE of each room's executable, asked with
  --list-test-names-only) is registered exactly once;
* it has all three OMPI variables of TRIBOMC_TEST_ENV in its ENVIRONMENT;
* it has the label `long` exactly when its TEST_CASE is tagged [long] (asked of the executable
  with the tag filter), so that the quick suite, ctest -LE 'long|slurm', leaves those out.
Exit 0 when all hold, 1 with the differences listed."""
import json
import os
import subprocess
import sys

ENV = {"OMPI_ALLOW_RUN_AS_ROOT=1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1", "OMPI_MCA_rmaps_base_oversubscribe=1"}


def names(exe, *spec):
    out = subprocess.run([exe, *spec, "--list-test-names-only"], capture_output=True, text=True).stdout
    return {line for line in out.splitlines() if line.strip()}


def main():
    ctest, build, exes = sys.argv[1], sys.argv[2], sys.argv[3:]
    shown = json.loads(subprocess.run([ctest, "--show-only=json-v1"], cwd=build, capture_output=True, text=True,
                                      check=True).stdout)
    by_command = {}
    for t in shown["tests"]:
        cmd = t.get("command") or []
        props = {p["name"]: p["value"] for p in t.get("properties", [])}
        if len(cmd) >= 2 and os.path.basename(cmd[0]) in {os.path.basename(e) for e in exes}:
            by_command.setdefault((os.path.basename(cmd[0]), cmd[1]), []).append((t["name"], props))
    bad, checked, longs = [], 0, 0
    for exe in exes:
        every, tagged = names(exe), names(exe, "[long]")
        base = os.path.basename(exe)
        for case in every:
            arg = case.replace(",", "\\,").replace("[", "\\[").replace("]", "\\]")
            regs = by_command.get((base, arg), [])
            if len(regs) != 1:
                bad.append(f"{base}: {case!r} registered {len(regs)} times")
                continue
            name, props = regs[0]
            env = set(props.get("ENVIRONMENT", []))
            if env != ENV:
                bad.append(f"{name}: ENVIRONMENT {sorted(env)}")
            labels = props.get("LABELS", [])
            if ("long" in labels) != (case in tagged):
                bad.append(f"{name}: labels {labels}, tagged [long]: {case in tagged}")
            checked += 1
            longs += case in tagged
    for b in bad:
        print(b)
    print(f"{checked} Catch tests checked, {longs} tagged [long]; {len(bad)} problems")
    return 1 if bad or checked == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
