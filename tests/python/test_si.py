"""SI input and output of the binding (Params, Relaxer, GL, tft.report)
against `wrinkle ... --thickness ... --json` (bit for bit: the same C
conversion and the same products) and against independent values for the
polystyrene film of the paper's experiments (h 100 nm, E 3.4 GPa, nu 0.33,
gamma 0.072 N/m, rho g 9800 N/m^3, R_in 2 mm, R_out 20 mm, tau 6): the
conversion by hand, the Lamé energy of the annulus computed in SI by
quadrature against the library's dimensionless energy times gamma_in R_in^2,
and the plausibility warnings through warnings.warn (a density rho given for
rho g among them)."""
import math
import pickle
import warnings

import numpy as np
import pytest
from scipy.integrate import quad

import wrinkle
from wrinkle import gl, relax, scales, tft
from wrinkle.params import Dimensional, Params, PlausibilityWarning
from conftest import same

SI = dict(thickness=100e-9, young=3.4e9, poisson=0.33, gamma_out=0.072,
          rho_g=9800, rin=2e-3, rout_m=20e-3, tau=6)
ARGS = ["--thickness", "100e-9", "--young", "3.4e9", "--poisson", "0.33",
        "--gamma-out", "0.072", "--rho-g", "9800", "--rin", "2e-3",
        "--rout-m", "20e-3", "--tau", "6"]
E_UNIT = 6 * 0.072 * 2e-3 ** 2  # gamma_in R_in^2 [J]


def same_tree(a, b):
    """a (binding) equals b (CLI JSON) key by key, recursively."""
    if isinstance(b, dict):
        assert set(a) == set(b), (sorted(a), sorted(b))
        for k in b:
            assert same_tree(a[k], b[k]), k
        return True
    if isinstance(b, list):
        return len(a) == len(b) and all(same_tree(x, y) for x, y in zip(a, b))
    return same(a, b)


def test_conversion_by_hand():
    p = Params(**SI)
    B = 3.4e9 * (100e-9) ** 3 / (12 * (1 - 0.33 ** 2))
    assert p.tau == 6
    assert p.eps == pytest.approx(B / (0.432 * 4e-6), rel=1e-14)
    assert p.bond == pytest.approx(9800 * 4e-6 / 0.432, rel=1e-14)
    assert p.stretch == pytest.approx(340 / 0.432, rel=1e-14)
    assert p.r_out == pytest.approx(10, rel=1e-15) and p.nu == 0.33
    u = p.units
    assert u.length == 2e-3 and u.energy == pytest.approx(E_UNIT, rel=1e-15)
    assert scales.lambda_bar(p) * u.length == pytest.approx(
        2 * math.pi * (B / 9800) ** 0.25, rel=1e-13)  # 4.742e-4 m
    # the aliases and --gamma-in give the same sheet
    q = Params(thickness=100e-9, young=3.4e9, poisson=0.33, gamma_out=0.072,
               rho_g=9800, r_in=2e-3, r_out_m=20e-3, gamma_in=0.432)
    assert q.tau == pytest.approx(6, rel=1e-15)
    assert q.eps == pytest.approx(p.eps, rel=1e-15)
    assert Params().dimensional is None and Params().units is None


def test_lame_energy_in_joules():
    """The library's U_lame_exact times gamma_in R_in^2 against the Lamé
    state of the annulus integrated here in SI."""
    p = Params(**SI)
    E, t, nu, go, gi, Ri, Ro = 3.4e9, 100e-9, 0.33, 0.072, 0.432, 2e-3, 20e-3
    Y = E * t
    C = (gi - go) / (1 / Ri ** 2 - 1 / Ro ** 2)
    A = gi - C / Ri ** 2

    def w(r):  # plane-stress energy density of sigma = A +- C/r^2
        s, h = A + C / r ** 2, A - C / r ** 2
        return (s * s + h * h - 2 * nu * s * h) / (2 * Y)
    U = quad(lambda r: 2 * math.pi * r * w(r), Ri, Ro, epsrel=1e-13)[0]
    u = (lambda r: r * ((A - C / r ** 2) - nu * (A + C / r ** 2)) / Y)
    W = 2 * math.pi * (Ro * go * u(Ro) - Ri * gi * u(Ri))
    got = tft.energies(p).u_lame_exact * p.units.energy
    assert got == pytest.approx(U - W, rel=1e-9)
    assert got == pytest.approx(-1.78926e-8, rel=1e-5)


def test_report_equals_cli_json(cli):
    ref = cli("tft", *ARGS)
    got = tft.report(Params(**SI))
    assert "si" in ref
    for k, v in ref.items():
        if k != "points":
            assert same_tree(got[k], v), k
    # the si lengths are L R_in, the energies E gamma_in R_in^2
    assert got["si"]["L"] == got["L"] * 2e-3
    assert got["si"]["U_lame_exact"] == pytest.approx(
        got["U_lame_exact"] * E_UNIT, rel=1e-15)
    assert "si" not in tft.report(Params(tau=6, bond=27, sqrt_bo_eps=0.01))


@pytest.mark.parametrize("extra, text", [
    (dict(bond=3), "bond is a dimensionless parameter"),
    (dict(eps=1e-5), "eps is a dimensionless parameter"),
    (dict(sqrt_bo_eps=0.01), "sqrt_bo_eps is a dimensionless"),
    (dict(stretch=1e3), "stretch is a dimensionless"),
    (dict(rout=10), "the outer radius in metres as rout_m"),
    (dict(gamma_in=0.4), "either tau or gamma_in, not both"),
    (dict(r_in=2e-3), "give rin or r_in, not both"),
])
def test_mixed_input_refused(extra, text):
    with pytest.raises(TypeError, match=text):
        Params(**SI, **extra)


