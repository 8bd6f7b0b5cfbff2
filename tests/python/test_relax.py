"""wrinkle.Relaxer against `wrinkle relax --json` (bit for bit on a small
case) and independent checks: the Lamé initial state has the exact
finite-annulus stresses (tft.lame), the gradient equals central
differences, a callback stops the run and its exception propagates,
checkpoints resume bit-identically, the files load in numpy and VTK."""
import math
import os

import numpy as np
import pytest

import wrinkle
from wrinkle import errors, relax, tft

pytestmark = pytest.mark.skipif(not relax.available(),
                                reason="library built without the relaxer")

P = wrinkle.Params(tau=6, bo=30, eps=3e-5, r_out=12, stretch=1e3, nu=0.3)
SMALL = dict(nr=24, ntheta=64)


def test_matches_cli_bit_for_bit(cli, tmp_path):
    ref = cli("relax", "--tau", 6, "--bond", 30, "--eps", 3e-5, "--stretch",
              1e3, "--rout", 12, "--nr", 24, "--ntheta", 64, "--max-steps",
              200, "--out", tmp_path / "o")
    with relax.Relaxer(P, **SMALL) as rx:
        res = rx.run(max_steps=200)
        assert res.stop == "steps" and ref["status"] == "max_steps"
        assert res.steps == ref["steps"] == 200
        assert res.energy._asdict() == ref["energy"]
        assert res.force_inf == ref["force_inf"]
        m = rx.measure()
        ex = rx.extent()
        # one L_measured: the CLI's is the analysis extent (null: no wrinkles)
        same = (lambda a, b: (b is None and math.isnan(a)) or a == b)
        assert same(ex.L_measured, ref["L_measured"])
        assert same(ex.L_fit, ref["L_fit"])
        assert m.zeta_max == ref["zeta_max"]
        assert ref["L_tft"] == tft.extent(P)
        assert ref["L_residual"] == tft.extent_residual(P)
        r = rx.radii
        with rx.analysis() as an:
            md = an.wrinkle_number(np.ascontiguousarray(rx.zeta)).m_dom
        got = {float(a): float(b) for a, b in zip(r, md)}
        for rr, mm in ref["m_of_r"]:
            assert got[rr] == mm
        s = rx.state()
        for k in ("zeta", "u_r", "u_theta"):
            assert np.array_equal(np.load(tmp_path / "o" / (k + ".npy")),
                                  getattr(s, k))
        assert np.array_equal(np.load(tmp_path / "o" / "radii.npy"), r)


def test_lame_initial_state_has_exact_stresses():
    with relax.Relaxer(P.replace(tau=3), zeta_noise=0.0, nr=200,
                       ntheta=8) as rx:
        st = rx.stresses()
        lm = tft.lame(P.replace(tau=3), st.r)
        np.testing.assert_allclose(st.sigma_rr, lm.sigma_rr, rtol=1e-3)
        np.testing.assert_allclose(st.sigma_tt, lm.sigma_tt, rtol=1e-3,
                                   atol=1e-3 * np.abs(lm.sigma_rr).max())
        assert rx.options["zeta_noise"] == 0.0
        assert rx.params == P.replace(tau=3)


def test_gradient_by_central_differences():
    with relax.Relaxer(P, nr=10, ntheta=16, zeta_noise=1e-3) as rx:
        s = rx.state()
        e, g = rx.energy(s, gradient=True)
        assert e.total == pytest.approx(e.stretch + e.bend + e.substrate +
                                        e.boundary, rel=1e-12)
        rng = np.random.default_rng(1)
        for field in range(3):
            for _ in range(4):
                i, j = rng.integers(1, 9), rng.integers(16)
                h = 1e-6
                a = [x.copy() for x in s]
                b = [x.copy() for x in s]
                a[field][i, j] += h
                b[field][i, j] -= h
                fd = (rx.energy(relax.State(*a)).total -
                      rx.energy(relax.State(*b)).total) / (2 * h)
                assert g[field][i, j] == pytest.approx(
                    fd, rel=1e-5, abs=1e-7 * np.abs(g[field]).max())


