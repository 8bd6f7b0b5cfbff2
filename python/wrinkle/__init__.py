"""libwrinkle from Python: coarse-grained (Ginzburg-Landau) energetics of
wrinkle patterns in thin elastic sheets.

A pure-ctypes binding over the C library (no compiled extension).  Modules:

  wrinkle.Params, wrinkle.Dimensional   parameters (library units, SI input)
  wrinkle.tft      TFT fields, Lamé state, extent, threshold, energies
  wrinkle.scales   lambda_bar, m_bar, Bo_a, ell_par (Eq. 17), pure states...
  wrinkle.npy      .npy read/write through the C library
  wrinkle.Grid, wrinkle.GL  polar grid and GL energy, gradient, L-BFGS (gl)
  wrinkle.Relaxer  FvK relaxation to a wrinkle pattern (relax)
  wrinkle.Protocol relaxation protocols for low-lying states (protocol)
  wrinkle.analysis pattern analysis: m(r), defects, ell_par, classification
  wrinkle.image    PGM/PNG images, background removal, polar resampling
  wrinkle.sweep    phase-diagram sweeps: results table, Bo_c, fitted exponent
  wrinkle.rundir   a run directory (wrinkle relax --out DIR): files, sheet.json
  wrinkle.plot     matplotlib figures (imported on demand; Agg-safe)

Errors raise wrinkle.WrinkleError (ValueError/MemoryError/OSError
subclasses) with the C library's message.
"""
from ._version import __version__
from . import errors
from .errors import (WrinkleError, WrinkleValueError, WrinkleMemoryError,
                     WrinkleIOError, WrinkleFormatError, WrinkleNumericError,
                     WrinkleStopped)
from . import _lib
from ._lib import strerror, last_error
from .params import Params, Dimensional, Units, units_from_dimensional
from . import tft, scales, npy
from . import analysis, image, gl, relax
from .gl import Grid, GL
from .relax import Relaxer
from . import protocol
from .protocol import Protocol, run_protocol
from . import sweep
from . import rundir
from . import case
from .case import run_case

library_path = _lib.path


def library_version():
    """wr_version() of the loaded C library."""
    return _lib.version


def __getattr__(name):
    # `wrinkle.plot` imports matplotlib only when first used.
    if name == "plot":
        import importlib
        mod = importlib.import_module(".plot", __name__)
        globals()["plot"] = mod
        return mod
    raise AttributeError("module 'wrinkle' has no attribute %r" % name)


__all__ = ["__version__", "Params", "Dimensional", "Units",
           "units_from_dimensional", "tft", "scales", "npy", "analysis",
           "image", "gl", "Grid", "GL", "relax", "Relaxer", "protocol",
           "Protocol", "run_protocol", "sweep", "rundir",
           "errors", "WrinkleError", "WrinkleValueError",
           "WrinkleMemoryError", "WrinkleIOError", "WrinkleFormatError",
           "WrinkleNumericError", "WrinkleStopped", "strerror", "last_error",
           "library_path", "library_version"]
