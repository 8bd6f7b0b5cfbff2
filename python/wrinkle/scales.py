"""Derived scales and the paper's predictions (docs/theory.md Sec. 3; paper
Eqs. 3, 9, 11, 13, 14, 17, 18; SI Sec. 1B, S9, S24ff;
include/wrinkle/scales.h).  Functions of a radius accept scalars or arrays
of any shape and return the same shape.

Known inconsistencies of the paper are kept as published (see scales.h):
``ell_par`` is Eq. 17; ``pure_state(...).half_period`` (pi/d) is sqrt(2)
times it when |sigma_tt| = 2 sqrt(B K).

    >>> p = wrinkle.Params(tau=6, bond=27, sqrt_bo_eps=0.01)
    >>> wrinkle.scales.lambda_bar(p)
    >>> wrinkle.scales.ell_par_over_lambda(p, np.linspace(1, 2.9, 50))
"""
import ctypes
import math
from collections import namedtuple

import numpy as np

from . import _lib
from ._arrays import array_call, radii, shaped, vectorize_scalar
from .params import as_params


def _d(fn, *args):
    v = ctypes.c_double()
    fn(*args, ctypes.byref(v))
    return v.value


def lambda_bar(params):
    """lambda_bar = 2 pi (B/K)^(1/4) (Eq. 11)."""
    return _d(_lib.wr_lambda_bar, as_params(params)._ref)


def m_bar(params, r):
    """Favoured wrinkle number m_bar(r) = r (K/B)^(1/4)."""
    return array_call(_lib.wr_m_bar_array, as_params(params), r)


def residual_hoop(params, r, m):
    """Residual hoop stress -(B (m/r)^2 + K (r/m)^2) (Eq. 9); r, m broadcast."""
    p = as_params(params)
    rb, mb = np.broadcast_arrays(np.asarray(r, float), np.asarray(m, float))
    out = np.empty(rb.shape)
    v = ctypes.c_double()
    for idx in np.ndindex(rb.shape):
        _lib.wr_residual_hoop(p._ref, float(rb[idx]), float(mb[idx]),
                              ctypes.byref(v))
        out[idx] = v.value
    return out[()] if out.ndim == 0 else out


def bond_local(params, r):
    """Local Bond number Bo_a = K r_a^2 / sigma_rr(r_a) (S9)."""
    return array_call(_lib.wr_bond_local_array, as_params(params), r)


def ell_bc(params, r):
    """Bendo-capillary length sqrt(B / sigma_rr(r_a)) (Eq. 14)."""
    return vectorize_scalar(_lib.wr_ell_bc, as_params(params), r)


def dlogphi(params, r):
    """Phi'/Phi = -(1 + 1/ln(L/r)) / (2 r) in the wrinkled zone."""
    return vectorize_scalar(_lib.wr_dlogphi, as_params(params), r)


def ell_bend(params, r):
    """ell_bend* = (1/r_a + |Phi'/Phi|)^-1 (Eq. 17)."""
    return vectorize_scalar(_lib.wr_ell_bend, as_params(params), r)


def ell_par(params, r):
    """ell_par = 4 pi^2 ell_BC* ell_bend* / lambda_bar (Eq. 17)."""
    return array_call(_lib.wr_ell_par_array, as_params(params), r)


def ell_par_over_lambda(params, r):
    """ell_par / lambda_bar = 2 sqrt(Bo_a) / (3 + 1/ln(L/r_a)) (Eq. 17)."""
    return array_call(_lib.wr_ell_par_over_lambda_array, as_params(params), r)


def ell_par_covariant(B, K, sigma, curvature, dlogphi_perp):
    """Covariant Eq. 18 from local quantities of any TFT background
    (arguments broadcast)."""
    args = np.broadcast_arrays(*(np.asarray(a, float) for a in
                                 (B, K, sigma, curvature, dlogphi_perp)))
    out = np.empty(args[0].shape)
    v = ctypes.c_double()
    for idx in np.ndindex(out.shape):
        _lib.wr_ell_par_covariant(*(float(a[idx]) for a in args),
                                  ctypes.byref(v))
        out[idx] = v.value
    return out[()] if out.ndim == 0 else out


def ell_par_over_lambda_eq17(params, r, L=None):
    """Eq. 17 over lambda_bar with the extent L in Phi'/Phi =
    -(1 + 1/ln(L/r)) / (2 r) of the Lame fields (sigma_rr = 1/r, curvature
    1/r; through the covariant Eq. 18, wr_ell_par_covariant):
    2 sqrt(Bo_a) / (3 + 1/ln(L/r)).  L = None is the TFT extent, i.e. Eq. 17
    as published (ell_par_over_lambda); L = tft.extent_residual(p) is the
    same with the residual-state extent (docs/theory.md Sec. 8.1), the
    comparison printed beside it.  NaN at r >= L."""
    p = as_params(params)
    if L is None:
        L = p.extent
    r = np.asarray(r, float)
    ok = (r >= 1.0) & (r < L)
    rr = np.where(ok, r, 1.0)
    dl = -(1 + 1 / np.log(np.where(ok, L / rr, math.e))) / (2 * rr)
    lam = 2 * math.pi * (p.eps / p.bo) ** 0.25
    out = ell_par_covariant(p.eps, p.bo, 1 / rr, 1 / rr, dl) / lam
    out = np.where(ok, out, np.nan)
    return out[()] if out.ndim == 0 else out


