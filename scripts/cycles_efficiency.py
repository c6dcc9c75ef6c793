#!/usr/bin/env python3
"""Efficiency of sssval's MC renderer against Blender's Cycles at equal noise (issue 28 goal 2;
docs/guide/rendering.md shows the table it prints).

Efficiency = 1 / (per-sample variance x time per sample), per colour channel, over the pixels
the translucent object covers entirely (sssval's mask = 1). Both variances come from two
independent estimates of the same pixel: Cycles renders the exported scene with seeds 1 and 2,
sssval's render.exr has the two half images `beauty_half0` / `beauty_half1` (even and odd
samples). With two estimates a, b of n samples each, mean((a - b)^2) / 2 is the variance of
one n-sample pixel mean; times n it is the per-sample variance. Times: Cycles' own render time
(Blender's "Sample 0" to "Finished" log lines, without its start-up and scene build); sssval's
`wall_seconds` of summary.json (the render alone). Both with 2 threads.

The machine may be shared: each repetition renders Cycles, then sssval, alternately, and the
ratio is the median of the per-repetition ratios. The load average is printed with it.

Usage: cycles_efficiency.py SSSVAL_CLI SCENE [--cycles-spp N] [--mc-spp N] [--repeats N]
       [--work DIR] [--mc-only] [--mc-arg=ARG ...]
Needs `blender` on PATH (Debian's 3.4.1) and the sssval Python module (PYTHONPATH=build/python).
"""
import argparse
import json
import os
import re
import shutil
import statistics
import subprocess
import sys

import numpy as np

import sssval


def run(args):
    proc = subprocess.run([str(a) for a in args], capture_output=True, text=True)
    if proc.returncode != 0:
        sys.stderr.write(proc.stdout[-3000:] + proc.stderr[-3000:])
        raise SystemExit("%s exited %d" % (" ".join(map(str, args)), proc.returncode))
    return proc.stdout


def clock(text):
    minutes, seconds = text.split(":")
    return 60.0 * float(minutes) + float(seconds)


def cycles_render(directory, exr, seed, spp):
    log = run(["blender", "-b", "-noaudio", "--factory-startup", "-t", "2", "-P",
               os.path.join(directory, "scene.py"), "--", exr, spp, seed])
    start = re.search(r"Time:(\d+:[\d.]+) .*Sample 0/", log)
    end = re.search(r"Time:(\d+:[\d.]+) .*Finished", log)
    if not start or not end:
        raise SystemExit("no render time in Blender's log:\n" + log[-2000:])
    return clock(end.group(1)) - clock(start.group(1))


def object_pixels(mask):
    return mask[..., 0] >= 1.0


def variance_of_mean(a, b, pixels):
    """Per channel: the mean over `pixels` of (a - b)^2 / 2, the variance of one estimate."""
    d = (a[pixels].astype(np.float64) - b[pixels].astype(np.float64))
    return 0.5 * np.mean(d * d, axis=0)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("cli")
    parser.add_argument("scene")
    parser.add_argument("--cycles-spp", type=int, default=64)
    parser.add_argument("--mc-spp", type=int, default=256)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--work", default="cycles_efficiency_work")
    parser.add_argument("--mc-arg", action="append", default=[],
                        help="an extra argument of sssval render (repeat it: --mc-arg=--flag "
                        "--mc-arg=value)")
    parser.add_argument("--mc-only", action="store_true",
                        help="sssval alone (its efficiency, no ratio)")
    args = parser.parse_args()
    os.makedirs(args.work, exist_ok=True)
    export = os.path.join(args.work, "export")
    if not args.mc_only:
        shutil.rmtree(export, ignore_errors=True)
        run([args.cli, "export", args.scene, "--to", "blender", "--out", export, "--quiet"])

    ratios, mc_effs, cy_effs = [], [], []
    for rep in range(args.repeats):
        pixels = None
        cy_eff = None
        mc_dir = os.path.join(args.work, "mc%d" % rep)
        run([args.cli, "render", args.scene, "--method", "mc", "--spp", args.mc_spp,
             "--threads", 2, "--seed", 11 + rep, "--out", mc_dir, "--quiet"] + args.mc_arg)
        with open(os.path.join(mc_dir, "summary.json")) as f:
            mc_time = json.load(f)["wall_seconds"]
        mc = sssval.load_exr(os.path.join(mc_dir, "render.exr"))["layers"]
        pixels = object_pixels(mc["mask"])
        mc_var = variance_of_mean(mc["beauty_half0"], mc["beauty_half1"], pixels)
        # Per-sample variance (n/2 samples per half) times time per sample.
        mc_eff = 1.0 / (mc_var * (args.mc_spp / 2) * (mc_time / args.mc_spp))
        mc_effs.append(mc_eff)
        if not args.mc_only:
            times, images = [], []
            for seed in (1, 2):
                exr = os.path.join(args.work, "cycles%d_%d.exr" % (rep, seed))
                times.append(cycles_render(export, exr, seed + 2 * rep, args.cycles_spp))
                images.append(sssval.load_exr(exr)["layers"])
            layer = next(iter(images[0]))
            cy_var = variance_of_mean(images[0][layer], images[1][layer], pixels)
            cy_time = 0.5 * (times[0] + times[1])
            cy_eff = 1.0 / (cy_var * args.cycles_spp * (cy_time / args.cycles_spp))
            cy_effs.append(cy_eff)
            ratios.append(mc_eff / cy_eff)
        print("rep %d: %d object pixels; sssval %.3f s for %d spp, var/sample %s; eff %s%s" % (
            rep, int(pixels.sum()), mc_time, args.mc_spp,
            np.array2string(mc_var * args.mc_spp / 2, precision=4),
            np.array2string(mc_eff, precision=4),
            "" if cy_eff is None else "; Cycles %.3f s for %d spp, var/sample %s, eff %s" % (
                cy_time, args.cycles_spp, np.array2string(cy_var * args.cycles_spp, precision=4),
                np.array2string(cy_eff, precision=4))), flush=True)
    load = os.getloadavg()
    result = {"scene": args.scene, "mc_spp": args.mc_spp, "cycles_spp": args.cycles_spp,
              "repeats": args.repeats, "load_average": load,
              "mc_efficiency_median": [statistics.median(e[c] for e in mc_effs) for c in range(3)]}
    if ratios:
        result["cycles_efficiency_median"] = [statistics.median(e[c] for e in cy_effs)
                                              for c in range(3)]
        result["ratio_median"] = [statistics.median(r[c] for r in ratios) for c in range(3)]
        result["ratios"] = [list(map(float, r)) for r in ratios]
    print(json.dumps(result))


if __name__ == "__main__":
    main()
