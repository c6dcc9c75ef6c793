#!/usr/bin/python3
"""Issue 28's speed table (docs/guide/speed.md#the-speed-table-issue-28): each goal's figure
measured with its peer in the same run, the two alternating, the median of every round.

Rows (ids for --only):
  rendering    `sssval mc`, 1 thread, against MCML 1.2.2 on the rendering case (goal 1)
  skin         `sssval mc --mci` against MCML on the 7-layer skin file, MCML's tallies (goal 1)
  cycles-grey  the MC renderer against Blender's Cycles, the grey sphere (goal 2)
  cycles-disc  the same on `backlit-disc`, skin (goal 2)
  mesh         bench_scene: BM_MeshSphere/20 against BM_PlaneParallel, steps per CPU s (goal 3)
  mpi          `sssval mc` on 1 process against 2 (bench/mpi_scaling.sh; goal 4)
  diffusion    the diffusion render's fixed cost in a 64x64 validate-render case (goal 5)

Rates are per CPU second of the whole process (user + system, from the kernel's accounting of
the child: start-up and output writing included, on both sides), so a loaded machine moves them
less than wall time; the MPI and Cycles rows are wall time (what scaling and a renderer's user
see) and say so. Every row states the date, the machine (nproc, CPU model) and the load average
before and after it.

The peer MCML comes from the environment: SSSVAL_MCML=/path/to/mcml (MCML 1.2.2 built by hand,
docs/guide/speed.md#building-mcml-122); unset, the MCML rows measure sssval alone and say "MCML
not given". An MCML that prints its per-photon moments of Rd (a `MOMENTS photons=N rd_s1=...`
line per run on stderr, docs/guide/speed.md#mcmls-per-photon-variance) gives both MCML rows
MCML's exact per-photon variance; otherwise the rendering row's comes from the spread of the
sub-runs (+-13 % over 3 rounds) and the skin row gives none. The script never downloads or builds MCML. Cycles is Debian's `blender` on PATH;
without it the Cycles rows say so.

Outputs: the Markdown table between the markers of --doc (default docs/guide/speed.md) and every
raw run in --json (default docs/guide/speed_table.json), both written to a temporary file and
renamed. Rows not measured in this run (--only) keep their entry from the existing JSON. With
--quick (1 round, smoke-test sizes) nothing in docs/ is touched unless --doc / --json say so.

Exit status: 0 done, 1 a row's command failed (the other rows are still written), 2 bad input
(one line naming the option, variable or file; nothing written).

Usage: scripts/speed_table.py [--build DIR] [--quick] [--rounds N] [--only ID,...] [--doc FILE]
       [--json FILE] [--work DIR] [--table-only]
"""
import argparse
import datetime
import json
import os
import re
import resource
import shlex
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BEGIN = "<!-- speed-table:begin -->"
END = "<!-- speed-table:end -->"
ROWS = ("rendering", "skin", "cycles-grey", "cycles-disc", "mesh", "mpi", "diffusion")

# Sizes: a full run takes about 6 minutes of wall on 2 idle cores, about 14 at a load average of
# 7-9 (docs/guide/speed.md); quick is a smoke test of every command (under a minute). MCML's
# runs are sized to 10-40 s each.
SIZES = {
    "full": {
        # MCML: 2e6 photons (about 17 s at 120k/s) in 40 sub-runs for its per-photon variance.
        "rendering_mcml_photons": 2_000_000, "rendering_mcml_runs": 40,
        "rendering_sssval_photons": 10_000_000,
        "skin_photons": 500_000,  # MCML about 19 s at 27k/s, sssval about 7 s
        "bench_min_time": 1.0,
        "mpi_photons": 8_000_000,  # about 17 s on one process (goal 4: a run of >= 10 s)
        "cycles_mc_spp": 1024, "cycles_spp": 256,
        "diffusion_size": 64,
    },
    "quick": {
        "rendering_mcml_photons": 40_000, "rendering_mcml_runs": 8,
        "rendering_sssval_photons": 200_000,
        "skin_photons": 5_000,
        "bench_min_time": 0.1,
        "mpi_photons": 200_000,
        "cycles_mc_spp": 16, "cycles_spp": 4,
        "diffusion_size": 64,
    },
}


class BadInput(Exception):
    """Bad input: exit 2 with one line."""


class RowFailed(Exception):
    """A row's command failed: the row is recorded as not measured, the script exits 1."""


# ---------------------------------------------------------------------------------------------
# The machine and running commands


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown CPU"


def load_average():
    return [round(x, 2) for x in os.getloadavg()]


def now_utc():
    return datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")


