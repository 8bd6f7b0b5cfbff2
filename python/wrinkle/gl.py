"""Polar grids and the coarse-grained (Ginzburg-Landau) energy of a complex
wrinkle amplitude Psi (docs/theory.md Secs. 4-5, 7; paper Eqs. 10, 12, 13,
15-17; include/wrinkle/{grid,gl}.h): energies with exact gradients, L-BFGS
minimisation with a Python monitor, initial fields, .npy I/O, defects and
modulation lengths.

    >>> p = wrinkle.Params(tau=6, bond=27, sqrt_bo_eps=0.01)
    >>> with wrinkle.Grid(nr=48, ntheta=512, r_min=2.2, r_max=2.6) as g, \\
    ...      wrinkle.GL(g, p, carrier=129) as gl:
    ...     psi = gl.init_slaved() + gl.init_random(1e-2 * gl.psi_scale, seed=1)
    ...     res = gl.minimize(psi, max_evals=2000,
    ...                       callback=lambda it: it.iteration >= 500)
    ...     res.status, res.energy.total, gl.defects(res.psi)

Psi arrays are complex128 [nr][ntheta]; C-contiguous complex128 arrays are
passed without a copy (and ``minimize(psi, copy=False)`` updates psi in
place).  Shapes are checked here before any C call.
"""
import ctypes
import warnings
from collections import namedtuple

import numpy as np

from . import _lib, errors
from ._callback import Monitor
from ._handle import Handle
from .params import KEYWORDS as _PARAM_KEYWORDS, Params, as_params, warn_all

_AVAILABLE = _lib.has("wr_gl_create_lame") and _lib.has("wr_grid_create")

# Option names: the library's tables (names.h), e.g. SHEAR = {"eq15": 0, ...}.
UM_FORM = _lib.NAMES["gl_um_form"]
MSQ = _lib.NAMES["gl_msq"]
HOOP = _lib.NAMES["gl_hoop"]
HOOP_STRAIN = _lib.NAMES["gl_hoop_strain"]
SHEAR = _lib.NAMES["gl_shear"]
UM_PREF = _lib.NAMES["gl_um_prefactor"]
PSI_PREF = _lib.NAMES["gl_psi_prefactor"]
BC = _lib.NAMES["gl_bc"]
TERMS = _lib.NAMES["gl_term"]
_OPTION_ENUMS = dict(um_form="gl_um_form", msq="gl_msq", hoop="gl_hoop",
                     hoop_strain="gl_hoop_strain", shear="gl_shear",
                     bc_inner="gl_bc", bc_outer="gl_bc",
                     um_prefactor="gl_um_prefactor",
                     psi_prefactor="gl_psi_prefactor")

Energy = namedtuple("Energy", "u_m u_psi u_nonlin total")
Energy.__doc__ = "GL energy breakdown (unweighted terms) and weighted total."
IterInfo = namedtuple("IterInfo",
                      "iteration evaluations energy grad_inf seconds")
Modulation = namedtuple("Modulation", "ell mode contrast")
Background = namedtuple("Background",
                        "sigma_rr phi2 sigma_tt_abs m_bar dlogphi")
DemodInfo = namedtuple("DemodInfo", "carrier band captured")
DemodInfo.__doc__ = ("Carrier m_a and band used by demodulate(), and the "
                     "fraction of the ring power inside the band.")

_c_long = ctypes.c_long
_c_double = ctypes.c_double
_c_int = ctypes.c_int
_c_size_t = ctypes.c_size_t
_P = ctypes.POINTER
_V = ctypes.c_void_p

