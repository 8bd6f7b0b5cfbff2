"""Loading libwrinkle with ctypes and declaring its C functions.

Search order for the shared library (the first that exists is loaded):
  1. the package directory (``libwrinkle.so.MAJOR`` or ``libwrinkle.so``);
  2. ``$WRINKLE_LIBRARY`` (a path; if set it must load);
  3. the repository's ``lib/`` (``python/wrinkle`` -> ``../../lib``);
  4. ``PREFIX/lib`` when the package is installed as
     ``PREFIX/lib/python3.X/dist-packages/wrinkle`` (``make install``);
  5. ``ctypes.util.find_library("wrinkle")`` (ldconfig cache, LD_LIBRARY_PATH).
The run-time ``wr_version()`` must equal this package's ``__version__``.

Every C function is declared once here with ``argtypes``/``restype``; arrays
go through numpy ``ndpointer`` (C-contiguous float64 / complex128 / int32),
and functions returning ``wr_status`` get an ``errcheck`` that raises the
matching :mod:`wrinkle.errors` exception.
"""
import ctypes
import ctypes.util
import os
from pathlib import Path

import numpy as np

from . import errors
from ._version import __version__

_HERE = Path(__file__).resolve().parent
_MAJOR = __version__.split(".")[0]
_NAMES = ("libwrinkle.so.%s" % _MAJOR, "libwrinkle.so")


def _candidates():
    """Yield (path, source) pairs in search order."""
    for n in _NAMES:
        yield _HERE / n, "package directory"
    env = os.environ.get("WRINKLE_LIBRARY")
    if env:
        yield Path(env), "$WRINKLE_LIBRARY"
    for n in _NAMES:
        yield _HERE.parent.parent / "lib" / n, "repository lib/"
    if _HERE.parent.name.endswith("-packages") and len(_HERE.parents) > 2:
        for n in _NAMES:
            yield _HERE.parents[2] / n, "installation prefix"
    found = ctypes.util.find_library("wrinkle")
    if found:
        yield Path(found), "find_library"


def _load():
    # OpenMP threads wait passively unless the environment says otherwise
    # (docs/bench.md, "Threads under load"); libgomp reads this when the
    # library loads it, so it is set before the first load.
    os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
    tried = []
    env = os.environ.get("WRINKLE_LIBRARY")
    for path, source in _candidates():
        is_env = source == "$WRINKLE_LIBRARY"
        if not is_env and path.is_absolute() and not path.exists():
            tried.append(str(path))
            continue
        try:
            lib = ctypes.CDLL(str(path))
        except OSError as e:
            if is_env:
                raise ImportError("wrinkle: cannot load $WRINKLE_LIBRARY="
                                  "%r: %s" % (env, e)) from e
            tried.append("%s (%s)" % (path, e))
            continue
        return lib, str(path)
    raise ImportError("wrinkle: libwrinkle shared library not found; build it "
                      "with `make` or set WRINKLE_LIBRARY.  Tried: "
                      + ", ".join(tried))


lib, path = _load()

# --- the core functions needed by error handling -------------------------
lib.wr_strerror.argtypes = [ctypes.c_int]
lib.wr_strerror.restype = ctypes.c_char_p
lib.wr_last_error.argtypes = []
lib.wr_last_error.restype = ctypes.c_char_p
lib.wr_clear_error.argtypes = []
lib.wr_clear_error.restype = None
lib.wr_version.argtypes = []
lib.wr_version.restype = ctypes.c_char_p
lib.wr_version_number.argtypes = []
lib.wr_version_number.restype = ctypes.c_int

version = lib.wr_version().decode()
if version != __version__:
    raise ImportError("wrinkle: library %s has version %s but the Python "
                      "package is %s; rebuild or point WRINKLE_LIBRARY at the "
                      "matching library" % (path, version, __version__))


def _text(b):
    return b.decode("utf-8", "replace") if b else ""


def strerror(status):
    """wr_strerror: short description of a status code."""
    return _text(lib.wr_strerror(int(status)))


def last_error():
    """wr_last_error: detail message of the calling thread's last failure."""
    return _text(lib.wr_last_error())


def raise_status(status, function="", detail=None):
    """Raise the exception for a nonzero wr_status."""
    if detail is None:
        detail = last_error()
    cls = errors.error_class(status)
    raise cls(status, strerror(status), detail, function)