def run(cmd, cwd=None, env=None, timeout=1800):
    """Runs cmd; its wall and CPU seconds (user + system of the child and what it waited for).
    A non-zero exit raises RowFailed with the command and its last stderr line."""
    cmd = [str(c) for c in cmd]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.monotonic()
    try:
        proc = subprocess.run(cmd, cwd=cwd, env=env, stdin=subprocess.DEVNULL,
                              capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        raise RowFailed("%s: no exit after %d s" % (shlex.join(cmd), timeout))
    except OSError as e:
        raise RowFailed("%s: %s" % (shlex.join(cmd), e.strerror))
    wall = time.monotonic() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode != 0:
        last = (proc.stderr.strip().splitlines() or proc.stdout.strip().splitlines() or [""])[-1]
        raise RowFailed("%s exited %d: %s" % (shlex.join(cmd), proc.returncode, last))
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return {"wall_s": round(wall, 4), "cpu_s": round(cpu, 4), "stdout": proc.stdout,
            "stderr": proc.stderr}


def median(values):
    return statistics.median(values)


def fmt_rate(x):
    """Photons or steps per second: 1.31 M, 104 k."""
    if x >= 1e6:
        return "%.3g M" % (x / 1e6)
    if x >= 1e3:
        return "%.3g k" % (x / 1e3)
    return "%.3g" % x


def fmt_ratio(x):
    return "%.3g×" % x


# ---------------------------------------------------------------------------------------------
# MCML's files


def mci_text(runs, layers, n_above, n_below):
    """An MCML 1.2 input file (lengths in cm, coefficients in 1/cm). runs: (output name,
    photons, dz, dr, nz, nr, na) per run, each over the same layers (n, mua, mus, g, d)."""
    lines = ["# Written by scripts/speed_table.py (issue 28's speed table). cm, 1/cm.",
             "1.0\t# file version", "%d\t# number of runs" % len(runs)]
    for name, photons, dz, dr, nz, nr, na in runs:
        lines += ["", "%s\tA\t# output file, ASCII" % name, "%d\t# photons" % photons,
                  "%r\t%r\t# dz, dr" % (dz, dr), "%d\t%d\t%d\t# nz, nr, na" % (nz, nr, na),
                  "%d\t# layers" % len(layers), "%r\t# n above" % n_above]
        lines += ["%r\t%r\t%r\t%r\t%r" % layer for layer in layers]
        lines.append("%r\t# n below" % n_below)
    return "\n".join(lines) + "\n"


def read_rat(path):
    """Rsp, Rd, A, Tt of an .mco (MCML's ASCII output): the four numbers after its RAT line."""
    try:
        with open(path) as f:
            lines = f.read().splitlines()
    except OSError as e:
        raise RowFailed("%s: %s" % (path, e.strerror))
    for i, line in enumerate(lines):
        if line.startswith("RAT"):
            try:
                values = [float(lines[i + 1 + k].split()[0]) for k in range(4)]
            except (IndexError, ValueError):
                raise RowFailed("%s line %d: RAT needs four numbers after it" % (path, i + 1))
            return dict(zip(("Rsp", "Rd", "A", "Tt"), values))
    raise RowFailed("%s: no RAT section" % path)


MOMENT_KEYS = ("photons", "rd_s1", "rd_s2", "rd_s3", "rd_s4")


def read_moments(text):
    """The per-run moment lines of an instrumented MCML
    (docs/guide/speed.md#mcmls-per-photon-variance):
    `MOMENTS photons=N rd_s1=S1 rd_s2=S2 rd_s3=S3 rd_s4=S4`, the sums over the run's
    photons of each photon's escaping weight w (its Rd contribution) and of w^2, w^3, w^4. A
    pristine MCML prints none: []. A line that names the keys but cannot be read is an error."""
    found = []
    for line in text.splitlines():
        if not line.startswith("MOMENTS "):
            continue
        fields = dict(f.split("=", 1) for f in line.split()[1:] if "=" in f)
        try:
            found.append({k: float(fields[k]) for k in MOMENT_KEYS})
        except (KeyError, ValueError):
            raise RowFailed("MCML's moment line needs %s: %s" % (", ".join(
                k + "=" for k in MOMENT_KEYS), line.strip()))
    return found


def pooled_variance(moments):
    """Per-photon variance of Rd over the pooled photons of `moments` (read_moments' dicts), and
    its standard error sqrt((m4 - var^2) / N) from the central fourth moment."""
    n = sum(m["photons"] for m in moments)
    mean, m2, m3, m4 = (sum(m[k] for m in moments) / n for k in MOMENT_KEYS[1:])
    var = (m2 - mean * mean) * n / (n - 1)
    c4 = m4 - 4 * mean * m3 + 6 * mean * mean * m2 - 3 * mean ** 4
    return var, (max(c4 - var * var, 0.0) / n) ** 0.5, n


# The rendering case (bench/bench_mc.cpp's RenderingCase): semi-infinite, mu_a 0.01, mu_s 0.99
# per mm (albedo 0.99, mu_t 1 / mm), g 0, eta 1.3, Rd(r) in 2000 bins of 0.01 mm. In MCML's units
# (cm): mu_a 0.1, mu_s 9.9, bins of 0.001 cm; "semi-infinite" a layer of 10^4 cm (10^5 mean free
# paths, which no photon of albedo 0.99 reaches); MCML always tallies A(r, z) and Rd(r, alpha),
# so those grids are 1 bin deep.
RENDERING_LAYER = (1.3, 0.1, 9.9, 0.0, 1.0e4)
RENDERING_FLAGS = ["--mua", "0.01", "--mus", "0.99", "--g", "0", "--eta", "1.3", "--r-max", "20",
                   "--bins", "2000"]

# MCML's 7-layer skin model at 600 nm, the input GPU-MCML benchmarks with (7layerskin_600nm):
# the layer table of I. V. Meglinski, S. J. Matcher, "Quantitative assessment of skin layers
# absorption and skin reflectance spectra simulated by Monte Carlo", Physiol. Meas. 23, 741
# (2002), as that input file gives it (n, mua 1/cm, mus 1/cm, g, d cm; re-typed here; the same
# table in mm is bench/bench_mc.cpp's SkinCase). Its grid: dz 0.002 cm, dr 0.01 cm, 500 x 200
# bins, 30 exit angles: A(z), A(r, z) and Rd, Tt(r, alpha), MCML's tallies.
SKIN_LAYERS = [
    (1.53, 0.2, 1000.0, 0.9, 0.002),   # stratum corneum
    (1.34, 0.15, 400.0, 0.85, 0.008),  # living epidermis
    (1.4, 0.7, 300.0, 0.8, 0.01),      # papillary dermis
    (1.39, 1.0, 350.0, 0.9, 0.008),    # upper blood net dermis
    (1.4, 0.7, 200.0, 0.76, 0.162),    # dermis
    (1.39, 1.0, 350.0, 0.95, 0.02),    # deep blood net dermis
    (1.44, 0.3, 150.0, 0.8, 0.59),     # subcutaneous fat
]


# ---------------------------------------------------------------------------------------------
# The rows. Each returns a dict: the table's cells (sssval, peer, figure, goal_text, met) and
# "runs", every raw run.


def alternate(ctx, ours, theirs, with_theirs=True):
    """Every round's runs of both sides, the side that goes first alternating between rounds
    (without the peer, with_theirs False, sssval's side alone)."""
    runs = []
    for r in range(ctx.rounds):
        sides = (ours, theirs) if r % 2 == 0 else (theirs, ours)
        runs += [side(r) for side in sides if side is ours or with_theirs]
    return runs


def mcml_missing(ctx):
    return "MCML not given (SSSVAL_MCML unset)" if not ctx.mcml else None


def row_rendering(ctx):
    s = ctx.sizes
    sub = s["rendering_mcml_photons"] // s["rendering_mcml_runs"]
    names = ["render%d.mco" % i for i in range(s["rendering_mcml_runs"])]
    mci = ctx.write("rendering.mci", mci_text(
        [(n, sub, 0.01, 0.001, 1, 2000, 1) for n in names], [RENDERING_LAYER], 1.0, 1.0))
    n_sssval = s["rendering_sssval_photons"]

    def sssval(r):
        out = ctx.dir("rendering_sssval%d" % r)
        t = run([ctx.cli, "mc", *RENDERING_FLAGS, "--photons", n_sssval, "--threads", 1,
                 "--seed", r + 1, "--quiet", "--out", out])
        rd = ctx.summary(out)["Rd"]
        return {"side": "sssval", "round": r, "photons": n_sssval, "wall_s": t["wall_s"],
                "cpu_s": t["cpu_s"], "photons_per_cpu_s": n_sssval / t["cpu_s"], "Rd": rd["mean"],
                "var_rd_per_photon": n_sssval * rd["stderr"] ** 2}

    def mcml(r):
        cwd = ctx.dir("rendering_mcml%d" % r)
        t = run([ctx.mcml, mci], cwd=cwd)
        rds = [read_rat(os.path.join(cwd, n))["Rd"] for n in names]
        # The sub-runs continue one random stream: independent estimates of Rd.
        x = {"side": "mcml", "round": r, "photons": sub * len(names), "sub_runs": len(names),
             "wall_s": t["wall_s"], "cpu_s": t["cpu_s"],
             "photons_per_cpu_s": sub * len(names) / t["cpu_s"], "Rd_sub_runs": rds,
             "Rd": statistics.fmean(rds), "var_rd_per_photon": sub * statistics.variance(rds)}
        moments = read_moments(t["stderr"])
        if moments:
            if len(moments) != len(names):
                raise RowFailed("%s printed %d moment lines for %d runs" % (
                    ctx.mcml, len(moments), len(names)))
            x["rd_moments"] = moments
        return x

    runs = alternate(ctx, sssval, mcml, with_theirs=bool(ctx.mcml))
    ours = [x for x in runs if x["side"] == "sssval"]
    rate = median([x["photons_per_cpu_s"] for x in ours])
    var = median([x["var_rd_per_photon"] for x in ours])
    # Rd over all rounds (independent seeds) with its standard error: the two programs' totals
    # side by side check that the .mci is the same case.
    photons = sum(x["photons"] for x in ours)
    rd = sum(x["Rd"] * x["photons"] for x in ours) / photons
    row = {"sssval": "%s photons/CPU s; per-photon var(Rd) %.4f; Rd %.5f ± %.5f" % (
        fmt_rate(rate), var, rd, (var / photons) ** 0.5),
        "goal_text": "≥ 20× MCML at ≤ its per-photon variance", "runs": runs}
    if not ctx.mcml:
        return dict(row, peer=mcml_missing(ctx), figure="—", met=None)
    theirs = [x for x in runs if x["side"] == "mcml"]
    their_rate = median([x["photons_per_cpu_s"] for x in theirs])
    ratio = median([a["photons_per_cpu_s"] / b["photons_per_cpu_s"]
                    for a, b in pairs(ours, theirs)])
    photons = sum(x["photons"] for x in theirs)
    their_rd = sum(x["Rd"] * x["photons"] for x in theirs) / photons
    if all("rd_moments" in x for x in theirs):
        # An instrumented MCML: its per-photon variance from every photon's weight, pooled
        # over the rounds (independent seeds), with its standard error.
        their_var, var_se, n = pooled_variance([m for x in theirs for m in x["rd_moments"]])
        how = "± %.4f (per-photon moments, %s photons)" % (var_se, fmt_rate(n))
    else:
        # MCML writes no standard errors: its per-photon variance is pooled over the sub-runs
        # of every round (sub_runs - 1 degrees of freedom each), with its relative uncertainty.
        # Unbiased (the instrumented MCML's batch means agree with its per-photon variance,
        # docs/guide/speed.md#mcmls-per-photon-variance) but only as good as its +-13 %.
        dof = sum(x["sub_runs"] - 1 for x in theirs)
        their_var = sum(x["var_rd_per_photon"] * (x["sub_runs"] - 1) for x in theirs) / dof
        how = "± %.0f %% (spread of %d sub-runs)" % (100 * (2.0 / dof) ** 0.5, dof + len(theirs))
    row["peer"] = ("%s photons/CPU s; per-photon var(Rd) %.4f %s; Rd %.5f ± %.5f" % (
        fmt_rate(their_rate), their_var, how, their_rd, (their_var / photons) ** 0.5))
    if their_var > 0:
        row["figure"] = "%s photons per CPU s at %.2f× MCML's variance" % (fmt_ratio(ratio),
                                                                             var / their_var)
    else:  # MCML seeds from the clock's second: rounds in one second repeat one stream
        row["figure"] = "%s photons per CPU s (MCML's sub-runs all equal)" % fmt_ratio(ratio)
    row["ratio"] = ratio
    row["met"] = ratio >= 20.0 and var <= their_var
    return row


def pairs(ours, theirs):
    """Per round: (sssval's run, the peer's run)."""
    by_round = {x["round"]: x for x in theirs}
    return [(a, by_round[a["round"]]) for a in ours if a["round"] in by_round]


def row_skin(ctx):
    n = ctx.sizes["skin_photons"]
    mci = ctx.write("skin.mci", mci_text([("skin.mco", n, 0.002, 0.01, 500, 200, 30)],
                                         SKIN_LAYERS, 1.0, 1.0))

    def sssval(r):
        out = ctx.dir("skin_sssval%d" % r)
        t = run([ctx.cli, "mc", "--mci", mci, "--threads", 1, "--seed", r + 1, "--quiet",
                 "--out", out])
        rd = ctx.summary(os.path.join(out, "skin.mco.sssval"))["Rd"]
        return dict(side="sssval", round=r, photons=n, wall_s=t["wall_s"], cpu_s=t["cpu_s"],
                    photons_per_cpu_s=n / t["cpu_s"], var_rd_per_photon=n * rd["stderr"] ** 2,
                    **read_rat(os.path.join(out, "skin.mco")))

    def mcml(r):
        cwd = ctx.dir("skin_mcml%d" % r)
        t = run([ctx.mcml, mci], cwd=cwd)
        x = dict(side="mcml", round=r, photons=n, wall_s=t["wall_s"], cpu_s=t["cpu_s"],
                 photons_per_cpu_s=n / t["cpu_s"], **read_rat(os.path.join(cwd, "skin.mco")))
        moments = read_moments(t["stderr"])
        if moments:
            x["rd_moments"] = moments
        return x

    runs = alternate(ctx, sssval, mcml, with_theirs=bool(ctx.mcml))
    ours = [x for x in runs if x["side"] == "sssval"]
    rate = median([x["photons_per_cpu_s"] for x in ours])

    def totals(xs):
        return "Rd %.4f, A %.4f, Tt %.5f" % tuple(median([x[k] for x in xs])
                                                   for k in ("Rd", "A", "Tt"))

    # MCML's per-photon variance only from an instrumented MCML's moment lines: sub-runs would
    # each write the 1.5 MB .mco of this grid, inside its timing.
    row = {"sssval": "%s photons/CPU s; per-photon var(Rd) %.4f; %s" % (
        fmt_rate(rate), median([x["var_rd_per_photon"] for x in ours]), totals(ours)),
        "goal_text": "≥ 20× MCML", "runs": runs}
    if not ctx.mcml:
        return dict(row, peer=mcml_missing(ctx), figure="—", met=None)
    theirs = [x for x in runs if x["side"] == "mcml"]
    ratio = median([a["photons_per_cpu_s"] / b["photons_per_cpu_s"]
                    for a, b in pairs(ours, theirs)])
    variance = ""
    if all("rd_moments" in x for x in theirs):
        their_var, var_se, _ = pooled_variance([m for x in theirs for m in x["rd_moments"]])
        variance = "per-photon var(Rd) %.4f ± %.4f; " % (their_var, var_se)
    row["peer"] = "%s photons/CPU s; %s%s" % (
        fmt_rate(median([x["photons_per_cpu_s"] for x in theirs])), variance, totals(theirs))
    row["figure"] = "%s photons per CPU s" % fmt_ratio(ratio)
    row["ratio"] = ratio
    row["met"] = ratio >= 20.0
    return row


def row_mesh(ctx):
    program = os.path.join(ctx.build, "bench", "bench_scene")
    if not os.access(program, os.X_OK):
        return skipped("no %s (built with -DSSSVAL_BUILD_BENCH=ON)" % program)

    def bench(name):
        def measure(r):
            t = run([program, "--benchmark_filter=^%s$" % name, "--benchmark_format=json",
                     "--benchmark_min_time=%g" % ctx.sizes["bench_min_time"]])
            entry = json.loads(t["stdout"])["benchmarks"][0]
            return {"side": name, "round": r, "steps_per_cpu_s": entry["steps_per_cpu_s"],
                    "steps_per_photon": entry["steps_per_photon"],
                    "queries_per_step": entry.get("queries_per_step"),
                    "iterations": entry["iterations"], "wall_s": t["wall_s"]}
        return measure

    mesh, plane = bench("BM_MeshSphere/20"), bench("BM_PlaneParallel")
    runs = alternate(ctx, mesh, plane)
    ours = [x for x in runs if x["side"] == "BM_MeshSphere/20"]
    theirs = [x for x in runs if x["side"] == "BM_PlaneParallel"]
    ratio = median([a["steps_per_cpu_s"] / b["steps_per_cpu_s"] for a, b in pairs(ours, theirs)])
    return {"sssval": "BM_MeshSphere/20 %s steps/CPU s" % fmt_rate(
                median([x["steps_per_cpu_s"] for x in ours])),
            "peer": "BM_PlaneParallel %s steps/CPU s" % fmt_rate(
                median([x["steps_per_cpu_s"] for x in theirs])),
            "figure": "%.1f %% of the plane kernel's steps per CPU s" % (100 * ratio),
            "ratio": ratio, "goal_text": "≥ 40 %", "met": ratio >= 0.40, "runs": runs}


def row_mpi(ctx):
    if not shutil.which("mpirun"):
        return skipped("no mpirun on PATH")
    out = os.path.join(ctx.work, "mpi_scaling.json")
    t = run(["bash", os.path.join(REPO, "bench", "mpi_scaling.sh"), ctx.build,
             ctx.sizes["mpi_photons"], ctx.rounds, out])
    with open(out) as f:
        m = json.load(f)
    speedup = m["speedup"]
    one, two = m["seconds_1_process"], m["seconds_2_processes"]
    runs = ([{"side": "1 process", "round": i, "wall_s": w}
             for i, w in enumerate(m["runs_1_process"])]
            + [{"side": "2 processes", "round": i, "wall_s": w}
               for i, w in enumerate(m["runs_2_processes"])])
    return {"sssval": "`mpirun -np 2`: %.2f s wall" % two,
            "peer": "1 process: %.2f s wall (%d photons, 1 thread each)" % (one, m["photons"]),
            "figure": "%s (outputs bitwise equal: %s)" % (fmt_ratio(speedup),
                                                          "yes" if m["bitwise_equal"] else "NO"),
            "ratio": speedup, "goal_text": "≥ 1.9× on a run of ≥ 10 s",
            "met": speedup >= 1.9 and one >= 10.0, "runs": runs, "mpi_scaling": m,
            "stdout": t["stdout"].splitlines()}


def row_cycles(ctx, scene, label):
    if not shutil.which("blender"):
        return skipped("blender not on PATH (Debian's `blender` package)")
    python_dir = os.path.join(ctx.build, "python")
    names = os.listdir(python_dir) if os.path.isdir(python_dir) else []
    if not any(n.startswith("sssval") and n.endswith(".so") for n in names):
        return skipped("no sssval Python module in %s (make python)" % python_dir)
    env = dict(os.environ, PYTHONPATH=python_dir + os.pathsep + os.environ.get("PYTHONPATH", ""))
    s = ctx.sizes
    t = run([sys.executable, os.path.join(REPO, "scripts", "cycles_efficiency.py"), ctx.cli,
             scene, "--cycles-spp", s["cycles_spp"], "--mc-spp", s["cycles_mc_spp"],
             "--repeats", ctx.rounds, "--work", ctx.dir("cycles_" + label)], env=env)
    lines = t["stdout"].strip().splitlines()
    try:
        result = json.loads(lines[-1])
        ratio = result["ratio_median"]
    except (IndexError, ValueError, KeyError):
        raise RowFailed("cycles_efficiency.py printed no result line")
    # Its per-repetition lines: each side's render time and per-sample variance, which say
    # whether a ratio comes from speed or from noise.
    runs = []
    for i, line in enumerate(lines[:-1]):
        sides = {}
        for side, m in zip(("sssval", "cycles"), CYCLES_SIDE.finditer(line)):
            sides[side] = {"seconds": float(m.group(1)), "spp": int(m.group(2)),
                           "var_per_sample": [float(v) for v in m.group(3).split()]}
        runs.append(dict(round=i, ratios=result.get("ratios", [None] * (i + 1))[i], **sides))

    def side(name, who):
        xs = [r[name] for r in runs if name in r]
        if not xs:
            return who
        return "%s: %d spp in %.2f s; per-sample variance R, G, B %s" % (
            who, xs[0]["spp"], median([x["seconds"] for x in xs]),
            ", ".join("%.3g" % median([x["var_per_sample"][c] for x in xs]) for c in range(3)))

    return {"sssval": side("sssval", "2 threads, `wall_seconds`"),
            "peer": side("cycles", "Cycles, 2 threads, its render time"),
            "figure": "R, G, B %s Cycles' efficiency at equal noise" % ", ".join(
                fmt_ratio(x) for x in ratio),
            "ratio": min(ratio), "goal_text": "≥ 5× in every channel", "met": min(ratio) >= 5.0,
            "runs": runs, "cycles_efficiency": result, "stdout": lines[:-1]}


# "sssval 13.623 s for 1024 spp, var/sample [18.3856  5.8812  1.003 ]" and Cycles' likewise, in
# each repetition line of scripts/cycles_efficiency.py.
CYCLES_SIDE = re.compile(r"(?:sssval|Cycles) ([\d.]+) s for (\d+) spp, var/sample \[([^\]]*)\]")


def row_diffusion(ctx):
    size = ctx.sizes["diffusion_size"]
    runs = []
    for r in range(ctx.rounds):
        cache = ctx.dir("diffusion_cache%d" % r)  # a fresh cache: every round renders
        run([ctx.cli, "validate-render", "backlit-disc", "--width", size, "--height", size,
             "--models", "bd", "--cache-dir", cache, "--out", ctx.dir("diffusion_out%d" % r),
             "--quiet"])
        meta = None
        for root, _, files in os.walk(cache):
            if "meta.json" in files:
                with open(os.path.join(root, "meta.json")) as f:
                    m = json.load(f)
                if m.get("method") == "diffusion":
                    meta = m
        if meta is None:
            raise RowFailed("validate-render wrote no diffusion render into %s" % cache)
        cpu = meta["stages_cpu_seconds"]
        runs.append({"round": r, "stages_cpu_seconds": cpu, "points": meta.get("points"),
                     "fixed_cpu_s": cpu["illumination_map"] + cpu["profile_tables"]})
    fixed = median([x["fixed_cpu_s"] for x in runs])
    shading = median([x["stages_cpu_seconds"]["shading"] for x in runs])
    return {"sssval": "illumination map %.3f s + profile tables %.3f s CPU (shading %.2f s)" % (
                median([x["stages_cpu_seconds"]["illumination_map"] for x in runs]),
                median([x["stages_cpu_seconds"]["profile_tables"] for x in runs]), shading),
            "peer": "— (goal 5 has no peer)",
            "figure": "%.2f s CPU fixed cost" % fixed, "ratio": fixed,
            "goal_text": "≤ 1 s (4–9 s when the issue was filed)", "met": fixed <= 1.0,
            "runs": runs}


def skipped(reason):
    return {"skipped": reason}


CASES = {
    "rendering": (1, "rendering case (semi-infinite, albedo 0.99, g 0, η 1.3), `sssval mc`, "
                     "1 thread"),
    "skin": (1, "7-layer skin `.mci` (600 nm), MCML's tallies, `sssval mc --mci`, 1 thread"),
    "cycles-grey": (2, "MC render vs Cycles, grey sphere (`tests/blender/grey-sphere.json`)"),
    "cycles-disc": (2, "MC render vs Cycles, `backlit-disc` (skin1)"),
    "mesh": (3, "mesh kernel: sphere of 20 mfp vs plane-parallel (`bench_scene`)"),
    "mpi": (4, "MPI 1 → 2 processes (`bench/mpi_scaling.sh`)"),
    "diffusion": (5, "diffusion render's fixed cost, `validate-render backlit-disc` 64×64"),
}


# Where each row's time goes (the profiles behind a goal not met), relative to docs/guide/: the
# generated table links them, and docs_fast checks the links once the table is in speed.md.
PROFILES = {
    "rendering": "#photons-in-simd-lanes",
    "skin": "#where-sssvals-time-goes-and-what-20-would-need",
    "cycles-grey": "rendering.md#efficiency-against-cycles",
    "cycles-disc": "rendering.md#efficiency-against-cycles",
    "mesh": "#where-the-mesh-kernels-time-goes-issue-28-goal-3",
    "mpi": "mc.md#where-the-time-of-a-run-goes",
    "diffusion": "#the-diffusion-renders-fixed-cost-issue-28-goal-5",
}


# Goals shown, with their profiles, not to be reachable on this machine (issue 28: "or the README
# shows, with profiles, why a goal cannot be met"): a row of them that misses says so and links
# the argument.
NOT_ON_THIS_MACHINE = {
    "skin": "#where-sssvals-time-goes-and-what-20-would-need",
}
# Goals not shown impossible, but measured out of reach of the largest single saving: the same
# kernel with that part costing nothing still misses (bench/study_photon_lanes.cpp's table draws,
# bench/bench_scene.cpp's exact queries). A row of them that misses names the bound and links it.
BEYOND_A_FREE_PART = {
    "rendering": ("random numbers", "#photons-in-simd-lanes"),
    "mesh": ("queries", "#third-round-the-carried-bound-and-the-ceiling-of-any-geometry"),
}


def met_cell(row_id, met):
    if met is False and row_id in NOT_ON_THIS_MACHINE:
        return "no: cannot be met on this machine ([why](%s))" % NOT_ON_THIS_MACHINE[row_id]
    if met is False and row_id in BEYOND_A_FREE_PART:
        part, anchor = BEYOND_A_FREE_PART[row_id]
        return "no, nor with free %s ([bound](%s))" % (part, anchor)
    return {True: "**yes**", False: "no", None: "—"}[met]


def measure(ctx, row_id):
    if row_id == "rendering":
        return row_rendering(ctx)
    if row_id == "skin":
        return row_skin(ctx)
    if row_id == "cycles-grey":
        return row_cycles(ctx, os.path.join(REPO, "tests", "blender", "grey-sphere.json"), "grey")
    if row_id == "cycles-disc":
        return row_cycles(ctx, "backlit-disc", "disc")
    if row_id == "mesh":
        return row_mesh(ctx)
    if row_id == "mpi":
        return row_mpi(ctx)
    return row_diffusion(ctx)


# ---------------------------------------------------------------------------------------------
# The table


def cell(text):
    return str(text).replace("|", "\\|").replace("\n", " ")


def table_markdown(rows):
    """The Markdown between the markers: one line per row of ROWS present in rows."""
    out = ["| goal | case | sssval | peer | figure (median) | target | met | measured | machine "
           "| load avg before → after |", "|---|---|---|---|---|---|---|---|---|---|"]
    for row_id in ROWS:
        row = rows.get(row_id)
        if row is None:
            continue
        goal, case = CASES[row_id]
        case += " ([where the time goes](%s))" % PROFILES[row_id]
        when = row["when"] + (" (quick)" if row.get("quick") else "")
        rounds = "%d round%s" % (row["rounds"], "" if row["rounds"] == 1 else "s")
        machine = "%d × %s" % (row["nproc"], row["cpu"])
        load = "%.2f → %.2f" % (row["load_before"][0], row["load_after"][0])
        if "skipped" in row:
            cells = ["not measured: " + row["skipped"], "", "—", "", "—"]
        else:
            cells = [row["sssval"], row["peer"], "%s (%s)" % (row["figure"], rounds),
                     row["goal_text"], met_cell(row_id, row["met"])]
        out.append("| " + " | ".join(cell(c) for c in [goal, case, *cells, when, machine, load])
                   + " |")
    return "\n".join(out)


def section_text(data, json_name):
    rows = data["rows"]
    return "\n".join([
        BEGIN,
        "",
        "Generated by `scripts/speed_table.py` (git %s); every raw run in [`%s`](%s)." % (
            ", ".join(sorted({r.get("git", "?") for r in rows.values()})) or "?", json_name,
            json_name),
        "",
        table_markdown(rows),
        "",
        END])


def replace_section(text, section, doc):
    begin, end = marker_lines(text, doc)
    lines = text.splitlines(keepends=True)
    return "".join(lines[:begin]) + section + "\n" + "".join(lines[end + 1:])


def marker_lines(text, doc):
    """The line indices of the begin and end markers; BadInput unless there is exactly one of
    each, begin first."""
    lines = text.splitlines()
    found = {}
    for marker in (BEGIN, END):
        at = [i for i, line in enumerate(lines) if line.strip() == marker]
        if len(at) != 1:
            raise BadInput("%s: needs exactly one line '%s' (found %d)" % (doc, marker, len(at)))
        found[marker] = at[0]
    if found[BEGIN] > found[END]:
        raise BadInput("%s line %d: '%s' comes before '%s'" % (doc, found[END] + 1, END, BEGIN))
    return found[BEGIN], found[END]


def write_atomic(path, text):
    """Writes a temporary file beside path and renames it: never a half-written file. The mode
    is the old file's (mkstemp's is 0600), or what the umask gives a new one."""
    directory = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", dir=directory)
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        if os.path.exists(path):
            mode = os.stat(path).st_mode & 0o777
        else:
            umask = os.umask(0)
            os.umask(umask)
            mode = 0o666 & ~umask
        os.chmod(tmp, mode)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def read_json(path):
    if not os.path.exists(path):
        return {"rows": {}}
    try:
        with open(path) as f:
            data = json.load(f)
    except json.JSONDecodeError as e:
        raise BadInput("%s line %d: not JSON: %s" % (path, e.lineno, e.msg))
    except OSError as e:
        raise BadInput("%s: %s" % (path, e.strerror))
    if not isinstance(data, dict) or not isinstance(data.get("rows"), dict):
        raise BadInput("%s: no \"rows\" object (not a speed table JSON)" % path)
    for row_id in data["rows"]:
        if row_id not in ROWS:
            raise BadInput("%s: unknown row \"%s\" (rows: %s)" % (path, row_id, ", ".join(ROWS)))
    return data


# ---------------------------------------------------------------------------------------------
# The run


class Context:
    def __init__(self, args):
        self.build = os.path.abspath(args.build)
        self.cli = os.path.join(self.build, "sssval")
        mcml = os.environ.get("SSSVAL_MCML")
        self.mcml = os.path.abspath(mcml) if mcml else None  # MCML runs in its round's directory
        self.rounds = args.rounds
        self.sizes = SIZES["quick" if args.quick else "full"]
        self.work = args.work

    def dir(self, name):
        path = os.path.join(self.work, name)
        shutil.rmtree(path, ignore_errors=True)
        os.makedirs(path)
        return path

    def write(self, name, text):
        path = os.path.join(self.work, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    @staticmethod
    def summary(out):
        with open(os.path.join(out, "summary.json")) as f:
            return json.load(f)


class Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2 (argparse prints its usage too)
        raise BadInput(message)


def parse(argv):
    p = Parser(description=__doc__.split("\n")[0])
    p.add_argument("--build", default=os.path.join(REPO, "build"),
                   help="build directory with sssval, bench/ and python/ (default: build)")
    p.add_argument("--quick", action="store_true", help="1 round, smoke-test sizes")
    p.add_argument("--rounds", type=int, help="alternating rounds per row (default 3; quick 1)")
    p.add_argument("--only", help="comma-separated row ids (default: all): " + ", ".join(ROWS))
    p.add_argument("--doc", help="Markdown file with the markers (default docs/guide/speed.md; "
                   "quick: none)")
    p.add_argument("--json", help="raw runs (default docs/guide/speed_table.json; quick: "
                   "BUILD/speed_table_quick.json)")
    p.add_argument("--work", help="scratch directory (default: a temporary one, removed)")
    p.add_argument("--table-only", action="store_true",
                   help="rewrite the table from --json without measuring")
    args = p.parse_args(argv)
    if args.rounds is None:
        args.rounds = 1 if args.quick else 3
    if args.rounds < 1:
        raise BadInput("--rounds %d: needs >= 1" % args.rounds)
    args.only = args.only.split(",") if args.only else list(ROWS)
    for row_id in args.only:
        if row_id not in ROWS:
            raise BadInput("--only %s: unknown row (rows: %s)" % (row_id, ", ".join(ROWS)))
    if args.doc is None and not args.quick:
        args.doc = os.path.join(REPO, "docs", "guide", "speed.md")
    if args.json is None:
        args.json = (os.path.join(args.build, "speed_table_quick.json") if args.quick else
                     os.path.join(REPO, "docs", "guide", "speed_table.json"))
    return args


def check_inputs(args):
    """Everything that can be wrong before an hour of measuring: BadInput with one line."""
    if args.doc is not None:
        try:
            with open(args.doc) as f:
                marker_lines(f.read(), args.doc)
        except OSError as e:
            raise BadInput("--doc %s: %s" % (args.doc, e.strerror))
    data = read_json(args.json)
    if args.table_only:
        return data
    cli = os.path.join(args.build, "sssval")
    if not os.access(cli, os.X_OK):
        raise BadInput("--build %s: no executable %s (make build first)" % (args.build, cli))
    mcml = os.environ.get("SSSVAL_MCML")
    if mcml and not (os.path.isfile(mcml) and os.access(mcml, os.X_OK)):
        raise BadInput("SSSVAL_MCML=%s: not an executable file" % mcml)
    if args.work is not None and os.path.exists(args.work) and not os.path.isdir(args.work):
        raise BadInput("--work %s: not a directory" % args.work)
    return data


def git_head():
    try:
        return subprocess.run(["git", "-C", REPO, "rev-parse", "--short=12", "HEAD"],
                              capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def write_outputs(args, data):
    text = json.dumps(data, indent=1, ensure_ascii=False) + "\n"
    os.makedirs(os.path.dirname(os.path.abspath(args.json)), exist_ok=True)
    if args.doc is not None:
        json_name = os.path.relpath(os.path.abspath(args.json),
                                    os.path.dirname(os.path.abspath(args.doc)))
        with open(args.doc) as f:
            doc_text = f.read()
        new_doc = replace_section(doc_text, section_text(data, json_name), args.doc)
        write_atomic(args.json, text)
        write_atomic(args.doc, new_doc)
    else:
        write_atomic(args.json, text)
    print(table_markdown(data["rows"]))


def main(argv):
    args = parse(argv)
    data = check_inputs(args)
    if args.table_only:
        write_outputs(args, data)
        return 0
    own_work = args.work is None
    args.work = tempfile.mkdtemp(prefix="speed_table.") if own_work else os.path.abspath(args.work)
    os.makedirs(args.work, exist_ok=True)
    ctx = Context(args)
    failed = False
    start = time.monotonic()
    data["git"] = git_head()
    data["generated_by"] = "scripts/speed_table.py"
    try:
        for row_id in args.only:
            print("speed_table: %s ..." % row_id, file=sys.stderr, flush=True)
            head = {"when": now_utc(), "nproc": os.cpu_count(), "cpu": cpu_model(),
                    "load_before": load_average(), "rounds": args.rounds, "quick": args.quick,
                    "git": data["git"], "sizes": ctx.sizes,
                    "mcml": ctx.mcml if row_id in ("rendering", "skin") else None}
            row_start = time.monotonic()
            try:
                row = measure(ctx, row_id)
            except RowFailed as e:
                row = skipped("failed: %s" % e)
                failed = True
                print("speed_table: %s: %s" % (row_id, e), file=sys.stderr)
            row = dict(head, **row, load_after=load_average(),
                       seconds=round(time.monotonic() - row_start, 1))
            data["rows"][row_id] = row
            print("speed_table: %s done in %.0f s: %s" % (
                row_id, row["seconds"], row.get("figure", row.get("skipped"))), file=sys.stderr)
    finally:
        if own_work:
            shutil.rmtree(args.work, ignore_errors=True)
    data["seconds_last_run"] = round(time.monotonic() - start, 1)
    write_outputs(args, data)
    return 1 if failed else 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except BadInput as e:
        print("speed_table: %s" % e, file=sys.stderr)
        sys.exit(2)