if _AVAILABLE:
    class CGridParams(ctypes.Structure):
        _fields_ = [("nr", _c_size_t), ("ntheta", _c_size_t),
                    ("r_min", _c_double), ("r_max", _c_double),
                    ("radii", _P(_c_double)), ("sector", ctypes.c_uint),
                    ("plan_measure", _c_int)]

    class CGLOptions(ctypes.Structure):
        _fields_ = [("carrier", _c_int), ("um_form", _c_int),
                    ("msq", _c_int), ("hoop", _c_int),
                    ("hoop_strain", _c_int), ("shear", _c_int),
                    ("eta", _c_double), ("weight_m", _c_double),
                    ("weight_psi", _c_double), ("weight_nonlin", _c_double),
                    ("bc_inner", _c_int), ("bc_outer", _c_int),
                    ("um_prefactor", _c_int), ("psi_prefactor", _c_int)]

    class CDemodOptions(ctypes.Structure):
        _fields_ = [("carrier", _c_int), ("band", _c_int)]

    class CDemodInfo(ctypes.Structure):
        _fields_ = [("carrier", _c_int), ("band", _c_int),
                    ("captured", _c_double)]

    class CBackground(ctypes.Structure):
        _fields_ = [("B", _c_double), ("K", _c_double), ("Y", _c_double),
                    ("sigma_rr", _P(_c_double)), ("phi2", _P(_c_double)),
                    ("sigma_tt_abs", _P(_c_double)),
                    ("m_bar", _P(_c_double)), ("dlogphi", _P(_c_double)),
                    ("nu", _c_double), ("r_out", _c_double)]

    class CEnergy(ctypes.Structure):
        _fields_ = [("u_m", _c_double), ("u_psi", _c_double),
                    ("u_nonlin", _c_double), ("total", _c_double)]

    class CIterInfo(ctypes.Structure):
        _fields_ = [("iteration", _c_long), ("evaluations", _c_long),
                    ("energy", _c_double), ("grad_inf", _c_double),
                    ("seconds", _c_double)]

    MONITOR = ctypes.CFUNCTYPE(_c_int, _P(CIterInfo), _V)

    class CMinOptions(ctypes.Structure):
        _fields_ = [("ftol_rel", _c_double), ("xtol_rel", _c_double),
                    ("maxeval", _c_long), ("maxtime", _c_double),
                    ("memory", _c_int), ("monitor", MONITOR), ("user", _V),
                    ("precond", _c_int), ("precond_every", _c_long),
                    ("starts", _c_int), ("start_noise", _c_double),
                    ("start_seed", ctypes.c_ulong)]

    class CMinResult(ctypes.Structure):
        _fields_ = [("status", _c_int), ("nlopt_result", _c_int),
                    ("iterations", _c_long), ("evaluations", _c_long),
                    ("energy", CEnergy), ("grad_inf", _c_double),
                    ("seconds", _c_double)]

    DEFECT_DTYPE = np.dtype([("r", np.float64), ("theta", np.float64),
                             ("charge", np.intc)], align=True)

    D = _lib.declare
    F64, F64o, F64oo = _lib.F64, _lib.F64_OUT, _lib.F64_OUT_OPT
    C128, C128o, C128oo = _lib.C128, _lib.C128_OUT, _lib.C128_OUT_OPT

    _grid_params_default = D("wr_grid_params_default", [_P(CGridParams)])
    _grid_create = D("wr_grid_create", [_P(CGridParams), _P(_V)])
    _grid_destroy = D("wr_grid_destroy", [_V], None, status=False)
    _grid_nr = D("wr_grid_nr", [_V], _c_size_t, status=False)
    _grid_ntheta = D("wr_grid_ntheta", [_V], _c_size_t, status=False)
    _grid_sector = D("wr_grid_sector", [_V], ctypes.c_uint, status=False)
    _grid_radii = D("wr_grid_radii", [_V], _P(_c_double), status=False)
    _grid_weights = D("wr_grid_weights", [_V], _P(_c_double), status=False)
    _grid_qtheta = D("wr_grid_qtheta", [_V], _c_double, status=False)
    _grid_theta = D("wr_grid_theta", [_V, _c_size_t], _c_double,
                    status=False)
    _grid_wavenumber = D("wr_grid_wavenumber", [_V, _c_size_t], _c_double,
                         status=False)
    _grid_integrate = D("wr_grid_integrate", [_V, F64, _P(_c_double)])
    _grid_memory_bytes = D("wr_grid_memory_bytes",
                           [_P(CGridParams), _P(_c_size_t)], optional=True)
    _gl_memory_bytes_for = D("wr_gl_memory_bytes_for",
                             [_V, _V, _c_double, _P(_c_size_t)])
    _gl_memory_bytes = D("wr_gl_memory_bytes", [_V, _P(_c_size_t)],
                         optional=True)
    _grid_dtheta = D("wr_grid_dtheta", [_V, C128, C128o])

    _opts_default = D("wr_gl_options_default", [_P(CGLOptions)])
    _opts_published = D("wr_gl_options_published", [_P(CGLOptions)],
                        optional=True)
    _gl_create = D("wr_gl_create", [_V, _P(CBackground), _P(CGLOptions),
                                    _P(_V)])
    _gl_create_lame = D("wr_gl_create_lame", [_V, _lib.PP, _P(CGLOptions),
                                              _P(_V)])
    _gl_destroy = D("wr_gl_destroy", [_V], None, status=False)
    _gl_get_options = D("wr_gl_get_options", [_V, _P(CGLOptions)])
    _gl_psi_scale = D("wr_gl_psi_scale", [_V], _c_double, status=False)
    _gl_grid = D("wr_gl_grid", [_V], _V, status=False)
    _gl_get_background = D("wr_gl_get_background", [_V] + [F64oo] * 5)
    _gl_eval = D("wr_gl_eval", [_V, C128, _P(CEnergy), C128oo])
    _gl_eval_term = D("wr_gl_eval_term", [_V, _c_int, C128, _P(_c_double),
                                          C128oo])
    _gl_gradcheck = D("wr_gl_gradcheck", [_V, C128, _c_size_t,
                                          ctypes.c_ulong, _P(_c_double)])
    _gl_init_slaved = D("wr_gl_init_slaved", [_V, C128o])
    _gl_init_local = D("wr_gl_init_local", [_V, C128o])
    _gl_init_pure = D("wr_gl_init_pure", [_V, _lib.PP, _c_double, _c_int,
                                          _c_int, C128o, _P(_c_int)])
    _gl_init_random = D("wr_gl_init_random", [_V, _c_double, ctypes.c_ulong,
                                              _c_int, C128o])
    _gl_psi_write = D("wr_gl_psi_write", [_V, ctypes.c_char_p,
                                          ctypes.c_char_p, C128])
    _gl_psi_read = D("wr_gl_psi_read", [_V, ctypes.c_char_p, C128o])
    _gl_min_options_default = D("wr_gl_min_options_default",
                                [_P(CMinOptions)])
    _gl_minimize_memory_bytes = D("wr_gl_minimize_memory_bytes",
                                  [_V, _P(CMinOptions), _P(_c_size_t)],
                                  optional=True)
    _gl_minimize = D("wr_gl_minimize", [_V, C128o, _P(CMinOptions),
                                        _P(CMinResult)], status=False)
    _gl_winding = D("wr_gl_winding", [_V, C128,
                                      _lib.ndptr(np.intc, writeable=True)])
    _gl_defects = D("wr_gl_defects", [_V, C128,
                                      _lib.ndptr(DEFECT_DTYPE, writeable=True,
                                                 nullable=True),
                                      _c_size_t, _P(_c_size_t)])
    _gl_modulation_length = D("wr_gl_modulation_length",
                              [_V, C128, F64o, F64oo])
    _gl_ell_par_eq17 = D("wr_gl_ell_par_eq17", [_V, F64o])
    _gl_demod_options_default = D("wr_gl_demod_options_default",
                                  [_P(CDemodOptions)], optional=True)
    _gl_demodulate = D("wr_gl_demodulate",
                       [_V, _c_size_t, _c_size_t, F64, F64,
                        _P(CDemodOptions), C128o, _P(CDemodInfo)],
                       optional=True)
    _gl_background_relax = D("wr_gl_background_relax", [_V, _V] + [F64o] * 4,
                             optional=True)
    _gl_c_bar = D("wr_gl_c_bar", [_V, _P(_c_double)], optional=True)


