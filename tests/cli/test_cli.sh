#!/bin/sh
# Tests of the `wrinkle` command-line tool: exit codes, one-line errors,
# JSON that parses and carries the right numbers.
set -u
tool=${1:-bin/wrinkle}
py=/usr/bin/python3
fails=0
tmp=$(mktemp -d /tmp/wrinkle-cli.XXXXXX)
trap 'rm -rf "$tmp"' EXIT

. "$(dirname "$0")/cli_check.sh"

expect 0 --version
grep -q "^wrinkle [0-9]*\.[0-9]*\.[0-9]*$" "$tmp/out" || { echo "FAIL: --version"; fails=$((fails + 1)); }
expect 0 --help
expect 2
expect 2 frobnicate
expect 0 tft --help
grep -q -- "--wrinkle-length" "$tmp/out" || { echo "FAIL: tft --help"; fails=$((fails + 1)); }

# JSON of the paper's defect-rich case with R_out = 12.
expect 0 tft --tau 6 --bond 27 --eps 3.7037037037037037e-06 --rout 12 --json --r 1,2.4,3.3,12
pycheck "abs(j['L'] - 2*(12 - math.sqrt(108))) < 1e-12"
pycheck "abs(j['tau_threshold'] - (2 + 4*math.sqrt(27*3.7037037037037037e-06))) < 1e-12"
pycheck "abs(j['L_residual'] - 2.8907) < 5e-5 and abs(j['s_residual'] - 0.02) < 1e-15"
pycheck "abs(j['lambda_bar'] - 2*math.pi*(3.7037037037037037e-06/27)**0.25) < 1e-14"
pycheck "j['U_dom'] < j['U_lame'] and j['U_dom_exact'] < j['U_lame_exact']"
pycheck "[p['zone'] for p in j['points']] == ['wrinkled', 'wrinkled', 'flat', 'flat']"
pycheck "abs(j['points'][1]['Bo_a'] - 27*2.4**3) < 1e-9"
pycheck "abs(j['points'][1]['ell_par_over_lambda'] - 2*math.sqrt(27*2.4**3)/(3 + 1/math.log(j['L']/2.4))) < 1e-11"
pycheck "'ell_par' not in j['points'][2] and 'sigma_rr' in j['points'][2]"
pycheck "abs(j['points'][3]['sigma_rr'] - 1/6) < 1e-13"
pycheck "j['residual_m'] is None and abs(j['E_residual'] + j['E_residual_stretch']) < 1e-15 and j['E_residual_slaved'] > 0"
pycheck "abs(j['E_residual'] - (j['E_residual_stretch'] + j['E_residual_boundary'] + j['E_residual_slaved'])) < 1e-15"
# Residual state of a defect-free sheet (physics.md 9.2, set A: m = 27).
expect 0 tft --tau 5 --bond 12 --sqrt-bo-eps 0.03 --rout 12 --stretch 1e3 --residual-m 27 --json
pycheck "j['residual_m'] == 27 and abs(j['L_residual'] - 2.008869) < 1e-6 and abs(j['E_residual'] - j['U_dom_exact'] - 1.985e-4) < 5e-8"
expect 2 tft --tau 5 --bond 12 --sqrt-bo-eps 0.03 --residual-m 0
expect 2 tft --tau 5 --bond 12 --sqrt-bo-eps 0.03 --residual-m x
expect 0 tft --tau 1.5 --bond 27 --eps 1e-4 --rout 12 --json --r 2
pycheck "j['L'] is None and j['L_residual'] is None and j['E_residual'] is None"
# Unbounded sheet: closed-form energies are null, Eq. 6 given.
expect 0 tft --tau 6 --bond 27 --eps 1e-5 --json
pycheck "j['L'] == 3 and j['U_dom'] is None and j['U_dom_eq6'] is not None and j['r_out'] is None"
# tau inferred from the wrinkle length.
expect 0 tft --wrinkle-length 3.2153903091734723 --rout 12 --bond 27 --eps 1e-5 --json
pycheck "abs(j['tau'] - 6) < 1e-12"
# Dimensional input (SI): t = 100 nm, E = 3.4 GPa, nu = 0.34, gamma_out = 70 mN/m.
expect 0 tft --thickness 100e-9 --young 3.4e9 --poisson 0.34 --gamma-out 0.07 \
    --rho-g 9810 --rin 2e-3 --rout-m 20e-3 --tau 5 --json
