"""wrinkle.Grid / wrinkle.GL against `wrinkle gl --json` (bit for bit: same
C calls in the same order) and against independent values: trapezoid
weights, spectral d_theta of e^{i n theta}, the slaved amplitude
2 r Phi / m_a from the TFT fields, gradients by finite differences computed
here; a Python callback stops L-BFGS and an exception in it propagates."""
import math

import numpy as np
import pytest

import wrinkle
from wrinkle import errors, gl, scales, tft

pytestmark = pytest.mark.skipif(not gl.available(),
                                reason="library built without GL")

EPS = 3.7037037037037037e-06
P = wrinkle.Params(tau=6, bo=27, eps=EPS)
CASE = dict(rmin=2.2, rmax=2.6, nr=24, ntheta=256)


def _setup(nr=CASE["nr"], nt=CASE["ntheta"], carrier=None, **opts):
    g = gl.Grid(nr=nr, ntheta=nt, r_min=CASE["rmin"], r_max=CASE["rmax"])
    if carrier is None:
        carrier = int(round(float(scales.m_bar(P, 0.5 * (CASE["rmin"] +
                                                         CASE["rmax"])))))
    return g, gl.GL(g, P, carrier=carrier, **opts)


def _energy_dict(e):
    return {"U_m": e.u_m, "U_psi": e.u_psi, "U_nonlin": e.u_nonlin,
            "total": e.total}


def test_matches_cli_bit_for_bit(cli, tmp_path):
    out = tmp_path / "psi.npy"
    ref = cli("gl", "--tau", 6, "--bond", 27, "--eps", repr(EPS), "--rmin",
              2.2, "--rmax", 2.6, "--nr", 24, "--ntheta", 256, "--max-evals",
              600, "--noise", 0.01, "--seed", 3, "--gradcheck", "--out", out)
    g, f = _setup()
    with g, f:
        assert f.carrier == ref["carrier"]
        psi = f.init_random(0.01 * f.psi_scale, seed=3,
                            add_to=f.init_slaved())
        assert _energy_dict(f.energy(psi)) == ref["initial_energy"]
        x = f.init_random(f.psi_scale, seed=3 + 7919, add_to=f.init_slaved())
        assert f.gradcheck(x, 256, seed=3) == ref["gradcheck_max_rel_err"]
        res = f.minimize(psi, max_evals=600, ftol_rel=1e-12, xtol_rel=1e-10,
                         lbfgs_pairs=10)
        assert res.status_name == "WR_OK" and ref["status"] == "ok"
        assert _energy_dict(res.energy) == ref["energy"]
        assert (res.iterations, res.evaluations) == (ref["iterations"],
                                                     ref["evaluations"])
        assert res.grad_inf == ref["grad_inf"]
        assert res.nlopt_result == ref["nlopt_result"]
        assert list(f.winding(res.psi)) == ref["winding"]
        assert len(f.defects(res.psi)) == ref["defect_count"]
        mod = f.modulation_length(res.psi)
        r = g.radii
        assert [[a, b] for a, b in zip(r, mod.ell) if np.isfinite(b)] == \
            ref["ell_par_measured"]          # the CLI lists finite rings
        con = [b for a, b in ref["modulation_contrast"]]
        np.testing.assert_allclose(mod.contrast, np.array(con, float),
                                   rtol=1e-12, atol=1e-14)  # summation order
        eq17 = f.ell_par_eq17()
        assert [[a, b] for a, b in zip(r, eq17) if np.isfinite(b)] == \
            ref["ell_par_eq17"]
        assert np.array_equal(np.load(out), res.psi)
        assert np.array_equal(g.load_psi(out), res.psi)


