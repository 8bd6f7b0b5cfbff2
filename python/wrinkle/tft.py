"""Tension-field-theory fields of the Lamé set-up and the axisymmetric Lamé
state (docs/theory.md Sec. 2; paper Eqs. 4-6, SI Eqs. S1-S5, S8, SI 7C;
include/wrinkle/tft.h).

    >>> p = wrinkle.Params(tau=6, bond=27, sqrt_bo_eps=0.01, r_out=12)
    >>> f = wrinkle.tft.fields(p, np.linspace(1, 12, 200))
    >>> f.sigma_rr, f.phi2, f.zone          # numpy arrays
    >>> wrinkle.tft.extent(p)              # L = 3.2153903...
    >>> wrinkle.tft.extent_residual(p)     # L = 2.890684 (s = 2 sqrt(Bo eps))
    >>> wrinkle.tft.energies(p).u_dom
    >>> st = wrinkle.tft.residual(p, m=27)  # residual state, 27 wrinkles
    >>> st.L, st.energy, st.sigma_rr        # (include/wrinkle/residual.h)
"""
import ctypes
import math
from collections import namedtuple

import numpy as np

from . import _lib, scales
from ._arrays import radii, shaped
from .params import as_params

ZONE_FLAT = 0
ZONE_WRINKLED = 1

TFTPoint = namedtuple("TFTPoint", "zone sigma_rr sigma_tt u_r phi2 dphi2_dr")
TFTFields = namedtuple("TFTFields",
                       "r zone sigma_rr sigma_tt u_r phi2 dphi2_dr")
TFTFields.__doc__ = """TFT fields at radii r (arrays of r's shape; zone is
int32, 1 = wrinkled, 0 = flat)."""
LamePoint = namedtuple("LamePoint", "sigma_rr sigma_tt u_r")
LameFields = namedtuple("LameFields", "r sigma_rr sigma_tt u_r")
TFTEnergies = namedtuple("TFTEnergies",
                         "u_lame u_dom u_lame_exact u_dom_exact u_dom_eq6")
TFTEnergies.__doc__ = """Energies in units gamma_in R_in^2 (wr_tft_energies):
closed forms u_lame, u_dom; exact finite-annulus values by quadrature;
u_dom_eq6 the R_out-independent part (Eq. 6)."""


ResidualState = namedtuple(
    "ResidualState",
    "r zone sigma_rr sigma_tt u_r phi2 s L energy u_stretch u_stretch_zone "
    "e_boundary e_slaved s_in s_L sigma_rr_L A C phi2_max kind")
ResidualState.__doc__ = """The residual tension-field state
(wr_residual_eval_array, include/wrinkle/residual.h): arrays on the radii r
(zone int32, 1 = wrinkled; s NaN in the flat zone, phi2 0 there); L its
extent; energy = E_res = u_stretch + e_boundary + e_slaved (units
gamma_in R_in^2, relaxer convention; NaN for R_out = inf); u_stretch_zone
the part of u_stretch in 1 < r < L; s_in, s_L = s(1), s(L); sigma_rr_L;
A, C the Lame constants outside; phi2_max; kind the wrinkle-number kind
("mbar", "constant", "function", "table", "hoop")."""


def _d(fn, *args):
    v = ctypes.c_double()
    fn(*args, ctypes.byref(v))
    return v.value


def extent(params):
    """Extent L of the wrinkled zone (wr_tft_extent); ValueError if none."""
    p = as_params(params)
    return _d(_lib.wr_tft_extent, p._ref)


def extent_residual(params, s=None):
    """Extent L of the wrinkled zone with the residual hoop compression s
    in the zone (docs/theory.md Sec. 8.1; wr_tft_extent_residual): s = None
    uses Eq. 9's s = 2 sqrt(Bo eps); s = 0 gives extent().  ValueError if
    there is no wrinkled zone or no planar equilibrium."""
    p = as_params(params)
    return _d(_lib.wr_tft_extent_residual, p._ref,
              -1.0 if s is None else float(s))


def _residual_m(m, s):
    """(CResidualM, objects to keep alive, callback holder) for residual()."""
    c = _lib.CResidualM()
    keep = []
    holder = {}
    kinds = _lib.NAMES["residual_m_kind"]
    if s is not None:
        if m is not None:
            raise ValueError("residual: give m or s, not both")
        c.kind, c.s = kinds["hoop"], float(s)
    elif m is None:
        c.kind = kinds["mbar"]
    elif callable(m):
        def call(r, out, user):
            try:
                out[0] = float(m(r))
                return 0
            except BaseException as e:  # noqa: B902 - re-raised below
                holder.setdefault("error", e)
                return 1
        c.kind = kinds["function"]
        c.fn = _lib.RESIDUAL_M_FN(call)
        keep.append(c.fn)
    elif isinstance(m, tuple) and len(m) == 2:
        rt = np.ascontiguousarray(m[0], dtype=np.float64).ravel()
        mt = np.ascontiguousarray(m[1], dtype=np.float64).ravel()
        if rt.size != mt.size:
            raise ValueError("residual: table radii (%d) and m (%d) differ "
                             "in length" % (rt.size, mt.size))
        keep += [rt, mt]
        c.kind, c.n = kinds["table"], rt.size
        c.r = rt.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
        c.m_of_r = mt.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
    else:
        c.kind, c.m = kinds["constant"], float(m)
    return c, keep, holder


