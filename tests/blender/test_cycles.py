#!/usr/bin/env python3
"""Blender's Cycles against sssval's MC ground truth (issue 22 part 4; ctest blender_cycles,
label `blender`): `sssval export SCENE --to blender`, the script rendered by Debian's `blender`
(3.4.1) with two seeds, and `sssval validate-external` must accept both built-in test scenes
(sky-sphere: a translucent sphere under a sky, pinhole camera, Lambert floor; slab-angle: a slab
seen at 50 degrees, orthographic camera, a quad light; and latlong-ball, tests/blender: a glassy
ball refracting a lat-long map turned by 30 degrees) and reject an export of each with the IOR
raised by 0.05 (sky-sphere), mus by 5 % (slab-angle) or the map's rotation of the wrong sign
(latlong-ball).

Exit 77 (ctest: skipped) when `blender` is not on PATH.

Statistics (compare/image/external_validation.h; measured numbers in docs/guide/external.md, "Validate your
renderer"): a correct pair is rejected with probability at most alpha = 0.01 per scene when both
variance estimates are right. The
perturbations are sized against the sample counts: measured, IOR + 0.05 moves sky-sphere's
object mean by -1.9 % (se 0.14 %, 14 se) and mus x 1.05 moves slab-angle's by +1.8 % (se 0.27 %,
6.8 se); the object region rejects beyond k = 3.7 se, so a perturbed export is accepted with
probability about Phi(3.7 - 14) < 1e-20 resp. Phi(3.7 - 6.8) = 1e-3; the wrong rotation moves
latlong-ball's by -19 % (se 0.11 % at 2 x 128 / 512 spp; at the test's 2 x 64 / 256 spp about
0.16 %, still more than 100 se). False failures: at most 3 % for the three accept checks together.

Usage: test_cycles.py SSSVAL_CLI SOURCE_DIR WORK_DIR
"""
import json
import os
import shutil
import subprocess
import sys
import time

# Sample counts sized so that both perturbations are rejected with power > 99.9 % (docstring).
SPP_CYCLES = int(os.environ.get("SSSVAL_BLENDER_SPP", "320"))
SPP_MC = int(os.environ.get("SSSVAL_BLENDER_MC_SPP", "2048"))
SEEDS = (1, 2)


def run(args, expect=None, **kw):
    start = time.monotonic()
    proc = subprocess.run([str(a) for a in args], capture_output=True, text=True, **kw)
    seconds = time.monotonic() - start
    if expect is not None and proc.returncode not in expect:
        sys.stderr.write(proc.stdout[-4000:] + proc.stderr[-4000:])
        raise SystemExit("FAIL: %s exited %d (expected %s)" % (" ".join(map(str, args)),
                                                               proc.returncode, expect))
    return proc, seconds


def export(cli, scene, out):
    run([cli, "export", scene, "--to", "blender", "--out", out, "--quiet"], expect=(0,))


def cycles(directory, exr, seed, spp):
    proc, seconds = run(["blender", "-b", "-noaudio", "--factory-startup", "-t", "2", "-P",
                         os.path.join(directory, "scene.py"), "--", exr, spp, seed],
                        expect=(0,))
    if not os.path.isfile(exr):
        raise SystemExit("FAIL: blender wrote no %s:\n%s" % (exr, proc.stdout[-2000:]))
    return seconds


def validate(cli, scene, renders, out, cache, spp):
    """validate-external against the unperturbed scene; the MC reference is rendered once per
    scene and taken from the render cache the second time."""
    proc, seconds = run([cli, "validate-external", scene, "--render", *renders, "--spp", spp,
                         "--threads", "2", "--cache-dir", cache, "--out", out, "--quiet"],
                        expect=(0, 1))
    with open(os.path.join(out, "report.json")) as f:
        report = json.load(f)
    bias = {}
    with open(os.path.join(out, "metrics.csv")) as f:
        for line in f:
            words = line.strip().split(",")
            if len(words) >= 5 and words[2] == "mask" and words[3] == "bias_percent":
                bias[words[1]] = float(words[4])
    return proc.returncode, report, bias, seconds


