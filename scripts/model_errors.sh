#!/usr/bin/env bash
# `make model-errors`: regenerates data/model_errors.json, the table of measured model errors
# that `sssval profile --model auto --max-error E` chooses from (compare/model_selection.h).
#
# One `sssval sweep` over semi-infinite media: albedo 0.5 ... 0.9999 x g 0, 0.5, 0.9 x eta 1.0,
# 1.3, 1.5 (90 cases),
# sigma_t = 1/mm (the table is in mean free paths, so any sigma_t maps onto it), every model,
# metrics over 0.1-20 transport mean free paths, each case's Monte Carlo run afresh (--no-cache:
# the table measures the code as built, never a cached run of another build). Photons per case
# (default 1000000) were chosen from the sweep's own numbers (albedo 0.9, eta 1.3): at 2*10^5
# the far-band L1 of the good models is inflated by MC noise (pbd+ss 0.037, qd@total 0.034,
# against 0.026 and 0.021 at 10^6); at 10^6 two seeds agree to about 0.001 in L1 and 0.008 in
# far-band L1 (absolute), well below the differences between models. The whole run takes
# about 6 minutes of CPU (3.5 minutes wall on two cores; the g = 0.9 cases, whose photons take
# ~10x more steps, are most of it).
#
# Writes data/model_errors.json atomically (a temporary file in data/, then mv), and sweep.csv,
# the error curves and the MC runs into results/model_errors/ (evidence, not committed). The
# table's "_provenance" holds the command line, version, git revision, date, photons and seed.
#
# Usage: scripts/model_errors.sh [BUILD_DIR]   (default build; run from anywhere: BUILD_DIR,
# data/ and results/ are taken relative to the source tree, or give BUILD_DIR absolute)
# Environment: MODEL_ERRORS_PHOTONS (photons per case), MODEL_ERRORS_SEED (default 1).
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
build_dir=${1:-build}
cli="$build_dir/sssval"
if [ ! -x "$cli" ]; then
    echo "model_errors.sh: $cli not found; build first (make build)" >&2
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
mkdir -p "$out"
# --jobs 1: the cost column is timed with nothing else of ours running.
"$cli" sweep \
    --albedo 0.5,0.7,0.8,0.9,0.95,0.98,0.99,0.995,0.999,0.9999 --g 0,0.5,0.9 --eta 1.0,1.3,1.5 \
    --thickness inf --sigma-t 1 --models all --r-range 0.1,20 \
    --photons "$photons" --seed "$seed" --no-cache --jobs 1 \
    --out "$out" --error-table "$out/model_errors.json"
# Into data/ atomically: a temporary file on the same file system, then one rename.
tmp=$(mktemp --suffix=.tmp data/.model_errors.json.XXXXXX)
trap 'rm -f "$tmp"' EXIT
cp "$out/model_errors.json" "$tmp"
mv "$tmp" data/model_errors.json
trap - EXIT
echo "model_errors.sh: wrote data/model_errors.json ($photons photons per case, seed $seed)"