def test_callback_stop_exception_and_progress(capsys):
    with relax.Relaxer(P, **SMALL) as rx:
        res = rx.run(max_steps=1000, callback=lambda i: i.step >= 10,
                     record_every=1)
        assert res.stop == "monitor" and res.status == errors.ESTOPPED
        assert res.steps == 10
        assert [i.step for i in res.infos] == list(range(1, 11))

        def boom(info):
            if info.step == 13:
                raise KeyError("inside the monitor")
        with pytest.raises(KeyError, match="inside the monitor"):
            rx.run(max_steps=1000, callback=boom)
        assert rx.state().zeta.shape == rx.shape   # still consistent
        res = rx.run(max_steps=30, progress=True)
        assert res.steps == 30
        assert "relax: step 30" in capsys.readouterr().err


def test_checkpoint_resumes_bit_identically(tmp_path):
    ck = tmp_path / "c.wrc"
    with relax.Relaxer(P, **SMALL) as a:
        a.run(max_steps=20)
        a.checkpoint(ck)
        a.run(max_steps=40)
        want = a.state()
    with relax.Relaxer.from_checkpoint(ck) as b:
        b.run(max_steps=40)
        got = b.state()
    for x, y in zip(want, got):
        assert np.array_equal(x, y)
    data = bytearray(ck.read_bytes())
    data[len(data) // 2] ^= 0xFF
    bad = tmp_path / "bad.wrc"
    bad.write_bytes(bytes(data))
    with pytest.raises(wrinkle.WrinkleFormatError):
        relax.Relaxer.from_checkpoint(bad)
    with pytest.raises(OSError):
        relax.Relaxer.from_checkpoint(tmp_path / "missing.wrc")


def test_save_files_load(tmp_path):
    with relax.Relaxer(P, **SMALL) as rx:
        rx.run(max_steps=5)
        rx.save(tmp_path / "run")
        for k in ("zeta", "u_r", "u_theta"):
            assert np.load(tmp_path / "run" / (k + ".npy")).shape == rx.shape
        h = rx.history()
        assert h.step.size >= 1 and h.step[-1] <= 5
        assert np.isfinite(h.total).all()
        text = (tmp_path / "run" / "energy.csv").read_text().splitlines()
        assert len(text) - 1 >= len(h.step)    # the CSV adds the current step
    vtk = pytest.importorskip("vtk")
    rd = vtk.vtkXMLStructuredGridReader()
    rd.SetFileName(str(tmp_path / "run" / "sheet.vts"))
    rd.Update()
    out = rd.GetOutput()
    assert out.GetNumberOfPoints() == (SMALL["ntheta"] + 1) * SMALL["nr"]
    assert out.GetPointData().GetArray("zeta") is not None


def test_rejections():
    with pytest.raises(ValueError) as ei:
        relax.Relaxer(P.replace(r_out=math.inf), **SMALL)
    assert ei.value.status == errors.EDOMAIN
    with pytest.raises(ValueError, match="nr"):
        relax.Relaxer(P, nr=2, ntheta=64)
    with pytest.raises(ValueError, match="integrator must be one of"):
        relax.Relaxer(P, integrator="verlet")
    with pytest.raises(TypeError):
        relax.Relaxer(P, no_such=1)
    rx = relax.Relaxer(P, **SMALL)
    with pytest.raises(ValueError, match="shape"):
        rx.set_state(np.zeros((3, 3)), np.zeros((3, 3)), np.zeros((3, 3)))
    z = rx.zeta
    z[0, 0] = math.nan
    s = rx.state()
    with pytest.raises(ValueError, match="finite|nan"):
        rx.set_state(s.u_r, s.u_theta, z)
    with pytest.raises(ValueError, match="etol_window|window"):
        rx.run(max_steps=10, etol_window=0)
    rx.close()
    with pytest.raises(ValueError, match="closed"):
        rx.run(max_steps=1)


def test_precond_options_by_name(cli, tmp_path):
    """precond takes the library's names (relax_precond: "none", "linear",
    the default, "hoop") and precond_every the refresh interval, as
    `wrinkle relax --precond/--precond-every`: same steps and energy, bit
    for bit."""
    assert list(relax.PRECONDS) == ["none", "linear", "hoop"]
    assert relax.default_options()["precond"] == "linear"
    ref = cli("relax", "--tau", 6, "--bond", 30, "--eps", 3e-5, "--stretch",
              1e3, "--rout", 12, "--nr", 24, "--ntheta", 64, "--max-steps",
              50, "--precond", "none", "--out", tmp_path / "o")
    assert ref["precond"] == "none" and ref["precond_refreshes"] == 0
    with relax.Relaxer(P, precond="NONE", precond_every=7, **SMALL) as rx:
        o = rx.options
        assert o["precond"] == "none" and o["precond_every"] == 7
        res = rx.run(max_steps=50)
        assert res.energy._asdict() == ref["energy"]
    with relax.Relaxer(P, precond="linear", precond_every=7, **SMALL) as rx:
        assert rx.options["precond"] == "linear"
        res = rx.run(max_steps=15)
        assert res.precond_refreshes >= 2  # at steps 0, 7 and 14
    with pytest.raises(ValueError, match="precond must be one of none, linear"):
        relax.Relaxer(P, precond="jacobi")
    with pytest.raises(ValueError, match="precond_every"):
        relax.Relaxer(P, precond_every=0)


def test_bending_by_name(cli, tmp_path):
    """bending takes the library's names ("kirchhoff", the default, and
    "laplacian"), as `wrinkle relax --bending`: the same run bit for bit;
    the two forms give different bending energies of one state."""
    assert list(relax.BENDINGS) == ["kirchhoff", "laplacian"]
    assert relax.default_options()["bending"] == "kirchhoff"
    ref = cli("relax", "--tau", 6, "--bond", 30, "--eps", 3e-5, "--stretch",
              1e3, "--rout", 12, "--nr", 24, "--ntheta", 64, "--max-steps",
              30, "--bending", "laplacian", "--out", tmp_path / "o")
    assert ref["bending"] == "laplacian"
    with relax.Relaxer(P, bending="Laplacian", **SMALL) as lap, \
            relax.Relaxer(P, **SMALL) as kir:
        assert lap.options["bending"] == "laplacian"
        assert kir.options["bending"] == "kirchhoff"
        res = lap.run(max_steps=30)
        assert res.energy._asdict() == ref["energy"]
        s = lap.state()
        assert lap.energy(s).bend != kir.energy(s).bend
    with pytest.raises(ValueError, match="bending must be one of kirchhoff"):
        relax.Relaxer(P, bending="plate")


def test_eliminate_inplane_minimises_over_u():
    """After eliminate_inplane the in-plane gradient vanishes and the energy
    is the minimum over u: any in-plane change raises it."""
    with relax.Relaxer(P, **SMALL) as rx:
        rx.run(max_steps=40)
        s = rx.state()
        rng = np.random.default_rng(3)
        rx.set_state(s.u_r + 1e-4 * rng.standard_normal(rx.shape), s.u_theta,
                     1.5 * s.zeta)
        res = rx.eliminate_inplane()
        assert res < 1e-9
        e, g = rx.energy(gradient=True)
        assert np.abs(g.u_r).max() < 1e-9 and np.abs(g.u_theta).max() < 1e-9
        t = rx.state()
        for d in (1e-4, -1e-4):
            bumped = t._replace(u_r=t.u_r + d * np.cos(np.arange(rx.ntheta)))
            assert rx.energy(bumped).total > e.total
    with relax.Relaxer(P, precond="none", **SMALL) as rx:
        with pytest.raises(ValueError, match="preconditioner"):
            rx.eliminate_inplane()


def test_refined_is_the_cli_multilevel(cli, tmp_path):
    """Relaxer.refined (wr_relax_create_from) from the coarse level of
    resolution_level (wr_relax_resolution_level) is `wrinkle relax
    --multilevel 2`, bit for bit: 50 steps on 12 x 32, then 50 on 24 x 64."""
    assert relax.resolution_level(24, 64, 1) == (12, 32)
    assert relax.resolution_level(106, 96, 3) == (14, 12)
    with pytest.raises(ValueError):
        relax.resolution_level(24, 64, 2)  # 6 radii: below the relaxer's 8
    ref = cli("relax", "--tau", 6, "--bond", 30, "--eps", 3e-5, "--stretch",
              1e3, "--rout", 12, "--nr", 24, "--ntheta", 64, "--max-steps",
              50, "--multilevel", 2, "--out", tmp_path / "o")
    with relax.Relaxer(P, nr=12, ntheta=32) as c:
        c.run(max_steps=50)
        with c.refined(24, 64) as f:
            assert f.shape == (24, 64) and f.params == c.params
            res = f.run(max_steps=50)
    assert ref["steps"] == 100 and (ref["nr"], ref["ntheta"]) == (24, 64)
    assert res.energy._asdict() == ref["energy"]


def test_same_automatic_grid_as_the_cli(tmp_path):
    """One resolution rule (wr_relax_resolution) for `wrinkle relax` and
    Relaxer: the README's case gets 106 x 96 in both."""
    import re
    import subprocess
    from conftest import tool_path
    q = wrinkle.Params(tau=4, bo=1, eps=1e-4, r_out=8)
    assert relax.resolution(q) == (106, 96)
    with relax.Relaxer(q) as rx:
        assert rx.shape == (106, 96)
    t = tool_path()
    if t is None:
        pytest.skip("bin/wrinkle not built")
    p = subprocess.run([t, "relax", "--tau", "4", "--bond", "1", "--eps",
                        "1e-4", "--rout", "8", "--max-steps", "0", "--out",
                        str(tmp_path / "o")], capture_output=True, text=True)
    assert re.search(r"grid 106 x 96", p.stdout), p.stdout + p.stderr


def test_refined_grid_carries_the_state():
    """Relaxer.refined (wr_relax_create_from): twice the grid by default,
    the state carried over (same energy scale), and it relaxes further."""
    p = wrinkle.Params(tau=3.0, bo=5.0, eps=1e-3, stretch=100.0, r_out=3.0)
    with relax.Relaxer(p, nr=16, ntheta=32) as rx:
        rx.run(max_steps=200)
        e0 = rx.energy().total
        with rx.refined() as fine:
            assert fine.shape == (31, 64)
            e1 = fine.energy().total
            assert abs(e1 - e0) < 0.05 * abs(e0)
            res = fine.run(max_steps=50)
            assert res.steps == 50 or res.status_name.startswith("converged")


def test_precond_option_and_plain_path():
    """precond="none" is the diagonal-mass FIRE path, "linear" the default;
    both relax the axisymmetric sheet to the same energy."""
    p = wrinkle.Params(tau=3.0, bo=5.0, eps=1e-3, stretch=100.0, r_out=3.0)
    e = {}
    for pc in ("none", "linear"):
        with relax.Relaxer(p, nr=24, ntheta=16, zeta_noise=0.0, init="zero",
                           precond=pc) as rx:
            assert rx.options["precond"] == pc
            assert rx.options["integrator"] == ("fire" if pc == "none"
                                                else "damped")
            rx.run(ftol=1e-9, etol=0.0, max_steps=100000)
            e[pc] = rx.energy().total
    assert abs(e["none"] - e["linear"]) <= 1e-8 * abs(e["none"])
    with pytest.raises(ValueError):
        relax.Relaxer(p, nr=24, ntheta=16, precond="cholesky")


SMALL_CASE = wrinkle.Params(tau=3, bo=5, eps=1e-3, r_out=3)


def test_convergence_needs_force_and_energy(cli, tmp_path):
    """The default rule (the library's, `--converge both`): a small case
    whose force falls below 1e-4 after a few hundred steps runs on until
    the energy change over the last 1000 steps is <= 1e-6 too, and its
    result names both; converge="either" stops at the force.  Both equal
    the CLI bit for bit, status and stop included."""
    args = ("relax", "--tau", 3, "--bond", 5, "--eps", 1e-3, "--rout", 3,
            "--nr", 24, "--ntheta", 32, "--noise", 1e-3)
    ref_b = cli(*args, "--out", tmp_path / "b")
    ref_e = cli(*args, "--converge", "either", "--out", tmp_path / "e")
    opts = dict(nr=24, ntheta=32, zeta_noise=1e-3)
    with relax.Relaxer(SMALL_CASE, **opts) as rx:
        b = rx.run()
    with relax.Relaxer(SMALL_CASE, **opts) as rx:
        e = rx.run(converge="either")
    with relax.Relaxer(SMALL_CASE, **opts) as rx:
        e2 = rx.run(require_both=False)
    assert b.converged and b.status_name == "WR_OK"
    assert b.run_status == "converged" and b.stop == "force_and_energy"
    assert b.criteria == {"force", "energy"}
    assert b.steps >= 1000 and b.force_inf <= 1e-4
    assert b.energy_change <= 1e-6
    assert e.converged and e.stop == "force" and e.criteria == {"force"}
    assert e.steps < 1000 < b.steps and math.isinf(e.energy_change)
    assert (e2.steps, e2.stop) == (e.steps, e.stop)
    for res, ref in ((b, ref_b), (e, ref_e)):
        assert (res.run_status, res.stop) == (ref["status"], ref["stop"])
        assert res.steps == ref["steps"]
        assert res.energy._asdict() == ref["energy"]
    # below the window the default cannot converge, though the force holds
    with relax.Relaxer(SMALL_CASE, **opts) as rx:
        s = rx.run(max_steps=900)
    assert not s.converged and s.run_status == "max_steps"
    assert s.stop == "steps" and s.criteria == frozenset()
    assert s.force_inf <= 1e-4
    with relax.Relaxer(SMALL_CASE, **opts) as rx:
        with pytest.raises(ValueError, match="converge"):
            rx.run(converge="neither")


def test_max_steps_counts_all_steps_across_resumes(tmp_path):
    ck = tmp_path / "c.wrc"
    with relax.Relaxer(P, **SMALL) as a:
        a.run(max_steps=20)
        a.checkpoint(ck)
    with relax.Relaxer.from_checkpoint(ck) as b:
        res = b.run(max_steps=50)
    assert (res.steps, res.steps_run) == (50, 30)


def test_save_refuses_a_run_directory_unless_overwrite(tmp_path):
    with relax.Relaxer(P, **SMALL) as rx:
        rx.run(max_steps=3)
        rx.save(tmp_path / "run")
        before = (tmp_path / "run" / "zeta.npy").read_bytes()
        rx.run(max_steps=10)
        with pytest.raises(FileExistsError, match="holds the outputs"):
            rx.save(tmp_path / "run")
        assert (tmp_path / "run" / "zeta.npy").read_bytes() == before
        rx.save(tmp_path / "run", overwrite=True)
        assert (tmp_path / "run" / "zeta.npy").read_bytes() != before
        (tmp_path / "other").mkdir()
        (tmp_path / "other" / "notes.txt").write_text("x")
        rx.save(tmp_path / "other")            # no run in it: fine
        (tmp_path / "file").write_text("x")
        with pytest.raises(NotADirectoryError):
            rx.save(tmp_path / "file", overwrite=True)


def test_relaxer_takes_the_cli_names():
    """Relaxer(tau=.., bond=.., sqrt_bo_eps=.., rout=.., noise=..): the
    sheet by Params' keywords (r_out 10 by default, as `wrinkle relax`) and
    noise for zeta_noise, as the CLI spells them."""
    with relax.Relaxer(tau=6, bond=30, eps=3e-5, rout=12, stretch=1e3,
                       poisson=0.3, noise=0.0, **SMALL) as rx:
        assert rx.params == P and rx.options["zeta_noise"] == 0.0
    with relax.Relaxer(tau=6, bond=30, eps=3e-5, **SMALL) as rx:
        assert rx.params.r_out == 10
    with pytest.raises(TypeError):
        relax.Relaxer(P, tau=5, **SMALL)
    with pytest.raises(TypeError):
        relax.Relaxer(P, noise=0.1, zeta_noise=0.1, **SMALL)