pycheck "abs(j['eps'] - 2.2883418405806461e-07) < 1e-19 and abs(j['Bo'] - 0.11211428571428572) < 1e-15 and j['r_out'] == 10"
expect 0 tft --thickness 100e-9 --young 3.4e9 --poisson 0.34 --gamma-out 0.07 \
    --rho-g 9810 --rin 2e-3 --rout-m 20e-3 --wrinkle-length 3 --json
pycheck "abs(j['tau'] - 2*3*100/(9 + 100)) < 1e-12 and abs(j['L'] - 3) < 1e-12"
# Plausibility: each wrong-unit case is refused or warned about (stderr and
# the JSON "warnings" list), naming the value.
SI="--young 3.4e9 --poisson 0.34 --gamma-out 0.07 --rho-g 9810 --tau 5"
# shellcheck disable=SC2086
expect 0 tft --thickness 100e-9 $SI --rin 2e-3 --rout-m 20e-3 --json
pycheck "j['warnings'] == []"
# thickness in nm, radii in mm: not a thin sheet (exit 1, one line)
# shellcheck disable=SC2086
expect 1 tft --thickness 100 $SI --rin 2 --rout-m 20
grep -q "thickness = 100 m >= R_in = 2 m" "$tmp/err" || { echo "FAIL: nm thickness"; fails=$((fails + 1)); }
# radii in mm
# shellcheck disable=SC2086
expect 0 tft --thickness 100e-9 $SI --rin 2 --rout-m 20 --json
pycheck "any('R_in = 2 m' in w for w in j['warnings']) and any('R_out = 20 m' in w for w in j['warnings'])"
grep -q "^wrinkle: tft: warning: R_in = 2 m is outside" "$tmp/err" || { echo "FAIL: mm radii on stderr"; fails=$((fails + 1)); }
# Young's modulus in GPa
expect 0 tft --thickness 100e-9 --young 3.4 --poisson 0.34 --gamma-out 0.07 \
    --rho-g 9810 --tau 5 --rin 2e-3 --rout-m 20e-3 --json
pycheck "any(\"Young's modulus = 3.4 Pa\" in w for w in j['warnings']) and any('Y/gamma_in = 9.71429e-07 < 10' in w for w in j['warnings'])"
# surface tension in mN/m
expect 0 tft --thickness 100e-9 --young 3.4e9 --gamma-out 70 --rho-g 9810 \
    --tau 5 --rin 2e-3 --rout-m 20e-3 --json
pycheck "any('gamma_out = 70 N/m' in w for w in j['warnings'])"
# --rout (R_out/R_in) does not apply to SI input: --rout-m does
# shellcheck disable=SC2086
expect 2 tft --thickness 100e-9 $SI --rin 2e-3 --rout 10
grep -q -- "--rout-m" "$tmp/err" || { echo "FAIL: --rout in SI mode"; fails=$((fails + 1)); }
# shellcheck disable=SC2086
expect 2 tft --thickness 100e-9 $SI --rin 2e-3 --bond 3
# dimensionless values far outside the paper's regimes
expect 0 tft --tau 4 --bond 10 --eps 0.05 --stretch 5 --rout 10 --json
pycheck "len(j['warnings']) == 3 and 'eps = 0.05 > 1e-2' in j['warnings'][0] and 'lambda_bar = 1.67079 R_in' in j['warnings'][2]"
expect 0 gl --tau 4 --bond 10 --eps 0.05 --stretch 5 --rout 10 --rmin 1 \
    --rmax 2 --nr 4 --ntheta 8 --max-evals 0 --json
pycheck "any('Y/gamma_in = 5 < 10' in w for w in j['warnings'])"
expect 1 tft --tau 4 --bond 10 --eps 0.1 --stretch 1 --rout 10
grep -q "times as thick as its inner radius" "$tmp/err" || { echo "FAIL: thick sheet"; fails=$((fails + 1)); }

# One set of option names: --sqrt-bo-eps in every command that takes --eps,
# gl's old spellings accepted with a deprecation note.
for c in tft gl relax sweep; do
    "$tool" "$c" --help | grep -q -- "--sqrt-bo-eps" ||
        { echo "FAIL: $c --help lacks --sqrt-bo-eps"; fails=$((fails + 1)); }
