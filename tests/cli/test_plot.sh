#!/bin/sh
# Tests of `wrinkle plot RUN_DIR` (cli/cmd_plot.c, python/wrinkle/plot.py):
# the figure of a run made by `wrinkle relax` and of the same run made by
# Python's Relaxer.save, with the same L_measured as `wrinkle relax` and
# `wrinkle analyze` report; the default output name; one-line errors and
# exit codes for bad directories, bad --out, a missing interpreter and an
# interpreter without numpy.
set -u
tool=${1:-bin/wrinkle}
py=/usr/bin/python3
here=$(dirname "$0")
root=$(cd "$here/../.." && pwd)
fails=0
tmp=$(mktemp -d /tmp/wrinkle-plot.XXXXXX)
trap 'rm -rf "$tmp"' EXIT

. "$here/cli_check.sh"

fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

# png FILE W H: a PNG of W x H pixels
png() {
    "$py" -c "import struct,sys; h=open('$1','rb').read(24); sys.exit(0 if h[:8]==b'\x89PNG\r\n\x1a\n' and struct.unpack('>II',h[16:24])==($2,$3) else 1)" \
        || fail "$1 is not a $2 x $3 PNG"
}

expect 0 plot --help
grep -q -- "--out FILE.png" "$tmp/out" || fail "plot --help"
expect 2 plot
expect 1 plot "$tmp/missing"
: >"$tmp/file"
expect 1 plot "$tmp/file"
grep -q "is not a directory" "$tmp/err" || fail "plot FILE message"
mkdir "$tmp/empty"
expect 1 plot "$tmp/empty"
grep -q "holds no zeta.npy" "$tmp/err" || fail "plot EMPTY_DIR message"

# the same 200-step relaxation by the CLI and by Python (bit-identical)
CASE="--tau 6 --bond 30 --eps 3e-5 --stretch 1e3 --rout 12 --nr 24 --ntheta 64"
# shellcheck disable=SC2086
"$tool" relax $CASE --max-steps 200 --json --out "$tmp/cli" >"$tmp/relax.json" 2>/dev/null
[ -f "$tmp/cli/run.json" ] || fail "relax wrote no run.json"
PYTHONPATH="$root/python${PYTHONPATH:+:$PYTHONPATH}" "$py" -c "
import sys, wrinkle
with wrinkle.Relaxer(tau=6, bond=30, eps=3e-5, stretch=1e3, rout=12, nr=24,
                     ntheta=64) as rx:
    rx.run(max_steps=200)
    rx.save(sys.argv[1])" "$tmp/py" || fail "Relaxer.save"
L=$("$py" -c "import json; print(repr(json.load(open('$tmp/relax.json'))['L_measured']))")

for d in cli py; do
    expect 0 plot "$tmp/$d" --out "$tmp/$d.png" --json
    pycheck "j['L_measured'] == $L and j['status']['known'] and j['status']['status'] == 'max_steps'"
    pycheck "j['energy_title'].startswith('NOT converged (max_steps) after 200 steps')"
    png "$tmp/$d.png" 1600 950
    expect 0 analyze "$tmp/$d" --json
    pycheck "j['L_measured'] == $L"
done
ls "$tmp" | grep -q "\.tmp" && fail "a temporary file was left"

# default output RUN_DIR/plot.png; the text report names it
expect 0 plot "$tmp/cli"
png "$tmp/cli/plot.png" 1600 950
grep -q "^figure .*cli/plot.png" "$tmp/out" || fail "plot names its figure"
grep -q "^status    NOT converged (max_steps)" "$tmp/out" || fail "plot status line"

# without run.json the title says the status is not known
rm "$tmp/py/run.json"
expect 0 plot "$tmp/py" --out "$tmp/py2.png" --json
pycheck "not j['status']['known'] and j['energy_title'].startswith('convergence not known (no run.json)')"

expect 2 plot "$tmp/cli" --out "$tmp/x.pdf"
expect 2 plot "$tmp/cli" --out "$tmp/nodir/x.png"
expect 2 plot "$tmp/cli" --out "$tmp/empty"
# a file that is not a .npy: the Python side's one-line error
mkdir "$tmp/bad" && cp "$tmp/cli/"* "$tmp/bad/" && echo garbage >"$tmp/bad/zeta.npy"
expect 1 plot "$tmp/bad"
grep -q "zeta.npy" "$tmp/err" || fail "corrupt zeta.npy not named"

# no interpreter; an interpreter without numpy (python3 -S: no site-packages)
export WRINKLE_PYTHON="$tmp/no-such-python"
expect 1 plot "$tmp/cli"
grep -q "cannot run '$tmp/no-such-python'" "$tmp/err" || fail "missing interpreter message"
printf '#!/bin/sh\nexec %s -S "$@"\n' "$py" >"$tmp/bare-python"
chmod +x "$tmp/bare-python"
export WRINKLE_PYTHON="$tmp/bare-python"
expect 1 plot "$tmp/cli"
grep -q "needs numpy and matplotlib" "$tmp/err" || fail "missing numpy message"
unset WRINKLE_PYTHON

if [ "$fails" -ne 0 ]; then
    echo "test_plot: $fails failure(s)"; exit 1
fi
echo "test_plot: all checks passed"