def published_prefactors():
    """The keyword options of the published prefactors (Eq. 10's B/2, Eq.
    16's 1/2 and 2 |sigma_tt|, Eq. 15's 1/8), as wr_gl_options_published()
    sets them: GL(grid, params, carrier, **published_prefactors()).  The
    defaults are the SI forms (docs/gl.md, the energy test)."""
    _need()
    c = CGLOptions()
    _opts_default(ctypes.byref(c))
    _opts_published(ctypes.byref(c))
    return {k: _lib.enum_name(_OPTION_ENUMS[k], getattr(c, k))
            for k in ("um_prefactor", "psi_prefactor", "shear")}


def available():
    """True if the loaded library has the grid and GL modules."""
    return _AVAILABLE


def _need():
    if not _AVAILABLE:
        raise NotImplementedError("this build of libwrinkle (%s) has no GL "
                                  "functionals" % _lib.path)


def _copy_vec(ptr, n):
    return np.ctypeslib.as_array(ptr, shape=(n,)).copy()


class Grid(Handle):
    """A polar grid (wr_grid): nr radii (uniform on [r_min, r_max] or the
    given ``radii``), ntheta angles on the sector [0, 2 pi / sector).
    Create/close call the FFTW planner (not thread-safe)."""

    _destroy_fn = staticmethod(lambda h: _grid_destroy(h))

    def __init__(self, nr=None, ntheta=None, r_min=None, r_max=None,
                 radii=None, sector=1, plan_measure=False):
        _need()
        super().__init__()
        c = CGridParams()
        _grid_params_default(ctypes.byref(c))
        keep = None
        if radii is not None:
            keep = _lib.as_array(np.reshape(radii, -1))
            c.radii = keep.ctypes.data_as(_P(_c_double))
            c.nr = keep.size if nr is None else int(nr)
            if c.nr != keep.size:
                raise ValueError("Grid: nr = %d but %d radii given"
                                 % (c.nr, keep.size))
        elif nr is not None:
            c.nr = int(nr)
        if ntheta is not None:
            c.ntheta = int(ntheta)
        if r_min is not None:
            c.r_min = float(r_min)
        if r_max is not None:
            c.r_max = float(r_max)
        c.sector = int(sector)
        c.plan_measure = int(bool(plan_measure))
        h = ctypes.c_void_p()
        _grid_create(ctypes.byref(c), ctypes.byref(h))
        self._set_handle(h)
        self.nr = int(_grid_nr(h))
        self.ntheta = int(_grid_ntheta(h))
        self.sector = int(_grid_sector(h))
        self.shape = (self.nr, self.ntheta)

    @property
    def radii(self):
        return _copy_vec(_grid_radii(self._ptr()), self.nr)

    r = radii

    @property
    def weights(self):
        """Trapezoid weights w_i of the one quadrature rule."""
        return _copy_vec(_grid_weights(self._ptr()), self.nr)

    @property
    def qtheta(self):
        return _grid_qtheta(self._ptr())

    @property
    def theta(self):
        h = self._ptr()
        return np.array([_grid_theta(h, j) for j in range(self.ntheta)])

    @property
    def wavenumbers(self):
        h = self._ptr()
        return np.array([_grid_wavenumber(h, j) for j in range(self.ntheta)])

    def zeros(self):
        """A complex128 zero field of the grid's shape."""
        return np.zeros(self.shape, dtype=np.complex128)

    def check(self, a, dtype=np.complex128, name="field"):
        a = _lib.as_array(a, dtype)
        if a.shape != self.shape:
            raise ValueError("%s has shape %s, the grid is %s"
                             % (name, a.shape, self.shape))
        return a

    def integrate(self, f):
        """sum_i w_i sum_j q f_ij of a real [nr][ntheta] array."""
        v = ctypes.c_double()
        _grid_integrate(self._ptr(), self.check(f, np.float64),
                        ctypes.byref(v))
        return v.value

    def dtheta(self, psi, out=None):
        """Spectral d_theta of a complex field (out may be psi)."""
        a = self.check(psi)
        if out is None:
            out = np.empty(self.shape, dtype=np.complex128)
        else:
            out = self._out(out)
        _grid_dtheta(self._ptr(), a, out)
        return out

    def _out(self, out):
        if (not isinstance(out, np.ndarray) or out.dtype != np.complex128
                or out.shape != self.shape or not out.flags.c_contiguous
                or not out.flags.writeable):
            raise ValueError("out must be a writeable C-contiguous "
                             "complex128 array of shape %s" % (self.shape,))
        return out

    # measurements that need only the grid
    def winding(self, psi):
        """Winding number of Psi around each ring (full circle)."""
        w = np.empty(self.nr, dtype=np.intc)
        _gl_winding(self._ptr(), self.check(psi), w)
        return w

    def defects(self, psi):
        """Phase defects: structured array r, theta, charge."""
        a = self.check(psi)
        n = ctypes.c_size_t()
        _gl_defects(self._ptr(), a, None, 0, ctypes.byref(n))
        out = np.zeros(n.value, dtype=DEFECT_DTYPE)
        if n.value:
            _gl_defects(self._ptr(), a, out, out.size, ctypes.byref(n))
        return out[:n.value]

    def modulation_length(self, psi):
        """Modulation(ell, mode, contrast) per ring: ell = 2 pi r / p, the
        arc length of one lobe of |Psi|, from the largest non-zero mode p of
        |Psi|^2 (NaN if unmodulated; wr_gl_modulation_length), and that
        mode's contrast 2 |c_p| / c_0 (1 for |cos(n theta)|, small for a
        weakly rippled ring; judge ell with it), computed here by the same
        direct sum as `wrinkle gl`."""
        a = self.check(psi)
        ell, mode = np.empty(self.nr), np.empty(self.nr)
        _gl_modulation_length(self._ptr(), a, ell, mode)
        rho = a.real ** 2 + a.imag ** 2
        th = self.theta
        con = np.full(self.nr, np.nan)
        for i in np.flatnonzero(np.isfinite(mode)):
            c0 = rho[i].sum()
            cp = (rho[i] * np.exp(-1j * mode[i] * th)).sum()
            con[i] = 2 * abs(cp) / c0 if c0 > 0 else np.nan
        return Modulation(ell, mode, con)

    def init_random(self, amplitude, seed=1, add_to=None):
        """Seeded complex Gaussian noise of rms |Psi| = amplitude; with
        add_to (a complex field) the noise is added to a copy of it."""
        if add_to is None:
            psi, add = self.zeros(), 0
        else:
            psi, add = np.array(self.check(add_to), copy=True), 1
        _gl_init_random(self._ptr(), float(amplitude), int(seed), add, psi)
        return psi

    def init_pure(self, params, r_a, carrier, sign=1):
        """Pure state of Eq. 13 about r_a: (psi, n) with n the azimuthal
        number used."""
        p = as_params(params)
        psi = self.zeros()
        n = ctypes.c_int()
        _gl_init_pure(self._ptr(), p._ref, float(r_a), int(carrier),
                      int(sign), psi, ctypes.byref(n))
        return psi, n.value

    def save_psi(self, path, psi, radii_path=None):
        """Write psi (complex128) and the radii (float64) as .npy."""
        _gl_psi_write(self._ptr(), _lib.fspath(path),
                      None if radii_path is None else _lib.fspath(radii_path),
                      self.check(psi))

    def load_psi(self, path):
        """Read a complex128 (nr, ntheta) .npy file of this grid's shape."""
        psi = self.zeros()
        _gl_psi_read(self._ptr(), _lib.fspath(path), psi)
        return psi

    def __repr__(self):
        if self.closed:
            return "Grid(closed)"
        r = self.radii
        return "Grid(nr=%d, ntheta=%d, r=[%g, %g], sector=%d)" % (
            self.nr, self.ntheta, r[0], r[-1], self.sector)