def summary(report, bias):
    mask = report["region_bias"]["regions"][0]
    return ("object bias %+.3f %% +- %.3f %% (R %+.2f %%, G %+.2f %%, B %+.2f %%), detectable "
            "%.2f %%, per-value accepted %.2f %%, |t| > 3 %.2f %%, MC %s" % (
                100 * mask["bias"], 100 * mask["std_error"], bias.get("r", 0), bias.get("g", 0),
                bias.get("b", 0), 100 * mask["detectable_bias_90"],
                100 * report["per_value"]["accepted_fraction"],
                100 * report["per_value"]["fraction_above_3"],
                "cached" if report["mc"]["cache_hit"] else "%.1f s" % report["mc"]["wall_seconds"]))


def scene_file(source_dir, name):
    built_in = os.path.join(source_dir, "data", "scenes", name + ".json")
    return built_in if os.path.isfile(built_in) else os.path.join(source_dir, "tests", "blender",
                                                                  name + ".json")


def perturbed_scene(source_dir, name, work, change, key):
    with open(scene_file(source_dir, name)) as f:
        scene = json.load(f)
    change(scene)
    path = os.path.join(work, name + "-" + key + ".json")
    with open(path, "w") as f:
        json.dump(scene, f)
    return path


def raise_ior(scene):
    scene["objects"][0]["material"]["eta"] += 0.05


def raise_mus(scene):
    material = scene["objects"][0]["material"]
    material["mus"] = [1.05 * m for m in material["mus"]]


def flip_rotation(scene):
    scene["environment"]["rotation_deg"] = -scene["environment"]["rotation_deg"]


def main():
    if shutil.which("blender") is None:
        print("blender_cycles: skipped: `blender` is not on PATH (apt-get install -y blender)")
        return 77
    cli, source_dir, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    failures = []
    # The lat-long check scene and its map, written by Blender (plain R, G, B channels).
    shutil.copy(os.path.join(source_dir, "tests", "blender", "latlong-ball.json"), work)
    run(["blender", "-b", "-noaudio", "--factory-startup", "-P",
         os.path.join(source_dir, "tests", "blender", "latlong_map.py"), "--",
         os.path.join(work, "latlong_map.exr")], expect=(0,))
    # (name, the scene validated against, the perturbation, Cycles spp, MC spp)
    cases = (("sky-sphere", "sky-sphere", raise_ior, "IOR + 0.05", SPP_CYCLES, SPP_MC),
             ("slab-angle", "slab-angle", raise_mus, "mus x 1.05", SPP_CYCLES, SPP_MC),
             ("latlong-ball", os.path.join(work, "latlong-ball.json"), flip_rotation,
              "rotation -30 for +30 degrees", SPP_CYCLES // 5, SPP_MC // 8))
    for name, reference, change, what, spp_cycles, spp_mc in cases:
        for variant, scene in (("exact", reference),
                               ("perturbed", perturbed_scene(source_dir, name, work, change,
                                                             "perturbed"))):
            directory = os.path.join(work, name + "-" + variant)
            export(cli, scene, directory)
            renders, seconds = [], 0.0
            for seed in SEEDS:
                exr = os.path.join(directory, "cycles_%d.exr" % seed)
                seconds += cycles(directory, exr, seed, spp_cycles)
                renders.append(exr)
            code, report, bias, _ = validate(cli, reference, renders, directory + "/validation",
                                             os.path.join(work, "cache"), spp_mc)
            print("%s, %s: exit %d; %s; Cycles %d x %d spp in %.1f s (MC %d spp)" % (
                name, what if variant == "perturbed" else "as exported", code,
                summary(report, bias), len(SEEDS), spp_cycles, seconds, spp_mc), flush=True)
            if variant == "exact" and code != 0:
                failures.append("%s: Cycles' render of the exported scene was rejected" % name)
            if variant == "perturbed" and (code != 1 or
                                           not report["region_bias"]["regions"][0]["rejected"]):
                failures.append("%s: the export with %s was not rejected over the object" %
                                (name, what))
    for f in failures:
        print("FAIL: " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