def _errcheck_thread(result, func, args):
    if result != 0:
        raise_status(result, func.__name__)
    return result


def _errcheck_with(errmsg):
    """errcheck that takes the detail message from an object (args[0])."""
    def check(result, func, args):
        if result != 0:
            detail = ""
            try:
                detail = _text(errmsg(args[0]))
            except Exception:  # pragma: no cover - defensive
                detail = ""
            raise_status(result, func.__name__, detail or last_error())
        return result
    return check


# --- ndpointer that also accepts None (optional outputs) -----------------
def ndptr(dtype=np.float64, ndim=None, writeable=False, nullable=False):
    """numpy ndpointer for C-contiguous arrays of dtype; nullable=True also
    accepts None (passed as NULL)."""
    flags = "C_CONTIGUOUS,ALIGNED" + (",WRITEABLE" if writeable else "")
    base = np.ctypeslib.ndpointer(dtype=dtype, ndim=ndim, flags=flags)
    if not nullable:
        return base

    def from_param(cls, obj):
        if obj is None:
            return None
        return base.from_param(obj)
    return type(base.__name__ + "_or_None", (base,),
                {"from_param": classmethod(from_param)})


F64 = ndptr(np.float64)
F64_OUT = ndptr(np.float64, writeable=True)
F64_OUT_OPT = ndptr(np.float64, writeable=True, nullable=True)
C128 = ndptr(np.complex128)
C128_OUT = ndptr(np.complex128, writeable=True)
C128_OUT_OPT = ndptr(np.complex128, writeable=True, nullable=True)
I32_OUT_OPT = ndptr(np.int32, writeable=True, nullable=True)
assert ctypes.sizeof(ctypes.c_int) == 4

P = ctypes.POINTER
c_double = ctypes.c_double
c_int = ctypes.c_int
c_size_t = ctypes.c_size_t
c_char_p = ctypes.c_char_p
c_void_p = ctypes.c_void_p


def declare(name, argtypes, restype=c_int, status=True, errmsg=None,
            optional=False):
    """Declare lib.<name>; status=True installs the wr_status errcheck.
    optional=True returns None if the symbol is absent (a module not yet in
    this build of the library)."""
    try:
        fn = getattr(lib, name)
    except AttributeError:
        if optional:
            return None
        raise ImportError("wrinkle: %s lacks %s (stale build?)" % (path, name))
    fn.argtypes = list(argtypes)
    fn.restype = restype
    if status:
        fn.errcheck = _errcheck_with(errmsg) if errmsg else _errcheck_thread
    return fn


# --- name tables of the C enums (names.h) --------------------------------
# The binding's keyword strings are the library's own tables: NAMES["gl_shear"]
# maps each name of wr_gl_shear_name() to its value.
ENUMS = ("status", "zone", "residual_m_kind", "dtype", "gl_um_form", "gl_msq", "gl_hoop",
         "gl_hoop_strain", "gl_shear", "gl_bc", "gl_term", "gl_um_prefactor",
         "gl_psi_prefactor", "gl_precond", "relax_integrator", "relax_precond",
         "relax_bending", "relax_init",
         "relax_stop", "pattern_class", "light")


def _read_names(enum):
    fn = declare("wr_%s_name" % enum, [c_int], c_char_p, status=False)
    declare("wr_%s_from_name" % enum, [c_char_p, P(c_int)])
    names = {}
    while True:
        s = fn(len(names))
        # wr_pattern_class_name (analysis.h) says "unknown" past its table
        if s is None or (enum == "pattern_class" and s == b"unknown"):
            return names
        names[s.decode()] = len(names)


NAMES = {e: _read_names(e) for e in ENUMS}
errors.STATUS_NAMES.update({v: k for k, v in NAMES["status"].items()})


def enum_value(enum, value, what=None):
    """The C value of a name of NAMES[enum] (case-insensitive, as
    wr_<enum>_from_name; ValueError listing the names), or int(value) (the
    C call validates it)."""
    table = NAMES[enum]
    if isinstance(value, str):
        for k, v in table.items():
            if k.lower() == value.lower():
                return v
        raise ValueError("%s must be one of %s, not %r"
                         % (what or enum, ", ".join(table), value))
    return int(value)


def enum_name(enum, value):
    """The name of a C value of NAMES[enum] (the value itself if unknown)."""
    for k, v in NAMES[enum].items():
        if v == value:
            return k
    return value