class MinResult:
    """Outcome of GL.minimize: status (int), status_name, converged,
    stopped, nlopt_result, iterations, evaluations, energy (Energy),
    grad_inf, seconds, psi (the best field), history (list of IterInfo if
    recorded)."""

    def __init__(self, c, psi, history):
        self.status = c.status
        self.status_name = errors.STATUS_NAMES.get(c.status, str(c.status))
        self.reason = _lib.strerror(c.status)
        self.converged = c.status == errors.OK
        self.stopped = c.status == errors.ESTOPPED
        self.nlopt_result = c.nlopt_result
        self.iterations = c.iterations
        self.evaluations = c.evaluations
        e = c.energy
        self.energy = Energy(e.u_m, e.u_psi, e.u_nonlin, e.total)
        self.grad_inf = c.grad_inf
        self.seconds = c.seconds
        self.psi = psi
        self.history = history
        self.detail = ""

    def raise_for_status(self):
        """Raise the matching WrinkleError unless the run converged."""
        if not self.converged:
            _lib.raise_status(self.status, "wr_gl_minimize", self.detail)
        return self

    def __repr__(self):
        return ("MinResult(status=%s, iterations=%d, evaluations=%d, "
                "energy=%.10g, grad_inf=%.3g, seconds=%.3g)"
                % (self.status_name, self.iterations, self.evaluations,
                   self.energy.total, self.grad_inf, self.seconds))


