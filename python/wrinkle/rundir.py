"""A relaxation's output directory (`wrinkle relax --out DIR`,
Relaxer.save): its files read and written the way the command-line tool
does, and the pattern analysis of the run by the library's measures
(include/wrinkle/analysis.h; docs/theory.md Sec. 7) with the rule of
`wrinkle relax`: L_measured from every ring, the summary (class, defects)
and m(r) over the rings r <= L_measured.

  zeta.npy u_r.npy u_theta.npy   [nr][ntheta] float64, theta fastest
  radii.npy                      the nr radii (units of R_in)
  sheet.json                     the sheet: {"tau", "Bo", "eps", "stretch",
                                 "r_out", "nu"} (r_out "inf" if unbounded),
                                 other keys (e.g. "si") kept as they are
  run.json                       the run's report, the object `wrinkle relax
                                 --json` prints (status, stop, steps,
                                 force_inf, energy_change, zeta_max, ...)
  energy.csv                     step,stretch,bend,substrate,boundary,total,
                                 force_inf,dt
  checkpoint.wrc, sheet.vts      the relaxer's state, the deformed sheet

    >>> run = wrinkle.rundir.load("relax-out")
    >>> run.params, run.zeta.shape, run.status().converged
    >>> m = wrinkle.rundir.measure(run)     # m.L_measured, m.summary, ...
    >>> wrinkle.rundir.write_sheet_json("mydir", params)   # as the CLI
"""
import math
import os
from collections import namedtuple

import numpy as np

from . import npy
# The run directory's file formats (re-exported: rundir.write_sheet_json, ...).
from .runfiles import (  # noqa: F401
    SHEET_KEYS, SI_KEYS, History, RunStatus, Sheet, json_ready, read_history,
    read_run_json, read_sheet_json, write_run_json, write_sheet_json)


class Run:
    """The files of one run directory (load()): path, params (Params),
    sheet_extra (sheet.json's other keys), radii, zeta, u_r, u_theta
    (None if absent), history (History or None), report (run.json's dict
    or None), checkpoint (its path or None)."""

    def __init__(self, path, params, sheet_extra, radii, zeta, u_r, u_theta,
                 history, report, checkpoint):
        self.path = path
        self.params = params
        self.sheet_extra = sheet_extra
        self.radii = radii
        self.zeta = zeta
        self.u_r = u_r
        self.u_theta = u_theta
        self.history = history
        self.report = report
        self.checkpoint = checkpoint

    @property
    def shape(self):
        return self.zeta.shape

    def status(self):
        """RunStatus: how the run ended, from run.json if it describes
        this zeta."""
        rep, zmax = self.report, float(np.max(np.abs(self.zeta)))
        h = self.history
        steps = int(h.step[-1]) if h is not None and h.step.size else None
        force = float(h.force_inf[-1]) if h is not None and h.step.size \
            else None
        if rep is None:
            note = "no run.json"
        elif rep.get("zeta_max") != zmax:
            note = "run.json is not of this zeta.npy"
        else:
            st = rep.get("status")
            return RunStatus(True, st == "converged", st, rep.get("stop"),
                             rep.get("steps"), rep.get("force_inf"),
                             rep.get("energy_change"), "")
        return RunStatus(False, None, None, None, steps, force, None, note)

    def __repr__(self):
        return "Run(%r, %d x %d, %r)" % (self.path, self.shape[0],
                                         self.shape[1], self.params)


def _load_array(directory, name, required, ndim):
    path = os.path.join(directory, name)
    if not os.path.isfile(path):
        if required:
            raise FileNotFoundError(
                "'%s' holds no %s: not the output directory of a run "
                "(wrinkle relax --out DIR, Relaxer.save)" % (directory, name))
        return None
    a = npy.load(path)
    if a.dtype != np.float64 or a.ndim != ndim:
        raise ValueError("'%s' must be a %d-D float64 array, not %d-D %s"
                         % (path, ndim, a.ndim, a.dtype))
    return a


def _check_directory(directory):
    d = os.fspath(directory)
    if not os.path.exists(d):
        raise FileNotFoundError("run directory '%s' does not exist" % d)
    if not os.path.isdir(d):
        raise NotADirectoryError("'%s' is not a directory (a run directory "
                                 "holds zeta.npy, radii.npy, sheet.json)" % d)
    return d


def load(directory):
    """Read a run directory (Run).  zeta.npy and radii.npy are required;
    the sheet comes from sheet.json, or from checkpoint.wrc without one.
    FileNotFoundError / NotADirectoryError / ValueError name the file."""
    d = _check_directory(directory)
    zeta = _load_array(d, "zeta.npy", True, 2)
    radii = _load_array(d, "radii.npy", True, 1)
    if radii.size != zeta.shape[0]:
        raise ValueError("'%s' has %d radii but zeta.npy has %d rings"
                         % (d, radii.size, zeta.shape[0]))
    fields = {}
    for k in ("u_r", "u_theta"):
        fields[k] = _load_array(d, k + ".npy", False, 2)
        if fields[k] is not None and fields[k].shape != zeta.shape:
            raise ValueError("'%s' has %s.npy of shape %s, zeta.npy %s"
                             % (d, k, fields[k].shape, zeta.shape))
    ck = os.path.join(d, "checkpoint.wrc")
    ck = ck if os.path.isfile(ck) else None
    sheet = read_sheet_json(d)
    if sheet is None and ck is None:
        raise FileNotFoundError("'%s' has neither sheet.json nor "
                                "checkpoint.wrc: the sheet is not known" % d)
    if sheet is None:
        from .relax import Relaxer
        with Relaxer.from_checkpoint(ck) as rx:
            sheet = Sheet(rx.params, {})
    return Run(d, sheet.params, sheet.extra, radii, zeta, fields["u_r"],
               fields["u_theta"], read_history(d), read_run_json(d), ck)


