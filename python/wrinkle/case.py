"""One case relaxed and measured in one call (include/wrinkle/case.h,
wr_case_run; docs/relax.md "One case in one call"): the automatic grid
(where nr/ntheta are not given), a coarse-to-fine start (levels) or a
protocol, the relaxation to the stopping rule, then the measures of
`wrinkle relax --json`: L_measured (NaN for a flat sheet), L_fit, L_tft,
L_residual, the class and summary by the one rule (the rings
r <= L_measured, at least 2), m(r).

    >>> p = wrinkle.Params(tau=6, bo=27, sqrt_bo_eps=0.01, stretch=1e3,
    ...                    r_out=12)
    >>> res = wrinkle.case.run_case(p, seed=5, nr=40, ntheta=128)
    >>> res.converged, res.L_measured, res.pattern, res.summary.n_defects
    >>> res, rx = wrinkle.case.run_case(p, relaxer=True)   # and the sheet

    >>> m = wrinkle.case.measure(rx)   # the same measures of any Relaxer
    >>> wrinkle.case.validate(p, protocol="ramp:0")     # raises, with why
    >>> res = wrinkle.case.continue_case(wrinkle.Relaxer.from_checkpoint(
    ...     "run/checkpoint.wrc"))                      # a resumed case

Keywords: the Relaxer's options (nr, ntheta, seed, noise, bending, ...),
Relaxer.run's stopping rule (max_steps, max_seconds, ftol, etol,
etol_window, require_both or converge, history_every, checkpoint_every,
checkpoint_path), protocol (a spec, see wrinkle.protocol.PROTOCOLS),
levels, checkpoint (the final state's checkpoint path), progress,
callback (as Relaxer.run).
"""
import ctypes
from collections import namedtuple

import numpy as np

from . import _lib, analysis, errors, protocol as _protocol, relax as _relax
from ._callback import Monitor
from .params import KEYWORDS as _PARAM_KEYWORDS, Params, as_params

_AVAILABLE = _lib.has("wr_case_run")

_d, _sz, _i = ctypes.c_double, ctypes.c_size_t, ctypes.c_int
_P, _V = ctypes.POINTER, ctypes.c_void_p

if _AVAILABLE:
    _RELAX_OPTIONS = _relax._table().blob  # opaque: set by name (options.py)

    @_lib.mirror("wr_case")
    class CCase(ctypes.Structure):
        _fields_ = [("params", _lib.CParams), ("relax", _RELAX_OPTIONS),
                    ("run", _relax.CRunOptions),
                    ("protocol", ctypes.c_char_p), ("levels", ctypes.c_uint),
                    ("checkpoint", ctypes.c_char_p), ("level_done", _V)]

    @_lib.mirror("wr_case_result")
    class CCaseResult(ctypes.Structure):
        _fields_ = [("status", _i), ("relaxed", _i),
                    ("relax", _relax.CResult), ("params", _lib.CParams),
                    ("options", _RELAX_OPTIONS), ("nr", _sz),
                    ("ntheta", _sz), ("protocol", ctypes.c_char * 160),
                    ("n_stages", _sz), ("stages", _P(_protocol.CStage)),
                    ("warnings", _lib.CWarnings), ("measured", _i),
                    ("L_measured", _d), ("L_fit", _d), ("L_tft", _d),
                    ("L_residual", _d), ("zeta_max", _d), ("pattern", _i),
                    ("n_summary", _sz), ("summary", analysis.CSummary),
                    ("r", _P(_d)), ("amp", _P(_d)), ("m", _P(_d)),
                    ("wrinkled", _P(ctypes.c_uint8)), ("levels", ctypes.c_uint)]

    D = _lib.declare
    _default = D("wr_case_default", [_P(CCase)])
    _run = D("wr_case_run", [_P(CCase), _P(CCaseResult), _P(_V)],
             status=False)
    _validate = D("wr_case_validate", [_P(CCase)])
    _continue = D("wr_case_continue", [_P(CCase), _V, _V, _P(CCaseResult),
                                       _P(_V)], status=False)
    _measure = D("wr_case_measure", [_V, _V, _i, _P(_relax.CResult),
                                     _P(CCaseResult)])
    _free = D("wr_case_result_free", [_P(CCaseResult)], None, status=False)
    _auto_start = D("wr_case_auto_start", [_lib.PP, _V, _sz, _sz, _P(_sz),
                                            _P(_sz)])

CaseResult = namedtuple(
    "CaseResult", "status converged run_status stop steps seconds energy "
    "force_inf energy_change relax nr ntheta params protocol stages "
    "warnings measured L_measured L_fit L_tft L_residual zeta_max pattern "
    "n_summary summary r amp m wrinkled m_of_r levels")
