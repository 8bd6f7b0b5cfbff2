"""The explicit-time Föppl-von Kármán relaxer of the Lamé set-up
(docs/theory.md Sec. 6; paper SI Sec. 7A; include/wrinkle/relax.h): FIRE 2.0 or
damped dynamics on a stretched polar grid, with a Python monitor (progress,
stop, Ctrl-C), energy history, measurements, .npy / .vts / CSV output and
bit-identical checkpoints.

    >>> p = wrinkle.Params(tau=6, bond=30, sqrt_bo_eps=0.03, r_out=12,
    ...                    stretch=1e3)
    >>> with wrinkle.Relaxer(p, nr=160, ntheta=512) as rx:
    ...     # or wrinkle.Relaxer(tau=6, bond=30, sqrt_bo_eps=0.03, rout=12,
    ...     #                    stretch=1e3, nr=160, ntheta=512)
    ...     res = rx.run(max_steps=20000, ftol=1e-4, progress=True)
    ...     zeta = rx.state().zeta            # [nr][ntheta]
    ...     rx.measure().L_measured, rx.history().total
    ...     rx.save("out/run")                # zeta.npy ... sheet.vts

A Python exception in ``callback`` (and KeyboardInterrupt) stops the run
cleanly after the current step and is re-raised; the state stays
consistent, so ``rx.checkpoint(path)`` afterwards resumes bit-identically.
"""
import ctypes
import math
import os
import sys
import time
from collections import namedtuple

import numpy as np

from . import _lib, errors, scales, tft
from . import options as _options
from ._callback import Monitor
from ._handle import Handle
from .params import (KEYWORDS as _PARAM_KEYWORDS, Params, as_params,
                     si_json, warn_all)

_AVAILABLE = _lib.has("wr_relax_create")

# Option names: the library's tables (names.h).
INTEGRATORS = _lib.NAMES["relax_integrator"]
INITS = _lib.NAMES["relax_init"]
PRECONDS = _lib.NAMES["relax_precond"]
BENDINGS = _lib.NAMES["relax_bending"]
STOPS = {v: k for k, v in _lib.NAMES["relax_stop"].items()}

RelaxEnergy = namedtuple("RelaxEnergy",
                         "stretch bend substrate boundary total")
Info = namedtuple("Info", "step energy force_inf energy_change dt elapsed")
State = namedtuple("State", "u_r u_theta zeta")
Stresses = namedtuple("Stresses", "r sigma_rr sigma_tt")
Measure = namedtuple("Measure", "L_measured zeta_max amp m")
History = namedtuple("History", "step stretch bend substrate boundary total "
                     "force_inf dt")

_u64 = ctypes.c_uint64
_d = ctypes.c_double
_sz = ctypes.c_size_t
_i = ctypes.c_int
_P = ctypes.POINTER
_V = ctypes.c_void_p

