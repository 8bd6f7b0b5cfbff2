"""wrinkle.gl.demodulate / background_from_relax / from_relax / GL.c_bar and
the prefactor options: the synthetic slaved pattern of tests/c/test_gl_demod.c
recovered here from an independent NumPy construction (Psi to 1e-4, energy
to 1e-3), and a relaxed sheet against `wrinkle gl --from DIR --json` (same
C calls, equal to round-off)."""
import numpy as np
import pytest

import wrinkle
from wrinkle import errors, gl, tft

pytestmark = pytest.mark.skipif(not gl.available(),
                                reason="library built without GL")

P = wrinkle.Params(tau=6, bo=27, eps=0.0025 / 27)
MA = 46


def _phi2(r):
    # Lame TFT, unbounded sheet: Phi^2 = ln(L/r) / (Y r), L = tau/2
    return np.log(P.tau / 2.0 / r) / (P.stretch * r)


def _amp(r, th):
    a = 2 * r * np.sqrt(_phi2(r)) / MA * (1 + 0.2 * np.sin(3 * (r - 1.5)))
    return a[:, None] * ((1 + 0.3 * np.cos(3 * th)) * np.exp(2j * th)
                         + 0.2j * np.exp(-5j * th))[None, :]


def test_synthetic_slaved_pattern():
    rin = np.linspace(1.4, 2.6, 241)
    thin = 2 * np.pi * np.arange(256) / 256
    zeta = np.real(_amp(rin, thin) * np.exp(1j * MA * thin)[None, :])
    s = np.linspace(0, 1, 41)
    rgl = 1.5 + s + 0.3 * s * (1 - s) + 1e-4 * np.sin(7 * s)
    rgl[0] = 1.5013
    with gl.Grid(radii=rgl, ntheta=64) as g:
        psi, info = gl.demodulate(g, zeta, rin, carrier=MA)
        assert info.carrier == MA and info.band == MA // 2
        assert abs(info.captured - 1) < 1e-12
        ref = _amp(rgl, g.theta)
        err = np.abs(psi - ref).max() / np.abs(ref).max()
        assert err < 1e-4
        with gl.GL(g, P, carrier=MA) as f:
            e, e0 = f.energy(psi).total, f.energy(ref).total
            assert abs(e - e0) < 1e-3 * abs(e0)
            # C_bar against int 2 pi r 2 sqrt(BK) Phi^2 dr (trapezoid here)
            w = g.weights
            cb = 2 * np.pi * 2 * np.sqrt(P.eps * P.bo) * np.sum(w * rgl * _phi2(rgl))
            assert abs(f.c_bar - cb) < 1e-13 * cb
        psi2, info2 = gl.demodulate(g, zeta, rin)   # automatic carrier
        assert info2.carrier == MA + 2


def test_demodulate_rejections():
    with gl.Grid(radii=np.linspace(1.2, 1.8, 5), ntheta=32) as g:
        z = np.cos(12 * 2 * np.pi * np.arange(64) / 64)[None, :].repeat(11, 0)
        r = np.linspace(1, 2, 11)
        with pytest.raises(ValueError):
            gl.demodulate(g, z, r[:5])
        with pytest.raises(errors.WrinkleError):
            gl.demodulate(g, z, r, carrier=12, band=16)
        with pytest.raises(errors.WrinkleError):
            gl.demodulate(g, np.zeros_like(z), r)


def test_prefactor_options():
    with gl.Grid(nr=12, ntheta=32, r_min=1.8, r_max=2.2) as g, \
            gl.GL(g, P, carrier=MA, um_prefactor="eq10", psi_prefactor="eq16",
                  shear="eq15") as a, \
            gl.GL(g, P, carrier=MA) as b:
        assert a.options["um_prefactor"] == "eq10"
        # the SI forms are the defaults (docs/gl.md, the energy test)
        assert b.options["psi_prefactor"] == "si"
        # the forms of the quadratic-response test (docs/gl.md)
        assert b.options["um_prefactor"] == "si" and b.options["shear"] == "none"
        assert b.options["hoop"] == "nonlocal" and b.options["um_form"] == "exact"
        psi = 0.01 * np.exp(3j * g.theta)[None, :].repeat(12, 0)
        ea, eb = a.energy(psi), b.energy(psi)
        assert abs(eb.u_m - 2 * ea.u_m) < 1e-14 * eb.u_m
        assert abs(eb.u_psi - 0.25 * ea.u_psi) < 1e-14 * ea.u_psi
        with pytest.raises(ValueError):
            gl.GL(g, P, carrier=MA, um_prefactor="b/2")


def test_from_relax_matches_cli(cli, tmp_path):
    d = tmp_path / "run"
    cli("relax", "--tau", 4, "--bond", 10, "--eps", 1e-3, "--rout", 4, "--nr",
        24, "--ntheta", 64, "--seed", 1, "--noise", 1e-3, "--max-steps", 300,
        "--out", d)
    for bg in ("tft", "relax"):
        ref = cli("gl", "--from", d, "--background", bg)
        with wrinkle.Relaxer.from_checkpoint(d / "checkpoint.wrc") as rx:
            g, f, psi, info = gl.from_relax(rx, background=bg)
            with g, f:
                e = f.energy(psi)
                assert info.carrier == ref["carrier"]
                assert info.band == ref["band"]
                for k, v in (("U_m", e.u_m), ("U_psi", e.u_psi),
                             ("U_nonlin", e.u_nonlin), ("total", e.total)):
                    assert v == pytest.approx(ref[k], rel=1e-13, abs=0)
                assert f.c_bar == pytest.approx(ref["C_bar"], rel=1e-13)
