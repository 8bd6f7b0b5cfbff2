"""wrinkle.tft and wrinkle.scales against the C library's own output
(`wrinkle tft --json`, exact to the last bit) and against the closed forms
of docs/theory.md Secs. 2-3 computed here independently."""
import math

import numpy as np
import pytest

import wrinkle
from wrinkle import scales, tft
from conftest import same

EPS = 1e-4 / 27  # sqrt(Bo eps) = 0.01 at Bo = 27

CASES = [
    # (tau, Bo, eps, r_out, extra CLI args)
    (6.0, 27.0, EPS, 12.0, ()),
    (6.0, 27.0, EPS, math.inf, ()),
    (4.0, 1.0, 1e-4, 8.0, ("--stretch", 1000, "--poisson", 0.25)),
    (3.0, 0.5, 2e-5, 5.0, ("--r", "1,1.2,1.4,2,4.5")),
    (1.5, 10.0, 1e-4, 4.0, ()),  # below onset: no wrinkled zone
    # residual state of a defect-free sheet (set A of docs/gl.md)
    (5.0, 12.0, 7.5e-5, 12.0, ("--stretch", 1000, "--residual-m", 27)),
]


def _params(tau, bo, eps, r_out, extra):
    kw = dict(tau=tau, bo=bo, eps=eps, r_out=r_out)
    it = iter(extra)
    for k, v in zip(it, it):
        if k == "--stretch":
            kw["stretch"] = v
        elif k == "--poisson":
            kw["nu"] = v
    return wrinkle.Params(**kw)


def _radii(extra):
    it = iter(extra)
    for k, v in zip(it, it):
        if k == "--r":
            return [float(x) for x in v.split(",")]
    return None


def _residual_m(extra):
    it = iter(extra)
    for k, v in zip(it, it):
        if k == "--residual-m":
            return float(v)
    return None


@pytest.mark.parametrize("case", CASES)
def test_report_equals_cli_json(cli, case):
    tau, bo, eps, r_out, extra = case
    args = ["--tau", repr(tau), "--bond", repr(bo), "--eps", repr(eps),
            "--rout", "inf" if math.isinf(r_out) else repr(r_out), *extra]
    ref = cli("tft", *args)
    p = _params(*case)
    got = wrinkle.tft.report(p, _radii(extra), _residual_m(extra))
    for k, v in ref.items():
        if k == "points":
            continue
        assert same(got[k], v), (k, got[k], v)
    assert len(got["points"]) == len(ref["points"])
    for a, b in zip(got["points"], ref["points"]):
        assert set(a) == set(b)
        for k, v in b.items():
            if k == "zone":
                assert a[k] == v
            else:
                assert same(a[k], v), (k, a["r"], a[k], v)


def test_fields_closed_forms():
    p = wrinkle.Params(tau=6, bo=27, eps=EPS, r_out=math.inf, stretch=1e4,
                       nu=0.3)
    L = tft.extent(p)
    assert L == pytest.approx(3.0, rel=1e-15)
    r = np.linspace(1.0, 6.0, 101)
    f = tft.fields(p, r)
    w = r <= L
    assert np.all(f.zone[w] == tft.ZONE_WRINKLED)
    assert np.all(f.zone[~w] == tft.ZONE_FLAT)
    np.testing.assert_allclose(f.sigma_rr[w], 1 / r[w], rtol=1e-15)
    np.testing.assert_array_equal(f.sigma_tt[w], 0.0)
    np.testing.assert_allclose(f.phi2[w], np.log(L / r[w]) / (1e4 * r[w]),
                               rtol=1e-13, atol=1e-20)
    np.testing.assert_allclose(f.u_r[w], (np.log(r[w] / L) - 0.3) / 1e4,
                               rtol=1e-13)
    # flat zone: A + C/r^2, A - C/r^2 with A = 1/(2L), C = L/2
    A, C = 1 / (2 * L), L / 2
    np.testing.assert_allclose(f.sigma_rr[~w], A + C / r[~w] ** 2, rtol=1e-14)
    np.testing.assert_allclose(f.sigma_tt[~w], A - C / r[~w] ** 2, rtol=1e-13,
                               atol=1e-16)
    # the array call equals the scalar call at every radius
    for i in (0, 37, 80, 100):
        pt = tft.point(p, r[i])
        assert pt == (f.zone[i], f.sigma_rr[i], f.sigma_tt[i], f.u_r[i],
                      f.phi2[i], f.dphi2_dr[i])


def test_fields_keep_shape_and_scalar():
    p = wrinkle.Params(r_out=12)
    r = np.linspace(1, 12, 24).reshape(4, 6)
    f = tft.fields(p, r)
    assert f.sigma_rr.shape == (4, 6) and f.zone.dtype == np.int32
    s = tft.fields(p, 2.0)
    assert np.ndim(s.sigma_rr) == 0
    assert float(s.sigma_rr) == 0.5
    # dPhi^2/dr against a central difference of Phi^2
    h = 1e-6
    fd = (tft.fields(p, 2 + h).phi2 - tft.fields(p, 2 - h).phi2) / (2 * h)
    assert float(s.dphi2_dr) == pytest.approx(fd, rel=1e-6)