def residual(params, m=None, r=None, s=None):
    """The residual tension-field state (include/wrinkle/residual.h): hoop
    stress -s(r) = -(eps m^2/r^2 + Bo r^2/m^2) in the wrinkled zone, Lame
    outside, and its energy E_res = U_stretch - W + int s Phi^2 dA.

    m: None (m_bar(r), s = 2 sqrt(Bo eps)), a number (defect-free, constant
    m), a callable m(r), or a table (radii, m values; piecewise linear).
    s: a constant hoop compression instead of m (s = 0: the TFT state).
    r: radii in [1, R_out]; default 201 in [1, L] and 200 in (L, R_out]
    (up to 3 L for R_out = inf).  Returns a ResidualState; ValueError
    (wrinkle.errors) if there is no such state."""
    p = as_params(params)
    c, keep, holder = _residual_m(m, s)
    st = _lib.CResidualState()

    def run(fn, *args):
        try:
            fn(*args)
        except Exception:
            if "error" in holder:
                raise holder["error"]
            raise

    run(_lib.wr_residual_eval, p._ref, ctypes.byref(c), ctypes.byref(st))
    if r is None:
        end = p.r_out if math.isfinite(p.r_out) else 3 * st.L
        rr = np.linspace(1.0, st.L, 201)
        if end > st.L:
            rr = np.concatenate([rr, np.linspace(st.L, end, 201)[1:]])
        shape, scalar = rr.shape, False
        flat = rr
    else:
        flat, shape, scalar = radii(r)
    n = flat.size
    zone = np.empty(n, dtype=np.int32)
    outs = [np.empty(n) for _ in range(5)]
    run(_lib.wr_residual_eval_array, p._ref, ctypes.byref(c), n, flat,
        ctypes.byref(st), zone, *outs)
    del keep
    sc = {k: getattr(st, k) for k, _ in _lib.CResidualState._fields_}
    return ResidualState(
        shaped(flat.copy(), shape, scalar), shaped(zone, shape, scalar),
        *(shaped(o, shape, scalar) for o in outs),
        L=sc["L"], energy=sc["energy"], u_stretch=sc["u_stretch"],
        u_stretch_zone=sc["u_stretch_zone"], e_boundary=sc["e_boundary"],
        e_slaved=sc["e_slaved"], s_in=sc["s_in"], s_L=sc["s_L"],
        sigma_rr_L=sc["sigma_rr_L"], A=sc["A"], C=sc["C"],
        phi2_max=sc["phi2_max"],
        kind=_lib.enum_name("residual_m_kind", c.kind))


def tau_from_extent(L, r_out=math.inf):
    """tau from a measured wrinkle extent L (wr_tft_tau_from_extent)."""
    return _d(_lib.wr_tft_tau_from_extent, float(L), float(r_out))


def tau_onset(r_out=math.inf):
    """tau at which the wrinkled zone appears (L = 1) (wr_tft_tau_onset)."""
    return _d(_lib.wr_tft_tau_onset, float(r_out))


def threshold(params):
    """Wrinkling threshold tau_w = 2 + 4 sqrt(Bo eps) (S8)."""
    p = as_params(params)
    return _d(_lib.wr_tft_threshold, p._ref)


def point(params, r):
    """TFT state at one radius (wr_tft_eval)."""
    p = as_params(params)
    out = _lib.CTftPoint()
    _lib.wr_tft_eval(p._ref, float(r), ctypes.byref(out))
    return TFTPoint(out.zone, out.sigma_rr, out.sigma_tt, out.u_r, out.phi2,
                    out.dphi2_dr)


def fields(params, r):
    """TFT fields at radii r (any shape), one C call (wr_tft_eval_array)."""
    p = as_params(params)
    flat, shape, scalar = radii(r)
    n = flat.size
    zone = np.empty(n, dtype=np.int32)
    outs = [np.empty(n) for _ in range(5)]
    _lib.wr_tft_eval_array(p._ref, n, flat, zone, *outs)
    return TFTFields(shaped(flat.copy(), shape, scalar),
                     shaped(zone, shape, scalar),
                     *(shaped(o, shape, scalar) for o in outs))


def lame_point(params, r):
    """Exact axisymmetric Lamé state of the finite annulus at r."""
    p = as_params(params)
    out = _lib.CLamePoint()
    _lib.wr_lame_eval(p._ref, float(r), ctypes.byref(out))
    return LamePoint(out.sigma_rr, out.sigma_tt, out.u_r)