# memory budget of the calling thread (common.h); 0 = no limit
declare("wr_set_memory_limit", [c_size_t], None, status=False)
declare("wr_memory_limit", [], c_size_t, status=False)


def set_memory_limit(nbytes):
    """wr_set_memory_limit: budget in bytes for objects created by the calling
    thread (0: no limit); a create over it raises with WR_ENOMEM."""
    lib.wr_set_memory_limit(int(nbytes))


def memory_limit():
    """wr_memory_limit: the calling thread's budget in bytes (0: none)."""
    return int(lib.wr_memory_limit())


def has(name):
    """True if the loaded library exports the symbol."""
    return hasattr(lib, name)


def as_array(x, dtype=np.float64):
    """x as a C-contiguous array of dtype; no copy if it already fits."""
    return np.ascontiguousarray(x, dtype=dtype)


def fspath(p):
    """A path argument as bytes for const char *."""
    return os.fsencode(os.fspath(p))


# --- value structs (private mirrors; the public API uses Python classes) --
class CParams(ctypes.Structure):
    _fields_ = [("tau", c_double), ("bo", c_double), ("eps", c_double),
                ("stretch", c_double), ("r_out", c_double), ("nu", c_double)]


class CDimensional(ctypes.Structure):
    _fields_ = [("thickness", c_double), ("young", c_double),
                ("poisson", c_double), ("gamma_out", c_double),
                ("rho_g", c_double), ("r_in", c_double), ("r_out", c_double),
                ("tau", c_double), ("gamma_in", c_double)]


class CUnits(ctypes.Structure):
    _fields_ = [("length", c_double), ("tension", c_double),
                ("energy", c_double), ("bending", c_double),
                ("stretching", c_double)]


class CTftPoint(ctypes.Structure):
    _fields_ = [("zone", c_int), ("sigma_rr", c_double),
                ("sigma_tt", c_double), ("u_r", c_double), ("phi2", c_double),
                ("dphi2_dr", c_double)]


class CLamePoint(ctypes.Structure):
    _fields_ = [("sigma_rr", c_double), ("sigma_tt", c_double),
                ("u_r", c_double)]


class CTftEnergies(ctypes.Structure):
    _fields_ = [("u_lame", c_double), ("u_dom", c_double),
                ("u_lame_exact", c_double), ("u_dom_exact", c_double),
                ("u_dom_eq6", c_double)]


class CPureState(ctypes.Structure):
    _fields_ = [("c", c_double), ("d", c_double), ("kappa", c_double),
                ("half_period", c_double), ("sigma_rr", c_double),
                ("sigma_tt_abs", c_double)]


RESIDUAL_M_FN = ctypes.CFUNCTYPE(c_int, c_double, P(c_double), c_void_p)


class CResidualM(ctypes.Structure):
    _fields_ = [("kind", c_int), ("m", c_double), ("s", c_double),
                ("fn", RESIDUAL_M_FN), ("user", c_void_p), ("n", c_size_t),
                ("r", P(c_double)), ("m_of_r", P(c_double))]


class CResidualState(ctypes.Structure):
    _fields_ = [(k, c_double) for k in (
        "L", "s_in", "s_L", "sigma_rr_L", "A", "C", "u_stretch",
        "u_stretch_zone", "e_boundary", "e_slaved", "energy", "phi2_max")]


PP = P(CParams)
PD = P(c_double)

# --- params.h -------------------------------------------------------------
wr_params_default = declare("wr_params_default", [PP])
wr_params_validate = declare("wr_params_validate", [PP])
wr_params_from_dimensional = declare("wr_params_from_dimensional",
                                     [P(CDimensional), PP])
wr_units_from_dimensional = declare("wr_units_from_dimensional",
                                    [P(CDimensional), P(CUnits)])


class CWarnings(ctypes.Structure):
    _fields_ = [("count", c_size_t),
                ("message", (ctypes.c_char * 192) * 12)]   # WR_MAX_WARNINGS


wr_params_warnings = declare("wr_params_warnings", [PP, P(CWarnings)])
wr_dimensional_warnings = declare("wr_dimensional_warnings",
                                  [P(CDimensional), P(CWarnings)])


def warning_list(fn, arg):
    """The messages of wr_params_warnings / wr_dimensional_warnings."""
    w = CWarnings()
    fn(ctypes.byref(arg), ctypes.byref(w))
    return [_text(w.message[k].value) for k in range(w.count)]