done
expect 0 tft --tau 6 --bond 27 --sqrt-bo-eps 0.01 --json
pycheck "j['eps'] == 0.01**2/27 and j['stretch'] == 1e4"
expect 2 tft --tau 6 --bond 27 --sqrt-bo-eps 0.01 --eps 1e-5
expect 0 gl --tau 6 --bond 27 --sqrt-bo-eps 0.01 --rmin 2.2 --rmax 2.6 --nr 4 \
    --ntheta 16 --maxeval 0 --memory 5 --json
grep -q "warning: --maxeval is deprecated; use --max-evals" "$tmp/err" &&
    grep -q "warning: --memory is deprecated; use --lbfgs-pairs" "$tmp/err" ||
    { echo "FAIL: gl deprecation notes"; cat "$tmp/err"; fails=$((fails + 1)); }
"$tool" relax --help | grep -q -- "--stretch 1e4" ||
    { echo "FAIL: relax default stretch"; fails=$((fails + 1)); }

# Human-readable table.
expect 0 tft --tau 4 --bond 1 --eps 1e-4 --rout 8
grep -q "wrinkled zone" "$tmp/out" || { echo "FAIL: table"; fails=$((fails + 1)); }

# Bad usage (exit 2) and failures (exit 1).
expect 2 tft --tau abc --bond 27 --eps 1e-5
expect 2 tft --tau 6 --bond 27
expect 2 tft --tau 6 --bond 27 --eps 1e-5 --frob 3
expect 2 tft --tau 6 --bond 27 --eps
expect 2 tft --tau nan --bond 27 --eps 1e-5
expect 2 tft --tau 6 --bond -1 --eps 1e-5
expect 2 tft --tau 6 --bond 27 --eps 1e-5 --r 1,,2
expect 2 tft --tau 6 --bond 27 --eps 1e-5 --poisson 0.7
expect 2 tft --tau 6 --bond 27 --eps 1e-5 --tau 1e999
expect 1 tft --tau 13 --bond 27 --eps 1e-5 --rout 12
expect 1 tft --tau 6 --bond 27 --eps 1e-5 --rout 12 --r 0.5
expect 1 tft --wrinkle-length 0.5 --bond 27 --eps 1e-5
expect 2 tft --tau 6 --wrinkle-length 3 --bond 27 --eps 1e-5

# Below onset (tau 1.5) the relaxed zeta is residual noise (~1e-6): flat
# against the sheet's scale, no L_measured, no m(r) (issue 12).
expect 0 relax --tau 1.5 --bond 30 --eps 3e-5 --rout 8 --nr 40 --ntheta 128 \
    --max-steps 3000 --json --out "$tmp/r15"
pycheck "j['class'] == 'flat' and j['L_measured'] is None and j['L_fit'] is None and j['m_of_r'] == [] and j['L_tft'] is None and j['L_residual'] is None"
expect 0 analyze "$tmp/r15" --sheet 30,3e-5,1000 --json
pycheck "j['class'] == 'flat' and j['wrinkled_rings'] == 0 and j['L_measured'] is None"
# the directory's sheet.json gives the same floor without --sheet
expect 0 analyze "$tmp/r15" --json
pycheck "j['class'] == 'flat' and j['wrinkled_rings'] == 0"
echo '{"tau": 1.5, "Bo": -3}' > "$tmp/r15/sheet.json"
expect 1 analyze "$tmp/r15" --json

# GNU long options in every command (cli_parse_args): --opt=value, an
# unambiguous prefix, "ambiguous" naming the candidates, "did you mean".
expect 0 tft --tau=6 --bond=27 --sqrt-bo=0.01 --json
pycheck "j['tau'] == 6 and j['Bo'] == 27 and j['eps'] == 0.01**2/27"
expect 2 relax --bnd 3
grep -q "unknown option '--bnd'; did you mean --bond?" "$tmp/err" || { echo "FAIL: --bnd suggestion"; cat "$tmp/err"; fails=$((fails + 1)); }
expect 2 relax --tau 6 --max-stpes 3
grep -q "did you mean --max-steps?" "$tmp/err" || { echo "FAIL: --max-stpes suggestion"; cat "$tmp/err"; fails=$((fails + 1)); }
expect 2 relax --tau 6 --max-s 3
grep -q "option '--max-s' is ambiguous: --max-steps, --max-seconds" "$tmp/err" || { echo "FAIL: ambiguous prefix"; cat "$tmp/err"; fails=$((fails + 1)); }
expect 2 relax --force=1
grep -q "option --force takes no value" "$tmp/err" || { echo "FAIL: flag with a value"; fails=$((fails + 1)); }
expect 2 sweep --taus 3 --bnds 1
grep -q "did you mean --bonds?" "$tmp/err" || { echo "FAIL: sweep suggestion"; cat "$tmp/err"; fails=$((fails + 1)); }
# a protocol whose canonical spec would not fit the table's column is refused
# (it was cut at 95 characters); 0.3 is written 0.3, so an ordinary one fits
expect 2 sweep --taus 3 --bonds 1 --sqrt-bo-eps 0.01 --synthetic 1,1 --out "$tmp/swp" \
    --protocol lowest:steps=64,kicks=64,start=0.30000000000000004,amp=0.30000000000000004,decay=0.30000000000000004