def test_finite_extent_and_inverse():
    p = wrinkle.Params(tau=6, r_out=12)
    R, tau = 12.0, 6.0
    L = (R / tau) * (R - math.sqrt(R * R - tau * tau))
    assert tft.extent(p) == pytest.approx(L, rel=1e-14)
    assert tft.tau_from_extent(L, R) == pytest.approx(tau, rel=1e-13)
    assert tft.tau_from_extent(2.5) == 5.0
    assert tft.tau_onset() == 2.0
    assert tft.tau_onset(3.0) == pytest.approx(2 * 9 / 10, rel=1e-15)
    assert tft.threshold(p) == pytest.approx(2 + 4 * 0.01, rel=1e-14)


def test_lame_exact_annulus():
    p = wrinkle.Params(tau=3, r_out=10, nu=0.25, stretch=500)
    r = np.linspace(1, 10, 50)
    lm = tft.lame(p, r)
    C = (1 - 1 / 3) / (1 - 1e-2)
    A = 1 - C
    np.testing.assert_allclose(lm.sigma_rr, A + C / r ** 2, rtol=1e-14)
    np.testing.assert_allclose(lm.sigma_tt, A - C / r ** 2, rtol=1e-13)
    np.testing.assert_allclose(lm.u_r, r * (lm.sigma_tt - 0.25 * lm.sigma_rr)
                               / 500, rtol=1e-13)
    assert lm.sigma_rr[0] == pytest.approx(1.0, rel=1e-15)
    assert lm.sigma_rr[-1] == pytest.approx(1 / 3, rel=1e-14)
    assert tft.lame_point(p, r[7]) == (lm.sigma_rr[7], lm.sigma_tt[7],
                                       lm.u_r[7])


def test_energies_closed_forms():
    tau, R, Y, nu = 4.0, 10.0, 1e3, 0.3
    p = wrinkle.Params(tau=tau, r_out=R, stretch=Y, nu=nu)
    e = tft.energies(p)
    u_lame = -math.pi / Y * ((1 + nu) - 4 / tau + 2 / tau ** 2
                             + (1 - nu) * R * R / tau ** 2)
    u_dom = -math.pi / Y * (math.log(tau / 2) + nu - 0.5
                            + (1 - nu) * R * R / tau ** 2)
    assert e.u_lame == pytest.approx(u_lame, rel=1e-14)
    assert e.u_dom == pytest.approx(u_dom, rel=1e-14)
    assert e.u_dom_eq6 == pytest.approx(-math.pi / Y * (math.log(2) + nu - .5),
                                        rel=1e-14)
    assert tft.energy_eq6(p) == e.u_dom_eq6
    assert e.u_dom < e.u_lame
    # exact values differ from the closed forms at O(R^-2) (docs/theory.md Sec. 2)
    assert abs(e.u_lame_exact / e.u_lame - 1) < 0.01
    assert abs(e.u_dom_exact / e.u_dom - 1) < 0.01


def test_scales_closed_forms():
    p = wrinkle.Params(tau=6, bo=27, eps=EPS, r_out=math.inf)
    B, K = EPS, 27.0
    lb = 2 * math.pi * (B / K) ** 0.25
    assert scales.lambda_bar(p) == pytest.approx(lb, rel=1e-15)
    r = np.linspace(1.0, 2.9, 40)
    np.testing.assert_allclose(scales.m_bar(p, r), r * (K / B) ** 0.25,
                               rtol=1e-15)
    np.testing.assert_allclose(scales.bond_local(p, r), K * r ** 3,
                               rtol=1e-14)
    L = 3.0
    q = 2 * np.sqrt(K * r ** 3) / (3 + 1 / np.log(L / r))
    np.testing.assert_allclose(scales.ell_par_over_lambda(p, r), q,
                               rtol=1e-13)
    np.testing.assert_allclose(scales.ell_par(p, r), q * lb, rtol=1e-13)
    ebc = np.sqrt(B * r)
    np.testing.assert_allclose(scales.ell_bc(p, r), ebc, rtol=1e-14)
    dl = -(1 + 1 / np.log(L / r)) / (2 * r)
    np.testing.assert_allclose(scales.dlogphi(p, r), dl, rtol=1e-13)
    np.testing.assert_allclose(scales.ell_bend(p, r), 1 / (1 / r - dl),
                               rtol=1e-13)
    # Eq. 18 with the Lamé inputs reproduces Eq. 17
    cov = scales.ell_par_covariant(B, K, 1 / r, 1 / r, dl)
    np.testing.assert_allclose(cov, scales.ell_par(p, r), rtol=1e-13)
    # residual hoop stress at m_bar is -2 sqrt(B K) (Eq. 9)
    mb = scales.m_bar(p, 2.0)
    assert scales.residual_hoop(p, 2.0, mb) == pytest.approx(
        -2 * math.sqrt(B * K), rel=1e-13)
    ke = scales.k_eff(p, r)
    np.testing.assert_allclose(ke.k_eff, K + dl ** 2 / r, rtol=1e-13)
    np.testing.assert_allclose(ke.lambda_eff,
                               2 * np.pi * (B / ke.k_eff) ** 0.25, rtol=1e-13)
    np.testing.assert_allclose(scales.bo_critical([3.0, 4.0], 2.0, -4.0),
                               [2.0, 2.0 / 16], rtol=1e-15)