KEff = namedtuple("KEff", "k_eff lambda_eff")


def k_eff(params, r):
    """Local-lambda-law K_eff = K + sigma_rr (Phi'/Phi)^2 and its wavelength
    2 pi (B/K_eff)^(1/4) (SI Sec. 1B)."""
    p = as_params(params)
    flat, shape, scalar = radii(r)
    k = np.empty(flat.size)
    lam = np.empty(flat.size)
    a, b = ctypes.c_double(), ctypes.c_double()
    for i, x in enumerate(flat):
        _lib.wr_k_eff(p._ref, float(x), ctypes.byref(a), ctypes.byref(b))
        k[i], lam[i] = a.value, b.value
    return KEff(shaped(k, shape, scalar), shaped(lam, shape, scalar))


def bo_critical(tau, prefactor=1.0, exponent=-3.4):
    """Phase boundary Bo_c = prefactor (tau - 2)^exponent (Eq. 3), tau > 2;
    tau may be an array."""
    flat, shape, scalar = radii(tau)
    out = np.empty(flat.size)
    v = ctypes.c_double()
    for i, t in enumerate(flat):
        _lib.wr_bo_critical(float(t), float(prefactor), float(exponent),
                            ctypes.byref(v))
        out[i] = v.value
    return shaped(out, shape, scalar)


class PureState:
    """Minimal-amplitude state of Eq. 13 about r_a with carrier m_a
    (wr_pure_state_params): Psi = c exp(s kappa (r - r_a)) cos(d r_a theta).

    Attributes c, d, kappa, half_period (pi/d), sigma_rr, sigma_tt_abs,
    r_a, m_a; ``value(r, theta, sign=+1)`` evaluates it (arrays broadcast).
    """

    def __init__(self, params, r_a, m_a):
        self.params = as_params(params)
        self.r_a = float(r_a)
        self.m_a = float(m_a)
        self._c = _lib.CPureState()
        _lib.wr_pure_state_params(self.params._ref, self.r_a, self.m_a,
                                  ctypes.byref(self._c))

    c = property(lambda s: s._c.c)
    d = property(lambda s: s._c.d)
    kappa = property(lambda s: s._c.kappa)
    half_period = property(lambda s: s._c.half_period)
    sigma_rr = property(lambda s: s._c.sigma_rr)
    sigma_tt_abs = property(lambda s: s._c.sigma_tt_abs)

    def value(self, r, theta, sign=1):
        """Psi(r, theta) (wr_pure_state_value); sign = +1 or -1."""
        rb, tb = np.broadcast_arrays(np.asarray(r, float),
                                     np.asarray(theta, float))
        out = np.empty(rb.shape)
        v = ctypes.c_double()
        ref = ctypes.byref(self._c)
        for idx in np.ndindex(rb.shape):
            _lib.wr_pure_state_value(ref, self.r_a, int(sign),
                                     float(rb[idx]), float(tb[idx]),
                                     ctypes.byref(v))
            out[idx] = v.value
        return out[()] if out.ndim == 0 else out

    def __repr__(self):
        return ("PureState(r_a=%g, m_a=%g, c=%g, d=%g, kappa=%g, "
                "half_period=%g)" % (self.r_a, self.m_a, self.c, self.d,
                                     self.kappa, self.half_period))


def pure_state(params, r_a, m_a):
    """PureState(params, r_a, m_a)."""
    return PureState(params, r_a, m_a)


Predictions = namedtuple("Predictions", "r m_bar bo_a ell_bc ell_bend "
                         "ell_par ell_par_over_lambda")


def predictions(params, r):
    """All radius-dependent predictions at r, NaN where a quantity is not
    defined (ell_* outside the interior of the wrinkled zone)."""
    p = as_params(params)
    flat, shape, scalar = radii(r)
    try:
        L = p.extent
    except ValueError:
        L = -math.inf
    inside = (flat >= 1.0) & (flat < L)
    cols = {}
    for name, fn in (("ell_bc", ell_bc), ("ell_bend", ell_bend),
                     ("ell_par", ell_par),
                     ("ell_par_over_lambda", ell_par_over_lambda)):
        col = np.full(flat.size, math.nan)
        if inside.any():
            col[inside] = fn(p, flat[inside])
        cols[name] = shaped(col, shape, scalar)
    return Predictions(shaped(flat.copy(), shape, scalar),
                       m_bar(p, r), bond_local(p, r), **cols)
