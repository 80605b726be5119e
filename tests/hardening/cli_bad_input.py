#!/usr/bin/python3
"""Bad input at the command line, whole-program (issue 6 item 1; docs/hardening.md).

Every case (109) runs the built `tribomc` binary (`run` under `mpirun -q -n 2`) on a bad scene, a bad
--set value, a bad option or a bad output path, and asserts what the issue asks of every one:

  * exit status 2;
  * exactly one line on stderr, "error: KEY = VALUE: what is wrong (allowed: ...)", containing
    the case's key and value fragments and an "(allowed: ...)" part;
  * no output file left behind (nor FILE.tmp), or an existing file byte-for-byte untouched
    (SHA-256 before and after).

tests/io/test_scene_errors.cpp covers the parser's messages case by case (in-process); these
cases are about the program: the subcommands, the files, MPI, exit codes.

A case marked `xfail` documents a known gap (with the file to fix): it must still fail, and
is reported as XFAIL; when it starts to pass it is reported as XPASS so the mark can go.

usage: cli_bad_input.py TRIBOMC WORKDIR [GROUP...]   (groups: check solve run estimate summary work-precision)
"""
import hashlib
import os
import shutil
import subprocess
import sys

ISHIGAMI = """[model]
kind = "ishigami"
[uncertain.x1]
distribution = "uniform"
lower = -3.14159
upper = 3.14159
[uncertain.x2]
distribution = "uniform"
lower = -3.14159
upper = 3.14159
[uncertain.x3]
distribution = "uniform"
lower = -3.14159
upper = 3.14159
[design]
kind = "sobol"
samples = 32
"""
BUSH = """[model]
k = 0.987
eps = 0.01
[solver]
horizon = 20.0
"""
UNIFORM_K = '[uncertain.k]\ndistribution = "uniform"\nlower = 0.9\nupper = 1.0\n'

# The physical scene shipped with the project (issue 15: unit slips, SI limits and horizons).
with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "ensembles", "bronze-bush.toml")) as _f:
    BRONZE = _f.read()

# Files made in WORKDIR before the cases run: name -> bytes (str is UTF-8 text).
FILES = {
    "bronze.toml": BRONZE,
    "ishigami.toml": ISHIGAMI,
    "bush.toml": BUSH,
    "bush-k.toml": BUSH + UNIFORM_K + "[design]\nsamples = 16\n",
    "other.toml": ISHIGAMI.replace("samples = 32", "samples = 16"),
    "not-toml.toml": "[model\nk = 0.9\n",
    "empty.toml": "",
    "comments.toml": "# only a comment\n",
    "binary.toml": bytes(range(256)) * 4,
    "unknown-key.toml": "[solver]\nhorizn = 50\n",
    "unknown-section.toml": "[desing]\nsamples = 64\n",
    "wrong-type.toml": '[design]\nsamples = "many"\n',
    "nan.toml": "[model]\nomega1 = nan\n",
    "inf.toml": "[model]\nBi = inf\n",
    "huge.toml": "[solver]\nhorizon = 1e300\n",
    "range.toml": "[model]\nk = 1.5\n",
    "effects.toml": "[effects]\nheat = false\n"
                    '[uncertain.gamma1]\ndistribution = "uniform"\nlower = 0.0\nupper = 0.1\n',
    "lognormal.toml": '[uncertain.k]\ndistribution = "lognormal"\nmu = -0.01\nsigma = 0.0\n',
    "truncnormal.toml": '[uncertain.eps]\ndistribution = "truncnormal"\nmean = 0.01\nstd = 0.01\n'
                        "lower = 0.02\nupper = 0.01\n",
    "beta.toml": '[uncertain.k]\ndistribution = "beta"\nalpha = 0.0\nbeta = 2.0\nlower = 0.9\nupper = 1.0\n',
    "triangular.toml": '[uncertain.k]\ndistribution = "triangular"\nlower = 0.9\nmode = 1.2\nupper = 1.0\n',
    "support.toml": '[uncertain.k]\ndistribution = "uniform"\nlower = 0.9\nupper = 1.2\n',
    "grid3.toml": ISHIGAMI.replace('kind = "sobol"', 'kind = "grid"\npoints = [4, 4, 4]'),
    "saltelli0.toml": BUSH + '[design]\nkind = "saltelli"\nsamples = 64\n',
    "corr-morris.toml": BUSH + UNIFORM_K + '[uncertain.eps]\ndistribution = "uniform"\nlower = 0.005\nupper = 0.02\n'
                        '[correlation]\nrank = [[1.0, 0.3], [0.3, 1.0]]\n[design]\nkind = "morris"\n',
    "direct.toml": '[model]\ngamma1 = 0.5\n[solver]\nheat = "direct"\nhorizon = 100.0\n',
    "heat.toml": "[model]\ngamma1 = 0.5\n[solver]\nhorizon = 5.0\n",
    "heat_unc.toml": "[model]\ngamma1 = 0.5\n[solver]\nhorizon = 5.0\n" + UNIFORM_K + "[design]\nkind = \"lhs\"\nsamples = 8\n",
    # The scene of issue 19: 100000 samples x 5 series x 5e6 points = 20 TB (tests/ensemble/scenes/huge.toml).
    "twenty-tb.toml": BUSH + UNIFORM_K + '[outputs]\ngrid = { start = 0.0, stop = 20.0, points = 5000000 }\n'
                 'series = ["phi", "v", "p", "theta", "wear"]\n[design]\nkind = "lhs"\nsamples = 100000\n',
    "existing.h5": b"precious bytes, not to be touched\n",
    "a-file": "a plain file, used as if it were a folder\n",
    "emptydir/": None,
}

