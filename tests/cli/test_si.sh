#!/bin/sh
# SI input and output of `wrinkle tft`, `relax`, `gl`, `sweep`, `analyze`
# and `gl --from` (cli/si_options.c): the polystyrene film of the paper's
# experiments (h 100 nm, E 3.4 GPa, nu 0.33, gamma 0.072 N/m, rho g 9800
# N/m^3, R_in 2 mm, R_out 20 mm, tau 6).  The JSON's "si" lengths are the
# dimensionless ones times R_in (to 1e-12), its energies the dimensionless
# ones times gamma_in R_in^2 = tau gamma_out R_in^2 (computed here from
# the input); mixed SI and dimensionless input is refused; the
# plausibility warnings (rho given for rho g) reach stderr.  The relax run
# is capped (40 x 96 nodes, 300 steps): its numbers are not the physics,
# only their units are checked.
set -u
tool=${1:-bin/wrinkle}
. "$(dirname "$0")/cli_check.sh"

# pyok 'python statements over j (the parsed JSON) that set ok'; rel(a, b):
# relative difference <= 1e-12; E = gamma_in R_in^2 = 6 x 0.072 x (2 mm)^2.
pyok() {
    if ! "$py" -c "import json, math, sys
j = json.load(open('$tmp/out'))
def rel(a, b): return abs(a - b) <= 1e-12 * abs(b)
E = 6 * 0.072 * 2e-3 ** 2
$1
sys.exit(0 if ok else 1)"; then
        echo "FAIL: JSON check: $1"; head -c 400 "$tmp/out"; echo
        fails=$((fails + 1))
    fi
}

FILM="--thickness 100e-9 --young 3.4e9 --poisson 0.33 --gamma-out 0.072 --rho-g 9800"
PS="$FILM --rin 2e-3 --rout-m 20e-3 --tau 6"

# tft: L in metres is L R_in; energies in J; the SI input echoed
# shellcheck disable=SC2086
expect 0 tft $PS --json
pycheck "j['si']['R_in'] == 2e-3 and abs(j['si']['L'] - j['L'] * 2e-3) <= 1e-12 * j['si']['L']"
pycheck "abs(j['L'] - 10/3) < 1e-12 and abs(j['si']['lambda'] - 4.74205e-4) < 1e-9"
pycheck "abs(j['si']['units']['energy'] - 6 * 0.072 * 4e-6) < 1e-20 and j['si']['input']['rho_g'] == 9800 and j['si']['input']['poisson'] == 0.33"
pycheck "all(abs(j['si'][k] - j[k] * 6 * 0.072 * 4e-6) <= 1e-12 * abs(j['si'][k]) for k in ('U_lame_exact', 'U_dom_exact', 'E_residual', 'U_dom_eq6'))"
pycheck "abs(j['si']['U_lame_exact'] + 1.78926e-8) < 1e-13 and j['warnings'] == []"
# the same sheet from --gamma-in, and R_out = 20 mm by default in relax only
# shellcheck disable=SC2086
expect 0 tft $FILM --rin 2e-3 --rout-m 20e-3 --gamma-in 0.432 --json
pycheck "abs(j['tau'] - 6) < 1e-12 and abs(j['si']['L'] - 2e-3 * 10/3) < 1e-15"
# text: mm beside the lengths in units of R_in
# shellcheck disable=SC2086
expect 0 tft $PS
grep -q "1 < r < L = 3.333333 (6.667 mm)" "$tmp/out" &&
    grep -q "SI: R_in = 2 mm, gamma_in = 0.432 N/m" "$tmp/out" ||
    { echo "FAIL: tft text in mm"; cat "$tmp/out"; fails=$((fails + 1)); }
# dimensionless input: no "si"
expect 0 tft --tau 6 --bond 27 --sqrt-bo-eps 0.01 --json
pycheck "'si' not in j"

# relax (capped): L_measured in metres, energies in J, sheet.json with si
# shellcheck disable=SC2086
runx 1 relax $PS --nr 40 --ntheta 96 --max-steps 300 --converge either \
    --json --out "$tmp/run"
pyok "s = j['si']
ok = j['L_measured'] is not None and rel(s['L_measured'], j['L_measured'] * 2e-3)
ok = ok and all(rel(s[k], j[k] * 2e-3) for k in ('L_fit', 'L_tft', 'L_residual', 'zeta_max'))
ok = ok and all(rel(s['energy'][k], j['energy'][k] * E) for k in j['energy'])
ok = ok and s['R_out'] == 0.02 and rel(s['units']['energy'], E)"
pycheck "j['nr'] == 40 and j['warnings'] == []"
"$py" -c "import json,sys; j=json.load(open('$tmp/run/sheet.json')); sys.exit(0 if j['si']['thickness'] == 1e-7 and j['si']['tau'] == 6 and j['r_out'] == 10 else 1)" ||
    { echo "FAIL: sheet.json si"; cat "$tmp/run/sheet.json"; fails=$((fails + 1)); }
