#!/bin/sh
# Tests of `wrinkle gl --from RELAX_DIR` (cli/cmd_gl_from.c) and of
# studies/gl_energy_test.py on two tiny relaxed runs: exit codes, one-line
# errors, JSON keys and the identities between the printed numbers (sum of
# the terms, C_bar + total, the prefactor variants: U_m doubles with the SI
# prefactor, the Eq. 15 / SI shear changes only U_nonlin), and the driver's
# tables.
set -u
tool=${1:-bin/wrinkle}
py=/usr/bin/python3
here=$(dirname "$0")
fails=0
tmp=$(mktemp -d /tmp/wrinkle-glfrom.XXXXXX)
trap 'rm -rf "$tmp"' EXIT

. "$here/cli_check.sh"

# two tiny relaxed runs (a few hundred steps; not converged, which does
# not matter for these checks)
for s in 1 2; do
    "$tool" relax --tau 4 --bond 10 --eps 1e-3 --rout 4 --nr 24 --ntheta 64 \
        --seed $s --noise 1e-3 --max-steps 300 --out "$tmp/r$s" >/dev/null 2>&1
    [ -f "$tmp/r$s/checkpoint.wrc" ] || { echo "FAIL: relax run $s"; fails=$((fails + 1)); }
done

expect 0 gl --from "$tmp/r1" --json
pycheck "abs(j['energy']['total'] - (j['U_m'] + j['U_psi'] + j['U_nonlin'])) <= 1e-15 * abs(j['energy']['total'])"
pycheck "abs(j['C_bar_plus_total'] - (j['C_bar'] + j['total'])) <= 1e-15 * j['C_bar_plus_total'] and j['C_bar'] > 0"
pycheck "j['background'] == 'tft' and j['prefactors'] == {'um': 'si', 'psi': 'si', 'shear': 'none'}"
pycheck "len(j['variants']) == 12 and j['variants'][11]['total'] == j['total']"
pycheck "all(abs(j['variants'][k + 1]['U_m'] - 2 * j['variants'][k]['U_m']) <= 1e-14 * j['variants'][k + 1]['U_m'] for k in (0, 2, 4, 6, 8, 10))"
pycheck "all(j['variants'][k + 4]['U_m'] == j['variants'][k]['U_m'] and j['variants'][k + 4]['U_psi'] == j['variants'][k]['U_psi'] for k in range(8))"
pycheck "j['relax_grid'] == [24, 64] and j['gl_grid']['nr'] == 24 and j['gl_grid']['ntheta'] == 64"
pycheck "abs(j['fvk']['total'] - sum(j['fvk'][k] for k in ('stretch', 'bend', 'substrate', 'boundary'))) < 1e-12"
pycheck "abs(j['fvk_minus_u_dom_exact'] - (j['fvk']['total'] - j['u_dom_exact'])) < 1e-15"
pycheck "1 <= j['band'] < j['carrier'] and 0 < j['captured'] <= 1"
expect 0 gl --from "$tmp/r1" --background relax --prefactors published --rmin 1.2 --rmax 2.5 --ntheta 32 --carrier 12 --band 6 --out "$tmp/psi.npy" --json
pycheck "j['background'] == 'relax' and j['prefactors'] == {'um': 'eq10', 'psi': 'eq16', 'shear': 'eq15'}"
pycheck "j['carrier'] == 12 and j['band'] == 6 and j['gl_grid']['ntheta'] == 32 and j['gl_grid']['rmin'] >= 1.2 and j['gl_grid']['rmax'] <= 2.5"
pycheck "j['variants'][0]['total'] == j['total']"
[ -f "$tmp/psi.npy" ] && [ -f "$tmp/psi_r.npy" ] || { echo "FAIL: --out files"; fails=$((fails + 1)); }
expect 0 gl --from "$tmp/r2"
grep -q "^C_bar " "$tmp/out" || { echo "FAIL: text output"; fails=$((fails + 1)); }
expect 0 gl --from x --help

