#!/usr/bin/python3
"""The pre-flight of a run, whole-program (issue 19; docs/preflight.md).

usage: check_preflight.py TRIBOMC SOURCE_DIR WORKDIR MODE   (MODE: sizes, refuse, allow-large, reads, memory)

sizes        on six scenes (heat and wear with series and exceedance; a Saltelli test model with
             bootstrap; event logs; a scene in physical units; a k sweep whose bifurcation diagram
             comes from /events; the 20 TB scene below with 40 samples and 5001 points), `tribomc check --json`'s file_bytes is within 10 % of the file a
             2-rank run then writes; and every dataset of that file is listed by `check --datasets`
             (a writer that adds a dataset the estimate does not know about fails here: add it to
             src/ensemble/preflight_finish.cpp, or to row_datasets in result_file.cpp), except
             /sensitivity/<output>/undefined, whose presence only the data decide.
refuse       the 20 TB scene of the issue (tests/ensemble/scenes/huge.toml): `check` exits 0 and says
             20.0 TB and that the run is refused; `run` on 2 ranks exits 2 with one line naming
             outputs.grid.points = 5000000 and the sizes, and its result file never exceeds 1 MB
             (polled while the run lasts); with --allow-large, --max-memory still refuses it (given
             explicitly, so that a machine with much memory never starts writing 20 TB).
allow-large  --max-output 1MB refuses a 4 MB run (exit 2, nothing written); --allow-large lets the
             same run go ahead and finish (exit 0, complete = 1).
reads        `summary` (text and --json) and scripts/report.py read only what they print: on a 20000-row
             file whose series make it 134 MB, the bytes they read stay under 1 % of the file beyond
             what they read of a 200-row file of the same scene (summary: the kernel's rchar of the
             process, from /proc/PID/io while it is a zombie; report.py: the bytes h5py reads
             through a counting file object, so that Python's own imports do not count).
memory       the peak RSS of every rank (measured by a Python parent per rank, getrusage of its
             child, written to rss.<rank>: independent of tribomc's own report) stays under --max-memory: on a scene with
             200001-point series, and on one with 2000 samples of 2001 points where the bound must
             shrink the post-pass blocks (its peak falls by more than 10 MB against the unbounded
             run); a --max-memory one sample cannot fit in is refused with exit 2 before anything
             is written.
"""
import json
import os
import shutil
import subprocess
import sys
import threading
import time

import h5py

ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")
MPIRUN = shutil.which("mpiexec") or "mpiexec"
# Runs one rank's command as a child and writes the child's peak RSS (KiB) to rss.<rank> (a file
# per rank: the ranks' stderr lines may interleave).
RSS_WRAPPER = ("import os, resource, subprocess, sys; r = subprocess.run(sys.argv[1:]); "
               "open('rss.' + os.environ.get('OMPI_COMM_WORLD_RANK', '0'), 'w').write("
               "str(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)); sys.exit(r.returncode)")

failures = []


def check(ok, what):
    print(("ok    " if ok else "FAIL  ") + what)
    if not ok:
        failures.append(what)


def run(cmd, **kw):
    return subprocess.run(cmd, env=ENV, capture_output=True, text=True, **kw)


def error_lines(stderr):
    return [ln for ln in stderr.splitlines() if ln.startswith("error")]