CaseResult.__doc__ = """Outcome of run_case: status (wr_status name,
"WR_OK", ...), converged, run_status (the JSON's "status": converged,
max_steps, max_seconds, interrupted, failed), stop, steps (all levels and
stages), seconds, energy (RelaxEnergy), force_inf, energy_change, relax
(the RelaxResult), nr, ntheta, params, protocol (canonical spec; "seed"),
stages (wrinkle.protocol.Stage), warnings (plausibility messages),
measured, L_measured (NaN: flat), L_fit, L_tft, L_residual, zeta_max,
pattern (class name), n_summary (rings summarised: r <= L_measured, at
least 2; 0 if flat), summary (wrinkle.analysis.Summary), r, amp, m
(dominant mode, NaN on flat rings), wrinkled (per ring), m_of_r ((r, m)
of the wrinkled rings r <= L_measured, as the JSON's m_of_r), levels
(grids relaxed, coarse ones included; 1: the grid alone)."""

_RUN_KEYS = ("max_steps", "max_seconds", "ftol", "etol", "checkpoint_every",
             "checkpoint_path", "require_both", "converge", "etol_window",
             "history_every")


# argument and I/O errors raise (as Relaxer.run); limits and faults are
# results
_HARD = (errors.EINVAL, errors.EDOMAIN, errors.ENOMEM, errors.EIO)


def available():
    return _AVAILABLE


def _result(c, status, detail):
    rr = _relax.RelaxResult(c.status, c.relax, None, detail)
    nr = c.nr if c.measured else 0
    arr = (lambda p: np.ctypeslib.as_array(p, (nr,)).copy() if nr
           else np.empty(0))
    r, amp, m = arr(c.r), arr(c.amp), arr(c.m)
    wr = (np.ctypeslib.as_array(c.wrinkled, (nr,)).astype(bool) if nr
          else np.empty(0, bool))
    inside = wr & (r <= c.L_measured) if np.isfinite(c.L_measured) \
        else np.zeros(nr, bool)
    s = c.summary
    sm = analysis.Summary(s.n_wrinkled, s.n_defects, s.net_charge,
                          s.n_open_regions, s.m_mean, s.m_inner, s.m_outer,
                          s.dm if s.n_wrinkled else None,
                          s.defects_per_wrinkle,
                          analysis.pattern_class_name(s.pattern),
                          s.n_buffer_defects)
    stages = [_protocol.Stage(t.name.decode(), t.tau, t.energy, t.steps,
                              t.seconds,
                              errors.STATUS_NAMES.get(t.status, t.status),
                              _relax.STOPS.get(t.stop, t.stop),
                              bool(t.converged))
              for t in (c.stages[k] for k in range(c.n_stages))]
    p = c.params
    return CaseResult(
        errors.STATUS_NAMES.get(c.status, str(c.status)), rr.converged,
        rr.run_status, rr.stop, rr.steps, rr.seconds, rr.energy,
        rr.force_inf, rr.energy_change, rr, c.nr, c.ntheta,
        Params(tau=p.tau, bo=p.bo, eps=p.eps, stretch=p.stretch,
               r_out=p.r_out, nu=p.nu),
        c.protocol.decode(), stages,
        [_lib._text(c.warnings.message[k].value)
         for k in range(c.warnings.count)],
        bool(c.measured), c.L_measured, c.L_fit, c.L_tft, c.L_residual,
        c.zeta_max, analysis.pattern_class_name(c.pattern), c.n_summary, sm,
        r, amp, m, wr, np.column_stack([r[inside], m[inside]]), c.levels)


def _need():
    if not _AVAILABLE:
        raise NotImplementedError("this build of libwrinkle (%s) has no "
                                  "case layer" % _lib.path)


def _levels(levels):
    """levels as wr_case takes it: "auto" (or 0) is WR_CASE_LEVELS_AUTO."""
    if isinstance(levels, str):
        if levels != "auto":
            raise ValueError("levels: 'auto' or 1..6, not %r" % levels)
        return 0
    if isinstance(levels, bool) or int(levels) != levels or levels < 0:
        raise ValueError("levels: 'auto' or 1..6, not %r" % (levels,))
    return int(levels)


def _case(params, protocol, levels, checkpoint, options):
    """The CCase of run_case's arguments (options: sheet keywords, the
    Relaxer's options, Relaxer.run's stopping rule)."""
    sheet = {k: options.pop(k) for k in list(options)
             if k in _PARAM_KEYWORDS}
    if sheet and params is not None:
        raise TypeError("run_case: give params or the sheet's keywords, "
                        "not both")
    if sheet:
        sheet.setdefault("r_out", sheet.pop("rout", 10.0))
    p = Params(**sheet) if sheet else as_params(params)
    run = {k: options.pop(k) for k in list(options) if k in _RUN_KEYS}
    if "noise" in options:
        options["zeta_noise"] = options.pop("noise")
    options.setdefault("nr", 0)      # 0: the library's automatic grid
    options.setdefault("ntheta", 0)
    c = CCase()
    _default(ctypes.byref(c))
    c.params = p._c
    c.relax = _relax.options_buffer(p, options, "run_case")
    c.run = ro = _relax.run_options_struct(**run)
    c._keep = ro  # the checkpoint path's buffer
    spec = None if protocol is None else str(protocol).encode()
    ck = None if checkpoint is None else _lib.fspath(checkpoint)
    c.protocol, c.checkpoint, c.levels = spec, ck, _levels(levels)
    c._strings = (spec, ck)
    return c


