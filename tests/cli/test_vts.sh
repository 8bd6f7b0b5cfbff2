#!/bin/sh
# Tests of `wrinkle relax` outputs and behaviour: the .vts loads in a real VTK
# reader and the .npy files in numpy (tests/cli/test_vts.py), the JSON has the
# documented keys, bad usage exits 2, --resume continues bit-identically,
# SIGINT writes a final checkpoint, and a corrupted checkpoint is rejected.
set -eu
tool=${1:-bin/wrinkle}
py=${PYTHON:-/usr/bin/python3}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
run() { OMP_NUM_THREADS=1 "$tool" relax --tau 3 --bond 5 --eps 1e-3 --rout 3 \
    --nr 24 --ntheta 32 --noise 1e-3 "$@"; }

run --max-steps 300 --out "$dir/a" --json > "$dir/a.json" || test $? = 1
"$py" - "$dir/a.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
keys = ["status", "stop", "steps", "seconds", "energy", "force_inf",
        "energy_change",
        "nr", "ntheta", "bending", "precond", "precond_every", "precond_refreshes",
        "precond_seconds", "levels", "L_measured",
        "L_fit", "L_tft", "L_residual", "class", "m_of_r", "zeta_max",
        "warnings", "protocol", "stages"]
assert list(d) == keys, list(d)
# a plain run is the one-stage seed protocol
assert d["protocol"] == "seed" and len(d["stages"]) == 1, d["stages"]
st = d["stages"][0]
assert st["name"] == "seed 1" and st["steps"] == 300 and not st["converged"]
assert st["energy"] == d["energy"]["total"] and st["stop"] == "steps", st
assert d["levels"] == 1, d["levels"]  # 24 x 32: no coarse start
assert set(d["energy"]) == {"stretch", "bend", "substrate", "boundary", "total"}
# 300 steps are below the energy window of the default --converge both
assert d["steps"] == 300 and d["status"] == "max_steps", d
assert d["stop"] == "steps", d
PY

# The stopping rule through the tool: the default (both) runs on past the
# force stop of --converge either and names both criteria; either names the
# force; status is "converged" in both cases.
run --out "$dir/both" --json > "$dir/both.json"
run --out "$dir/either" --converge either --json > "$dir/either.json"
"$py" - "$dir/both.json" "$dir/either.json" <<'PY'
import json, sys
b, e = (json.load(open(f)) for f in sys.argv[1:3])
assert b["status"] == "converged" and b["stop"] == "force_and_energy", b
assert b["steps"] >= 1000 and b["force_inf"] <= 1e-4, b
assert b["energy_change"] <= 1e-6, b
assert e["status"] == "converged" and e["stop"] == "force", e
assert e["steps"] < 1000 < b["steps"], (e["steps"], b["steps"])
assert e["energy_change"] is None or e["energy_change"] > 1e-6, e
PY
st=0; run --out "$dir/bad" --converge neither > /dev/null 2>&1 || st=$?
test "$st" = 2
run --out "$dir/short" --max-steps 10 > /dev/null 2> "$dir/short.err" || test $? = 1
grep -q "cannot converge" "$dir/short.err"
if "$py" -c "import vtk" 2>/dev/null; then
    "$py" tests/cli/test_vts.py "$dir/a" 24 32
else
    echo "test_vts: python3-vtk9 missing (make deps-vtk); VTK reader check skipped" >&2
fi

# --bending: the default is kirchhoff; laplacian is today's other form (a
# different bending energy of the same run); an unknown form exits 2.
run --max-steps 20 --bending laplacian --out "$dir/lap" --json > "$dir/lap.json" || test $? = 1
run --max-steps 20 --out "$dir/kir" --json > "$dir/kir.json" || test $? = 1
"$py" - "$dir/lap.json" "$dir/kir.json" <<'PY'
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
assert a["bending"] == "laplacian" and b["bending"] == "kirchhoff", (a, b)
assert a["energy"]["bend"] != b["energy"]["bend"]
PY
st=0; "$tool" relax --tau 3 --bond 5 --eps 1e-3 --bending plate > "$dir/bad.txt" 2>&1 || st=$?
test "$st" = 2 && grep -q "kirchhoff" "$dir/bad.txt"

# Bad usage exits 2.
st=0; "$tool" relax --tau 3 --bond 5 > /dev/null 2>&1 || st=$?
test "$st" = 2
st=0; "$tool" relax --resume x --tau 3 > /dev/null 2>&1 || st=$?
test "$st" = 2

# Resume: 150 steps, then on to 300, equals the straight 300-step run.
run --max-steps 150 --out "$dir/b" > /dev/null || test $? = 1
OMP_NUM_THREADS=1 "$tool" relax --resume "$dir/b/checkpoint.wrc" --max-steps 300 \
    --out "$dir/b" > /dev/null || test $? = 1
for f in zeta u_r u_theta; do cmp "$dir/a/$f.npy" "$dir/b/$f.npy"; done

# SIGINT: a long run is interrupted, writes its checkpoint and exits 1.
OMP_NUM_THREADS=1 "$tool" relax --tau 3 --bond 5 --eps 1e-3 --rout 3 --nr 24 \
    --ntheta 32 --max-steps 100000000 --ftol 0 --etol 0 --out "$dir/c" \
    > "$dir/c.txt" 2>&1 &
pid=$!
sleep 1
kill -INT "$pid"
st=0; wait "$pid" || st=$?
test "$st" = 1
grep -q "interrupted" "$dir/c.txt"
OMP_NUM_THREADS=1 "$tool" relax --resume "$dir/c/checkpoint.wrc" --max-steps 1 \
    --out "$dir/c" > /dev/null 2>&1 || test $? = 1

# A corrupted checkpoint is rejected with a clear message, exit 1.
cp "$dir/b/checkpoint.wrc" "$dir/bad.wrc"
printf 'XXXX' | dd of="$dir/bad.wrc" bs=1 seek=2000 conv=notrunc 2>/dev/null
st=0; "$tool" relax --resume "$dir/bad.wrc" --out "$dir/d" 2> "$dir/d.err" || st=$?
test "$st" = 1
grep -q "corrupted" "$dir/d.err"
# --out is checked before any work (--max-steps 0 would otherwise run and
# fail at the end with exit 1): a file, and a directory holding a run.
: > "$dir/file"
st=0; run --max-steps 0 --out "$dir/file" 2> "$dir/o.err" || st=$?
[ "$st" = 2 ] && grep -q "'$dir/file' exists and is not a directory" "$dir/o.err" ||
    { echo "test_vts: --out FILE: exit $st"; cat "$dir/o.err"; exit 1; }
st=0; run --max-steps 0 --out "$dir/a" 2> "$dir/o.err" || st=$?
[ "$st" = 2 ] && grep -q "holds the outputs of a run" "$dir/o.err" &&
    [ "$(wc -l < "$dir/o.err")" = 1 ] ||
    { echo "test_vts: --out of an earlier run: exit $st"; cat "$dir/o.err"; exit 1; }
cp "$dir/a/zeta.npy" "$dir/a.zeta"
run --max-steps 0 --out "$dir/a" --force > /dev/null 2>&1 || test $? = 1
cmp -s "$dir/a/zeta.npy" "$dir/a.zeta" &&
    { echo "test_vts: --force did not overwrite the run"; exit 1; }

echo "test_vts: relax outputs, JSON keys, stopping rule, usage, resume, SIGINT, --out checks, rejection: ok"