def test_pure_state_and_published_sqrt2():
    p = wrinkle.Params(tau=6, bo=27, eps=EPS, r_out=math.inf)
    ra = 2.4
    ma = round(float(scales.m_bar(p, ra)))
    s = scales.pure_state(p, ra, ma)
    # known inconsistency 1 (docs/theory.md Sec. 3): pi/d = sqrt(2) * Eq. 17
    assert s.half_period / scales.ell_par(p, ra) == pytest.approx(
        math.sqrt(2), rel=1e-12)
    assert s.sigma_tt_abs == pytest.approx(2 * math.sqrt(27 * EPS), rel=1e-14)
    assert s.half_period == pytest.approx(math.pi / s.d, rel=1e-15)
    phi = math.sqrt(math.log(3.0 / ra) / (1e4 * ra))
    assert s.c == pytest.approx(math.sqrt(8) * ra / ma * phi, rel=1e-13)
    th = np.linspace(0, 0.1, 7)
    v = s.value(ra + 0.01, th, sign=-1)
    ref = s.c * np.exp(-s.kappa * 0.01) * np.cos(s.d * ra * th)
    np.testing.assert_allclose(v, ref, rtol=1e-13, atol=1e-300)


def test_predictions_table():
    p = wrinkle.Params(tau=6, bo=27, eps=EPS, r_out=12)
    r = np.array([1.0, 2.0, 3.0, 5.0])
    t = scales.predictions(p, r)
    assert np.isnan(t.ell_par[3]) and np.isfinite(t.ell_par[:3]).all()
    np.testing.assert_array_equal(t.ell_par[:3], scales.ell_par(p, r[:3]))
    np.testing.assert_array_equal(t.m_bar, scales.m_bar(p, r))


def test_extent_residual_against_scipy_root():
    """wr_tft_extent_residual against a brentq root of the matching
    conditions written out here (docs/theory.md Sec. 8.1), the values pinned
    there, and the CLI's L_residual."""
    from scipy.optimize import brentq

    def root(tau, R, s):
        def f(L):
            srr = (1 - s * (L - 1)) / L
            return 0.5 * (srr - s) + 0.5 * L * L * (srr + s) / R ** 2 - 1 / tau
        return brentq(f, 1 + 1e-12, R * (1 - 1e-12), xtol=1e-15, rtol=1e-15)

    for tau, R, sbe, pinned in [(6, 12, 0.01, 2.8907), (6, 12, 0.03, 2.4345),
                                (5, 10, 0.04, 2.0062)]:
        p = wrinkle.Params(tau=tau, bo=30, sqrt_bo_eps=sbe, r_out=R)
        L = tft.extent_residual(p)
        assert L == pytest.approx(root(tau, R, 2 * sbe), rel=1e-12)
        assert abs(L - pinned) < 5e-5
        assert tft.extent_residual(p, 0.0) == pytest.approx(tft.extent(p),
                                                             rel=1e-14)
    p = wrinkle.Params(tau=6, bo=30, sqrt_bo_eps=0.01, r_out=12)
    assert tft.extent_residual(p, 0.0) == pytest.approx(3.2154, abs=5e-5)
    with pytest.raises(ValueError):
        tft.extent_residual(wrinkle.Params(tau=1.5, bo=30, eps=1e-5,
                                           r_out=12))


def test_ell_par_eq17_with_an_extent():
    """scales.ell_par_over_lambda_eq17: with the TFT extent it is Eq. 17 as
    published; with the residual-state extent it is the closed form
    2 sqrt(Bo r^3) / (3 + 1/ln(L_res/r)) computed here; NaN beyond L."""
    p = wrinkle.Params(tau=6, bo=27, sqrt_bo_eps=0.01, r_out=12)
    r = np.array([1.0, 1.5, 2.4])
    np.testing.assert_allclose(scales.ell_par_over_lambda_eq17(p, r),
                               scales.ell_par_over_lambda(p, r), rtol=1e-13)
    L_res = tft.extent_residual(p)
    want = 2 * np.sqrt(27 * r ** 3) / (3 + 1 / np.log(L_res / r))
    np.testing.assert_allclose(scales.ell_par_over_lambda_eq17(p, r, L_res),
                               want, rtol=1e-13)
    assert np.isnan(scales.ell_par_over_lambda_eq17(p, 3.0, L_res))
