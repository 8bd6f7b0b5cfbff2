#!/bin/sh
# Output snapshot for refactoring: runs the README's cases with the tool in
# BIN_DIR and writes, to OUT, every JSON (timing keys removed) and the SHA-256
# of every field file, so that two builds can be compared with `diff -r`.
# Usage: scripts/snapshot.sh BIN_DIR OUT [paper]
#   paper: also the paper's case (tau 6, Bo 27, sqrt(Bo eps) 0.01), about 5 min.
set -eu
bin=$1/wrinkle
out=$2
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
PY=${PYTHON:-/usr/bin/python3}
strip() {  # drop the keys that measure time (seconds, *_seconds)
    "$PY" -c '
import json, sys
def clean(o):
    if isinstance(o, dict):
        return {k: clean(v) for k, v in o.items()
                if k != "seconds" and not k.endswith("_seconds") and k != "wall"}
    if isinstance(o, list):
        return [clean(v) for v in o]
    return o
print(json.dumps(clean(json.load(sys.stdin)), indent=1, sort_keys=True)
      .replace(sys.argv[1], "WORK"))' "$work"
}
fields() {  # the SHA-256 of a run directory's files that hold no times
    (cd "$1" && for f in *.npy sheet.vts; do [ -f "$f" ] && sha256sum "$f"; done) || true
}
CASE="--tau 6 --bond 27 --eps 3.7037037037037037e-06 --rout 12"
"$bin" tft $CASE --json | strip > "$out/tft.json"
"$bin" tft $CASE --r 1,1.5,2,2.4,3,4,8,12 > "$out/tft.txt"
"$bin" relax --tau 4 --bond 1 --eps 1e-4 --rout 8 --stretch 1e3 --json \
    --out "$work/run" | strip > "$out/relax_small.json"
fields "$work/run" > "$out/relax_small.sha"
strip < "$work/run/sheet.json" > "$out/relax_small_sheet.json" 2>/dev/null || true
"$bin" analyze "$work/run" --json | strip > "$out/analyze_small.json"
"$bin" gl --from "$work/run" --json | strip > "$out/gl_from_small.json"
"$bin" gl --tau 6 --bond 27 --eps 3.7037037037e-6 --rmin 2.2 --rmax 2.6 \
    --nr 64 --ntheta 512 --noise 0.1 --seed 1 --prefactors published --json \
    | strip > "$out/gl_readme.json"
"$bin" gl --tau 6 --bond 27 --eps 3.7037037037e-6 --rmin 2.2 --rmax 2.6 \
    --nr 32 --ntheta 256 --noise 0.1 --seed 1 --json | strip > "$out/gl_default.json"
"$bin" relax --tau 5 --bond 20 --eps 5e-5 --rout 6 --nr 40 --ntheta 128 \
    --protocol ramp:2 --max-steps 3000 --json --out "$work/prot" \
    | strip > "$out/relax_protocol.json" || true
fields "$work/prot" > "$out/relax_protocol.sha"
"$bin" sweep --taus 4,5 --bonds 1 --sqrt-bo-eps 0.03 --rout 8 --stretch 1e3 \
    --out "$work/sw" > /dev/null
sed 's/,[0-9.e+-]*$//' "$work/sw/results.csv" > "$out/sweep.csv" 2>/dev/null ||
    cp "$work/sw"/* "$out/" 2>/dev/null || true
if [ "${3:-}" = paper ]; then
    "$bin" relax $CASE --json --out "$work/paper" | strip > "$out/paper.json"
    fields "$work/paper" > "$out/paper.sha"
fi
echo "snapshot: $out"
