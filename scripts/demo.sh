#!/usr/bin/env bash
# `make demo`: the flagship validation on a built-in default. Monte Carlo ground truth for the
# Jensen et al. 2001 skin1 medium (three colour channels, eta = 1.3, semi-infinite, normal
# incidence) against every diffusion model, through `sssval compare`.
#
# Prints the error table and writes into results/: report.md (tables), errors.csv (one row per
# channel, model row and radial bin), summary.json (every metric), and per channel
# rd_skin1_<C>.png and relerr_skin1_<C>.png. The MC results are cached in results/cache, so a
# second `make demo` reuses them and takes a few seconds.
#
# Then the render half: `sssval validate-render backlit-disc` (the MC ground truth against the
# diffusion pipeline for every model, results/render/report.md and one error strip per model and
# AOV pair); the MC render is cached in results/cache/render, so a second demo reuses it.
#
# Usage: scripts/demo.sh [BUILD_DIR]
# Environment: DEMO_PHOTONS (photons per channel, default 20000000), DEMO_THREADS (default 0 =
# all cores), DEMO_RENDER_SIZE (pixels per side, default 64), DEMO_RENDER_SPP (MC samples per
# pixel, default 256). Same photons and seed give the same numbers on any machine and thread count.
set -euo pipefail

build_dir=${1:-build}
cli="$build_dir/sssval"
if [ ! -x "$cli" ]; then
    echo "demo.sh: $cli not found; build first (make build)" >&2
    exit 2
fi
photons=${DEMO_PHOTONS:-20000000}
threads=${DEMO_THREADS:-0}

echo "sssval demo: skin1 (Jensen et al. 2001), channels R, G, B, eta = 1.3, semi-infinite;"
echo "  Monte Carlo with $photons photons per channel (seed 1) against every model."
echo "  Errors are (model - MC) / MC over 0.1-20 mean free paths; each row says which MC"
echo "  part it is compared with (total, multiply or singly scattered light)."
echo
start=$(date +%s.%N)
"$cli" compare --material skin1 --eta 1.3 --photons "$photons" --seed 1 --threads "$threads" \
    --models all --r-range 0.1,20 --out results --cache-dir results/cache
end=$(date +%s.%N)
echo
awk -v s="$start" -v e="$end" 'BEGIN { printf "sssval demo: profiles done in %.1f s; read results/report.md\n", e - s }'

size=${DEMO_RENDER_SIZE:-64}
spp=${DEMO_RENDER_SPP:-256}
echo
echo "sssval demo: render validation of backlit-disc (skin1 disc, 2 mm thick, lit from behind),"
echo "  ${size}x${size}, Monte Carlo ground truth at $spp spp (seed 1) against the diffusion"
echo "  pipeline for every model (physical configuration)."
echo
start=$(date +%s.%N)
"$cli" validate-render backlit-disc --width "$size" --height "$size" --spp "$spp" \
    --threads "$threads" --out results/render --cache-dir results/cache
end=$(date +%s.%N)
echo
sed -n '/^## Per model/,/^## Front-lit/p' results/render/report.md | sed '$d'
awk -v s="$start" -v e="$end" 'BEGIN { printf "sssval demo: render validation done in %.1f s; read results/render/report.md\n", e - s }'
echo "sssval demo: the error strip of bd: results/render/bd/strip_subsurface_vs_sss_single.png"
echo "  (MC | diffusion | signed relative error, -50 %..+50 % | |z|, 0..5)"