def test_grid_against_independent_values():
    radii = np.array([1.0, 1.1, 1.3, 1.6, 2.0])
    with gl.Grid(radii=radii, ntheta=16) as g:
        np.testing.assert_array_equal(g.radii, radii)
        h = np.diff(radii)
        w = np.concatenate([[h[0] / 2], (h[:-1] + h[1:]) / 2, [h[-1] / 2]])
        np.testing.assert_allclose(g.weights, w, rtol=1e-15)
        assert g.qtheta == pytest.approx(2 * math.pi / 16, rel=1e-15)
        np.testing.assert_allclose(g.theta, 2 * np.pi * np.arange(16) / 16,
                                   rtol=1e-15)
        assert g.integrate(np.ones(g.shape)) == pytest.approx(
            2 * math.pi * 1.0, rel=1e-14)
        th = g.theta
        psi = np.tile(np.exp(3j * th), (5, 1))
        np.testing.assert_allclose(g.dtheta(psi), 3j * psi, atol=1e-12)
        psi2 = psi.copy()
        assert g.dtheta(psi2, out=psi2) is psi2       # in place
        np.testing.assert_allclose(psi2, 3j * psi, atol=1e-12)
    with gl.Grid(nr=3, ntheta=8, r_min=1, r_max=2, sector=4) as g:
        assert g.sector == 4
        np.testing.assert_allclose(g.theta, (np.pi / 2) * np.arange(8) / 8,
                                   rtol=1e-15)


def test_slaved_field_and_background():
    g, f = _setup(nr=8, nt=64)
    with g, f:
        psi = f.init_slaved()
        r = g.radii
        phi = np.sqrt(tft.fields(P, r).phi2)
        np.testing.assert_allclose(np.abs(psi),
                                   (2 * r * phi / f.carrier)[:, None] *
                                   np.ones((1, 64)), rtol=1e-14)
        bg = f.background()
        np.testing.assert_allclose(bg.sigma_rr, 1 / r, rtol=1e-15)
        np.testing.assert_allclose(bg.m_bar, scales.m_bar(P, r), rtol=1e-15)
        np.testing.assert_allclose(bg.sigma_tt_abs,
                                   2 * math.sqrt(27 * EPS), rtol=1e-14)
        # a functional from the same background arrays is the same energy
        psi = f.init_random(f.psi_scale, seed=5, add_to=psi)
        custom = dict(B=EPS, K=27.0, Y=1e4, **bg._asdict())
        with gl.GL.from_background(g, custom, carrier=f.carrier) as f2:
            assert f2.energy(psi) == f.energy(psi)
        e = f.energy(psi)
        assert e.total == pytest.approx(e.u_m + e.u_psi + e.u_nonlin,
                                        rel=1e-14)
        assert sum(f.term(t, psi) for t in ("m", "psi", "nonlin")) == \
            pytest.approx(e.total, rel=1e-14)


def test_gradient_by_central_differences():
    g, f = _setup(nr=6, nt=32, hoop="pointwise", um_form="exact")
    with g, f:
        psi = f.init_random(f.psi_scale, seed=2, add_to=f.init_slaved())
        e, grad = f.energy_and_gradient(psi)
        rng = np.random.default_rng(0)
        h = 1e-5 * f.psi_scale
        for _ in range(12):
            i, j = rng.integers(6), rng.integers(32)
            for unit, part in ((1.0, grad.real), (1j, grad.imag)):
                a, b = psi.copy(), psi.copy()
                a[i, j] += unit * h
                b[i, j] -= unit * h
                fd = (f.energy(a).total - f.energy(b).total) / (2 * h)
                assert part[i, j] == pytest.approx(fd, rel=1e-5,
                                                   abs=1e-9 * abs(grad).max())
        assert f.options["hoop"] == "pointwise"
        assert f.options["um_form"] == "exact"