if _AVAILABLE:
    @_lib.mirror("wr_relax_energy")
    class CEnergy(ctypes.Structure):
        _fields_ = [(k, _d) for k in RelaxEnergy._fields]

    @_lib.mirror("wr_relax_info")
    class CInfo(ctypes.Structure):
        _fields_ = [("step", _u64), ("energy", _d), ("force_inf", _d),
                    ("energy_change", _d), ("dt", _d), ("elapsed", _d)]

    MONITOR = ctypes.CFUNCTYPE(_i, _P(CInfo), _V)

    @_lib.mirror("wr_relax_run_options")
    class CRunOptions(ctypes.Structure):
        _fields_ = [("max_steps", _u64), ("max_seconds", _d), ("ftol", _d),
                    ("etol", _d), ("etol_window", _u64),
                    ("history_every", _u64), ("checkpoint_every", _u64),
                    ("checkpoint_path", ctypes.c_char_p),
                    ("monitor", MONITOR), ("user", _V),
                    ("require_both", _i)]

    @_lib.mirror("wr_relax_result")
    class CResult(ctypes.Structure):
        _fields_ = [("stop", _i), ("steps", _u64), ("steps_run", _u64),
                    ("seconds", _d), ("energy", CEnergy),
                    ("force_inf", _d), ("energy_change", _d), ("dt", _d),
                    ("precond_refreshes", _u64), ("precond_seconds", _d)]

    D = _lib.declare
    F64, F64o, F64oo = _lib.F64, _lib.F64_OUT, _lib.F64_OUT_OPT
    _memory_bytes = D("wr_relax_memory_bytes",
                      [_V, _P(ctypes.c_size_t)], optional=True)
    _run_options_default = D("wr_relax_run_options_default",
                             [_P(CRunOptions)])
    _create = D("wr_relax_create", [_lib.PP, _V, _P(_V)])
    _create_from = D("wr_relax_create_from", [_V, _V, _P(_V)])
    _destroy = D("wr_relax_destroy", [_V], None, status=False)
    _run = D("wr_relax_run", [_V, _P(CRunOptions), _P(CResult)],
             status=False)
    _stop_converged = D("wr_relax_stop_converged", [_i], _i, status=False)
    _shape = D("wr_relax_shape", [_V, _P(_sz), _P(_sz)])
    _radii = D("wr_relax_radii", [_V, F64o])
    _params = D("wr_relax_params", [_V, _lib.PP, _V])
    _get_state = D("wr_relax_get_state", [_V, F64oo, F64oo, F64oo])
    _set_state = D("wr_relax_set_state", [_V, F64, F64, F64])
    _energy_eval = D("wr_relax_energy_eval",
                     [_V, F64, F64, F64, _P(CEnergy), F64oo, F64oo, F64oo])
    _stresses = D("wr_relax_stresses", [_V, F64o, F64o, F64o])
    _eliminate = D("wr_relax_eliminate_inplane", [_V, _P(_d)])
    _history = D("wr_relax_history", [_V, _P(_sz), F64oo, _sz])
    _history_csv = D("wr_relax_history_write_csv", [_V, ctypes.c_char_p])
    _measure = D("wr_relax_measure", [_V, _d, _P(_d), _P(_d), F64oo, F64oo])
    _write_vts = D("wr_relax_write_vts", [_V, ctypes.c_char_p])
    _ckpt_write = D("wr_relax_checkpoint_write", [_V, ctypes.c_char_p])
    _ckpt_read = D("wr_relax_checkpoint_read", [ctypes.c_char_p, _P(_V)])
    _radii_default = D("wr_relax_radii_default",
                       [_d, _d, _d, _sz, F64o])
    _resolution = D("wr_relax_resolution",
                    [_lib.PP, _d, _d, _P(_sz), _P(_sz)])
    _resolution_level = D("wr_relax_resolution_level",
                          [_sz, _sz, ctypes.c_uint, _P(_sz), _P(_sz)])


def resolution(params, r_fine=0.0, fine_fraction=None):
    """(nr, ntheta) of the automatic grid (wr_relax_resolution: the rule of
    `wrinkle relax` and `wrinkle sweep`), used by Relaxer when nr or
    ntheta is not given."""
    _need()
    if fine_fraction is None:
        fine_fraction = _table().option("fine_fraction").default
    nr, nt = _sz(), _sz()
    _resolution(as_params(params)._ref, float(r_fine), float(fine_fraction),
                ctypes.byref(nr), ctypes.byref(nt))
    return nr.value, nt.value


def resolution_level(nr, ntheta, level):
    """(nr, ntheta) of the grid coarser by 2**level in each direction than
    nr x ntheta (wr_relax_resolution_level: the coarse levels of `wrinkle
    relax --multilevel`); ValueError (EDOMAIN) below the relaxer's 8 x 4."""
    _need()
    a, b = _sz(), _sz()
    _resolution_level(int(nr), int(ntheta), int(level), ctypes.byref(a),
                      ctypes.byref(b))
    return a.value, b.value


def available():
    """True if the loaded library has the relaxer."""
    return _AVAILABLE


def _need():
    if not _AVAILABLE:
        raise NotImplementedError("this build of libwrinkle (%s) has no "
                                  "relaxer" % _lib.path)


def _table():
    """The library's table of wr_relax_options (options.py)."""
    return _options.table("relax")