def mode_sizes(tribomc, src):
    ens, tests = os.path.join(src, "ensembles"), os.path.join(src, "tests", "ensemble", "scenes")
    scenes = [
        ("default", os.path.join(ens, "default.toml"), ["--set", "design.samples=200"]),
        ("ishigami", os.path.join(ens, "ishigami.toml"), ["--set", "design.samples=512"]),
        ("events", os.path.join(tests, "repro.toml"), ["--set", "outputs.events=true"]),
        ("physical", os.path.join(ens, "bronze-bush.toml"), []),
        ("k-sweep", os.path.join(ens, "bifurcation-k.toml"), ["--set", "outputs.events=true", "--set", "design.points=81"]),
        # The 20 TB scene made small: 40 samples x 5 series x 5001 points (8 MB).
        ("20TB-small", os.path.join(tests, "huge.toml"), ["--set", "design.samples=40", "--set", "outputs.grid.points=5001"]),
    ]
    print(f"{'scene':12s} {'estimate':>12s} {'actual':>12s} {'ratio':>6s}  parts (estimate)")
    for name, scene, sets in scenes:
        out = name + ".h5"
        r = run([tribomc, "check", scene, "--out", out, "--json", "--ranks", "2"] + sets)
        if r.returncode != 0:
            check(False, f"{name}: check exits 0 ({r.stderr.strip()})")
            continue
        pre = json.loads(r.stdout)["preflight"]
        want = {"file_bytes", "file_bytes_max", "peak_disk_bytes", "parts", "memory_bytes_per_rank", "free_bytes"}
        check(set(pre) == want, f"{name}: check --json preflight has exactly {sorted(want)}")
        r = run([MPIRUN, "-n", "2", tribomc, "run", scene, "--out", out, "--force", "--quiet"] + sets)
        if r.returncode not in (0, 3):
            check(False, f"{name}: run exits 0 or 3 ({r.stderr.strip()})")
            continue
        actual = os.path.getsize(out)
        ratio = pre["file_bytes"] / actual
        print(f"{name:12s} {pre['file_bytes']:12d} {actual:12d} {ratio:6.3f}  {pre['parts']}")
        check(abs(ratio - 1) <= 0.10, f"{name}: estimate {pre['file_bytes']} B within 10 % of the file's {actual} B")
        check(pre["peak_disk_bytes"] >= 2 * actual * 0.9,
              f"{name}: peak disk {pre['peak_disk_bytes']} B counts the final phase's copy (>= 2 x 0.9 x file)")
        # Every dataset of the file is in the estimate; a pilot of every row sees every class.
        with h5py.File(out, "r") as f:
            n = int(f.attrs["n_samples"])
            in_file = set()
            f.visititems(lambda p, o: in_file.add(p) if isinstance(o, h5py.Dataset) else None)
        r = run([tribomc, "check", scene, "--out", out, "--datasets", "--estimate-time", str(n)] + sets)
        listed = {ln.split()[2] for ln in r.stdout.splitlines() if ln.startswith("#   ") and len(ln.split()) >= 6
                  and ln.split()[1] in ("rows", "series", "events", "summary", "sensitivity")}
        # Data-dependent and not estimated: whether a method's regression is exactly determined.
        missing = sorted(p for p in in_file - listed if not (p.startswith("sensitivity/") and p.endswith("/undefined")))
        check(not missing, f"{name}: every one of the file's {len(in_file)} datasets is listed by check --datasets"
                           + (f" (missing: {missing[:8]})" if missing else ""))


def file_size(path):
    try:
        return os.path.getsize(path)
    except OSError:
        return 0


def mode_refuse(tribomc, src):
    scene = os.path.join(src, "tests", "ensemble", "scenes", "huge.toml")
    r = run([tribomc, "check", scene, "--out", "huge.h5", "--ranks", "2"])
    block = [ln for ln in r.stdout.splitlines() if ln.startswith("#   ")][:6]
    print("\n".join(block))
    check(r.returncode == 0, "check exits 0 on the 20 TB scene (it is valid; the run is what is refused)")
    check("20.0 TB expected" in r.stdout and "series 20.0 TB" in r.stdout, "check shows a 20.0 TB file, series 20.0 TB")
    check("tribomc run refuses" in r.stdout, "check says that the run would be refused")
    # The run, with its output polled every 10 ms.
    biggest = [0]
    proc = subprocess.Popen([MPIRUN, "-n", "2", tribomc, "run", scene, "--out", "huge.h5"], env=ENV,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)

    def poll():
        while proc.poll() is None:
            biggest[0] = max(biggest[0], file_size("huge.h5"), file_size("huge.h5.tmp"))
            time.sleep(0.01)
    t = threading.Thread(target=poll)
    t.start()
    _, err = proc.communicate(timeout=300)
    t.join()
    lines = error_lines(err)
    print("run:", " | ".join(lines))
    check(proc.returncode == 2, f"run exits 2 (got {proc.returncode})")
    check(len(lines) == 1 and lines[0].startswith("error: outputs.grid.points = 5000000: the result file would take 20.0 TB "
                                                   "(series 20.0 TB)"),
          "one line: outputs.grid.points = 5000000: the result file would take 20.0 TB (series 20.0 TB) ...")
    check(len(lines) == 1 and "are free" in lines[0] and "--allow-large" in lines[0], "... names the free space and --allow-large")
    check(biggest[0] <= 1 << 20 and not os.path.exists("huge.h5"), f"the result file never exceeded 1 MB ({biggest[0]} B seen)")
    r = run([MPIRUN, "-n", "2", tribomc, "run", scene, "--out", "huge.h5", "--allow-large", "--max-memory", "1GB"], timeout=300)
    lines = error_lines(r.stderr)
    print("run --allow-large --max-memory 1GB:", " | ".join(lines))
    check(r.returncode == 2 and len(lines) == 1 and "more than --max-memory = 1.00 GB" in lines[0],
          "--allow-large: the memory bound still refuses it, exit 2, one line")
    check(not os.path.exists("huge.h5") and not os.path.exists("huge.h5.tmp"), "--allow-large: nothing written")


