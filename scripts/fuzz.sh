#!/usr/bin/env bash
# `make fuzz`: runs every libFuzzer target (fuzz/fuzz_target.h) for FUZZ_SECONDS seconds,
# starting from its seed corpus fuzz/corpus/NAME/ (read only: new inputs go to a working
# corpus in the build directory), FUZZ_JOBS targets at a time; names after the third argument
# select targets (default: every one). Exit status 1 when any target
# found a crash, a leak, a timeout or an out-of-memory; its input is in BUILD/artifacts/. Turn
# every such input into a regression test by copying it into fuzz/corpus/NAME/ (tests/fuzz
# runs them all) and fixing the parser.
set -uo pipefail
build=${1:-build-fuzz}
seconds=${2:-60}
jobs=${3:-1}
shift $(($# < 3 ? $# : 3))
selected=" $* "
root="$(cd "$(dirname "$0")/.." && pwd)"
mkdir -p "$build/artifacts"

# One target; its report goes to stdout once it has finished, so parallel reports do not mix.
run_target() {
    local binary=$1 name=${1##*/fuzz_}
    local work="$build/corpus/$name" log="$build/fuzz_$name.log"
    mkdir -p "$work"
    if ! "$binary" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
        -print_final_stats=1 -artifact_prefix="$build/artifacts/$name-" \
        "$work" "$root/fuzz/corpus/$name" >"$log" 2>&1; then
        echo "fuzz $name ($seconds s): FOUND A PROBLEM (see $log and $build/artifacts/)"
        tail -n 30 "$log"
        return 1
    fi
    echo "fuzz $name ($seconds s): $(grep -E '^stat::number_of_executed_units' "$log")," \
        "corpus $(ls "$work" | wc -l) inputs"
}

status=0
running=0
for binary in "$build"/fuzz/fuzz_*; do
    [ -x "$binary" ] || continue
    if [ "$selected" != "  " ] && [[ "$selected" != *" ${binary##*/fuzz_} "* ]]; then continue; fi
    if [ "$running" -ge "$jobs" ]; then
        wait -n || status=1
        running=$((running - 1))
    fi
    run_target "$binary" &
    running=$((running + 1))
done
while [ "$running" -gt 0 ]; do
    wait -n || status=1
    running=$((running - 1))
done
exit $status
