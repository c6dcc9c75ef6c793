#!/usr/bin/env bash
# The method error of the diffusion pipeline against the size of the object (issue 21): spheres
# of radius 2, 5, 10, 20 and 50 transport mean free paths (medium sigma_a 0.01, sigma_s 0.99 /mm,
# g 0, eta 1.3: 1 mfp = 1 mm, albedo' 0.99) in a constant environment, each through
# `validate-render --oracle` with the dipole; prints the subsurface pair's split (total, profile,
# method) per radius. Usage: scripts/study_curvature_oracle.sh BUILD_DIR [OUT_DIR]
# (about 5 minutes on 2 cores; the table in docs/guide/validate-render.md).
set -euo pipefail
build=${1:?usage: study_curvature_oracle.sh BUILD_DIR [OUT_DIR]}
out=${2:-results/curvature}
mkdir -p "$out"
for radius in 2 5 10 20 50; do
    distance=$((radius * 6))
    cat >"$out/sphere$radius.json" <<JSON
{"_comment": "a sphere of radius $radius mfp (written by scripts/study_curvature_oracle.sh)",
 "camera": {"type": "pinhole", "position": [0, 0, $distance], "look_at": [0, 0, 0],
            "up": [0, 1, 0], "fov_deg": 22, "width": 24, "height": 24},
 "environment": {"type": "constant", "radiance": 1},
 "objects": [{"name": "sphere", "shape": {"type": "sphere", "radius": $radius, "resolution": 256},
              "material": {"type": "translucent", "mua": 0.01, "mus": 0.99, "g": 0, "eta": 1.3}}]}
JSON
    "$build/sssval" validate-render "$out/sphere$radius.json" --models dipole --oracle \
        --oracle-photons 1000000 --spp 256 --sample-spacing 0.5 --irradiance-samples 32 \
        --pixel-samples 2 --cache-dir "$out/cache" --out "$out/r$radius" --quiet
    echo "radius $radius mfp: $(grep '| dipole | subsurface=sss+single | all' "$out/r$radius/report.md")"
done
