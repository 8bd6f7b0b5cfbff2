"""wrinkle.tft.residual (include/wrinkle/residual.h) against an independent
construction written here: closed forms of the zone for constant m and
constant s, the extent by scipy's brentq, and E_res = U_stretch - W +
int s Phi^2 dA by scipy.integrate.quad (adaptive Gauss-Kronrod, not the
library's fixed Gauss-Legendre rule); s = 0 against the TFT state."""
import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq

import wrinkle
from wrinkle import tft


def _p(tau, bo, sbe, r_out=12.0):
    return wrinkle.Params(tau=tau, bo=bo, sqrt_bo_eps=sbe, r_out=r_out,
                          stretch=1e3, nu=0.3)


class Reference:
    """The residual state for constant m (or constant s if m is None)."""

    def __init__(self, p, m=None, s=None):
        self.p, eps, bo = p, p.eps, p.bo
        if m is None:
            s0 = 2 * math.sqrt(bo * eps) if s is None else s
            self.s = lambda r: s0
            self.I = lambda r: s0 * (r - 1)
            self.K = lambda r: s0 * (r * math.log(r) - r + 1)
        else:
            m2 = m * m
            self.s = lambda r: eps * m2 / r ** 2 + bo * r ** 2 / m2
            self.I = lambda r: eps * m2 * (1 - 1 / r) + bo * (r ** 3 - 1) / (
                3 * m2)
            self.K = lambda r: (eps * m2 * (1 - (math.log(r) + 1) / r)
                                + bo / m2 * (r ** 3 * math.log(r) / 3
                                             - r ** 3 / 9 + 1 / 9))
        R, tau = p.r_out, p.tau

        def match(L):
            srr, s_ = (1 - self.I(L)) / L, self.s(L)
            return 0.5 * (srr - s_) + 0.5 * L * L * (srr + s_) / R ** 2 - 1 / tau

        self.L = L = brentq(match, 1.0, tft.extent(p), xtol=1e-15,
                            rtol=1e-15)
        srr = (1 - self.I(L)) / L
        self.A = 0.5 * (srr - self.s(L))
        self.C = 0.5 * L * L * (srr + self.s(L))
        self.uL = L * (-self.s(L) - p.nu * srr) / p.stretch

    def fields(self, r):
        p, L = self.p, self.L
        if r > L:
            srr, stt = self.A + self.C / r ** 2, self.A - self.C / r ** 2
            return srr, stt, r * (stt - p.nu * srr) / p.stretch, 0.0
        I, IL = self.I(r), self.I(L)
        srr, stt = (1 - I) / r, -self.s(r)
        u = self.uL - ((1 - IL) * math.log(L) - (1 - I) * math.log(r)
                       + self.K(L) - self.K(r) + p.nu * (IL - I)) / p.stretch
        return srr, stt, u, (stt - p.nu * srr) / p.stretch - u / r

    def energy(self):
        p, L, R = self.p, self.L, self.p.r_out

        def dens(r):
            srr, stt, _, _ = self.fields(r)
            return 2 * math.pi * r * (srr ** 2 + stt ** 2
                                      - 2 * p.nu * srr * stt) / (2 * p.stretch)

        def slaved(r):
            return 2 * math.pi * r * self.s(r) * self.fields(r)[3]

        q = dict(epsabs=0, epsrel=1e-13, limit=200)
        U = quad(dens, 1, L, **q)[0] + quad(dens, L, R, **q)[0]
        S = quad(slaved, 1, L, **q)[0]
        W = -2 * math.pi * (self.fields(1.0)[2] - R / p.tau * self.fields(R)[2])
        return U - W + S, U, -W, S


@pytest.mark.parametrize("case", [
    (5, 12, 0.03, 27), (5, 12, 0.03, 26), (4.5, 6, 0.02, 24),
    (6, 30, 0.03, None), (6, 27, 0.01, None), (7, 5, 0.03, 19)])