# Commands: "T" is the tribomc binary, "RUN" is `mpirun -q -n 2 T run`. Paths are relative to
# WORKDIR. Fields: group, name, args, key/value fragments the one line must contain, and
# `absent` (files that must not exist afterwards) / `same` (files that must be unchanged).
CASES = [
    # ---- check: scene files -------------------------------------------------------------------
    ("check", "not TOML", ["T", "check", "not-toml.toml"], ["not-toml.toml:1:7", "not valid TOML"]),
    ("check", "empty file", ["T", "check", "empty.toml"], ["empty.toml", "empty scene"]),
    ("check", "comment-only file", ["T", "check", "comments.toml"], ["comments.toml", "empty scene"]),
    ("check", "binary file", ["T", "check", "binary.toml"], ["binary.toml", "binary data"]),
    ("check", "missing scene file", ["T", "check", "no-such.toml"], ["no-such.toml", "cannot open"]),
    ("check", "a directory as the scene", ["T", "check", "emptydir"], ["emptydir", "is a directory"]),
    ("check", "an endless device as the scene", ["T", "check", "/dev/zero"], ["/dev/zero", "more than 16 MiB"]),
    ("check", "unknown key, nearest suggested", ["T", "check", "unknown-key.toml"],
     ["solver.horizn = 50", "did you mean solver.horizon?"]),
    ("check", "unknown section, nearest suggested", ["T", "check", "unknown-section.toml"],
     ["desing", "did you mean design?"]),
    ("check", "wrong type", ["T", "check", "wrong-type.toml"], ['design.samples = "many"', "wrong type"]),
    ("check", "NaN parameter", ["T", "check", "nan.toml"], ["model.omega1 = nan", "omega1 > 0"]),
    ("check", "inf parameter", ["T", "check", "inf.toml"], ["model.Bi = inf", "Bi > 0"]),
    ("check", "huge horizon", ["T", "check", "huge.toml"], ["solver.horizon = 1e+300", "horizon <= 1000000000"]),
    ("check", "k out of range", ["T", "check", "range.toml"], ["model.k = 1.5", "0 <= k <= 1"]),
    ("check", "contradictory effects", ["T", "check", "effects.toml"],
     ["effects.heat = false", "contradicts [uncertain.gamma1]"]),
    ("check", "solver.accuracy_pilot on a test model", ["T", "check", "ishigami.toml", "--set", "solver.accuracy_pilot=4"],
     ["solver.accuracy_pilot = 4", "bush model", "a test model has no solver settings to compare"]),
    ("check", "lognormal sigma <= 0", ["T", "check", "lognormal.toml"], ["uncertain.k.sigma = 0", "sigma > 0"]),
    ("check", "truncnormal bounds inverted", ["T", "check", "truncnormal.toml"],
     ["uncertain.eps.upper = 0.01", "upper > lower = 0.02"]),
    ("check", "beta shape <= 0", ["T", "check", "beta.toml"], ["uncertain.k.alpha = 0", "alpha > 0"]),
    ("check", "triangular mode outside", ["T", "check", "triangular.toml"],
     ["uncertain.k.mode = 1.2", "0.9 <= mode <= 1"]),
    ("check", "support leaves the parameter range", ["T", "check", "support.toml"], ["uncertain.k.upper = 1.2", "k <= 1"]),
    ("check", "grid design sweeping 3 inputs", ["T", "check", "grid3.toml"], ["design.points = [4, 4, 4]", "one or two entries"]),
    ("check", "grid design sweeping an unknown input",
     ["T", "check", "ishigami.toml", "--set", "design.kind=grid", "--set", 'design.inputs=["x1","x9"]'],
     ['design.inputs[1] = "x9"', 'did you mean "x1"?']),
    ("check", "saltelli design without inputs", ["T", "check", "saltelli0.toml"], ['design.kind = "saltelli"', "0 uncertain"]),
    ("check", "correlation with a morris design", ["T", "check", "corr-morris.toml"], ["correlation", "morris"]),
    ("check", "sobol samples not a power of two", ["T", "check", "ishigami.toml", "--set", "design.samples=100"],
     ["design.samples = 100", "power of two"]),
    ("check", "--set NaN", ["T", "check", "bush.toml", "--set", "model.eps=nan"], ["model.eps = nan", "eps >= 0"]),
    ("check", "--set unknown key", ["T", "check", "bush.toml", "--set", "model.kk=0.9"],
     ["model.kk = 0.9", "did you mean model.k?"]),
    ("check", "--set without '='", ["T", "check", "bush.toml", "--set", "model.k"], ["--set = model.k", "missing '='"]),
    ("check", "--set huge integer", ["T", "check", "bush.toml", "--set", "design.samples=99999999999999999999"],
     ["design.samples = 99999999999999999999", "number out of range", "9223372036854775807"]),
    ("check", "--set float that overflows", ["T", "check", "bush.toml", "--set", "design.samples=1e400"],
     ["design.samples = 1e400", "number out of range", "1.8e308"]),
    ("check", "--set negative float that overflows", ["T", "check", "bush.toml", "--set", "model.k=-1e400"],
     ["model.k = -1e400", "number out of range"]),
    ("check", "direct heat step too small for the horizon", ["T", "check", "direct.toml", "--set", "solver.direct_step=1e-5"],
     ["solver.direct_step = 1e-05", "more than 2e6", "5e-05 <= direct_step <= 1", "solver.horizon = 100"]),
    ("check", "direct heat step above 1", ["T", "check", "direct.toml", "--set", "solver.direct_step=2"],
     ["solver.direct_step = 2", "larger than 1", "direct_step <= 1"]),
    # issue 17 defect 2: check took 3 <= pde_points <= 100000, the heat coupling 4..400, so every
    # sample of an accepted scene failed; now check, solve and run all refuse it up front.
    ("check", "PDE points above what the heat coupling runs", ["T", "check", "direct.toml", "--set", "solver.heat=pde",
     "--set", "solver.pde_points=500"], ["solver.pde_points = 500", "out of range", "4 <= pde_points <= 400"]),
    ("check", "PDE points below what the heat coupling runs", ["T", "check", "direct.toml", "--set", "solver.heat=pde",
     "--set", "solver.pde_points=3"], ["solver.pde_points = 3", "out of range", "4 <= pde_points <= 400"]),
    # ---- check: physical scenes (issue 15): unit slips caught with the right key, SI limits -------
    ("check", "U0 in um typed as m", ["T", "check", "bronze.toml", "--set", "physical.U0=0.2"],
     ["physical.U0 = 0.2", "an interference of 0.2 m", "in um? 0.2 um = 2e-7 m", 'physical.unchecked = ["U0"]']),
    ("check", "R1 in mm typed as m", ["T", "check", "bronze.toml", "--set", "physical.R1=20"],
     ["physical.R1 = 20", "a shaft radius of 20 m", "in mm? 20 mm = 0.02 m"]),
    ("check", "K_w in mm^3/(N*m) typed as m^2/N", ["T", "check", "bronze.toml", "--set", "physical.K_w=1e-6"],
     ["physical.K_w = 1e-06", "1e-19 … 1e-11 m^2/N", "in mm^3/(N*m)? 1e-06 mm^3/(N*m) = 1e-15 m^2/N"]),
    ("check", "Omega in rpm typed as rad/s", ["T", "check", "bronze.toml", "--set", "physical.Omega=40000"],
     ["physical.Omega = 40000", "0.1 … 10000 rad/s", "in rpm? 40000 rpm = 4188.79 rad/s"]),
    ("check", "a derived bound names its keys by distance", ["T", "check", "bronze.toml", "--set", "physical.R1=20",
                                                             "--set", 'physical.unchecked=["R1"]'],
     ["physical.R1 = 20", "V0 = Omega*R1 = 800 m/s", "R1 = 20 m (1.3 decades above", "Omega = 40 rad/s (plausible)"]),
    ("check", "an uncertain input's tail outside its plausible range", ["T", "check", "bronze.toml", "--set",
                                                                          "uncertain.K_w.sigma=3"],
     ["uncertain.K_w", "0.1 % quantile", "1e-19 … 1e-11 m^2/N"]),
    ("check", "horizon in seconds with t_star uncertain", ["T", "check", "bronze.toml", "--set", "solver.horizon=0.5 s"],
     ['solver.horizon = "0.5 s"', "uncertain input Omega", "e.g. 3968.05"]),
    ("check", "horizon in seconds in a dimensionless scene", ["T", "check", "bush.toml", "--set", "solver.horizon=0.5 s"],
     ['solver.horizon = "0.5 s"', "needs a scene with [physical]"]),
    ("check", "exceedance limit in the wrong unit", ["T", "check", "bronze.toml", "--set", 'outputs.exceed={theta_max="12 MPa"}'],
     ['outputs.exceed.theta_max = "12 MPa"', "theta_max is in K, not in MPa"]),
    ("check", "exceedance limit with a unit in a dimensionless scene", ["T", "check", "bush.toml", "--set",
                                                                          'outputs.exceed={p_max="6 MPa"}'],
     ['outputs.exceed.p_max = "6 MPa"', "needs a scene in physical units"]),
    ("check", "sensitivity of an exceedance of an unknown scalar", ["T", "check", "bronze.toml", "--set",
                                                                      'sensitivity.outputs=["theta_mx > 12 K"]'],
     ['sensitivity.outputs[0] = "theta_mx > 12 K"', "not a scalar output"]),
    ("check", "--max-output not a size", ["T", "check", "bush.toml", "--max-output", "big"],
     ["--max-output = big", "not a size", "KiB"]),
    ("check", "--max-memory with an unknown unit", ["T", "check", "bush.toml", "--max-memory", "4GX"],
     ["--max-memory = 4GX", "unknown unit 'gx'"]),
    ("check", "--estimate-time 0", ["T", "check", "bush.toml", "--estimate-time", "0"], ["--estimate-time", "0"]),
    ("check", "--ranks 0", ["T", "check", "bush.toml", "--ranks", "0"], ["--ranks", "0"]),
    # ---- solve ----------------------------------------------------------------------------------
    ("solve", "bad scene", ["T", "solve", "unknown-key.toml"], ["solver.horizn = 50", "did you mean solver.horizon?"]),
    ("solve", "--set out of range", ["T", "solve", "bush.toml", "--set", "model.omega_t=-1"],
     ["model.omega_t = -1", "omega_t > 0"]),
    ("solve", "PDE points above what the heat coupling runs", ["T", "solve", "direct.toml", "--set", "solver.heat=pde",
     "--set", "solver.pde_points=500"], ["solver.pde_points = 500", "4 <= pde_points <= 400"]),
    ("solve", "--times not a number", ["T", "solve", "bush.toml", "--times", "1,abc"], ["--times = abc", "finite times >= 0"]),
    ("solve", "--times negative", ["T", "solve", "bush.toml", "--times", "-1"], ["--times = -1", "finite times >= 0"]),
    ("solve", "--times after the horizon", ["T", "solve", "bush.toml", "--times", "5,1e9"], ["--times", "1e+09", "horizon"]),
    ("solve", "--out in a missing folder", ["T", "solve", "bush.toml", "--out", "no-dir/t.h5"],
     ["--out = no-dir/t.h5", "does not exist"],
     {"absent": ["no-dir"]}),
    ("solve", "--out under a plain file", ["T", "solve", "bush.toml", "--out", "a-file/t.h5"],
     ["--out = a-file/t.h5", "not a folder"],
     {"same": ["a-file"]}),
    ("solve", "replay: --sample out of range", ["T", "solve", "result.h5", "--sample", "1000000"],
     ["--sample = 1000000", "0 <= I < 32"], {"same": ["result.h5"]}),
    ("solve", "replay: --sample missing", ["T", "solve", "result.h5"], ["--sample", "0 <= I < N"], {"same": ["result.h5"]}),
    ("solve", "replay: --sample -1", ["T", "solve", "result.h5", "--sample", "-1"], ["--sample = -1", "0 <= I < 32"],
     {"same": ["result.h5"]}),
    ("solve", "replay: --sample N (one past the last)", ["T", "solve", "result.h5", "--sample", "32"],
     ["--sample = 32", "0 <= I < 32"], {"same": ["result.h5"]}),
    ("solve", "replay: --sample that overflows", ["T", "solve", "result.h5", "--sample", "99999999999999999999"],
     ["--sample = 99999999999999999999", "out of range", "0 <= I < N"], {"same": ["result.h5"]}),
    ("solve", "replay: a missing file", ["T", "solve", "no-such.h5", "--sample", "0"], ["FILE = no-such.h5", "no such file"]),
    ("solve", "replay: a truncated result file", ["T", "solve", "truncated.h5", "--sample", "0"],
     ["FILE = truncated.h5", "truncated"], {"same": ["truncated.h5"]}),
    ("solve", "binary input", ["T", "solve", "binary.toml"], ["binary.toml", "binary data"]),
    ("solve", "--out is a directory", ["T", "solve", "bush.toml", "--out", "emptydir"], ["--out = emptydir", "a directory"],
     {"same": ["emptydir"]}),
    ("solve", "a test-model scene (no trajectory)", ["T", "solve", "ishigami.toml"],
     ['model.kind = "ishigami"', "no trajectory", "--sample"]),
    # ---- run (2 ranks) ----------------------------------------------------------------------------
    ("run", "bad scene, no output file", ["RUN", "unknown-key.toml", "--out", "r1.h5"], ["solver.horizn = 50"],
     {"absent": ["r1.h5", "r1.h5.tmp"]}),
    ("run", "default output name not created", ["RUN", "nan.toml"], ["model.omega1 = nan"], {"absent": ["nan.h5"]}),
    ("run", "--set lognormal sigma < 0", ["RUN", "lognormal.toml", "--set", "uncertain.k.sigma=-1", "--out", "r2.h5"],
     ["uncertain.k.sigma = -1", "sigma > 0"], {"absent": ["r2.h5", "r2.h5.tmp"]}),
    ("run", "sobol samples not a power of two", ["RUN", "ishigami.toml", "--set", "design.samples=100", "--out", "r3.h5"],
     ["design.samples = 100", "power of two"], {"absent": ["r3.h5", "r3.h5.tmp"]}),
    ("run", "solver.accuracy_pilot = 1 (a pilot needs two rows)",
     ["RUN", "bush-k.toml", "--set", "solver.accuracy_pilot=1", "--out", "r4.h5"],
     ["solver.accuracy_pilot = 1", "2 <= accuracy_pilot <="], {"absent": ["r4.h5", "r4.h5.tmp"]}),
    ("run", "solver.accuracy_pilot larger than the design",
     ["RUN", "bush-k.toml", "--set", "solver.accuracy_pilot=100000", "--out", "r5.h5"],
     ["solver.accuracy_pilot = 100000", "2 <= accuracy_pilot <= 16 (the design's rows)", "more rows than the design has"],
     {"absent": ["r5.h5", "r5.h5.tmp"]}),
    ("run", "solver.accuracy_pilot negative", ["RUN", "bush-k.toml", "--set", "solver.accuracy_pilot=-1", "--out", "r6.h5"],
     ["solver.accuracy_pilot = -1", "accuracy_pilot >= 0"], {"absent": ["r6.h5", "r6.h5.tmp"]}),
    ("run", "existing output without --resume/--force", ["RUN", "ishigami.toml", "--out", "existing.h5"],
     ["--out = existing.h5", "file exists", "--resume", "--force"], {"same": ["existing.h5"]}),
    ("run", "existing result without --resume/--force", ["RUN", "ishigami.toml", "--out", "result.h5"],
     ["--out = result.h5", "file exists"], {"same": ["result.h5"]}),
    ("run", "--resume of another scene's result", ["RUN", "other.toml", "--out", "result.h5", "--resume"],
     ["--resume = result.h5", "same scene"], {"same": ["result.h5"]}),
    ("run", "--resume with another seed", ["RUN", "ishigami.toml", "--set", "design.seed=2", "--out", "result.h5", "--resume"],
     ["--resume = result.h5"], {"same": ["result.h5"]}),
    ("run", "--resume of a file that is not HDF5", ["RUN", "ishigami.toml", "--out", "existing.h5", "--resume"],
     ["existing.h5", "not an HDF5 file"], {"same": ["existing.h5"]}),
    ("run", "--resume of a truncated result file", ["RUN", "ishigami.toml", "--out", "truncated.h5", "--resume"],
     ["--resume = truncated.h5", "truncated"], {"same": ["truncated.h5"]}),
    ("run", "a directory as the scene", ["RUN", "emptydir", "--out", "r5.h5"], ["SCENE = emptydir", "is a directory"],
     {"absent": ["r5.h5"]}),
    ("run", "an endless device as the scene", ["RUN", "/dev/zero", "--out", "r6.h5"], ["SCENE = /dev/zero", "more than 16 MiB"],
     {"absent": ["r6.h5"]}),
    ("run", "--resume and --force together", ["RUN", "ishigami.toml", "--out", "result.h5", "--resume", "--force"],
     ["--resume", "--force"], {"same": ["result.h5"]}),
    ("run", "--force onto a file that is not a result", ["RUN", "ishigami.toml", "--out", "existing.h5", "--force"],
     ["--out = existing.h5", "not"], {"same": ["existing.h5"]}),
    ("run", "--force onto a directory", ["RUN", "ishigami.toml", "--out", "emptydir", "--force"],
     ["--out = emptydir", "directory"]),
    ("run", "--out in a missing folder", ["RUN", "ishigami.toml", "--out", "no-dir/r.h5"],
     ["--out = no-dir/r.h5", "does not exist"], {"absent": ["no-dir"]}),
    ("run", "--out under a plain file", ["RUN", "ishigami.toml", "--out", "a-file/r.h5"],
     ["--out = a-file/r.h5", "not a folder"], {"same": ["a-file"]}),
    ("run", "direct heat step too small for the horizon",
     ["RUN", "direct.toml", "--set", "solver.direct_step=1e-5", "--out", "r5.h5"],
     ["solver.direct_step = 1e-05", "more than 2e6"], {"absent": ["r5.h5", "r5.h5.tmp"]}),
    ("run", "PDE points above what the heat coupling runs",
     ["RUN", "direct.toml", "--set", "solver.heat=pde", "--set", "solver.pde_points=500", "--out", "r8.h5"],
     ["solver.pde_points = 500", "4 <= pde_points <= 400"], {"absent": ["r8.h5", "r8.h5.tmp"]}),
    ("run", "--min-chunk above --max-chunk", ["RUN", "ishigami.toml", "--out", "r6.h5", "--min-chunk", "100", "--max-chunk", "10"],
     ["--min-chunk = 100", "--max-chunk = 10"], {"absent": ["r6.h5", "r6.h5.tmp"]}),
    ("run", "--set that overflows", ["RUN", "ishigami.toml", "--set", "design.samples=99999999999999999999", "--out", "r7.h5"],
     ["design.samples = 99999999999999999999", "number out of range"], {"absent": ["r7.h5", "r7.h5.tmp"]}),
    ("run", "--max-chunk 0", ["RUN", "ishigami.toml", "--out", "r4.h5", "--max-chunk", "0"], ["--max-chunk", "0"],
     {"absent": ["r4.h5"]}),
    # Pre-flight (issue 19; docs/preflight.md): refused before anything is written.
    ("run", "--max-output not a size", ["RUN", "ishigami.toml", "--out", "r8.h5", "--max-output", "lots"],
     ["--max-output = lots", "not a size", "KiB"], {"absent": ["r8.h5", "r8.h5.tmp"]}),
    ("run", "--max-output with an unknown unit", ["RUN", "ishigami.toml", "--out", "r8.h5", "--max-output", "5XB"],
     ["--max-output = 5XB", "unknown unit"], {"absent": ["r8.h5", "r8.h5.tmp"]}),
    ("run", "--max-memory 0", ["RUN", "ishigami.toml", "--out", "r8.h5", "--max-memory", "0"],
     ["--max-memory = 0", "a size > 0"], {"absent": ["r8.h5", "r8.h5.tmp"]}),
    ("run", "a result file larger than --max-output", ["RUN", "ishigami.toml", "--out", "r9.h5", "--max-output", "10kB"],
     ["design.samples = 32", "the result file would take", "--max-output = 10.0 kB", "--allow-large"],
     {"absent": ["r9.h5", "r9.h5.tmp"]}),
    ("run", "the 20 TB scene (more than the free space)", ["RUN", "twenty-tb.toml", "--out", "r10.h5"],
     ["outputs.grid.points = 5000000", "would take 20.0 TB (series 20.0 TB)", "are free", "--allow-large"],
     {"absent": ["r10.h5", "r10.h5.tmp"]}),
    ("run", "one sample's series do not fit in --max-memory", ["RUN", "twenty-tb.toml", "--out", "r11.h5", "--allow-large",
                                                              "--max-memory", "1GB"],
     ["outputs.grid.points = 5000000", "more than --max-memory = 1.00 GB", "a larger --max-memory"],
     {"absent": ["r11.h5", "r11.h5.tmp"]}),
    # ---- estimate ---------------------------------------------------------------------------------
    ("estimate", "--x NaN", ["T", "estimate", "--x", "nan"], ["x = nan", "-1 <= x < 1"]),
    ("estimate", "--x inf", ["T", "estimate", "--x", "inf"], ["x = inf"]),
    ("estimate", "--x at the stop (x = 1)", ["T", "estimate", "--x", "1"], ["x = 1", "x < 1"]),
    ("estimate", "--x not a number", ["T", "estimate", "--x", "abc"], ["--x", "abc"]),
    ("estimate", "--set out of range", ["T", "estimate", "--x", "0.5", "--set", "model.k=2"], ["model.k = 2", "0 <= k <= 1"]),
    ("estimate", "--set negative stiffness", ["T", "estimate", "--x", "0.5", "--set", "model.omega0_sq=-1"],
     ["model.omega0_sq = -1", "omega0_sq >= 0"]),
    ("estimate", "--set a key that is not a model parameter", ["T", "estimate", "--x", "0.5", "--set", "design.samples=4"],
     ["design.samples"]),
    ("estimate", "--x so negative that the estimates overflow", ["T", "estimate", "--x", "-1e308"],
     ["--x = -1e+308", "tau20 = inf", "finite"]),
    ("estimate", "--set model.kind of a test model", ["T", "estimate", "--x", "0.5", "--set", 'model.kind="ishigami"'],
     ['model.kind = "ishigami"', '"bush"']),
    ("estimate", "--set a number that overflows", ["T", "estimate", "--x", "0.5", "--set", "model.k=1e400"],
     ["model.k = 1e400", "number out of range"]),
    # ---- summary ----------------------------------------------------------------------------------
    ("summary", "a scene instead of a result file", ["T", "summary", "ishigami.toml"], ["FILE = ishigami.toml", "not an HDF5 file"]),
    ("summary", "missing file", ["T", "summary", "no-such.h5"], ["FILE = no-such.h5", "no such file"]),
    ("summary", "a directory", ["T", "summary", "emptydir"], ["FILE = emptydir", "is a directory"]),
    ("summary", "a truncated HDF5 file", ["T", "summary", "truncated.h5"], ["FILE = truncated.h5", "truncated"],
     {"same": ["truncated.h5"]}),
    ("summary", "empty file", ["T", "summary", "empty.toml"], ["FILE = empty.toml", "not an HDF5 file"]),
    ("summary", "an HDF5 file that is not a result file", ["T", "summary", "trajectory.h5"],
     ["FILE = trajectory.h5", "no scene attribute"], {"same": ["trajectory.h5"]}),
    # ---- work-precision (every case must fail before the study runs) -------------------------------
    ("work-precision", "heat off", ["T", "work-precision", "bush.toml", "--out", "wp"], ["effects.heat = false"],
     {"absent": ["wp"]}),
    ("work-precision", "missing scene", ["T", "work-precision", "no-such.toml", "--out", "wp"], ["no-such.toml", "cannot open"],
     {"absent": ["wp"]}),
    ("work-precision", "--out under a plain file", ["T", "work-precision", "heat.toml", "--out", "a-file/wp"],
     ["--out = a-file/wp", "not a folder"], {"same": ["a-file"]}),
    ("work-precision", "--out is a plain file", ["T", "work-precision", "heat.toml", "--out", "a-file"],
     ["--out = a-file", "not a folder"], {"same": ["a-file"]}),
    ("work-precision", "--repeats 0", ["T", "work-precision", "heat.toml", "--out", "wp", "--repeats", "0"],
     ["--repeats = 0", "1 <= repeats <= 100"], {"absent": ["wp"]}),
    ("work-precision", "--method unknown", ["T", "work-precision", "heat.toml", "--out", "wp", "--method", "rk4"],
     ["--method = rk4", "modal-memory"], {"absent": ["wp"]}),
    ("work-precision", "--plot-script missing", ["T", "work-precision", "heat.toml", "--out", "wp", "--plot-script", "no.py"],
     ["--plot-script = no.py", "no such file"], {"absent": ["wp"]}),
    ("work-precision", "--ensemble without uncertain inputs", ["T", "work-precision", "heat.toml", "--out", "wp", "--ensemble"],
     ["uncertain = (none)", "no uncertain inputs"], {"absent": ["wp"]}),
    ("work-precision", "--ensemble --pilot 1", ["T", "work-precision", "heat_unc.toml", "--out", "wp", "--ensemble", "--pilot", "1"],
     ["--pilot = 1", "2 <= pilot <="], {"absent": ["wp"]}),
]