class GL(Handle):
    """The GL energy on a grid (wr_gl), from the Lamé TFT fields of params
    or, with ``background=``, from caller-supplied arrays.

    Options (docs/theory.md Secs. 4, 8; gl.h): carrier (m_a, required),
    um_form, msq, hoop, hoop_strain, shear, um_prefactor (B/2 or B),
    psi_prefactor (names: UM_FORM, MSQ, HOOP, HOOP_STRAIN, SHEAR, UM_PREF,
    PSI_PREF, the library's tables), eta, weight_m, weight_psi,
    weight_nonlin, bc_inner / bc_outer (BC).

    Without params the sheet may be given by Params' keywords, the
    dimensionless ones (tau, bond, eps or sqrt_bo_eps, stretch, rout,
    poisson) or the SI ones (thickness, young, poisson, gamma_out, rho_g,
    rin, rout_m, tau or gamma_in; `wrinkle gl`'s options); grid radii stay
    in units of R_in.  The plausibility warnings of the sheet go through
    warnings.warn (PlausibilityWarning), as `wrinkle gl` prints them; with
    SI input ``units`` (params.units) turns energies into joules.
    """

    _destroy_fn = staticmethod(lambda h: _gl_destroy(h))

    def __init__(self, grid, params=None, carrier=None, background=None,
                 **options):
        _need()
        sheet = {k: options.pop(k) for k in list(options)
                 if k in _PARAM_KEYWORDS}
        if sheet and params is not None:
            raise TypeError("GL: give params or the sheet's keywords (%s), "
                            "not both" % ", ".join(sorted(sheet)))
        if sheet:
            params = Params(**sheet)
        super().__init__()
        if not isinstance(grid, Grid):
            raise TypeError("GL needs a wrinkle.Grid")
        self.grid = grid
        c = self._options(carrier, options)
        h = ctypes.c_void_p()
        if background is None:
            self.params = as_params(params)
            if self.params.dimensional is None:  # SI input warned already
                warn_all(self.params.warnings())
            _gl_create_lame(grid._ptr(), self.params._ref, ctypes.byref(c),
                            ctypes.byref(h))
        else:
            self.params = None if params is None else as_params(params)
            bg, keep = self._background(background)
            _gl_create(grid._ptr(), ctypes.byref(bg), ctypes.byref(c),
                       ctypes.byref(h))
            del keep
        self._set_handle(h)
        self._keep = [grid]        # the grid must outlive the functional
        grid._attach(self)

    @property
    def units(self):
        """The SI scales of the library units for SI input (Units: length
        R_in [m], energy gamma_in R_in^2 [J], ...), else None."""
        return None if self.params is None else self.params.units

    @staticmethod
    def _options(carrier, options):
        c = CGLOptions()
        _opts_default(ctypes.byref(c))
        if carrier is None:
            raise TypeError("GL: carrier (m_a) is required, e.g. "
                            "round(wrinkle.scales.m_bar(params, r_mid))")
        c.carrier = int(carrier)
        for k, v in options.items():
            if k in _OPTION_ENUMS:
                setattr(c, k, _lib.enum_value(_OPTION_ENUMS[k], v, k))
            elif k in ("eta", "weight_m", "weight_psi", "weight_nonlin"):
                setattr(c, k, float(v))
            else:
                raise TypeError("GL: unknown option %r" % k)
        return c

    def _background(self, bg):
        n = self.grid.nr
        get = bg.get if isinstance(bg, dict) else \
            (lambda k, d=None: getattr(bg, k, d))
        keep = {}
        c = CBackground(float(get("B")), float(get("K")), float(get("Y")))
        c.nu = float(get("nu", 0.3))
        c.r_out = float(get("r_out", float("inf")))
        for k in ("sigma_rr", "phi2", "sigma_tt_abs", "m_bar", "dlogphi"):
            v = get(k, None)
            if v is None:
                if k != "dlogphi":
                    raise ValueError("background: %s is required" % k)
                continue
            a = _lib.as_array(np.broadcast_to(np.asarray(v, float), (n,)))
            keep[k] = a
            setattr(c, k, a.ctypes.data_as(_P(_c_double)))
        return c, keep

    @classmethod
    def lame(cls, grid, params, carrier, **options):
        """GL functional with the Lamé TFT background of params."""
        return cls(grid, params, carrier, **options)

    @classmethod
    def from_background(cls, grid, background, carrier, **options):
        """GL functional with caller-supplied background arrays: a dict or
        object with B, K, Y, sigma_rr, phi2, sigma_tt_abs, m_bar and
        optionally dlogphi (arrays of nr values, or scalars), nu (0.3) and
        r_out (the sheet's outer radius, needed by hoop="nonlocal")."""
        return cls(grid, None, carrier, background=background, **options)

    def errmsg(self):
        return _lib.last_error()

    @property
    def options(self):
        c = CGLOptions()
        _gl_get_options(self._ptr(), ctypes.byref(c))
        d = dict(carrier=c.carrier, eta=c.eta, weight_m=c.weight_m,
                 weight_psi=c.weight_psi, weight_nonlin=c.weight_nonlin)
        for k, e in _OPTION_ENUMS.items():
            d[k] = _lib.enum_name(e, getattr(c, k))
        return d

    @property
    def carrier(self):
        return self.options["carrier"]

    @property
    def psi_scale(self):
        """max_i 2 r_i Phi_i / m_a (the slaved amplitude), or 1."""
        return _gl_psi_scale(self._ptr())

    def background(self):
        """Background arrays at the grid radii (Background)."""
        n = self.grid.nr
        outs = [np.empty(n) for _ in range(5)]
        _gl_get_background(self._ptr(), *outs)
        return Background(*outs)

    def energy(self, psi):
        """Energy breakdown and weighted total of psi."""
        e = CEnergy()
        _gl_eval(self._ptr(), self.grid.check(psi), ctypes.byref(e), None)
        return Energy(e.u_m, e.u_psi, e.u_nonlin, e.total)

    def energy_and_gradient(self, psi, out=None):
        """(Energy, gradient) with grad = dE/dRe Psi + i dE/dIm Psi of
        the weighted total; out: optional preallocated complex array."""
        g = self.grid.zeros() if out is None else self.grid._out(out)
        e = CEnergy()
        _gl_eval(self._ptr(), self.grid.check(psi), ctypes.byref(e), g)
        return Energy(e.u_m, e.u_psi, e.u_nonlin, e.total), g

    def term(self, name, psi, gradient=False):
        """One unweighted term ("m", "psi", "nonlin"): value, or (value,
        gradient) if gradient=True."""
        t = _lib.enum_value("gl_term", name, "term")
        v = ctypes.c_double()
        g = self.grid.zeros() if gradient else None
        _gl_eval_term(self._ptr(), t, self.grid.check(psi), ctypes.byref(v),
                      g)
        return (v.value, g) if gradient else v.value

    def gradcheck(self, psi, nsample=200, seed=1):
        """Largest relative error of the gradient against fourth-order
        central differences over nsample random components."""
        v = ctypes.c_double()
        _gl_gradcheck(self._ptr(), self.grid.check(psi), int(nsample),
                      int(seed), ctypes.byref(v))
        return v.value

    def init_slaved(self):
        """Slaved amplitude Psi = 2 r Phi(r) / m_a."""
        psi = self.grid.zeros()
        _gl_init_slaved(self._ptr(), psi)
        return psi

    def init_local(self):
        """Slaved amplitude with each ring's local wrinkle number set to
        the sector multiple nearest m_bar(r) (wr_gl_init_local)."""
        psi = self.grid.zeros()
        _gl_init_local(self._ptr(), psi)
        return psi

    def init_random(self, amplitude, seed=1, add_to=None):
        return self.grid.init_random(amplitude, seed, add_to)

    def init_pure(self, r_a, sign=1):
        """Pure state about r_a with this functional's carrier and params."""
        if self.params is None:
            raise ValueError("init_pure needs the Lamé parameters")
        return self.grid.init_pure(self.params, r_a, self.carrier, sign)

    @property
    def c_bar(self):
        """C_bar = int 2 sqrt(B K) Phi^2 dA over the grid (wr_gl_c_bar)."""
        v = ctypes.c_double()
        _gl_c_bar(self._ptr(), ctypes.byref(v))
        return v.value

    def ell_par_eq17(self):
        """Eq. 17 at the grid radii from the background (NaN where
        undefined)."""
        out = np.empty(self.grid.nr)
        _gl_ell_par_eq17(self._ptr(), out)
        return out

    def winding(self, psi):
        return self.grid.winding(psi)

    def defects(self, psi):
        return self.grid.defects(psi)

    def modulation_length(self, psi):
        return self.grid.modulation_length(psi)

    def minimize(self, psi, ftol_rel=None, xtol_rel=None, max_evals=None,
                 max_seconds=None, lbfgs_pairs=None, callback=None,
                 record=False, copy=True, precond="linear",
                 precond_every=0, starts=1, start_noise=0.1, start_seed=1,
                 **renamed):
        """L-BFGS (NLopt) from psi: at most max_evals evaluations (default
        2000) and max_seconds, keeping lbfgs_pairs correction pairs (the
        names of `wrinkle gl --max-evals --max-seconds --lbfgs-pairs`; the
        old maxeval, maxtime, memory are accepted with a
        DeprecationWarning).  precond: 'linear' (default: the per-mode
        banded change of variables of docs/gl.md) or 'none';
        precond_every=K > 0 rebuilds it at the current field and restarts
        L-BFGS every K evaluations.  starts=K > 1: multistart (run 1 from
        psi, run k from psi + start_noise * psi_scale complex noise of seed
        start_seed + k), the lowest final state kept; the counts are those
        of all runs.  ``callback(info)`` (an IterInfo) is
        called at each accepted step; a true return stops the run
        (status WR_ESTOPPED); an exception inside it stops the run and is
        re-raised here.  record=True keeps every IterInfo in
        result.history.  copy=False minimises psi in place (it must then
        be a C-contiguous complex128 array).  Returns a MinResult; limits,
        stops and round-off are reported in result.status (see
        raise_for_status()), argument errors raise.  Ctrl-C stops the run
        cleanly at the next iteration and raises KeyboardInterrupt; its
        .result is the MinResult (result.psi: the last iterate)."""
        for old, new in (("maxeval", "max_evals"), ("maxtime", "max_seconds"),
                         ("memory", "lbfgs_pairs")):
            if old in renamed:
                warnings.warn("GL.minimize: %s is deprecated; use %s"
                              % (old, new), DeprecationWarning, stacklevel=2)
                v = renamed.pop(old)
                if new == "max_evals":
                    max_evals = v
                elif new == "max_seconds":
                    max_seconds = v
                else:
                    lbfgs_pairs = v
        if renamed:
            raise TypeError("GL.minimize: unknown argument %r"
                            % sorted(renamed)[0])
        x = self.grid.check(psi)
        if copy or x is not psi:
            x = np.array(x, copy=True)
        o = CMinOptions()
        _gl_min_options_default(ctypes.byref(o))
        for k, v in (("ftol_rel", ftol_rel), ("xtol_rel", xtol_rel),
                     ("maxtime", max_seconds)):
            if v is not None:
                setattr(o, k, float(v))
        if max_evals is not None:
            o.maxeval = int(max_evals)
        if lbfgs_pairs is not None:
            o.memory = int(lbfgs_pairs)
        o.precond = _lib.enum_value("gl_precond", precond, "precond")
        o.precond_every = int(precond_every)
        o.starts = int(starts)
        o.start_noise = float(start_noise)
        o.start_seed = int(start_seed)
        history = [] if record else None
        mon = Monitor(MONITOR, lambda c: IterInfo(
            c.iteration, c.evaluations, c.energy, c.grad_inf, c.seconds),
            callback, record=history)
        o.monitor = mon.c_fn
        res = CMinResult()
        with mon.sigint():
            status = _gl_minimize(self._ptr(), x, ctypes.byref(o),
                                  ctypes.byref(res))
        detail = _lib.last_error() if status else ""
        hard = status in (errors.EINVAL, errors.EDOMAIN, errors.ENOMEM)
        out = None
        if not hard:
            out = MinResult(res, x, history)
            out.detail = detail
        mon.reraise(out)
        if hard:
            _lib.raise_status(status, "wr_gl_minimize", detail)
        return out


