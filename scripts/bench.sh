#!/bin/sh
# Run every benchmark of libwrinkle (docs/bench.md): the C programs in
# $WR_BENCH_BIN (default build/bench; built with -O3 by `make bench`), then the NumPy/SciPy
# reference (bench/reference/bench_numpy.py) and SciPy on the C functional
# (bench/bench_gl_scipy.py), then merge everything with a
# description of the machine into bench/results.json and print the table
# (bench/collect.py).  Intermediate outputs: build/bench/out/.
# WR_BENCH_QUICK=1: few short repetitions (a smoke test, not for quoting).
# The C programs, like the `wrinkle` tool, run with OMP_WAIT_POLICY=PASSIVE
# unless the environment sets it (cli/omp_wait.h); their 1 vs 2 thread
# figures are then rerun with OMP_WAIT_POLICY=active (spinning barriers)
# for comparison.
set -eu
cd "$(dirname "$0")/.."
PYTHON=${PYTHON:-/usr/bin/python3}
WR_BENCH_OUT=${WR_BENCH_OUT:-$(pwd)/build/bench/out}
bin=${WR_BENCH_BIN:-build/bench}
WR_BENCH_LOAD_START=$(cat /proc/loadavg)
WR_BENCH_T0=$(date +%s)
export WR_BENCH_OUT WR_BENCH_LOAD_START WR_BENCH_T0
rm -rf "$WR_BENCH_OUT"
mkdir -p "$WR_BENCH_OUT"
echo "load average before the run: $WR_BENCH_LOAD_START"
for b in "$bin"/bench_*; do
    [ -x "$b" ] || continue
    echo "== $b"
    "$b"
done
echo "== 1 vs 2 threads again with OMP_WAIT_POLICY=active"
for b in "$bin"/bench_gl_floor "$bin"/bench_relax; do
    [ -x "$b" ] || continue
    OMP_WAIT_POLICY=active WR_BENCH_THREADS_ONLY=1 "$b"
done
echo "== bench/reference/bench_numpy.py"
PYTHONPATH=$(pwd)/python WRINKLE_LIBRARY=${WRINKLE_LIBRARY:-$(pwd)/lib/libwrinkle.so} \
    "$PYTHON" bench/reference/bench_numpy.py
echo "== bench/bench_gl_scipy.py"
PYTHONPATH=$(pwd)/python WRINKLE_LIBRARY=${WRINKLE_LIBRARY:-$(pwd)/lib/libwrinkle.so} \
    "$PYTHON" bench/bench_gl_scipy.py
"$PYTHON" bench/collect.py --out bench/results.json \
    --markdown "$WR_BENCH_OUT/table.md"
