#!/usr/bin/env bash
# `make docs-figures`: regenerates the guide's two comparison plots under docs/ from the demo's
# red channel (skin1:R, eta = 1.3, the same photons and seed as `make demo`, so the MC comes
# from the cache when the demo has run): docs/compare_rd_skin1_R.png and
# docs/compare_relerr_skin1_R.png, drawn smaller than the report's and checked to stay under
# 200 KB each so that they can be committed.
#
# Usage: scripts/docs_figures.sh [BUILD_DIR]   (DEMO_PHOTONS as for demo.sh)
set -euo pipefail

build_dir=${1:-build}
cli="$build_dir/sssval"
if [ ! -x "$cli" ]; then
    echo "docs_figures.sh: $cli not found; build first (make build)" >&2
    exit 2
fi
photons=${DEMO_PHOTONS:-20000000}
limit=$((200 * 1024))

mkdir -p results
tmp=$(mktemp -d results/.docs-figures.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
"$cli" compare --material skin1:R --eta 1.3 --photons "$photons" --seed 1 --models all \
    --r-range 0.1,20 --out "$tmp" --cache-dir results/cache --plot-size 1500x520 --quiet >/dev/null
mkdir -p docs
for plot in rd relerr; do
    png="$tmp/${plot}_skin1_R.png"
    size=$(stat -c %s "$png")
    if [ "$size" -ge "$limit" ]; then
        echo "docs_figures.sh: $png is $size bytes, over the 200 KB limit" >&2
        exit 1
    fi
    mv "$png" "docs/compare_${plot}_skin1_R.png"
    echo "wrote docs/compare_${plot}_skin1_R.png ($((size / 1024)) KB)"
done
