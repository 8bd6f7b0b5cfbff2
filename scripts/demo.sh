#!/bin/sh
# `make demo`: the flagship run of libwrinkle on the paper's defect-rich case
# (tau = 6, Bo = 27, sqrt(Bo eps) = 0.01, R_out = 12): the TFT report of
# `wrinkle tft`, then examples/demo.py (Python binding) writes out/demo/
# with a PNG figure and .npy profiles and prints a summary.
# Usage: scripts/demo.sh [TOOL]   (run from the repository root by make)
set -eu
cd "$(dirname "$0")/.."
TOOL=${1:-bin/wrinkle}
OUT=${WRINKLE_DEMO_OUT:-out/demo}
PY=${PYTHON:-/usr/bin/python3}
scripts/deps.sh core python
mkdir -p "$OUT"

TAU=6 BO=27 EPS=3.7037037037037037e-06 ROUT=12   # eps = 1e-4/27
echo "== wrinkle tft --tau $TAU --bond $BO --eps $EPS --rout $ROUT"
"$TOOL" tft --tau $TAU --bond $BO --eps $EPS --rout $ROUT | tee "$OUT/tft.txt"
"$TOOL" tft --tau $TAU --bond $BO --eps $EPS --rout $ROUT --json \
    > "$OUT/tft.json"
echo
PYTHONPATH="$PWD/python${PYTHONPATH:+:$PYTHONPATH}" \
WRINKLE_LIBRARY="${WRINKLE_LIBRARY:-$PWD/lib/libwrinkle.so}" \
MPLBACKEND=Agg "$PY" examples/demo.py --out "$OUT" \
    --tau $TAU --bond $BO --eps $EPS --rout $ROUT