cp "$tmp/out" "$tmp/relax.json"
# analyze and gl --from of that run report SI from its sheet.json
expect 0 analyze "$tmp/run" --json
pyok "r = json.load(open('$tmp/relax.json'))
ok = rel(j['si']['L_measured'], r['si']['L_measured']) and rel(j['si']['L_measured'], j['L_measured'] * 2e-3)"
expect 0 gl --from "$tmp/run" --json
pyok "ok = rel(j['si']['energy']['total'], j['energy']['total'] * E) and rel(j['si']['fvk']['total'], j['fvk']['total'] * E)"
# --resume keeps the SI report; --resume with SI options is refused
runx 1 relax --resume "$tmp/run/checkpoint.wrc" --max-steps 320 \
    --converge either --json
pyok "ok = j['steps'] == 320 and rel(j['si']['L_measured'], j['L_measured'] * 2e-3)"
# shellcheck disable=SC2086
expect 2 relax --resume "$tmp/run/checkpoint.wrc" --rin 2e-3
# text: mm beside L_measured, J beside the energy
# shellcheck disable=SC2086
"$tool" relax $PS --nr 40 --ntheta 96 --max-steps 50 --converge either \
    --out "$tmp/run2" > "$tmp/out" 2> "$tmp/err"
grep -q "^L_measured [0-9.]* ([0-9.]* mm), L_fit" "$tmp/out" &&
    grep -q "^energy: total [-0-9.e]* ([-0-9.e]* J) = stretch" "$tmp/out" ||
    { echo "FAIL: relax text in mm"; cat "$tmp/out"; fails=$((fails + 1)); }

# gl: energies in J, the window in metres (--rmin/--rmax in units of R_in)
# shellcheck disable=SC2086
expect 0 gl $PS --rmin 2 --rmax 2.4 --nr 16 --ntheta 128 --max-evals 20 --json
pyok "s = j['si']
ok = rel(s['rmin'], 4e-3) and rel(s['rmax'], 4.8e-3) and rel(s['L'], 2e-3 * 10/3)
ok = ok and all(rel(s['energy'][k], j['energy'][k] * E) for k in j['energy'])
ok = ok and rel(s['initial_energy']['total'], j['initial_energy']['total'] * E)"

# Mixed input is refused in every command, naming the option.
# shellcheck disable=SC2086
expect 2 relax $PS --bond 3
grep -q "relax: --bond is an option of the dimensionless mode" "$tmp/err" ||
    { echo "FAIL: relax mixed"; fails=$((fails + 1)); }
# shellcheck disable=SC2086
expect 2 gl $PS --eps 1e-5 --rmin 2 --rmax 2.4 --nr 4 --ntheta 16
# shellcheck disable=SC2086
expect 2 tft $PS --stretch 1e3
# shellcheck disable=SC2086
expect 2 relax $PS --rout 10
grep -q -- "--rout-m" "$tmp/err" || { echo "FAIL: relax --rout"; fails=$((fails + 1)); }
# shellcheck disable=SC2086
expect 2 sweep $FILM --taus 4 --rin 2e-3 --bonds 1 --out "$tmp/swx"
grep -q -- "--rin R1,R2" "$tmp/err" || { echo "FAIL: sweep --bonds"; fails=$((fails + 1)); }
# incomplete SI input, and --tau with --gamma-in
expect 2 relax --thickness 100e-9 --young 3.4e9 --tau 6
grep -q "SI input needs --gamma-out --rho-g --rin as well" "$tmp/err" ||
    { echo "FAIL: incomplete"; cat "$tmp/err"; fails=$((fails + 1)); }
# shellcheck disable=SC2086
expect 2 relax $PS --gamma-in 0.4
# thickness in nm: refused (exit 1) by every command
NM="--thickness 100 --young 3.4e9 --gamma-out 0.072 --rho-g 9800 --rin 2e-3 --tau 6"
# shellcheck disable=SC2086
expect 1 relax $NM --out "$tmp/nm"
# shellcheck disable=SC2086
expect 1 gl $NM --rmin 2 --rmax 3 --nr 4 --ntheta 16
# GNU forms work for the SI options too
expect 0 tft --thick=100e-9 --young=3.4e9 --gamma-o=0.072 --rho-g=9800 \
    --rin=2e-3 --rout-m=20e-3 --tau=6 --json
pycheck "abs(j['si']['L'] - 2e-3 * 10/3) < 1e-15"

# rho (kg/m^3) for rho g: warned on stderr by every command
RHO="--thickness 100e-9 --young 3.4e9 --gamma-out 0.072 --rho-g 1000 --rin 2e-3 --tau 6"
# shellcheck disable=SC2086
expect 0 tft $RHO --rout-m 20e-3 --json
pycheck "any('looks like a density' in w for w in j['warnings'])"
grep -q "^wrinkle: tft: warning: rho_g = 1000 N/m^3 looks like a density" "$tmp/err" ||
    { echo "FAIL: tft rho warning"; fails=$((fails + 1)); }