def test_callback_stops_and_exceptions_propagate():
    g, f = _setup(nr=12, nt=128)
    with g, f:
        psi0 = f.init_random(0.05 * f.psi_scale, seed=1,
                             add_to=f.init_slaved())
        seen = []

        def stop_at_5(info):
            seen.append(info)
            return info.iteration >= 5
        res = f.minimize(psi0, max_evals=1000, callback=stop_at_5, record=True)
        assert res.stopped and res.status == errors.ESTOPPED
        assert res.status_name == "WR_ESTOPPED"
        assert seen[-1].iteration == 5 and res.iterations == 5
        assert [h.iteration for h in res.history] == [s.iteration
                                                      for s in seen]
        en = [s.energy for s in seen]
        assert all(b <= a for a, b in zip(en, en[1:]))
        assert res.energy.total <= f.energy(psi0).total
        with pytest.raises(wrinkle.WrinkleStopped):
            res.raise_for_status()

        class Boom(Exception):
            pass

        def explode(info):
            if info.iteration == 3:
                raise Boom("from the callback")
        with pytest.raises(Boom, match="from the callback"):
            f.minimize(psi0, max_evals=1000, callback=explode)

        def ctrl_c(info):
            raise KeyboardInterrupt
        with pytest.raises(KeyboardInterrupt):
            f.minimize(psi0, max_evals=1000, callback=ctrl_c)
        # in place: copy=False updates the caller's array
        x = psi0.copy()
        r2 = f.minimize(x, max_evals=50, copy=False)
        assert r2.psi is x and not np.array_equal(x, psi0)


def test_rejections():
    with pytest.raises(ValueError, match="r_min"):
        gl.Grid(nr=4, ntheta=16, r_min=2, r_max=1)
    with pytest.raises(ValueError, match="strictly increasing"):
        gl.Grid(radii=[1, 1, 2], ntheta=16)
    g = gl.Grid(nr=4, ntheta=16, r_min=1.1, r_max=1.5)
    with pytest.raises(ValueError, match="carrier"):
        gl.GL(g, P, carrier=0)
    with pytest.raises(TypeError):
        gl.GL(g, P)
    with pytest.raises(ValueError, match="hoop must be one of"):
        gl.GL(g, P, carrier=50, hoop="round")
    far = gl.Grid(nr=4, ntheta=16, r_min=1.1, r_max=30)
    with pytest.raises(ValueError) as ei:
        gl.GL(far, P.replace(r_out=12), carrier=50)
    assert ei.value.status in (errors.EDOMAIN, errors.EINVAL)
    f = gl.GL(g, P, carrier=50)
    with pytest.raises(ValueError, match="shape"):
        f.energy(np.zeros((3, 16), complex))
    bad = f.init_slaved()
    bad[1, 2] = complex(math.nan, 0)
    with pytest.raises(wrinkle.WrinkleError):
        f.energy(bad)
    del g                      # the functional keeps its grid alive
    assert np.isfinite(f.energy(f.init_slaved()).total)
    g2 = gl.Grid(nr=4, ntheta=16, r_min=1.1, r_max=1.5)
    f2 = gl.GL(g2, P, carrier=50)
    g2.close()                 # deferred: f2 still uses the C grid
    assert not g2.closed and np.isfinite(f2.energy(f2.init_slaved()).total)
    f2.close()                 # the last user closes the grid too
    assert g2.closed
    f.close()
    with pytest.raises(ValueError, match="closed"):
        f.energy(bad)


def test_npy_round_trip(tmp_path):
    g, f = _setup(nr=5, nt=16)
    with g, f:
        psi = f.init_random(1.0, seed=9)
        g.save_psi(tmp_path / "p.npy", psi)
        assert np.array_equal(np.load(tmp_path / "p.npy"), psi)
        assert np.array_equal(np.load(tmp_path / "p_r.npy"), g.radii)
        assert np.array_equal(g.load_psi(tmp_path / "p.npy"), psi)
        np.save(tmp_path / "q.npy", np.zeros((4, 16), complex))
        with pytest.raises(ValueError, match="shape|4"):
            g.load_psi(tmp_path / "q.npy")


def test_old_minimize_names_are_deprecated():
    g, f = _setup()
    psi = f.init_slaved()
    with pytest.warns(DeprecationWarning, match="maxeval is deprecated; use max_evals"):
        a = f.minimize(psi, maxeval=5, memory=4)
    b = f.minimize(psi, max_evals=5, lbfgs_pairs=4)
    assert a.evaluations == b.evaluations and a.energy == b.energy
    with pytest.raises(TypeError):
        f.minimize(psi, no_such=1)