grep -q "does not fit the 95 characters of the table's protocol column" "$tmp/err" || { echo "FAIL: long protocol"; cat "$tmp/err"; fails=$((fails + 1)); }
expect 0 gl --tau 6 --bond 27 --sqrt-bo-eps 0.01 --rmin=2.2 --rmax 2.6 --nr 4 \
    --ntheta 16 --max-ev 0 --json
pycheck "j['rmin'] == 2.2 and j['evaluations'] == 0"
"$tool" relax --tau=1.5 --bond 30 --eps 3e-5 --rout 8 --nr 24 --ntheta 32 \
    --max-st=20 --converge=either --json --out="$tmp/gnu" > "$tmp/out" 2> "$tmp/err"
pycheck "j['steps'] == 20 and j['status'] == 'max_steps'"
# --out is checked before any work in every command that writes.
expect 2 gl --tau 6 --bond 27 --sqrt-bo-eps 0.01 --rmin 2.2 --rmax 2.6 --nr 64 \
    --ntheta 512 --out "$tmp/nodir/psi.npy"
grep -q "'$tmp/nodir/psi.npy': cannot write in directory '$tmp/nodir'" "$tmp/err" || { echo "FAIL: gl --out nodir"; cat "$tmp/err"; fails=$((fails + 1)); }
expect 2 gl --tau 6 --bond 27 --sqrt-bo-eps 0.01 --rmin 2.2 --rmax 2.6 --nr 4 \
    --ntheta 16 --out "$tmp"
expect 2 gl --from "$tmp/r15" --out "$tmp/nodir/psi.npy"
expect 2 sweep --taus 3 --bonds 1 --sqrt-bo-eps 0.01 --synthetic 1,1 --out "$tmp/nodir/sw"
expect 2 sweep --taus 3 --bonds 1 --sqrt-bo-eps 0.01 --synthetic 1,1 --out "$tmp/sw" \
    --save-fields "$tmp/nodir"
# relax: --out, and --resume continues in the checkpoint's directory (named on stderr), not
# in ./relax-out; a missing checkpoint is named.
expect 2 relax --tau 6 --bond 30 --eps 3e-5 --out "$tmp/nodir/run"
mkdir "$tmp/cwd"
cp "$tmp/gnu/zeta.npy" "$tmp/zeta20.npy"
atool=$(cd "$(dirname "$tool")" && pwd)/$(basename "$tool")
(cd "$tmp/cwd" && "$atool" relax --resume "$tmp/gnu/checkpoint.wrc" --max-steps 40 \
    --converge either --json > "$tmp/out" 2> "$tmp/err")
pycheck "j['steps'] == 40 and j['status'] == 'max_steps'"
grep -q "outputs in '$tmp/gnu'" "$tmp/err" || { echo "FAIL: resume names its directory"; cat "$tmp/err"; fails=$((fails + 1)); }
[ ! -e "$tmp/cwd/relax-out" ] && ! cmp -s "$tmp/zeta20.npy" "$tmp/gnu/zeta.npy" ||
    { echo "FAIL: resume did not write next to its checkpoint"; fails=$((fails + 1)); }
mkdir -p "$tmp/cwd/relax-out" && : > "$tmp/cwd/relax-out/zeta.npy"
(cd "$tmp/cwd" && "$atool" relax --resume run/checkpoint.wrc > "$tmp/out" 2> "$tmp/err")
[ $? -eq 2 ] && grep -q "^wrinkle: relax: --resume 'run/checkpoint.wrc': No such file" "$tmp/err" ||
    { echo "FAIL: missing checkpoint not named"; cat "$tmp/err"; fails=$((fails + 1)); }

if [ "$fails" -ne 0 ]; then
    echo "test_cli: $fails failure(s)"; exit 1
fi
echo "test_cli: all CLI checks passed"