def mode_allow_large(tribomc, src):
    scene = os.path.join(src, "tests", "hardening", "scenes", "disk.toml")
    r = run([MPIRUN, "-n", "2", tribomc, "run", scene, "--out", "big.h5", "--max-output", "1MB"])
    lines = error_lines(r.stderr)
    print("--max-output 1MB:", " | ".join(lines))
    check(r.returncode == 2 and len(lines) == 1 and "--max-output = 1.00 MB" in lines[0] and "--allow-large" in lines[0],
          "--max-output 1MB refuses a larger run: exit 2, one line naming --max-output and --allow-large")
    check(not os.path.exists("big.h5") and not os.path.exists("big.h5.tmp"), "nothing written")
    r = run([MPIRUN, "-n", "2", tribomc, "run", scene, "--out", "big.h5", "--max-output", "1MB", "--allow-large", "--quiet"])
    ok = r.returncode == 0 and os.path.exists("big.h5")
    if ok:
        with h5py.File("big.h5", "r") as f:
            ok = int(f.attrs["complete"]) == 1
    check(ok, f"--allow-large: the same run finishes (exit {r.returncode}, complete = 1, {file_size('big.h5')} B > 1 MB)")
    check(file_size("big.h5") > 1 << 20, "--allow-large: the file is larger than --max-output")


