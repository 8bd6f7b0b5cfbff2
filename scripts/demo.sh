#!/bin/sh
# `make demo`: the TFT report of the paper's defect-rich case.
set -eu
tool=${1:-bin/wrinkle}
echo "libwrinkle demo: TFT state of tau = 6, Bo = 27, sqrt(Bo eps) = 0.01, R_out = 12"
"$tool" tft --tau 6 --bond 27 --eps 3.7037037037037037e-06 --rout 12 \
    --r 1,1.5,2,2.4,3,4,8,12
