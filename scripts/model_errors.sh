#!/usr/bin/env bash
# `make model-errors`: regenerates data/model_errors.json, the table of measured model errors
# that `sssval profile --model auto --max-error E` and a swiss layer's "model": "auto" choose
# from (compare/model_selection.h).
#
# Three `sssval sweep` runs, merged into one table (jq):
#  1. semi-infinite media: albedo 0.5 ... 0.9999 x g 0, 0.5, 0.9 x eta 1.0, 1.3, 1.5 (90 cases),
#     every registered model (dirpole, burley-dt and burley-dmfp included);
#  2. slabs (issue 26): the same albedos and etas x g 0, 0.5 x thickness d sigma_t = 0.5, 1, 2, 5,
#     10, 20 mfp (360 cases; for g = 0 that is d sigma_t' = 0.5-20, for g = 0.5 half of it), the
#     slab models qd and multipole only: a slab takes only rows whose every model handles one
#     (compare/model_selection.h), so measuring the semi-infinite models there would be time
#     spent on rows that can never be chosen. The grid is in d sigma_t, the coordinate the
#     selection brackets; a slab thicker than 20 mfp is bracketed by the 20-mfp case and the
#     half-space. Left out, and so not validated on a slab: g = 0.9 (its photons take ~10x more
#     steps) and ext (its exact slab quadrature is 12 s per case, three times all the other
#     models together);
#  3. oblique incidence (issue 26): semi-infinite, albedo 0.5, 0.8, 0.9, 0.95, 0.99, 0.999 x
#     g 0 x eta 1.0, 1.3, 1.5 x incidence 30, 60, 75 degrees (54 cases), every model: each
#     case's MC keeps a 60 x 60 Rd(x, y) map over +-6 mfp with its multiply scattered part, and
#     each row is compared over the map against the MC's like light (a row against the MC's
#     multiple light with the multiply scattered map, docs/rendering.md#like-for-like-pairs);
#     the M+ss rows have no oblique counterpart (no oblique single-scattering model) and are
#     not in these cases. A coarser albedo grid than part 1's: the selection brackets an
#     oblique medium on the grid of the cases at that angle (compare/model_selection.h).
# sigma_t = 1/mm (the table is in mean free paths, so any sigma_t maps onto it), metrics over
# 0.1-20 transport mean free paths, each case's Monte Carlo run afresh (--no-cache: the table
# measures the code as built, never a cached run of another build). Photons per case (default
# 1000000) were chosen from the sweep's own numbers (albedo 0.9, eta 1.3): at 2*10^5 the far-band
# L1 of the good models is inflated by MC noise (pbd+ss 0.037, qd@total 0.034, against 0.026 and
# 0.021 at 10^6); at 10^6 two seeds agree to about 0.001 in L1 and 0.008 in far-band L1
# (absolute), well below the differences between models. Part 1 takes about 6 minutes of CPU
# (3.5 minutes wall on two cores; the g = 0.9 cases, whose photons take ~10x more steps, are most
# of it); part 2 took 671 s of CPU (44 minutes of wall time on the shared two-core machine,
# 2026-12-24; the comparisons, not the MC, are most of it). The CPU time of the last
# regeneration is in data/README.md.
#
# Deterministic: the MC is bitwise reproducible for its seed and the comparisons are
# deterministic, so a regeneration with the same code and seed changes only the timings
# (ns_per_eval, precompute_us) and the date (tests/cli/test_cli_sweep.cpp checks it).
#
# Writes data/model_errors.json atomically (a temporary file in data/, then mv), and sweep.csv,
# the error curves and the MC runs into results/model_errors/ (evidence, not committed). The
# table's "_provenance" holds the command line, version, git revision, date, photons and seed.
#
# Usage: scripts/model_errors.sh [BUILD_DIR]   (default build; run from anywhere: BUILD_DIR,
# data/ and results/ are taken relative to the source tree, or give BUILD_DIR absolute)
# Environment: MODEL_ERRORS_PHOTONS (photons per case), MODEL_ERRORS_SEED (default 1),
# MODEL_ERRORS_SEMI_TABLE=FILE, MODEL_ERRORS_SLAB_TABLE=FILE, MODEL_ERRORS_OBLIQUE_TABLE=FILE:
# take part 1 (the semi-infinite normal-incidence cases), part 2 (the slab cases) or part 3
# (the oblique cases) from FILE, an earlier table, instead of running it, to regenerate the
# other parts alone; the merged provenance says so (reused_from).
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
build_dir=${1:-build}
cli="$build_dir/sssval"
if [ ! -x "$cli" ]; then
    echo "model_errors.sh: $cli not found; build first (make build)" >&2
    exit 2