def default_options():
    """wr_relax_options_default as a dict (the library's table)."""
    _need()
    return _table().as_dict(_table().new())


def radii_default(r_out, r_fine, fine_fraction, nr):
    """The relaxer's stretched radii: nr nodes on [1, r_out], a fraction
    fine_fraction of the cells uniform over [1, r_fine]."""
    _need()
    out = np.empty(int(nr))
    _radii_default(float(r_out), float(r_fine), float(fine_fraction),
                   int(nr), out)
    return out


# `wrinkle relax --json`'s "status" of a wr_status (the CLI's names).
RUN_STATUS = {errors.OK: "converged", errors.EMAXITER: "max_steps",
              errors.EMAXTIME: "max_seconds", errors.ESTOPPED: "interrupted"}


class RelaxResult:
    """Outcome of Relaxer.run: status (int wr_status) / status_name
    ("WR_OK", ...), converged (True iff the stopping rule was met, status
    WR_OK), run_status (the CLI JSON's "status": "converged", "max_steps",
    "max_seconds", "interrupted", "failed"), stop (a name of
    wr_relax_stop_name, STOPS: for a converged run the criteria that
    held, force, energy or force_and_energy; else the limit that ended
    it: steps, time or monitor), criteria (the set of criteria that held
    at the last step: {"force"}, {"energy"}, {"force", "energy"}, or
    empty if the run did not converge), steps (total), steps_run,
    seconds, energy (RelaxEnergy), force_inf, energy_change, dt,
    precond_refreshes, precond_seconds (the preconditioner's builds and
    their time), infos (recorded monitor infos, if asked)."""

    def __init__(self, status, c, infos, detail):
        self.status = status
        self.status_name = errors.STATUS_NAMES.get(status, str(status))
        self.run_status = RUN_STATUS.get(status, "failed")
        self.reason = _lib.strerror(status)
        self.detail = detail
        self.converged = status == errors.OK
        self.stop = STOPS.get(c.stop, c.stop)
        # "force_and_energy" names both criteria
        self.criteria = (frozenset(str(self.stop).split("_and_"))
                         if self.converged and _stop_converged(c.stop)
                         else frozenset())
        self.steps = c.steps
        self.steps_run = c.steps_run
        self.seconds = c.seconds
        e = c.energy
        self.energy = RelaxEnergy(e.stretch, e.bend, e.substrate, e.boundary,
                                  e.total)
        self.force_inf = c.force_inf
        self.energy_change = c.energy_change
        self.dt = c.dt
        self.precond_refreshes = c.precond_refreshes
        self.precond_seconds = c.precond_seconds
        self.infos = infos

    def raise_for_status(self):
        if not self.converged:
            _lib.raise_status(self.status, "wr_relax_run", self.detail)
        return self

    def __repr__(self):
        return ("RelaxResult(status=%s, stop=%s, steps=%d, seconds=%.3g, "
                "energy=%.10g, force_inf=%.3g)"
                % (self.run_status, self.stop, self.steps, self.seconds,
                   self.energy.total, self.force_inf))


class _Progress:
    """At most one progress line per second on stderr."""

    def __init__(self, stream=None):
        self.stream = stream or sys.stderr
        self.last = -math.inf
        self.step = None

    def __call__(self, info, final=False):
        now = time.monotonic()
        if (final and info.step != self.step) or now - self.last >= 1.0:
            self.last, self.step = now, info.step
            self.stream.write("relax: step %d  E %.10g  |F| %.3e  dE/E %.2e"
                              "  dt %.3g  %.1f s\n"
                              % (info.step, info.energy, info.force_inf,
                                 info.energy_change, info.dt, info.elapsed))
            self.stream.flush()


def options_buffer(p, options, who="Relaxer"):
    """The wr_relax_options (an opaque buffer, options.py) of Relaxer's
    keyword options for params p, set by name through the library's
    table; the automatic grid where nr or ntheta is not given."""
    t = _table()
    buf = t.update(t.new(), options, who)
    given = {t.option(k.split("[")[0]).name for k in options}
    if "nr" not in given or "ntheta" not in given:
        nr, nt = resolution(p, t.get(buf, "r_fine"),
                            t.get(buf, "fine_fraction"))
        for k, v in (("nr", nr), ("ntheta", nt)):
            if k not in given:
                t.set(buf, k, v)
    return buf


