"""Phase-diagram sweeps (include/wrinkle/sweep.h; paper Fig. 2I, Eq. 3):
the (tau, Bo) case grid, the results table (results.csv), the phase
boundary Bo_c(tau) from bracketing cases and the fit
log Bo_c = log A + b log(tau - 2) next to the paper's -3.4 +- 0.3.

    >>> rows = wrinkle.sweep.read_table("out/results.csv")
    >>> pts = wrinkle.sweep.phase_boundary(rows)
    >>> fit = wrinkle.sweep.fit_power_law(pts)     # fit.exponent, ...
"""
import ctypes
from collections import namedtuple

import numpy as np

from . import _lib

P = ctypes.POINTER
c_double, c_size_t, c_int, c_long = (ctypes.c_double, ctypes.c_size_t,
                                     ctypes.c_int, ctypes.c_long)

PAPER_EXPONENT, PAPER_EXPONENT_ERR, THEORY_EXPONENT = -3.4, 0.3, -4.0
NONE = -1


@_lib.mirror("wr_sweep_case")
class _CCase(ctypes.Structure):
    _fields_ = [("id", c_size_t), ("tau", c_double), ("bo", c_double),
                ("eps", c_double)]


@_lib.mirror("wr_sweep_row")
class _CRow(ctypes.Structure):
    _fields_ = [("id", c_size_t), ("tau", c_double), ("bo", c_double),
                ("eps", c_double), ("status", c_int),
                ("steps", ctypes.c_uint64), ("pattern", c_int),
                ("n_defects", c_size_t), ("net_charge", c_long),
                ("dm", c_long),
                ("defects_per_wrinkle", c_double), ("m_inner", c_double),
                ("m_outer", c_double), ("m_mean", c_double),
                ("L_measured", c_double), ("L_fit", c_double),
                ("energy", c_double), ("force_inf", c_double),
                ("stop", c_int), ("protocol", ctypes.c_char * 96)]


@_lib.mirror("wr_phase_point")
class _CPoint(ctypes.Structure):
    _fields_ = [("tau", c_double), ("bo_c", c_double), ("bo_lo", c_double),
                ("bo_hi", c_double), ("n_cases", c_size_t),
                ("n_misclassified", c_size_t), ("bracketed", c_int),
                ("n_unconverged", c_size_t)]


@_lib.mirror("wr_phase_fit")
class _CFit(ctypes.Structure):
    _fields_ = [("exponent", c_double), ("exponent_stderr", c_double),
                ("log_prefactor", c_double),
                ("log_prefactor_stderr", c_double), ("cov", c_double),
                ("sumsq", c_double), ("npoints", c_size_t)]


_lib.declare("wr_sweep_grid", [_lib.F64, c_size_t, _lib.F64, c_size_t,
                               c_double, c_double, P(_CCase)])
_lib.declare("wr_sweep_row_format", [P(_CRow), ctypes.c_char_p, c_size_t])
_lib.declare("wr_sweep_table_read", [ctypes.c_char_p, P(_CRow), c_size_t,
                                     P(c_size_t)])
_lib.declare("wr_sweep_table_add", [ctypes.c_char_p, P(_CRow)])
_lib.declare("wr_sweep_pending", [P(_CCase), c_size_t, P(_CRow), c_size_t,
                                  P(c_size_t), P(c_size_t)])
_lib.declare("wr_phase_boundary", [P(_CRow), c_size_t, ctypes.c_uint,
                                   P(_CPoint), c_size_t, P(c_size_t)])
_lib.declare("wr_sweep_status_name", [c_int], ctypes.c_char_p, status=False)
_lib.declare("wr_sweep_status_from_name", [ctypes.c_char_p, ctypes.POINTER(c_int)])

INCLUDE_UNCONVERGED = 1
_lib.declare("wr_phase_fit_power_law", [P(_CPoint), c_size_t, P(_CFit)])
_lib.declare("wr_phase_refine", [P(_CRow), c_size_t, ctypes.c_uint,
                                 P(ctypes.c_double), c_size_t, ctypes.c_double,
                                 ctypes.c_double, ctypes.c_double,
                                 ctypes.c_double, c_size_t, P(_CCase),
                                 c_size_t, P(c_size_t)])
_lib.declare("wr_phase_write_json", [ctypes.c_char_p, P(_CPoint), c_size_t,
                                     P(_CFit)])

Case = namedtuple("Case", [k for k, _ in _CCase._fields_])
# stop defaults to NONE ("not recorded"), so Rows built without it (code
# written before the column) still work
Row = namedtuple("Row", [k for k, _ in _CRow._fields_],
                 defaults=(NONE, "seed"))
PhasePoint = namedtuple("PhasePoint", [k for k, _ in _CPoint._fields_])
PhaseFit = namedtuple("PhaseFit", [k for k, _ in _CFit._fields_])


def _tuple(cls, s):
    v = (getattr(s, k) for k, _ in s._fields_)
    return cls(*(x.decode() if isinstance(x, bytes) else x for x in v))