# --- tft.h ----------------------------------------------------------------
wr_tft_extent = declare("wr_tft_extent", [PP, PD])
wr_tft_extent_residual = declare("wr_tft_extent_residual",
                                 [PP, c_double, PD])
wr_tft_tau_from_extent = declare("wr_tft_tau_from_extent",
                                 [c_double, c_double, PD])
wr_tft_tau_onset = declare("wr_tft_tau_onset", [c_double, PD])
wr_tft_threshold = declare("wr_tft_threshold", [PP, PD])
wr_tft_eval = declare("wr_tft_eval", [PP, c_double, P(CTftPoint)])
wr_tft_eval_array = declare("wr_tft_eval_array",
                            [PP, c_size_t, F64, I32_OUT_OPT, F64_OUT_OPT,
                             F64_OUT_OPT, F64_OUT_OPT, F64_OUT_OPT,
                             F64_OUT_OPT])
wr_lame_eval = declare("wr_lame_eval", [PP, c_double, P(CLamePoint)])
wr_lame_eval_array = declare("wr_lame_eval_array",
                             [PP, c_size_t, F64, F64_OUT_OPT, F64_OUT_OPT,
                              F64_OUT_OPT])
wr_tft_energies_eval = declare("wr_tft_energies_eval",
                               [PP, P(CTftEnergies)])
wr_tft_energy_eq6 = declare("wr_tft_energy_eq6", [PP, PD])

# --- residual.h -------------------------------------------------------------
wr_residual_eval = declare("wr_residual_eval",
                           [PP, P(CResidualM), P(CResidualState)])
wr_residual_eval_array = declare(
    "wr_residual_eval_array",
    [PP, P(CResidualM), c_size_t, F64, P(CResidualState), I32_OUT_OPT,
     F64_OUT_OPT, F64_OUT_OPT, F64_OUT_OPT, F64_OUT_OPT, F64_OUT_OPT])

# --- scales.h -------------------------------------------------------------
wr_lambda_bar = declare("wr_lambda_bar", [PP, PD])
wr_m_bar = declare("wr_m_bar", [PP, c_double, PD])
wr_residual_hoop = declare("wr_residual_hoop", [PP, c_double, c_double, PD])
wr_bond_local = declare("wr_bond_local", [PP, c_double, PD])
wr_ell_bc = declare("wr_ell_bc", [PP, c_double, PD])
wr_dlogphi = declare("wr_dlogphi", [PP, c_double, PD])
wr_ell_bend = declare("wr_ell_bend", [PP, c_double, PD])
wr_ell_par = declare("wr_ell_par", [PP, c_double, PD])
wr_ell_par_over_lambda = declare("wr_ell_par_over_lambda",
                                 [PP, c_double, PD])
wr_ell_par_covariant = declare("wr_ell_par_covariant",
                               [c_double] * 5 + [PD])
wr_pure_state_params = declare("wr_pure_state_params",
                               [PP, c_double, c_double, P(CPureState)])
wr_pure_state_value = declare("wr_pure_state_value",
                              [P(CPureState), c_double, c_int, c_double,
                               c_double, PD])
wr_k_eff = declare("wr_k_eff", [PP, c_double, PD, PD])
wr_bo_critical = declare("wr_bo_critical", [c_double, c_double, c_double, PD])
wr_m_bar_array = declare("wr_m_bar_array", [PP, c_size_t, F64, F64_OUT])
wr_ell_par_array = declare("wr_ell_par_array", [PP, c_size_t, F64, F64_OUT])
wr_ell_par_over_lambda_array = declare("wr_ell_par_over_lambda_array",
                                       [PP, c_size_t, F64, F64_OUT])
wr_bond_local_array = declare("wr_bond_local_array",
                              [PP, c_size_t, F64, F64_OUT])

# --- npy.h ----------------------------------------------------------------
wr_npy_write = declare("wr_npy_write",
                       [c_char_p, c_int, c_int, P(c_size_t), c_void_p])
wr_npy_info = declare("wr_npy_info",
                      [c_char_p, P(c_int), P(c_int), P(c_size_t)])
wr_npy_read = declare("wr_npy_read",
                      [c_char_p, c_int, P(c_int), P(c_size_t), c_void_p,
                       c_size_t])