# shellcheck disable=SC2086
"$tool" relax $RHO --nr 24 --ntheta 64 --max-steps 5 --converge either \
    --out "$tmp/rho" --json > "$tmp/out" 2> "$tmp/err"
grep -q "^wrinkle: relax: warning: rho_g = 1000 N/m^3 looks like a density" "$tmp/err" ||
    { echo "FAIL: relax rho warning"; cat "$tmp/err"; fails=$((fails + 1)); }
pycheck "any('looks like a density' in w for w in j['warnings'])"
# shellcheck disable=SC2086
expect 0 gl $RHO --rmin 2 --rmax 2.4 --nr 4 --ntheta 16 --max-evals 0
grep -q "^wrinkle: gl: warning: rho_g = 1000" "$tmp/err" ||
    { echo "FAIL: gl rho warning"; fails=$((fails + 1)); }
# shellcheck disable=SC2086
expect 0 sweep $FILM --rho-g 1000 --taus 4,6 --rin 1e-3,3e-3 --synthetic 1,-3.4 \
    --out "$tmp/swr"
grep -q "^wrinkle: sweep: warning: case 3 (tau 6, Bo 0.0208333, R_in 3 mm): rho_g = 1000" "$tmp/err" ||
    { echo "FAIL: sweep rho warning"; cat "$tmp/err"; fails=$((fails + 1)); }
# dimensionless sweeps print their cases' warnings too
expect 0 sweep --taus 4 --bonds 0.1,10 --sqrt-bo-eps 0.01 --synthetic 1,-3.4 \
    --out "$tmp/swd"
grep -q "^wrinkle: sweep: warning: case 0 (tau 4, Bo 0.1): lambda_bar = 1.98692 R_in > R_in" "$tmp/err" &&
    ! grep -q "case 1" "$tmp/err" ||
    { echo "FAIL: sweep warnings"; cat "$tmp/err"; fails=$((fails + 1)); }

# sweep: the grid taus x R_in with the material fixed; Bo and eps of each
# case from the conversion, the boundary as a drop radius
# shellcheck disable=SC2086
expect 0 sweep $FILM --taus 4,6 --rin 1e-3,3e-3,10e-3 --synthetic 1,-3.4 \
    --out "$tmp/sw" --json
pyok "b = j['si']['boundary'][0]
ok = b['tau'] == 4 and rel(b['R_in_c'], (1e-3 * 3e-3) ** 0.5)
ok = ok and j['si']['input']['r_in'] == [1e-3, 3e-3, 1e-2] and j['si']['input']['r_out_over_r_in'] == 10"
"$py" - "$tmp/sw/results.csv" <<'EOF' || { echo "FAIL: SI sweep table"; fails=$((fails + 1)); }
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
B = 3.4e9 * 1e-7 ** 3 / (12 * (1 - 0.33 ** 2))
ok = len(rows) == 6
for r in rows:
    k = int(r["id"])
    tau, rin = [4, 6][k // 3], [1e-3, 3e-3, 1e-2][k % 3]
    gin = tau * 0.072
    ok = ok and abs(float(r["tau"]) - tau) == 0
    ok = ok and abs(float(r["bo"]) - 9800 * rin ** 2 / gin) <= 1e-12 * float(r["bo"])
    ok = ok and abs(float(r["eps"]) - B / (gin * rin ** 2)) <= 1e-12 * float(r["eps"])
sys.exit(0 if ok else 1)
EOF
# shellcheck disable=SC2086
expect 0 sweep $FILM --taus 4,6 --rin 1e-3,3e-3,10e-3 --synthetic 1,-3.4 --out "$tmp/sw"
grep -q "R_in_c \[mm\]" "$tmp/out" && grep -q "1.7321$" "$tmp/out" ||
    { echo "FAIL: SI sweep text"; cat "$tmp/out"; fails=$((fails + 1)); }
# one relaxed SI case (capped), its fields and sheet.json kept
mkdir "$tmp/fields"
# shellcheck disable=SC2086
expect 0 sweep $FILM --taus 6 --rin 2e-3 --rout-m 20e-3 --nr 24 --ntheta 64 \
    --max-steps 40 --converge either --out "$tmp/sw1" --save-fields "$tmp/fields"
expect 0 analyze "$tmp/fields/case-0" --json
pycheck "j['si']['input']['r_out'] == 0.02 and j['si']['R_in'] == 2e-3"
# shellcheck disable=SC2086
expect 2 sweep $FILM --taus 4 --rin 1e-3 --refine 2 --out "$tmp/swf"
# shellcheck disable=SC2086
expect 2 sweep $FILM --taus 4 --rin 1e-3,1e-3 --out "$tmp/swf"
# shellcheck disable=SC2086
expect 2 sweep $FILM --taus 4 --out "$tmp/swf"

for c in tft relax gl sweep; do
    "$tool" "$c" --help | grep -q -- "--rho-g" ||
        { echo "FAIL: $c --help lacks --rho-g"; fails=$((fails + 1)); }
done

if [ "$fails" -ne 0 ]; then
    echo "test_si: $fails failure(s)"; exit 1
fi
echo "test_si: all SI checks passed"