def test_against_scipy(case):
    tau, bo, sbe, m = case
    p = _p(tau, bo, sbe)
    ref = Reference(p, m)
    st = tft.residual(p, m=m)
    assert st.kind == ("mbar" if m is None else "constant")
    assert st.L == pytest.approx(ref.L, rel=1e-13)
    E, U, B, S = ref.energy()
    assert st.energy == pytest.approx(E, rel=1e-9)
    assert st.u_stretch == pytest.approx(U, rel=1e-9)
    assert st.e_boundary == pytest.approx(B, rel=1e-12)
    assert st.e_slaved == pytest.approx(S, rel=1e-9)
    for i in range(0, st.r.size, 37):
        srr, stt, u, phi2 = ref.fields(float(st.r[i]))
        assert st.sigma_rr[i] == pytest.approx(srr, rel=1e-12)
        assert st.sigma_tt[i] == pytest.approx(stt, rel=1e-12, abs=1e-15)
        assert st.u_r[i] == pytest.approx(u, rel=1e-11)
        assert st.phi2[i] == pytest.approx(phi2, rel=1e-8, abs=1e-17)
    w = st.zone == tft.ZONE_WRINKLED
    assert np.all(st.phi2[w] >= -1e-12 * st.phi2_max)
    assert np.all(np.isnan(st.s[~w])) and np.all(st.phi2[~w] == 0)


def test_s0_is_tft():
    p = _p(6, 27, 0.01)
    r = np.linspace(1, 12, 301)       # the TFT L (3.215...) is not a node
    st = tft.residual(p, s=0.0, r=r)
    f = tft.fields(p, r)
    assert st.kind == "hoop"
    assert st.L == pytest.approx(tft.extent(p), rel=1e-15)
    np.testing.assert_array_equal(st.zone, f.zone)
    np.testing.assert_allclose(st.sigma_rr, f.sigma_rr, rtol=1e-13)
    np.testing.assert_allclose(st.u_r, f.u_r, rtol=1e-12)
    np.testing.assert_allclose(st.phi2, f.phi2, rtol=1e-10, atol=1e-18)
    assert st.energy == pytest.approx(tft.energies(p).u_dom_exact, rel=1e-12)
    assert st.e_slaved == 0.0


def test_callable_and_table():
    p = _p(5, 12, 0.03)
    a = tft.residual(p, m=lambda r: 22.0 + 4.0 * r)
    rt = np.array([0.9, 1.5, 2.0, 4.0])
    b = tft.residual(p, m=(rt, 22.0 + 4.0 * rt), r=a.r)
    assert a.kind == "function" and b.kind == "table"
    assert b.L == pytest.approx(a.L, rel=1e-13)
    assert b.energy == pytest.approx(a.energy, rel=1e-12)
    np.testing.assert_allclose(b.u_r, a.u_r, rtol=1e-12)
    assert a.energy == pytest.approx(-a.u_stretch, rel=1e-12)
    # the constant-m table is the constant m
    c = tft.residual(p, m=([1.0], [27.0]))
    assert c.energy == pytest.approx(tft.residual(p, m=27).energy, rel=1e-13)
    # scalar radius, given radii
    d = tft.residual(p, m=27, r=1.0)
    assert d.sigma_rr == pytest.approx(1.0, rel=1e-14)


def test_errors():
    p = _p(5, 12, 0.03)

    def boom(r):
        raise KeyError("from the callback")

    with pytest.raises(KeyError):
        tft.residual(p, m=boom)
    with pytest.raises(ValueError):
        tft.residual(p, m=-2)
    with pytest.raises(ValueError):
        tft.residual(p, m=27, s=0.1)
    with pytest.raises(ValueError):
        tft.residual(p, m=([1.0, 2.0], [27.0]))
    with pytest.raises(ValueError):
        tft.residual(_p(1.5, 12, 0.03))      # no wrinkled zone
    inf = tft.residual(_p(6, 30, 0.03, math.inf))
    assert inf.L == pytest.approx(1.06 / (2 / 6 + 0.12), rel=1e-14)
    assert math.isnan(inf.energy)