def sha(path):
    if os.path.isdir(path):
        return "dir:" + ",".join(sorted(os.listdir(path)))
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def strip_mpirun(lines):
    """Drop Open MPI's own banners (blocks between lines of dashes) that `mpirun` without -q adds."""
    out, inside = [], False
    for ln in lines:
        if ln.startswith("-----"):
            inside = not inside
            continue
        if not inside:
            out.append(ln)
    return out


def main():
    tribomc, work = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    groups = set(sys.argv[3:]) or {"check", "solve", "run", "estimate", "summary", "work-precision"}
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    mpirun = shutil.which("mpirun") or "mpirun"
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    for name, data in FILES.items():
        if name.endswith("/"):
            os.makedirs(os.path.join(work, name))
            continue
        with open(os.path.join(work, name), "wb") as f:
            f.write(data.encode() if isinstance(data, str) else data)
    # A real result file (for --resume and replay cases) and a trajectory file (not a result file).
    if groups & {"run", "solve"}:
        subprocess.run([mpirun, "-q", "-n", "2", tribomc, "run", "ishigami.toml", "--out", "result.h5", "--quiet"],
                       cwd=work, env=env, check=True)
    if groups & {"summary", "solve", "run"}:
        subprocess.run([tribomc, "solve", "bush.toml", "--out", "trajectory.h5"], cwd=work, env=env, check=True,
                       stdout=subprocess.DEVNULL)
        # An HDF5 file cut short (a copy that stopped, a full disk): the signature is there, the rest is not.
        with open(os.path.join(work, "trajectory.h5"), "rb") as f, open(os.path.join(work, "truncated.h5"), "wb") as g:
            g.write(f.read()[:3000])

    failures, n, xfails = [], 0, 0
    for case in CASES:
        group, name, args, want = case[:4]
        opts = case[4] if len(case) > 4 else {}
        if group not in groups:
            continue
        n += 1
        cmd = []
        for a in args:
            if a == "T":
                cmd.append(tribomc)
            elif a == "RUN":
                cmd += [mpirun, "-q", "-n", "2", tribomc, "run"]
            else:
                cmd.append(a)
        same = {p: sha(os.path.join(work, p)) for p in opts.get("same", [])}
        r = subprocess.run(cmd, cwd=work, env=env, capture_output=True, text=True, errors="replace", timeout=120)
        lines = strip_mpirun([ln for ln in r.stderr.splitlines() if ln.strip()])
        problems = []
        if r.returncode != 2:
            problems.append(f"exit {r.returncode}, expected 2")
        if len(lines) != 1:
            problems.append(f"{len(lines)} lines on stderr, expected 1")
        line = lines[0] if lines else ""
        if not line.startswith("error: "):
            problems.append("the line does not start with 'error: '")
        if "(allowed: " not in line:
            problems.append("no '(allowed: ...)' in the message")
        for w in want:
            if w not in line:
                problems.append(f"message lacks {w!r}")
        for p in opts.get("absent", []):
            if os.path.exists(os.path.join(work, p)):
                problems.append(f"{p} was left behind")
        for p, h in same.items():
            if not os.path.exists(os.path.join(work, p)):
                problems.append(f"{p} was removed")
            elif sha(os.path.join(work, p)) != h:
                problems.append(f"{p} was changed")
        xfail = opts.get("xfail")
        shown = " | ".join(lines) if lines else "(nothing on stderr)"
        if problems and xfail:
            xfails += 1
            print(f"XFAIL [{group}] {name}: {'; '.join(problems)}\n      known: {xfail}")
        elif problems:
            failures.append(name)
            print(f"FAIL  [{group}] {name}: {'; '.join(problems)}\n      cmd: {' '.join(cmd)}\n      stderr: {shown}")
        elif xfail:
            print(f"XPASS [{group}] {name}: passes now; remove its xfail mark ({xfail})\n      {shown}")
        else:
            print(f"ok    [{group}] {name}\n      {shown}")
    print(f"{n} cases: {n - len(failures) - xfails} ok, {xfails} known gaps (xfail), {len(failures)} failed")
    return 1 if failures or n == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