def lame(params, r):
    """Exact axisymmetric Lamé state at radii r (wr_lame_eval_array)."""
    p = as_params(params)
    flat, shape, scalar = radii(r)
    n = flat.size
    outs = [np.empty(n) for _ in range(3)]
    _lib.wr_lame_eval_array(p._ref, n, flat, *outs)
    return LameFields(shaped(flat.copy(), shape, scalar),
                      *(shaped(o, shape, scalar) for o in outs))


def energies(params):
    """Closed-form and exact energies (wr_tft_energies_eval); finite R_out."""
    p = as_params(params)
    e = _lib.CTftEnergies()
    _lib.wr_tft_energies_eval(p._ref, ctypes.byref(e))
    return TFTEnergies(e.u_lame, e.u_dom, e.u_lame_exact, e.u_dom_exact,
                       e.u_dom_eq6)


def energy_eq6(params):
    """Eq. 6: -pi (1/Y)(ln(tau/2) + nu - 1/2), any R_out (tau >= 2)."""
    p = as_params(params)
    return _d(_lib.wr_tft_energy_eq6, p._ref)


def default_radii(params):
    """The radii `wrinkle tft` reports when --r is not given: six equally
    spaced in [1, L), then 1.25 L, 1.5 L, 2 L inside the sheet."""
    p = as_params(params)
    try:
        L = extent(p)
    except ValueError:
        return np.array([f for f in (1.0, 1.5, 2.0, 3.0) if f <= p.r_out])
    r = [1.0 + k * (L - 1.0) / 6.0 for k in range(6)]
    r += [f * L for f in (1.25, 1.5, 2.0) if f * L <= p.r_out]
    return np.array(r)


def report(params, r=None, residual_m=None):
    """Everything `wrinkle tft --json [--residual-m M]` prints, as a dict
    with the same keys (numbers as floats; NaN where undefined; ``points`` a
    list of dicts; for Params made from SI input also ``si``, lengths in m
    and energies in J as `wrinkle tft --thickness ... --json`).
    residual_m: the constant wrinkle number of the residual state (None:
    m_bar(r))."""
    p = as_params(params)
    try:
        L = extent(p)
        wrinkled = True
    except ValueError:
        L, wrinkled = math.nan, False
    try:
        en = energies(p)
    except ValueError:
        en = TFTEnergies(*([math.nan] * 5))
    eq6 = energy_eq6(p) if p.tau >= 2 else math.nan
    c, keep, _ = _residual_m(residual_m, None)
    rs = _lib.CResidualState()
    try:
        _lib.wr_residual_eval(p._ref, ctypes.byref(c), ctypes.byref(rs))
    except ValueError:
        pass  # all NaN
    out = {"tau": p.tau, "Bo": p.bo, "eps": p.eps, "stretch": p.stretch,
           "r_out": p.r_out, "nu": p.nu, "L": L, "L_residual": rs.L,
           "s_residual": 2 * math.sqrt(p.bo * p.eps),
           "residual_m": (math.nan if residual_m is None
                          else float(residual_m)),
           "E_residual": rs.energy, "E_residual_stretch": rs.u_stretch,
           "E_residual_boundary": rs.e_boundary,
           "E_residual_slaved": rs.e_slaved,
           "tau_threshold": threshold(p), "lambda_bar": scales.lambda_bar(p),
           "U_dom": en.u_dom, "U_lame": en.u_lame,
           "U_dom_exact": en.u_dom_exact, "U_lame_exact": en.u_lame_exact,
           "U_dom_eq6": eq6, "warnings": p.warnings()}
    rr = default_radii(p) if r is None else np.atleast_1d(
        np.asarray(r, dtype=float))
    f = fields(p, rr)
    mb = scales.m_bar(p, rr)
    boa = scales.bond_local(p, rr)
    pts = []
    for i, x in enumerate(rr):
        d = {"r": float(x), "zone": _lib.enum_name("zone", int(f.zone[i])),
             "sigma_rr": f.sigma_rr[i], "sigma_tt": f.sigma_tt[i],
             "u_r": f.u_r[i], "Phi2": f.phi2[i], "m_bar": mb[i],
             "Bo_a": boa[i]}
        if wrinkled and x < L:
            d["ell_bc"] = scales.ell_bc(p, x)
            d["ell_bend"] = scales.ell_bend(p, x)
            d["ell_par"] = scales.ell_par(p, x)
            d["ell_par_over_lambda"] = scales.ell_par_over_lambda(p, x)
        pts.append({k: (float(v) if not isinstance(v, str) else v)
                    for k, v in d.items()})
    out["points"] = pts
    if p.dimensional is not None:  # SI input: `wrinkle tft`'s "si" object
        from .params import si_json
        ek = ("E_residual", "E_residual_stretch", "E_residual_boundary",
              "E_residual_slaved", "U_dom", "U_lame", "U_dom_exact",
              "U_lame_exact", "U_dom_eq6")
        out["si"] = si_json(
            p, [("R_in", 1.0), ("R_out", p.r_out), ("L", L),
                ("L_residual", rs.L), ("lambda", out["lambda_bar"])],
            [(k, out[k]) for k in ek])
    return out