# bad usage (2) and failures (1)
expect 2 gl --from
expect 2 gl --from "$tmp/r1" --background frob
expect 2 gl --from "$tmp/r1" --prefactors eq10
expect 2 gl --from "$tmp/r1" --rmin 2 --rmax 1.5
expect 2 gl --from "$tmp/r1" --tau 6
expect 2 gl --from "$tmp/r1" --band 0
expect 1 gl --from "$tmp/nonexistent"
expect 1 gl --from "$tmp/r1" --rmin 3.99 --rmax 3.995
expect 2 gl --from "$tmp/r1" --carrier 40
expect 1 gl --from "$tmp/r1" --carrier 12 --band 30

# the quadratic-response test (wrinkle gl --response): the FvK coefficient
# from symmetric differences is in its quadratic regime (a and 2a agree),
# the default GL coefficient is the default variant's, every variant has a
# ratio; the phase perturbation; usage errors
expect 0 gl --response "$tmp/r1" --modes 1,2 --json
pycheck "[r['n'] for r in j['response']] == [1, 2] and all(r['c_fvk'] > 0 and abs(r['c_fvk_2a'] / r['c_fvk'] - 1) < 0.05 for r in j['response'])"
pycheck "j['options']['hoop'] == 'nonlocal' and j['background'] == 'relax' and j['perturb'] == 'amplitude' and j['inplane_residual'] < 1e-8"
pycheck "all(len(r['variants']) == 96 and any(v['c_gl'] == r['c_gl'] for v in r['variants'] if (v['hoop'], v['hoop_strain'], v['shear'], v['um_form'], v['um'], v['psi']) == ('nonlocal', 'exact', 'none', 'exact', 'si', 'si')) for r in j['response'])"
pycheck "all(abs(r['parts']['U_m'] + r['parts']['U_psi'] + r['parts']['U_nonlin'] - r['c_gl']) <= 1e-9 * abs(r['c_gl']) for r in j['response'])"
expect 0 gl --response "$tmp/r1" --modes 3 --perturb phase --amplitude 0.01 --json
pycheck "j['perturb'] == 'phase' and j['amplitude'] == 0.01 and j['response'][0]['c_fvk'] > 0"
expect 0 gl --response "$tmp/r1" --modes 2 --rband 1.2,2.5 --json
pycheck "j['rband'] == [1.2, 2.5]"
expect 2 gl --response "$tmp/r1" --modes 0
expect 2 gl --response "$tmp/r1" --modes 1.5
expect 2 gl --response "$tmp/r1" --amplitude 0.5
expect 2 gl --response "$tmp/r1" --rband 2,1
expect 2 gl --response "$tmp/r1" --perturb twist
expect 2 gl --response "$tmp/r1" --perturb phase --rmin 1.5
expect 2 gl --from "$tmp/r1" --modes 1
expect 1 gl --response "$tmp/nonexistent"

# the energy-test driver
if ! "$py" "$here/../../studies/gl_energy_test.py" --wrinkle "$tool" "$tmp/r1" "$tmp/r2" >"$tmp/drv" 2>&1; then
    echo "FAIL: gl_energy_test.py"; cat "$tmp/drv"; fails=$((fails + 1))
fi
grep -q "best variant on differences" "$tmp/drv" && grep -q "background relax" "$tmp/drv" || {
    echo "FAIL: driver tables"; cat "$tmp/drv"; fails=$((fails + 1)); }
"$py" "$here/../../studies/gl_energy_test.py" --wrinkle "$tool" --json "$tmp/r1" "$tmp/r2" >"$tmp/out" 2>&1
pycheck "set(j) == {'tft', 'relax'} and len(j['tft']['dE_fvk']) == 2 and min(abs(x) for x in j['tft']['dE_fvk']) == 0"
"$py" "$here/../../studies/gl_energy_test.py" --wrinkle "$tool" "$tmp/r1" >/dev/null 2>&1
[ $? -eq 2 ] || { echo "FAIL: driver with one directory must exit 2"; fails=$((fails + 1)); }

if [ "$fails" -ne 0 ]; then
    echo "test_gl_from: $fails failure(s)"; exit 1
fi
echo "test_gl_from: all checks passed"