def test_incomplete_input_refused():
    kw = dict(SI)
    del kw["rin"]
    with pytest.raises(TypeError, match="SI input needs rin as well"):
        Params(**kw)
    kw = dict(SI)
    del kw["tau"]
    with pytest.raises(TypeError, match="SI input needs tau or gamma_in"):
        Params(**kw)
    with pytest.raises(ValueError, match="thickness = 100 m >= R_in"):
        Params(**dict(SI, thickness=100))  # nm for m


def test_warnings_go_through_warnings_warn():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        Params(**SI)  # the paper's film: no warning
    with pytest.warns(PlausibilityWarning,
                      match=r"rho_g = 1000 N/m\^3 looks like a density"):
        p = Params(**dict(SI, rho_g=1000))
    assert any("looks like a density" in m for m in p.warnings())
    with pytest.warns(PlausibilityWarning, match="Young's modulus = 3.4 Pa"):
        Dimensional(thickness=100e-9, young=3.4, gamma_out=0.07, rho_g=9810,
                    r_in=2e-3, r_out=20e-3, tau=5)
    with pytest.warns(PlausibilityWarning, match="Bo = .* is 9.81 times"):
        Params.from_dimensional(thickness=100e-9, young=3.4e9,
                                gamma_out=0.072, rho_g=998, r_in=2e-3,
                                tau=6)
    # the warning names the caller's line, not the package's
    with pytest.warns(PlausibilityWarning) as rec:
        Params(**dict(SI, rho_g=1000))
    assert rec[0].filename == __file__


def test_replace_and_pickle_keep_the_si_input():
    p = Params(**SI)
    q = p.replace(tau=5)  # gamma_in = 5 gamma_out: eps, Bo, Y/gamma_in x 6/5
    assert q.units.tension == pytest.approx(0.36, rel=1e-15)
    assert q.eps == pytest.approx(p.eps * 6 / 5, rel=1e-14)
    assert q.bo == pytest.approx(p.bo * 6 / 5, rel=1e-14)
    r = p.replace(gamma_in=0.36, rin=3e-3)
    assert r.tau == pytest.approx(5, rel=1e-15) and r.units.length == 3e-3
    with pytest.raises(TypeError, match="bond is a dimensionless"):
        p.replace(bond=3)
    s = pickle.loads(pickle.dumps(p))
    assert s == p and s.units == p.units


@pytest.mark.skipif(not relax.available(), reason="no relaxer")
def test_relaxer_si_equals_cli(cli, tmp_path):
    """Relaxer(**SI keywords).si(result) is `wrinkle relax`'s "si"; its
    L_measured is L_measured R_in, its energies E gamma_in R_in^2."""
    ref = cli("relax", *ARGS, "--nr", 24, "--ntheta", 64, "--max-steps", 60,
              "--converge", "either", "--out", tmp_path / "o")
    kw = dict(SI)
    del kw["rout_m"]  # R_out = 10 R_in by default, as `wrinkle relax`
    with relax.Relaxer(**kw, nr=24, ntheta=64) as rx:
        assert rx.params.r_out == pytest.approx(10, rel=1e-15)
        res = rx.run(max_steps=60, converge="either")
        si = rx.si(res)
        assert res.energy._asdict() == ref["energy"]
        assert same_tree(si, ref["si"])
        assert si["L_measured"] == rx.extent().L_measured * 2e-3
        assert si["energy"]["total"] == res.energy.total * rx.units.energy
    with relax.Relaxer(tau=6, bond=30, eps=3e-5, nr=24, ntheta=64) as rx:
        assert rx.si() is None and rx.units is None


@pytest.mark.skipif(not relax.available(), reason="no relaxer")
def test_relaxer_and_gl_warn_about_their_sheet():
    bad = dict(tau=4, bond=10, eps=0.05, stretch=5, rout=10)
    with pytest.warns(PlausibilityWarning, match="eps = 0.05 > 1e-2"):
        relax.Relaxer(**bad, nr=16, ntheta=16).close()
    if gl.available():
        with gl.Grid(nr=4, ntheta=16, r_min=1, r_max=2) as g:
            with pytest.warns(PlausibilityWarning, match="Y/gamma_in = 5 < 10"):
                gl.GL(g, carrier=3, **bad).close()


@pytest.mark.skipif(not gl.available(), reason="no GL")
def test_gl_si_keywords_equal_cli(cli):
    ref = cli("gl", *ARGS, "--rmin", 2, "--rmax", 2.4, "--nr", 16,
              "--ntheta", 128, "--max-evals", 0)
    with gl.Grid(nr=16, ntheta=128, r_min=2, r_max=2.4) as g:
        f = gl.GL(g, carrier=ref["carrier"], **SI)
        with f:
            e = f.energy(f.init_slaved())
            got = {"U_m": e.u_m, "U_psi": e.u_psi, "U_nonlin": e.u_nonlin,
                   "total": e.total}
            assert got == ref["initial_energy"]
            J = {k: v * f.units.energy for k, v in got.items()}
            assert same_tree(J, ref["si"]["initial_energy"])
            assert f.params.units.length * 2.4 == ref["si"]["rmax"]
