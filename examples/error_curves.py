#!/usr/bin/env python3
"""The error-curve figure of docs/guide/models.md (docs/compare_relerr_skin1_R.png) drawn from Python.

Relative error (model - MC) / MC of every model against r, for the red channel of the Jensen
2001 skin1 preset with eta = 1.3, in the three pairings of `sssval compare` (model alone vs the
MC total; model + single scattering vs the MC total, ss vs the MC single; model vs the MC
multiply scattered light), with the MC's +-2 sigma band shaded. The MC run is the one behind
the guide's figure (`make docs-figures`): seed 1, 100 logarithmic bins from 0.01 to 25 mean
free paths, errors over 0.1-20 mfp; only the photon count is an option (the guide's figure
uses 2e7, about a minute on 2 cores). --mc DIR uses an existing `sssval mc` result instead.

Usage (from the repository root, after `make python`):
    PYTHONPATH=build/python python3 examples/error_curves.py --photons 1e6 --out results/py
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")  # headless: a file, never a window
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import sssval  # noqa: E402

MATERIAL, CHANNEL, ETA = "Skin1", 0, 1.3
# compare/plots.cpp's colours, so the figure reads like the CLI's.
COLOURS = {"dipole": "#1f77b4", "bd": "#ff7f0e", "qd": "#2ca02c", "multipole": "#d62728",
           "pbd": "#9467bd", "burley": "#8c564b", "ss": "#e377c2", "ext": "#17becf"}
PANELS = ["model alone vs MC total", "model + ss vs MC total (ss vs MC single)",
          "model vs MC multiply scattered"]


def panel_of(row):
    """compare/plots.cpp's Panel(): which of the three pairings a report row belongs to."""
    if row["mc_tally"] == "multiple":
        return 2
    return 1 if len(row["models"]) > 1 or row["mc_tally"] == "single" else 0


def run_mc(photons, threads):
    material = next(m for m in sssval.materials() if m["name"] == MATERIAL)
    # 1 mfp = 1 / (sigma_a + sigma_s'), g = 0: as `sssval compare` scales its bins.
    mfp = 1.0 / (material["sigma_a"][CHANNEL] + material["sigma_s_prime"][CHANNEL])
    return sssval.mc(material=MATERIAL.lower() + ":R", eta=ETA, photons=photons, seed=1,
                     threads=threads, bins=100, log_bins=True, r_min=0.01 * mfp,
                     r_max=25.0 * mfp)


def draw(rows, result, out_png):
    r_rows = [row for row in rows if row["quantity"] == "R" and row["error"] is None]
    mfp = r_rows[0]["mfp"]
    lo, hi = r_rows[0]["range"]  # the declared range, mm
    profile = result.rd_profile
    mid = 0.5 * (profile["r_lo"] + profile["r_hi"])
    in_range = (mid >= lo) & (mid < hi)
    fig, axes = plt.subplots(1, 3, figsize=(15, 5.6))
    for panel, ax in enumerate(axes):
        mean, stderr = ((profile["rd_multiple"], profile["rd_multiple_stderr"]) if panel == 2
                        else (profile["rd"], profile["rd_stderr"]))
        with np.errstate(divide="ignore", invalid="ignore"):
            band = np.where(mean > 0, 200.0 * stderr / mean, np.nan)
        ax.fill_between(mid[in_range], -band[in_range], band[in_range], color="#bbbbbb",
                        alpha=0.6, lw=0,
                        label="MC multiple ±2σ" if panel == 2 else "MC total ±2σ")
        ax.axhline(0.0, color="black", lw=1)
        for row in r_rows:
            if panel_of(row) != panel:
                continue
            bins = row["bins_detail"]
            row_mid = 0.5 * (bins["r_lo"] + bins["r_hi"])
            keep = (row_mid >= lo) & (row_mid < hi)
            model = row["models"][0]
            # As the CLI's plot: the semi-infinite multipole (= the dipole) dashed, ss dotted.
            style = {"multipole": "--", "ss": ":"}.get(model, "-")
            ax.plot(row_mid[keep], 100.0 * bins["rel_error"][keep], marker="o", ms=2, lw=1.5,
                    color=COLOURS.get(model, "#555555"), ls=style, label=row["row"])
        for edge in (1.0, 5.0):  # the near / mid / far band edges (compare/metrics.h)
            ax.axvline(edge * mfp, color="#888888", ls=":", lw=1)
        ax.set_xscale("log")
        low, high = ax.get_ylim()  # autoscaled, clamped to +-60 % as the CLI's plot
        ax.set_ylim(max(low, -60), min(high, 60))
        ax.set_title(PANELS[panel], fontsize=10)
        ax.set_xlabel("r (mm)")
        ax.grid(True, alpha=0.4)
        ax.set_ylabel("(model - MC) / MC (%)")
        ax.legend(fontsize=7, ncol=3, loc="upper center", bbox_to_anchor=(0.5, -0.14))
    fig.suptitle(f"skin1:R, eta = {ETA}, semi-infinite (1 mfp = {mfp:.4g} mm); "
                 f"MC {result.photons} photons", fontsize=10)
    fig.tight_layout()
    fig.savefig(out_png, dpi=100)
    plt.close(fig)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--photons", type=float, default=1e6, help="MC photons (default 1e6)")
    parser.add_argument("--threads", type=int, default=0, help="worker threads (0 = all)")
    parser.add_argument("--mc", help="an existing `sssval mc` result directory instead of a run")
    parser.add_argument("--out", default="results/error_curves", help="output directory")
    args = parser.parse_args(argv)
    result = sssval.load_mc(args.mc) if args.mc else run_mc(int(args.photons), args.threads)
    rows = sssval.compare(result, models="all", r_range=(0.1, 20.0), name="skin1:R")
    os.makedirs(args.out, exist_ok=True)
    out_png = os.path.join(args.out, "relerr_skin1_R.png")
    draw(rows, result, out_png)
    print(f"wrote {out_png}")
    for row in rows:
        if row["quantity"] == "R" and row["error"] is None:
            l1 = "-" if row["l1"] is None else f"{100 * row['l1']:.2f} %"
            print(f"  {row['row']:<15} {row['mc_tally']:<9} L1 = {l1}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