def demodulate(grid, zeta, r_in, carrier=0, band=0):
    """Psi on grid from a real field zeta[nr_in][nt_in] at radii r_in
    (wr_gl_demodulate: the analytic signal in the band |k - m_a| <= band,
    times e^{-i m_a theta}, interpolated linearly in r; carrier 0 = the
    dominant mode, band 0 = m_a/2 or the largest allowed).  Returns
    (psi, DemodInfo)."""
    _need()
    z = _lib.as_array(np.asarray(zeta, dtype=np.float64))
    r = _lib.as_array(np.asarray(r_in, dtype=np.float64))
    if z.ndim != 2 or r.ndim != 1 or r.shape[0] != z.shape[0]:
        raise ValueError("demodulate: zeta must be (nr_in, nt_in) and r_in "
                         "(nr_in,), got %s and %s" % (z.shape, r.shape))
    o = CDemodOptions()
    _gl_demod_options_default(ctypes.byref(o))
    o.carrier, o.band = int(carrier), int(band)
    info = CDemodInfo()
    psi = grid.zeros()
    _gl_demodulate(grid._ptr(), z.shape[0], z.shape[1], r, z,
                   ctypes.byref(o), psi, ctypes.byref(info))
    return psi, DemodInfo(info.carrier, info.band, info.captured)