def run_options_struct(max_steps=None, max_seconds=None, ftol=None,
                       etol=None, checkpoint_every=0, checkpoint_path=None,
                       require_both=True, converge=None, etol_window=None,
                       history_every=None):
    """The wr_relax_run_options of Relaxer.run's keywords (the library's
    defaults for None)."""
    o = CRunOptions()
    _run_options_default(ctypes.byref(o))
    for k, v in (("max_steps", max_steps), ("etol_window", etol_window),
                 ("history_every", history_every)):
        if v is not None:
            setattr(o, k, int(v))
    for k, v in (("max_seconds", max_seconds), ("ftol", ftol),
                 ("etol", etol)):
        if v is not None:
            setattr(o, k, float(v))
    o.checkpoint_every = int(checkpoint_every)
    if converge is not None:
        if converge not in ("both", "either"):
            raise ValueError("Relaxer.run: converge must be 'both' or "
                             "'either', not %r" % (converge,))
        require_both = converge == "both"
    o.require_both = 1 if require_both else 0
    ck = None if checkpoint_path is None else _lib.fspath(checkpoint_path)
    o.checkpoint_path = ck
    o._ck = ck  # keeps the path alive with the struct
    return o


class Relaxer(Handle):
    """A wr_relax handle for params (finite r_out).  Keyword options: the
    library's table of wr_relax_options (listed below; default_options()),
    by the fields' names or their aliases, the names of `wrinkle relax`'s
    options (noise for zeta_noise); nr and ntheta default to the automatic
    grid of resolution(), as `wrinkle relax`.  Without params, the sheet
    may be given by Params' keywords (tau, bond, eps or sqrt_bo_eps,
    stretch, r_out or rout, poisson; bo and nu as aliases), with r_out 10
    when not given, as `wrinkle relax`, or by the SI keywords (thickness,
    young, poisson, gamma_out, rho_g, rin, rout_m, tau or gamma_in: Params'
    SI input), with rout_m = 10 rin when not given.  The plausibility
    warnings of the sheet go through warnings.warn (PlausibilityWarning),
    as `wrinkle relax` prints them; with SI input si() gives the JSON's
    "si" object (metres and joules) and units the scales.

    Options:
"""

    _destroy_fn = staticmethod(lambda h: _destroy(h))
    # The RelaxResult of the last run() while the state is the one it
    # ended in (None after set_state / eliminate_inplane): the status that
    # report() and save()'s run.json give.
    _last = None

    def __init__(self, params=None, **options):
        _need()
        sheet = {k: options.pop(k) for k in list(options)
                 if k in _PARAM_KEYWORDS}
        if sheet and params is not None:
            raise TypeError("Relaxer: give params or the sheet's keywords "
                            "(%s), not both" % ", ".join(sorted(sheet)))
        si = any(k in sheet for k in ("thickness", "young", "gamma_out",
                                      "rho_g", "rin", "r_in", "rout_m",
                                      "r_out_m", "gamma_in"))
        if si and "rout_m" not in sheet and "r_out_m" not in sheet:
            rin = sheet.get("rin", sheet.get("r_in"))
            if rin is not None:  # R_out = 10 R_in, as `wrinkle relax`
                sheet["rout_m"] = 10.0 * float(rin)
        elif sheet and not si and "r_out" not in sheet and "rout" not in sheet:
            sheet["r_out"] = 10.0  # `wrinkle relax --rout`'s default
        super().__init__()
        p = Params(**sheet) if sheet else as_params(params)
        if p.dimensional is None:  # SI input warned when it was given
            warn_all(p.warnings())
        self._sheet = p
        c = options_buffer(p, options)
        h = ctypes.c_void_p()
        _create(p._ref, c, ctypes.byref(h))
        self._set_handle(h)
        self._init_shape()

    def _init_shape(self):
        nr, nt = _sz(), _sz()
        _shape(self._ptr(), ctypes.byref(nr), ctypes.byref(nt))
        self.nr, self.ntheta = nr.value, nt.value
        self.shape = (self.nr, self.ntheta)

    def refined(self, nr=None, ntheta=None):
        """A new Relaxer for the same sheet on an nr x ntheta grid (default
        twice this one in each direction), started from this state
        (wr_relax_create_from: spectral in theta, cubic spline in r)."""
        t = _table()
        c = t.new()
        _params(self._ptr(), None, c)
        t.set(c, "nr", nr or 0)  # 0: twice this grid (the library's rule)
        t.set(c, "ntheta", ntheta or 0)
        h = ctypes.c_void_p()
        _create_from(self._ptr(), c, ctypes.byref(h))
        new = Relaxer.__new__(Relaxer)
        Handle.__init__(new)
        new._set_handle(h)
        new._init_shape()
        new._sheet = getattr(self, "_sheet", None)
        return new

    @classmethod
    def _from_handle(cls, h):
        """A Relaxer owning the wr_relax handle h."""
        self = cls.__new__(cls)
        Handle.__init__(self)
        self._set_handle(h)
        self._init_shape()
        return self

    @classmethod
    def from_checkpoint(cls, path):
        """Resume from a checkpoint file (continues bit-identically)."""
        _need()
        self = cls.__new__(cls)
        Handle.__init__(self)
        h = ctypes.c_void_p()
        _ckpt_read(_lib.fspath(path), ctypes.byref(h))
        self._set_handle(h)
        self._init_shape()
        return self

    @property
    def radii(self):
        out = np.empty(self.nr)
        _radii(self._ptr(), out)
        return out

    r = radii

    @property
    def theta(self):
        return 2 * np.pi * np.arange(self.ntheta) / self.ntheta

    def _params_options(self):
        cp, co = _lib.CParams(), _table().new()
        _params(self._ptr(), ctypes.byref(cp), co)
        return cp, co

    @property
    def params(self):
        return Params._from_c(self._params_options()[0], validate=False)

    @property
    def options(self):
        """The handle's wr_relax_options as a dict (enums by name)."""
        return _table().as_dict(self._params_options()[1])

    @property
    def dimensional(self):
        """The SI input of the sheet (a Dimensional), or None."""
        p = getattr(self, "_sheet", None)
        return None if p is None else p.dimensional

    @property
    def units(self):
        """The SI scales of the library units (Units: length R_in, energy
        gamma_in R_in^2, ...) for SI input, else None."""
        p = getattr(self, "_sheet", None)
        return None if p is None else p.units

    def si(self, result=None):
        """`wrinkle relax --json`'s "si" object for SI input (None
        otherwise): input, units, R_in, R_out, L_measured, L_fit, L_tft,
        L_residual, lambda (lambda_bar), zeta_max in m, and energy {stretch,
        bend, substrate, boundary, total} in J, of result (a RelaxResult;
        default: the current state's energy)."""
        p = getattr(self, "_sheet", None)
        if p is None or p.dimensional is None:
            return None
        ext = self.extent()

        def maybe(f):
            try:
                return f(p)
            except ValueError:
                return math.nan
        e = (result.energy if result is not None else self.energy())._asdict()
        return si_json(
            p, [("R_in", 1.0), ("R_out", p.r_out),
                ("L_measured", ext.L_measured), ("L_fit", ext.L_fit),
                ("L_tft", maybe(tft.extent)),
                ("L_residual", maybe(tft.extent_residual)),
                ("lambda", scales.lambda_bar(p)),
                ("zeta_max", float(np.max(np.abs(self.zeta))))],
            [("energy", e)])

    def state(self):
        """Copies of the current u_r, u_theta, zeta ([nr][ntheta])."""
        outs = [np.empty(self.shape) for _ in range(3)]
        _get_state(self._ptr(), *outs)
        return State(*outs)

    @property
    def zeta(self):
        z = np.empty(self.shape)
        _get_state(self._ptr(), None, None, z)
        return z

    def _field(self, a, name):
        a = _lib.as_array(a)
        if a.shape != self.shape:
            raise ValueError("%s has shape %s, the relaxer is %s"
                             % (name, a.shape, self.shape))
        return a

    def set_state(self, u_r, u_theta, zeta):
        """Replace the state (resets velocities and integrator)."""
        _set_state(self._ptr(), self._field(u_r, "u_r"),
                   self._field(u_theta, "u_theta"), self._field(zeta, "zeta"))
        self._last = None

    def energy(self, state=None, gradient=False):
        """Discrete energy (RelaxEnergy) of a State (default: the current
        one); with gradient=True also (g_ur, g_ut, g_zeta)."""
        s = self.state() if state is None else state
        a = [self._field(x, n) for x, n in zip(s, State._fields)]
        e = CEnergy()
        g = [np.empty(self.shape) for _ in range(3)] if gradient \
            else [None] * 3
        _energy_eval(self._ptr(), *a, ctypes.byref(e), *g)
        en = RelaxEnergy(e.stretch, e.bend, e.substrate, e.boundary, e.total)
        return (en, State(*g)) if gradient else en

    def eliminate_inplane(self):
        """Replace u_r, u_theta by the exact minimiser of the energy at the
        current zeta (wr_relax_eliminate_inplane: Newton steps with the
        preconditioner's in-plane block; needs precond="linear"); returns
        the final max-norm in-plane force.  Resets velocities and the
        integrator.  The tool of the quadratic-response test: perturb zeta
        (set_state), eliminate, read energy()."""
        r = _d()
        self._last = None
        _eliminate(self._ptr(), ctypes.byref(r))
        return r.value

    def stresses(self):
        """Ring-averaged sigma_rr, sigma_tt at the nr-1 cell midpoints."""
        rm, srr, stt = (np.empty(self.nr - 1) for _ in range(3))
        _stresses(self._ptr(), rm, srr, stt)
        return Stresses(rm, srr, stt)

    def history(self):
        """Energy history (History of column arrays)."""
        n = _sz()
        _history(self._ptr(), ctypes.byref(n), None, 0)
        rows = np.empty((n.value, 8))
        if n.value:
            _history(self._ptr(), ctypes.byref(n), rows, n.value)
        return History(*(rows[:, k].copy() for k in range(8)))

    def measure(self, frac=0.0):
        """Deprecated: use wrinkle.case.measure(rx) (wr_case_measure), the
        measures and class of `wrinkle relax`, the sweeps and the docs
        (its L_measured is NaN for a flat sheet, as extent()'s).
        The relaxer's raw measures (wr_relax_measure): its own threshold
        extent (frac of the largest ring rms, 0.2 if 0; 1 for a flat
        sheet), zeta_max, and per ring the rms amplitude and the dominant
        azimuthal mode of zeta."""
        L, zm = _d(), _d()
        amp, m = np.empty(self.nr), np.empty(self.nr)
        _measure(self._ptr(), float(frac), ctypes.byref(L), ctypes.byref(zm),
                 amp, m)
        return Measure(L.value, zm.value, amp, m)

    def analysis(self, **params):
        """wrinkle.analysis.Analysis of this grid with the sheet's flat
        floor (wr_analysis_params_for_sheet; keywords override); use it on
        self.zeta: .summarize, .zones, .defects, .wrinkle_number."""
        from . import analysis
        kw = analysis.params_for_sheet(self.params)
        kw.update(params)
        return analysis.Analysis(self.radii, self.ntheta, **kw)

    def extent(self):
        """The one L_measured (and the threshold-free L_fit) of the current
        zeta, as `wrinkle relax` and the sweeps report it
        (wr_analysis_extent with the sheet's flat floor; NaN: no
        wrinkles)."""
        with self.analysis() as a:
            return a.extent(np.ascontiguousarray(self.zeta))

    def write_history_csv(self, path):
        _history_csv(self._ptr(), _lib.fspath(path))

    def write_vts(self, path):
        """The deformed sheet as a VTK XML structured grid (ParaView)."""
        _write_vts(self._ptr(), _lib.fspath(path))

    def checkpoint(self, path):
        """Versioned, checksummed checkpoint (crash-safe write)."""
        _ckpt_write(self._ptr(), _lib.fspath(path))

    # The files of a run (`wrinkle relax --out DIR`'s list).
    OUTPUTS = ("u_r.npy", "u_theta.npy", "zeta.npy", "radii.npy",
               "sheet.vts", "energy.csv", "checkpoint.wrc", "sheet.json",
               "run.json")

    def report(self, result=None):
        """The object `wrinkle relax --json` prints, for the current state
        and result (a RelaxResult; default: that of the last run(), if the
        state has not been set since): status, stop, steps, seconds,
        energy, force_inf, energy_change (None without a result), the
        options the library's table reports (options.REPORT: the grid,
        the preconditioner, the bending), precond_refreshes,
        precond_seconds, levels (1: this handle's grid alone; a case's
        coarse start is wrinkle.case's), L_measured, L_fit (extent()), L_tft, L_residual,
        class (over the rings r <= L_measured), m_of_r ([r, dominant mode]
        of the wrinkled rings r <= L_measured), zeta_max, and si (si())
        for SI input.  Non-finite numbers are NaN here (null in the
        JSON)."""
        from . import tft
        res = self._last if result is None else result
        p, o, r = self.params, self.options, self.radii
        z = np.ascontiguousarray(self.zeta)
        with self.analysis() as a:
            ext = a.extent(z)
            wr = a.ring_amplitude(z).wrinkled
            mdom = a.wrinkle_number(z).m_dom
        cls = "flat"
        inside = r <= ext.L_measured          # all False for NaN
        if inside.any():
            n = max(int(np.count_nonzero(inside)), min(2, self.nr))
            from . import analysis
            with analysis.Analysis(r[:n], self.ntheta,
                                   **analysis.params_for_sheet(p)) as a:
                cls = a.summarize(np.ascontiguousarray(z[:n])).pattern

        def nan_if_refused(fn):
            try:
                return fn(p)
            except ValueError:
                return math.nan
        e = None if res is None else res.energy._asdict()
        si = self.si(res)
        get = (lambda k: None) if res is None else \
            (lambda k: getattr(res, k))
        return {"status": None if res is None else res.run_status,
                "stop": get("stop"), "steps": get("steps"),
                "seconds": get("seconds"), "energy": e,
                "force_inf": get("force_inf"),
                "energy_change": get("energy_change"),
                **{op.name: o[op.name] for op in _table()
                   if op.flags & _options.REPORT},
                "precond_refreshes": get("precond_refreshes"),
                "precond_seconds": get("precond_seconds"),
                "levels": None if res is None else 1,  # one grid's run
                "L_measured": ext.L_measured, "L_fit": ext.L_fit,
                "L_tft": nan_if_refused(tft.extent),
                "L_residual": nan_if_refused(tft.extent_residual),
                "class": cls,
                "m_of_r": [[float(r[i]), float(mdom[i])]
                           for i in range(self.nr) if wr[i] and inside[i]],
                "zeta_max": float(np.max(np.abs(z))),
                **({} if si is None else {"si": si})}

    def save(self, directory, overwrite=False):
        """The files `wrinkle relax --out DIR` writes: zeta.npy, u_r.npy,
        u_theta.npy, radii.npy, sheet.vts, energy.csv, checkpoint.wrc,
        sheet.json (the sheet, read by `wrinkle analyze DIR` and `wrinkle
        plot DIR`: wrinkle.rundir.write_sheet_json) and run.json
        (report(): how the last run() ended; written only if the state is
        that run's, i.e. not set since, else removed so that no stale
        status stays beside the files).
        A directory that already holds a run's outputs (OUTPUTS) is
        refused with FileExistsError unless overwrite=True, as `wrinkle
        relax` refuses it without --force; a file that is not a directory
        raises NotADirectoryError.  Returns directory."""
        from . import npy, runfiles
        d = os.fspath(directory)
        if os.path.exists(d) and not os.path.isdir(d):
            raise NotADirectoryError("Relaxer.save: %r exists and is not a "
                                     "directory" % d)
        if not overwrite and os.path.isdir(d):
            there = [f for f in self.OUTPUTS
                     if os.path.exists(os.path.join(d, f))]
            if there:
                raise FileExistsError(
                    "Relaxer.save: %r holds the outputs of a run (%s); give "
                    "another directory, or overwrite=True" % (d, there[0]))
        os.makedirs(directory, exist_ok=True)
        s = self.state()
        for k in ("zeta", "u_r", "u_theta"):
            npy.save(os.path.join(directory, k + ".npy"), getattr(s, k))
        npy.save(os.path.join(directory, "radii.npy"), self.radii)
        self.write_vts(os.path.join(directory, "sheet.vts"))
        self.write_history_csv(os.path.join(directory, "energy.csv"))
        self.checkpoint(os.path.join(directory, "checkpoint.wrc"))
        sheet = getattr(self, "_sheet", None)   # with its SI input, if any
        runfiles.write_sheet_json(directory, sheet or self.params)
        run_json = os.path.join(directory, "run.json")
        if self._last is not None:
            runfiles.write_run_json(directory, self.report())
        elif os.path.exists(run_json):
            os.unlink(run_json)
        return directory

    def run(self, max_steps=None, max_seconds=None, ftol=None, etol=None,
            etol_window=None, history_every=None, checkpoint_every=0,
            checkpoint_path=None, callback=None, progress=False,
            record_every=0, require_both=True, converge=None):
        """Relax from the current state.  max_steps counts all steps of
        this relaxer, across resumes (as `wrinkle relax --max-steps`): a
        relaxer at step 150 (from_checkpoint) run with max_steps=300
        takes 150 more steps; result.steps is the total, result.steps_run
        this call's.  ``callback(info)`` (an Info) runs
        after every step; a true return stops (status WR_ESTOPPED, stop
        "monitor"); an exception stops and is re-raised here.
        progress=True prints one line a second on stderr (or pass a
        file).  record_every=k keeps every k-th Info in result.infos.
        By default (require_both=True, `--converge both`, the library's
        default) the run converges when force_inf <= ftol (1e-4) and the
        relative energy change over the last etol_window (1000) steps is
        <= etol (1e-6), so never before etol_window steps; etol=0 leaves
        the force alone.  require_both=False (or converge="either") stops
        when either criterion holds, the old default.  converge="both" /
        "either", if given, overrides require_both.
        Limits, stops and numerical faults (WR_ENUMERIC) are reported in
        the result (result.converged, result.status_name, and
        result.raise_for_status()); argument and I/O errors raise.
        Ctrl-C stops the run cleanly at the next step and raises
        KeyboardInterrupt (its .result is the RelaxResult); the relaxer
        keeps the state it reached and can run on."""
        o = run_options_struct(max_steps, max_seconds, ftol, etol,
                               checkpoint_every, checkpoint_path,
                               require_both, converge, etol_window,
                               history_every)
        ck = o.checkpoint_path
        prog = None
        if progress:
            prog = _Progress(None if progress is True else progress)

        def user(info):
            if prog is not None:
                prog(info)
            return callback(info) if callback is not None else False
        infos = [] if record_every else None
        mon = Monitor(MONITOR, lambda c: Info(c.step, c.energy, c.force_inf,
                                              c.energy_change, c.dt,
                                              c.elapsed),
                      user, every=record_every or 1, record=infos)
        o.monitor = mon.c_fn
        res = CResult()
        with mon.sigint():
            status = _run(self._ptr(), ctypes.byref(o), ctypes.byref(res))
        detail = _lib.last_error() if status else ""
        hard = status in (errors.EINVAL, errors.EDOMAIN, errors.ENOMEM,
                          errors.EIO)
        out = None if hard else RelaxResult(status, res, infos, detail)
        self._last = out
        mon.reraise(out)
        if hard:
            _lib.raise_status(status, "wr_relax_run", detail)
        if prog is not None:
            prog(Info(out.steps, out.energy.total, out.force_inf,
                      out.energy_change, out.dt, out.seconds), final=True)
        return out

    def __repr__(self):
        if self.closed:
            return "Relaxer(closed)"
        return "Relaxer(%r, nr=%d, ntheta=%d)" % (self.params, self.nr,
                                                  self.ntheta)


if _AVAILABLE:
    Relaxer.__doc__ += _table().doc(" " * 8)
