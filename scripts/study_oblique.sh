#!/usr/bin/env bash
# The oblique-incidence study of docs/guide/models.md (issue 26, section 1): `sssval compare
# --incidence-angle` at theta = 0, 30, 60 and 75 degrees for skin1 (eta 1.3, all three
# channels), every row against the MC's Rd(x, y) map of its light (M: the multiply scattered
# map; M@total, burley, dirpole: the whole map). Usage:
#   scripts/study_oblique.sh BUILD_DIR [OUT_DIR] [PHOTONS]
# (PHOTONS default 1000000: about 12 MC runs of 10-20 s each on 2 cores; cached afterwards).
set -euo pipefail
build=${1:?usage: study_oblique.sh BUILD_DIR [OUT_DIR] [PHOTONS]}
out=${2:-results/oblique}
photons=${3:-1000000}
mkdir -p "$out"
for theta in 0 30 60 75; do
    "$build/sssval" compare --material skin1 --eta 1.3 --photons "$photons" \
        --incidence-angle "$theta" --no-plots --quiet --cache-dir "$out/cache" \
        --out "$out/theta$theta" | sed -n '/ at theta_i = /,$p'
done
