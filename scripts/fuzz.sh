#!/usr/bin/env bash
# `make fuzz`: runs every libFuzzer target (fuzz/fuzz_target.h) for FUZZ_SECONDS seconds,
# starting from its seed corpus fuzz/corpus/NAME/ (read only: new inputs go to a working
# corpus in the build directory). Exit status 1 when any target found a crash, a leak, a
# timeout or an out-of-memory; its input is in BUILD/artifacts/. Turn every such input into a
# regression test by copying it into fuzz/corpus/NAME/ (tests/fuzz runs them all) and fixing
# the parser.
set -uo pipefail
build=${1:-build-fuzz}
seconds=${2:-60}
root="$(cd "$(dirname "$0")/.." && pwd)"
mkdir -p "$build/artifacts"
status=0
for binary in "$build"/fuzz/fuzz_*; do
    [ -x "$binary" ] || continue
    name=${binary##*/fuzz_}
    work="$build/corpus/$name"
    mkdir -p "$work"
    echo "fuzz $name: $seconds s"
    if ! "$binary" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
        -print_final_stats=1 -artifact_prefix="$build/artifacts/$name-" \
        "$work" "$root/fuzz/corpus/$name" >"$build/fuzz_$name.log" 2>&1; then
        echo "fuzz $name: FOUND A PROBLEM (see $build/fuzz_$name.log and $build/artifacts/)"
        tail -n 30 "$build/fuzz_$name.log"
        status=1
    else
        grep -E "^stat::number_of_executed_units|^#[0-9]+.*DONE" "$build/fuzz_$name.log" | tail -n 1
    fi
done
exit $status