def _struct(cls, t):
    s = cls()
    for k, _ in cls._fields_:
        v = getattr(t, k)
        setattr(s, k, v.encode() if isinstance(v, str) else v)
    return s


def grid(taus, bos, sqrt_bo_eps=0.0, eps=0.0):
    """Cases of the grid taus x bos (id = itau * len(bos) + ibo)."""
    t, b = _lib.as_array(taus), _lib.as_array(bos)
    out = (_CCase * max(t.size * b.size, 1))()
    _lib.lib.wr_sweep_grid(t, t.size, b, b.size, float(sqrt_bo_eps),
                           float(eps), out)
    return [_tuple(Case, c) for c in out[:t.size * b.size]]


def read_table(path):
    """Rows of a results.csv (empty list if the file does not exist)."""
    n = c_size_t()
    _lib.lib.wr_sweep_table_read(_lib.fspath(path), None, 0, ctypes.byref(n))
    buf = (_CRow * max(n.value, 1))()
    _lib.lib.wr_sweep_table_read(_lib.fspath(path), buf, n.value,
                                 ctypes.byref(n))
    return [_tuple(Row, r) for r in buf[:n.value]]


def add_row(path, row):
    _lib.lib.wr_sweep_table_add(_lib.fspath(path),
                                ctypes.byref(_struct(_CRow, row)))


def pending(cases, rows):
    """Indices of the cases not yet in rows."""
    cs = (_CCase * max(len(cases), 1))(*[_struct(_CCase, c) for c in cases])
    rs = (_CRow * max(len(rows), 1))(*[_struct(_CRow, r) for r in rows])
    idx = (c_size_t * max(len(cases), 1))()
    n = c_size_t()
    _lib.lib.wr_sweep_pending(cs, len(cases), rs, len(rows), idx,
                              ctypes.byref(n))
    return list(idx[:n.value])


def status_name(status):
    """Name of a case status as the table writes it ("converged",
    "max_steps", ...; wr_sweep_status_name)."""
    return _lib.lib.wr_sweep_status_name(int(status)).decode()


def stop_name(stop):
    """Name of a row's relax stop as the table writes it (column stop):
    the library's wr_relax_stop_name (for a converged case the criteria
    that held, e.g. force_and_energy; else the limit, e.g. steps); "none"
    if not recorded (NONE: a failed case, or a table from before the
    column)."""
    if int(stop) == NONE:
        return "none"
    return _lib.enum_name("relax_stop", int(stop))


def status_value(name):
    """The wr_status of a status name of the table (its inverse,
    wr_sweep_status_from_name; ValueError listing the names)."""
    v = c_int()
    _lib.lib.wr_sweep_status_from_name(str(name).encode(), ctypes.byref(v))
    return v.value


def phase_boundary(rows, include_unconverged=False):
    """Bo_c(tau) (PhasePoint list; bo_c NaN where not bracketed).  Only
    converged rows are used unless include_unconverged (the others are
    counted in n_unconverged)."""
    rs = (_CRow * max(len(rows), 1))(*[_struct(_CRow, r) for r in rows])
    n = c_size_t()
    fl = INCLUDE_UNCONVERGED if include_unconverged else 0
    _lib.lib.wr_phase_boundary(rs, len(rows), fl, None, 0, ctypes.byref(n))
    out = (_CPoint * max(n.value, 1))()
    _lib.lib.wr_phase_boundary(rs, len(rows), fl, out, n.value,
                               ctypes.byref(n))
    return [_tuple(PhasePoint, p) for p in out[:n.value]]


def refine(rows, taus, factor=1.3, extend=3.0, sqrt_bo_eps=0.0, eps=0.0,
           first_id=0, include_unconverged=False):
    """The next cases of an adaptive sweep (wr_phase_refine): per tau the
    bisection of a bracket wider than factor, or an extension by extend;
    a list of Case (ids first_id + j len(taus) + i)."""
    rs = (_CRow * max(len(rows), 1))(*[_struct(_CRow, r) for r in rows])
    ts = (ctypes.c_double * max(len(taus), 1))(*map(float, taus))
    out = (_CCase * max(len(taus), 1))()
    n = c_size_t()
    fl = INCLUDE_UNCONVERGED if include_unconverged else 0
    _lib.lib.wr_phase_refine(rs, len(rows), fl, ts, len(taus), float(factor),
                             float(extend), float(sqrt_bo_eps), float(eps),
                             int(first_id), out, len(taus), ctypes.byref(n))
    return [_tuple(Case, c) for c in out[:n.value]]


def fit_power_law(points):
    ps = (_CPoint * max(len(points), 1))(*[_struct(_CPoint, p)
                                           for p in points])
    f = _CFit()
    _lib.lib.wr_phase_fit_power_law(ps, len(points), ctypes.byref(f))
    return _tuple(PhaseFit, f)


def write_phase_json(path, points, fit=None):
    ps = (_CPoint * max(len(points), 1))(*[_struct(_CPoint, p)
                                           for p in points])
    fp = ctypes.byref(_struct(_CFit, fit)) if fit is not None else None
    _lib.lib.wr_phase_write_json(_lib.fspath(path), ps, len(points), fp)
