#!/bin/sh
# Run every benchmark program in build/bench and collect bench/results.json.
set -eu
cd "$(dirname "$0")/.."
for b in build/bench/bench_*; do
    [ -x "$b" ] || continue
    echo "== $b"
    "$b"
done