Measures = namedtuple("Measures", "L_measured L_fit L_tft L_residual r m "
                      "m_bar defects summary ell_par n_buffers eq17 "
                      "eq17_residual psi m_carrier zeta_max")
Measures.__doc__ = """The pattern analysis of a run (measure()):
L_measured, L_fit (wr_analysis_extent with the sheet's flat floor over
every ring; NaN: no wrinkles), L_tft (TFT extent), L_residual (with Eq. 9's
residual hoop stress; NaN where there is none); over the rings r <=
L_measured: r, m (autocorrelation m(r), NaN on flat rings), m_bar,
defects (record array r, theta, sign), summary (analysis.Summary: class,
defect count, ...), ell_par (buffer spacing / lambda, NaN on rings with
fewer than 6 buffers), n_buffers, eq17 and eq17_residual (Eq. 17 with
the TFT L and with L_residual, NaN outside), psi (demodulated amplitude)
and its carrier m_carrier; zeta_max."""


def _nan_if_refused(fn, *args):
    try:
        return fn(*args)
    except ValueError:
        return math.nan


def measure(run):
    """The library's pattern analysis of a Run (Measures), with the rule
    of `wrinkle relax`: the extent from every ring, the rest over the
    rings r <= L_measured (at least 2); flat (no rings) if there are no
    wrinkles."""
    from . import analysis, scales, tft
    p, r, z = run.params, run.radii, np.ascontiguousarray(run.zeta)
    kw = analysis.params_for_sheet(p)
    with analysis.Analysis(r, z.shape[1], **kw) as a:
        ext = a.extent(z)
    L_tft = _nan_if_refused(tft.extent, p)
    L_res = _nan_if_refused(tft.extent_residual, p)
    n = 0
    if math.isfinite(ext.L_measured):
        n = max(int(np.count_nonzero(r <= ext.L_measured)), min(2, r.size))
    rr, zz = r[:n], np.ascontiguousarray(z[:n])
    if n:
        with analysis.Analysis(rr, z.shape[1], **kw) as a:
            m = a.wrinkle_number(zz).m_acf
            defects = a.defects(zz)
            summary = a.summarize(zz)
            zones = a.zones(zz)
            psi, m_carrier = a.demodulate(zz)
        ell, nb = zones.ell_par_over_lambda, zones.n_buffers
    else:
        m = ell = np.zeros(0)
        nb = np.zeros(0, dtype=np.uintp)
        defects = np.zeros(0, dtype=analysis.DEFECT_DTYPE).view(np.recarray)
        summary, psi, m_carrier = None, np.zeros((0, z.shape[1]), complex), 0
    eq17 = _eq17(p, rr, None)
    eq17r = _eq17(p, rr, L_res) if math.isfinite(L_res) else \
        np.full(rr.size, math.nan)
    return Measures(ext.L_measured, ext.L_fit, L_tft, L_res, rr, m,
                    scales.m_bar(p, rr), defects, summary, ell, nb, eq17,
                    eq17r, psi, m_carrier, float(np.max(np.abs(z))))


def _eq17(p, r, L):
    from . import scales
    if r.size == 0:
        return np.zeros(0)
    try:
        return np.asarray(scales.ell_par_over_lambda_eq17(p, r, L), float)
    except ValueError:   # no wrinkled zone: no prediction
        return np.full(r.size, math.nan)


Stresses = namedtuple("Stresses", "r sigma_rr sigma_tt note")
Stresses.__doc__ = """Ring-averaged stresses of the saved state at the
cell midpoints (wr_relax_stresses), or None arrays and a note saying why
they are not available."""


def stresses(run):
    """Ring-averaged sigma_rr, sigma_tt of the saved state: the relaxer of
    checkpoint.wrc (its grid) set to zeta.npy, u_r.npy, u_theta.npy
    (Stresses; arrays None and a note without a checkpoint, or if the
    checkpoint's grid is not the files')."""
    if run.checkpoint is None:
        return Stresses(None, None, None, "no checkpoint.wrc")
    from .relax import Relaxer
    with Relaxer.from_checkpoint(run.checkpoint) as rx:
        if rx.shape != run.shape or not np.array_equal(rx.radii, run.radii):
            return Stresses(None, None, None, "checkpoint.wrc is of another "
                            "grid than zeta.npy")
        if run.u_r is not None and run.u_theta is not None:
            rx.set_state(run.u_r, run.u_theta, run.zeta)
        elif not np.array_equal(rx.zeta, run.zeta):
            return Stresses(None, None, None, "no u_r.npy / u_theta.npy and "
                            "checkpoint.wrc is of another state")
        st = rx.stresses()
    return Stresses(st.r, st.sigma_rr, st.sigma_tt, "")
