#!/usr/bin/env bash
# Regenerates diffusion/reference_total_table.inc: the Monte Carlo total reflectance table that
# gives Christensen-Burley's surface albedo A (diffusion/reference_total.h, issue 13). Runs
# bench/study_reference_total (135 seeded half-space runs; about 10 minutes of CPU at the
# default 10^6 photons per entry) and replaces the file atomically. Rebuild afterwards, then
# regenerate data/model_errors.json and recalibrate the gates (make model-errors; docs/guide/models.md).
#
# Usage: scripts/reference_total_table.sh [BUILD_DIR] [PHOTONS]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
build_dir=${1:-build}
photons=${2:-1000000}
tool="$build_dir/bench/study_reference_total"
if [ ! -x "$tool" ]; then
    echo "reference_total_table.sh: $tool not found; build it first" \
        "(cmake --build $build_dir --target study_reference_total)" >&2
    exit 2
fi
tmp=$(mktemp --suffix=.tmp diffusion/.reference_total_table.inc.XXXXXX)
trap 'rm -f "$tmp"' EXIT
"$tool" "$photons" >"$tmp"
mv "$tmp" diffusion/reference_total_table.inc
trap - EXIT
echo "reference_total_table.sh: wrote diffusion/reference_total_table.inc ($photons photons per entry)"