def background_from_relax(relaxer, grid):
    """Background of a relaxed sheet (wrinkle.Relaxer) at the grid radii
    from its ring-averaged stresses (wr_gl_background_relax), as a dict
    for GL.from_background (B, K, Y, nu and r_out from the relaxer's
    parameters)."""
    _need()
    n = grid.nr
    outs = [np.empty(n) for _ in range(4)]
    _gl_background_relax(relaxer._ptr(), grid._ptr(), *outs)
    p = relaxer.params
    return dict(B=p.eps, K=p.bo, Y=p.stretch, sigma_rr=outs[0],
                phi2=outs[1], sigma_tt_abs=outs[2], m_bar=outs[3], nu=p.nu,
                r_out=p.r_out)


def from_relax(relaxer, rmin=-np.inf, rmax=np.inf, ntheta=None, carrier=0,
               band=0, background="tft", **options):
    """GL energy of a relaxed sheet, as `wrinkle gl --from`: the grid of
    the relaxer's radii in [rmin, rmax] with ntheta angles (default the
    relaxer's), Psi demodulated from its zeta, the TFT (Lamé) or the
    relaxed ("relax") background.  Returns (grid, gl, psi, DemodInfo);
    close gl and grid when done (or use them as context managers)."""
    r = relaxer.radii
    sel = (r >= rmin) & (r <= rmax)
    if sel.sum() < 2:
        raise ValueError("from_relax: fewer than two relaxer radii in "
                         "[%g, %g]" % (rmin, rmax))
    z = relaxer.zeta
    g = Grid(radii=r[sel], ntheta=ntheta or z.shape[1])
    psi, info = demodulate(g, z, r, carrier, band)
    if background == "tft":
        gl = GL(g, relaxer.params, info.carrier, **options)
    elif background == "relax":
        gl = GL.from_background(g, background_from_relax(relaxer, g),
                                info.carrier, **options)
    else:
        raise ValueError("from_relax: background must be 'tft' or 'relax'")
    return g, gl, psi, info
