#!/usr/bin/env bash
# Runs every benchmark program in BUILD_DIR/bench (Google Benchmark), median of 5 repetitions,
# printing the table and writing BUILD_DIR/bench/results/<program>.json.
# Usage: scripts/bench.sh [BUILD_DIR]   (`make bench` passes its BUILD_DIR)
set -euo pipefail

build_dir=${1:-build}
bench_dir="$build_dir/bench"
if [ ! -d "$bench_dir" ]; then
    echo "bench.sh: no $bench_dir; build with -DSSSVAL_BUILD_BENCH=ON first" >&2
    exit 2
fi
results="$bench_dir/results"
mkdir -p "$results"

found=0
for program in "$bench_dir"/bench_*; do  # study_* programs print tables, not benchmarks
    [ -f "$program" ] && [ -x "$program" ] || continue
    found=1
    name=$(basename "$program")
    echo "== $name"
    # Medians of 5 repetitions; the JSON keeps the aggregates, with the machine's context.
    "$program" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
        --benchmark_out="$results/$name.json.tmp" --benchmark_out_format=json
    mv "$results/$name.json.tmp" "$results/$name.json"
done
if [ "$found" = 0 ]; then
    echo "bench.sh: no benchmark programs in $bench_dir" >&2
    exit 2
fi
# MPI scaling 1 -> 2 processes (a script: it times whole runs under mpirun).
echo "== mpi_scaling"
bash "$(dirname "$0")/../bench/mpi_scaling.sh" "$build_dir"
echo "JSON results in $results/"
