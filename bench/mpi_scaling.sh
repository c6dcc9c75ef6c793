#!/usr/bin/env bash
# MPI scaling of `sssval mc` (dist/, mc/run/distributed_run.h): the wall time of one fixed run
# (same seed, same photons, one thread per process) on 1 process and under `mpirun -np 2`, and
# the speedup. The outputs of the two runs must be bitwise equal (checked here too). Prints the
# machine's load average before and after: on a shared machine the speedup is only as good as
# the two cores are free. Each is timed RUNS times (alternating) and the medians are compared.
# With each run's accounting (SSSVAL_MC_TIMING, docs/guide/mc.md#where-the-time-of-a-run-goes):
# per process, wall and CPU seconds of start-up, transport, the synchronisation between batches
# (and the idle part of it) and the rest, which a shared machine's load leaves readable where the
# wall times are not. Writes JSON_OUT (default BUILD_DIR/bench/results/mpi_scaling.json) with
# every run's wall time (scripts/speed_table.py reads it).
# Usage: bench/mpi_scaling.sh [BUILD_DIR] [PHOTONS] [RUNS] [JSON_OUT]   (scripts/bench.sh runs it)
#
# What is compared: the 1-process run is `sssval` started directly, as a user runs one process
# (no mpirun, MPI not initialized); the 2-process run is `mpirun -np 2 sssval`, timed from
# mpirun's start to its exit, so mpirun's launch and teardown and MPI_Init/MPI_Finalize are in
# it. Each round also times one process with `--threads 2` (the same two cores without MPI),
# and the fixed cost of a 2-process run is timed alone: `mpirun -np 2 true` (the launcher) and
# `mpirun -np 2 sssval mc` of one chunk (launcher, MPI start-up and finish, no transport).
# 8 * 10^6 photons (about 16 s on one core): that fixed cost (0.3-0.5 s here) must be small
# against the run for the speedup to show the run's scaling.
set -euo pipefail

build_dir=${1:-build}
photons=${2:-8000000}
runs=${3:-3}
json_out=${4:-$build_dir/bench/results/mpi_scaling.json}
sssval="$build_dir/sssval"
mpirun=$(command -v mpirun || true)
if [ -z "$mpirun" ]; then
    echo "mpi_scaling: no mpirun; skipped"
    exit 0
fi
# OpenMPI refuses to run as root unless told (CI and containers run as root).
if [ "$(id -u)" = 0 ]; then
    export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
mkdir -p "$(dirname "$json_out")"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# The semi-infinite skin-like case of bench_mc: albedo 0.99, so photons are long.
run=(mc --mua 0.01 --mus 0.99 --g 0.8 --eta 1.4 --photons "$photons" --seed 3 --quiet)

seconds() {  # wall seconds of a command; its stderr (the accounting lines) to $work/err
    local start end
    start=$(date +%s.%N)
    SSSVAL_MC_TIMING=1 "$@" >/dev/null 2>"$work/err"
    end=$(date +%s.%N)
    # printf: bc writes ".09" without its leading zero, which is not a JSON number.
    printf '%.6f\n' "$(echo "$end - $start" | bc -l)"
}
accounting=()  # "run N, P process(es): <the timing line>", every run's
keep_accounting() {  # run label
    local line
    while IFS= read -r line; do
        accounting+=("$1: ${line#sssval mc timing: }")
    done < <(grep '^sssval mc timing:' "$work/err" | sort)
}

median() {  # of the arguments
    printf '%s\n' "$@" | sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'
}

load_before=$(cut -d' ' -f1-3 /proc/loadavg)
# mpirun's own start-up is part of what a user waits for, so it is in the 2-process time; it
# is also measured alone (`mpirun -np 2 true`) to show how much of the time it is.
t_start=$(seconds "$mpirun" -q --oversubscribe -np 2 true)
t_fixed=$(seconds "$mpirun" -q --oversubscribe -np 2 "$sssval" mc --mua 0.01 --mus 0.99 --g 0.8 \
    --eta 1.4 --photons 4096 --seed 3 --threads 1 --quiet --out "$work/fixed")
ones=() twos=() threads=()
same=true
for i in $(seq "$runs"); do
    rm -rf "$work/one" "$work/two"
    ones+=("$(seconds "$sssval" "${run[@]}" --threads 1 --out "$work/one")")
    keep_accounting "run $i, 1 process"
    twos+=("$(seconds "$mpirun" -q --oversubscribe -np 2 "$sssval" "${run[@]}" --threads 1 \
                  --out "$work/two")")
    keep_accounting "run $i, 2 processes"
    rm -rf "$work/threads"
    threads+=("$(seconds "$sssval" "${run[@]}" --threads 2 --out "$work/threads")")
    for f in rd.csv; do
        cmp -s "$work/one/$f" "$work/two/$f" || same=false
        cmp -s "$work/one/$f" "$work/threads/$f" || same=false
    done
done
load_after=$(cut -d' ' -f1-3 /proc/loadavg)
t1=$(median "${ones[@]}")
t2=$(median "${twos[@]}")
tt=$(median "${threads[@]}")
speedup=$(printf '%.4f' "$(echo "$t1 / $t2" | bc -l)")
speedup_threads=$(printf '%.4f' "$(echo "$t1 / $tt" | bc -l)")
printf 'mpi_scaling: %s photons, 1 thread per process, median of %s runs\n' "$photons" "$runs"
printf '  1 process   %8.2f s (runs: %s)\n' "$t1" "${ones[*]}"
printf '  2 processes %8.2f s (runs: %s)\n' "$t2" "${twos[*]}"
printf '    fixed cost: mpirun -np 2 true %.2f s, mpirun -np 2 sssval mc of one chunk %.2f s\n' \
    "$t_start" "$t_fixed"
printf '  1 process, --threads 2 %8.2f s (runs: %s): %.2f x\n' "$tt" "${threads[*]}" \
    "$speedup_threads"
printf '  speedup     %8.2f x (goal >= 1.9); outputs bitwise equal: %s\n' "$speedup" "$same"
printf '  load average before %s, after %s (2 cores)\n' "$load_before" "$load_after"
printf '  accounting per process (wall/cpu seconds; idle: the wait for the slowest process):\n'
printf '    %s\n' "${accounting[@]}"
json_lines=$(printf '"%s",' "${accounting[@]}")
ones_json=$(printf '%s,' "${ones[@]}")
twos_json=$(printf '%s,' "${twos[@]}")
threads_json=$(printf '%s,' "${threads[@]}")
cat >"$json_out.tmp" <<JSON
{"photons": $photons, "runs": $runs, "seconds_1_process": $t1, "seconds_2_processes": $t2,
 "runs_1_process": [${ones_json%,}], "runs_2_processes": [${twos_json%,}],
 "runs_1_process_2_threads": [${threads_json%,}], "seconds_1_process_2_threads": $tt,
 "speedup_threads": $speedup_threads,
 "mpirun_startup_seconds": $t_start, "fixed_2_process_seconds": $t_fixed,
 "speedup": $speedup, "bitwise_equal": $same,
 "load_before": "$load_before", "load_after": "$load_after",
 "accounting": [${json_lines%,}]}
JSON
mv "$json_out.tmp" "$json_out"
[ "$same" = true ]