fi
if ! command -v jq >/dev/null; then
    echo "model_errors.sh: jq not found (it merges the two sweeps); sudo apt-get install -y jq" >&2
    exit 2
fi
photons=${MODEL_ERRORS_PHOTONS:-1000000}
seed=${MODEL_ERRORS_SEED:-1}

# The provenance records the commit, not uncommitted edits: say so when the physics is dirty.
if git rev-parse --git-dir >/dev/null 2>&1 &&
    [ -n "$(git status --porcelain -- core diffusion mc compare 2>/dev/null)" ]; then
    echo "model_errors.sh: warning: uncommitted changes under core/ diffusion/ mc/ compare/;" \
        "the table's git revision will not describe the code that made it" >&2
fi

out=results/model_errors
mkdir -p "$out/semi" "$out/slab" "$out/oblique"
common=(--sigma-t 1 --r-range 0.1,20 --photons "$photons" --seed "$seed" --no-cache --jobs 1)
# --jobs 1: the cost column is timed with nothing else of ours running.

# reuse PART FILE SELECT: an earlier table's cases of one part, its provenance marked.
reuse() {
    jq "{_provenance: (._provenance + {reused_from: \$f}), range_mfp, cases: [.cases[] | $3]}" \
        --arg f "$2" "$2" >"$out/$1/model_errors.json"
}
semi='select(.thickness_mfp == "inf" and (.incidence_deg // 0) == 0)'
slab='select(.thickness_mfp != "inf" and (.incidence_deg // 0) == 0)'
oblique='select((.incidence_deg // 0) != 0)'
if [ -n "${MODEL_ERRORS_SEMI_TABLE:-}" ]; then
    reuse semi "$MODEL_ERRORS_SEMI_TABLE" "$semi"
else
    "$cli" sweep \
        --albedo 0.5,0.7,0.8,0.9,0.95,0.98,0.99,0.995,0.999,0.9999 --g 0,0.5,0.9 --eta 1.0,1.3,1.5 \
        --thickness inf --models all "${common[@]}" \
        --out "$out/semi" --error-table "$out/semi/model_errors.json"
fi
if [ -n "${MODEL_ERRORS_SLAB_TABLE:-}" ]; then
    reuse slab "$MODEL_ERRORS_SLAB_TABLE" "$slab"
else
    "$cli" sweep \
        --albedo 0.5,0.7,0.8,0.9,0.95,0.98,0.99,0.995,0.999,0.9999 --g 0,0.5 --eta 1.0,1.3,1.5 \
        --thickness 0.5,1,2,5,10,20 \
        --models qd,multipole \
        "${common[@]}" --out "$out/slab" --error-table "$out/slab/model_errors.json"
fi
if [ -n "${MODEL_ERRORS_OBLIQUE_TABLE:-}" ]; then
    reuse oblique "$MODEL_ERRORS_OBLIQUE_TABLE" "$oblique"
else
    "$cli" sweep \
        --albedo 0.5,0.8,0.9,0.95,0.99,0.999 --g 0 --eta 1.0,1.3,1.5 --thickness inf \
        --incidence-angle 30,60,75 --xy-bins 60 --xy-half-width-mfp 6 --models all \
        "${common[@]}" --out "$out/oblique" --error-table "$out/oblique/model_errors.json"
fi
# One table: every part's provenance, the cases one after the other (the ranges must agree),
# written one case per line (compact JSON inside it): indented, the 504 cases' shortest
# round-trip numbers made a file of 4.6 MB; this way it is 3.1 MB and still diffs by case.
jq -s -r 'if (map(.range_mfp) | unique | length) != 1 then error("the parts have different ranges")
       else {_provenance: {generated_by: "scripts/model_errors.sh",
                           parts: map(._provenance)},
             range_mfp: .[0].range_mfp, cases: (map(.cases) | add)} end
       | "{\"_provenance\": \(._provenance | tojson),\n\"range_mfp\": \(.range_mfp | tojson),\n"
         + "\"cases\": [\n" + (.cases | map(tojson) | join(",\n")) + "\n]}"' \
    "$out/semi/model_errors.json" "$out/slab/model_errors.json" \
    "$out/oblique/model_errors.json" >"$out/model_errors.json"
# Into data/ atomically: a temporary file on the same file system, then one rename.
tmp=$(mktemp --suffix=.tmp data/.model_errors.json.XXXXXX)
trap 'rm -f "$tmp"' EXIT
cp "$out/model_errors.json" "$tmp"
mv "$tmp" data/model_errors.json
trap - EXIT
echo "model_errors.sh: wrote data/model_errors.json ($photons photons per case, seed $seed)"