def bytes_read(cmd):
    """Bytes a command reads (rchar: read and pread calls, page cache included), taken from
    /proc/PID/io once the process has exited and before it is reaped."""
    p = subprocess.Popen(cmd, env=ENV, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    rchar = None
    while rchar is None:
        with open(f"/proc/{p.pid}/stat") as f:
            state = f.read().rsplit(")", 1)[1].split()[0]
        if state == "Z":
            with open(f"/proc/{p.pid}/io") as f:
                rchar = int(dict(ln.split(": ") for ln in f.read().splitlines())["rchar"])
        else:
            time.sleep(0.002)
    p.wait()
    return p.returncode, rchar


# Runs a Python script with every h5py.File opened through a file object that counts the bytes
# read from it, and prints the count to stderr.
COUNTING_RUNNER = r"""
import h5py, io, runpy, sys
class Counting(io.FileIO):
    n = 0
    def readinto(self, b):
        k = super().readinto(b)
        Counting.n += k or 0
        return k
real = h5py.File
h5py.File = lambda name, mode="r", *a, **kw: real(Counting(name, "rb"), mode, *a, **kw)
script = sys.argv[1]
sys.argv = sys.argv[1:]
try:
    runpy.run_path(script, run_name="__main__")
except SystemExit as e:
    if e.code:
        raise
print("h5_bytes_read", Counting.n, file=sys.stderr)
"""


def h5_bytes_read(script, args):
    r = run(["/usr/bin/python3", "-c", COUNTING_RUNNER, script] + args)
    got = [int(ln.split()[1]) for ln in r.stderr.splitlines() if ln.startswith("h5_bytes_read")]
    return r.returncode, got[0] if got else None


def mode_reads(tribomc, src):
    scene = os.path.join(src, "tests", "ensemble", "scenes", "repro.toml")
    report = os.path.join(src, "scripts", "report.py")
    sets = ["--set", "outputs.grid.points=401"]
    read = {}
    for name, n in (("small", 200), ("large", 20000)):
        r = run([MPIRUN, "-n", "2", tribomc, "run", scene, "--out", name + ".h5", "--quiet", "--set", f"design.samples={n}"] + sets)
        check(r.returncode == 0, f"{name}: the run finishes ({r.stderr.strip()[:200]})")
        for what, cmd in (("summary", [tribomc, "summary", name + ".h5"]),
                          ("summary --json", [tribomc, "summary", name + ".h5", "--json"])):
            rc, b = bytes_read(cmd)
            check(rc == 0, f"{name}: {what} exits 0")
            read[(name, what)] = b
        rc, b = h5_bytes_read(report, [name + ".h5", "--out", name + "_report"])
        check(rc == 0 and b is not None, f"{name}: report.py exits 0")
        read[(name, "report.py")] = b or 0
    size = os.path.getsize("large.h5")
    for what in ("summary", "summary --json", "report.py"):
        extra = read[("large", what)] - read[("small", what)]
        print(f"{what}: reads {read[('small', what)]} B of the 200-row file, {read[('large', what)]} B of the "
              f"20000-row file of {size} B")
        check(extra < 0.01 * size, f"{what}: the larger file costs {extra} B more to read, under 1 % of its {size} B")


def peak_rss_run(tribomc, scene, out, extra):
    """Run on 2 ranks, each under the RSS wrapper; returns (exit code, [peak RSS bytes per rank], stderr)."""
    for k in (0, 1):
        if os.path.exists(f"rss.{k}"):
            os.remove(f"rss.{k}")
    cmd = [MPIRUN, "-n", "2", "/usr/bin/python3", "-c", RSS_WRAPPER, tribomc, "run", scene, "--out", out, "--force"] + extra
    r = run(cmd)
    rss = []
    for k in (0, 1):
        if os.path.exists(f"rss.{k}"):
            with open(f"rss.{k}") as f:
                rss.append(int(f.read()) * 1024)
    return r.returncode, rss, r.stderr


def mode_memory(tribomc, src):
    scene = os.path.join(src, "tests", "ensemble", "scenes", "long-series.toml")
    mb = 1e6
    # Long series: 200001 points x 3 series per sample.
    est = json.loads(run([tribomc, "check", scene, "--json", "--ranks", "2", "--max-memory", "240MB"]).stdout)["preflight"]
    rc, rss, err = peak_rss_run(tribomc, scene, "long.h5", ["--max-memory", "240MB"])
    print(f"long series, --max-memory 240MB: estimate {est['memory_bytes_per_rank'] / mb:.1f} MB, "
          f"measured {[round(x / mb, 1) for x in rss]} MB per rank")
    check(rc == 0 and len(rss) == 2, f"long series: the run finishes (exit {rc})")
    check(len(rss) == 2 and max(rss) <= 240 * mb, "long series: every rank's peak RSS <= --max-memory 240 MB")
    check(len(rss) == 2 and est["memory_bytes_per_rank"] >= max(rss), "long series: the estimate is not below the measured peak")
    # Refused when one sample's series and the post-pass's bands cannot fit.
    r = run([MPIRUN, "-n", "2", tribomc, "run", scene, "--out", "small.h5", "--max-memory", "80MB"])
    lines = error_lines(r.stderr)
    print("--max-memory 80MB:", " | ".join(lines))
    check(r.returncode == 2 and len(lines) == 1 and "outputs.grid.points = 200001" in lines[0]
          and "more than --max-memory = 80.0 MB" in lines[0], "--max-memory 80MB: exit 2, one line with the key and the numbers")
    check(not os.path.exists("small.h5"), "--max-memory 80MB: nothing written")
    # Many rows of medium series: the bound has to shrink the post-pass's series blocks.
    sets = ["--set", "design.samples=2000", "--set", "outputs.grid.points=2001", "--quiet"]
    rc0, free_rss, err0 = peak_rss_run(tribomc, scene, "medium.h5", sets)
    rc1, bound_rss, err1 = peak_rss_run(tribomc, scene, "medium.h5", sets + ["--max-memory", "52MB"])
    for rc, rss, err in ((rc0, free_rss, err0), (rc1, bound_rss, err1)):
        if rc != 0 or len(rss) != 2:
            print(f"exit {rc}, stderr:\n{err}")
    print(f"2000 x 2001 points: unbounded {[round(x / mb, 1) for x in free_rss]} MB, "
          f"--max-memory 52MB {[round(x / mb, 1) for x in bound_rss]} MB per rank")
    check(rc0 == 0 and rc1 == 0 and len(free_rss) == 2 and len(bound_rss) == 2, "2000 x 2001 points: both runs finish")
    check(len(bound_rss) == 2 and max(bound_rss) <= 52 * mb, "2000 x 2001 points: every rank's peak RSS <= --max-memory 52 MB")
    check(len(bound_rss) == 2 and len(free_rss) == 2 and max(bound_rss) < max(free_rss) - 10 * mb,
          "2000 x 2001 points: the bound lowered the peak by more than 10 MB (smaller post-pass blocks)")


def main():
    tribomc, src, work, mode = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2]), sys.argv[3], sys.argv[4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    os.chdir(work)
    {"sizes": mode_sizes, "refuse": mode_refuse, "allow-large": mode_allow_large, "reads": mode_reads,
     "memory": mode_memory}[mode](tribomc, src)
    print(f"{mode}: {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