def _go(call, c, progress, callback, relaxer):
    """Run call(case, result, handle out) with a monitor (progress,
    callback, Ctrl-C) and turn its result into a CaseResult."""
    prog = _relax._Progress(None if progress is True else progress) \
        if progress else None

    def user(info):
        if prog is not None:
            prog(info)
        return callback(info) if callback is not None else False
    mon = Monitor(_relax.MONITOR,
                  lambda i: _relax.Info(i.step, i.energy, i.force_inf,
                                        i.energy_change, i.dt, i.elapsed),
                  user)
    c.run.monitor = mon.c_fn
    res = CCaseResult()
    h = _V()
    with mon.sigint():
        status = call(ctypes.byref(c), ctypes.byref(res), ctypes.byref(h))
    detail = _lib.last_error() if status else ""
    rx = _relax.Relaxer._from_handle(h) if h.value else None
    try:
        if not res.relaxed or status != res.status or status in _HARD:
            _lib.raise_status(status, "wr_case_run", detail)
        out = _result(res, status, detail)
    except BaseException:
        if rx is not None:
            rx.close()
        raise
    finally:
        _free(ctypes.byref(res))
    mon.reraise(out)
    if relaxer:
        return out, rx
    if rx is not None:
        rx.close()
    return out


def run_case(params=None, protocol=None, levels="auto", checkpoint=None,
             progress=False, callback=None, relaxer=False, **options):
    """Run one case (wr_case_run) and return its CaseResult, or
    (CaseResult, Relaxer) with relaxer=True.  params: a Params, or the
    sheet by Params' keywords (r_out 10 when not given, as `wrinkle
    relax`).  levels: "auto" (the default: first a relaxation on the
    automatic grid when the grid is at least twice it in each direction,
    wr_case_auto_start) or 1..6 (halvings).  A relaxation that ends on a limit, a fault or the monitor
    is a result (converged False); failures before any relaxation and
    argument and I/O errors raise (WrinkleError with the library's
    message)."""
    _need()
    c = _case(params, protocol, levels, checkpoint, options)
    return _go(lambda a, r, h: _run(a, r, h), c, progress, callback, relaxer)


def auto_start(params, nr, ntheta, **options):
    """The start grid (nr0, ntheta0) of levels="auto" for the sheet params
    (a Params) on the grid nr x ntheta (wr_case_auto_start): the automatic
    grid when nr x ntheta is at least twice it in each direction, else
    None.  options: the Relaxer's options that shape the automatic grid
    (r_fine, fine_fraction)."""
    _need()
    p = as_params(params)
    o = _relax.options_buffer(p, dict(options, nr=0, ntheta=0), "auto_start")
    a, b = _sz(), _sz()
    _auto_start(p._ref, o, int(nr), int(ntheta), ctypes.byref(a),
                ctypes.byref(b))
    return (a.value, b.value) if a.value else None


def validate(params=None, protocol=None, levels="auto", **options):
    """Check a case as run_case would take it (wr_case_validate): raises
    WrinkleError with the library's message, else returns None."""
    _need()
    c = _case(params, protocol, levels, None, options)
    _validate(ctypes.byref(c))


def continue_case(rx, levels=1, checkpoint=None, progress=False,
                  callback=None, relaxer=False, **run):
    """Go on from a Relaxer (e.g. Relaxer.from_checkpoint) as run_case
    would (wr_case_continue): relax to the stopping rule (run: Relaxer.run's
    keywords), first on levels coarser grids if levels > 1, write
    checkpoint, measure.  The Relaxer is taken over (closed here); with
    relaxer=True the relaxed sheet comes back as a new Relaxer."""
    _need()
    bad = [k for k in run if k not in _RUN_KEYS]
    if bad:
        raise TypeError("continue_case: unknown option(s) %s" % bad)
    c = CCase()
    _default(ctypes.byref(c))
    c.run = ro = _relax.run_options_struct(**run)
    c._keep = ro
    ck = None if checkpoint is None else _lib.fspath(checkpoint)
    c.checkpoint, c.levels, c._strings = ck, _levels(levels), (ck,)
    h = rx._ptr()
    rx._h = None  # the library owns the handle from here
    return _go(lambda a, r, o: _continue(a, h, None, r, o), c, progress,
               callback, relaxer)


def measure(rx):
    """The case's measures and class (wr_case_measure) of a Relaxer's
    current state, by the same rule as run_case: L_measured (NaN: flat),
    L_fit, L_tft, L_residual, zeta_max, pattern, summary over the rings
    r <= L_measured (at least 2), r, amp, m, wrinkled, m_of_r.  The
    relaxation fields (status, steps, energy, ...) are those of a run of
    no steps: read them from the RelaxResult."""
    _need()
    res = CCaseResult()
    try:
        _measure(rx._ptr(), None, errors.OK, ctypes.byref(_relax.CResult()),
                 ctypes.byref(res))
        return _result(res, errors.OK, "")
    finally:
        _free(ctypes.byref(res))
