"""NumPy .npy files through the C library (include/wrinkle/npy.h):
float64 or complex128, 1-D or 2-D, crash-safe writes (temporary file, fsync,
rename).  Files are interchangeable with numpy.save / numpy.load.

    >>> wrinkle.npy.save("psi.npy", psi)        # complex128 (nr, ntheta)
    >>> psi = wrinkle.npy.load("psi.npy")
    >>> wrinkle.npy.info("psi.npy")             # NpyInfo(dtype, shape)
"""
import ctypes
from collections import namedtuple

import numpy as np

from . import _lib

FLOAT64 = 0
COMPLEX128 = 1
_DTYPES = {FLOAT64: np.dtype(np.float64), COMPLEX128: np.dtype(np.complex128)}

NpyInfo = namedtuple("NpyInfo", "dtype shape")


def _code(a):
    if np.iscomplexobj(a):
        return COMPLEX128, np.complex128
    return FLOAT64, np.float64


def save(path, array):
    """Write a 1-D or 2-D real (float64) or complex (complex128) array.
    A C-contiguous array of the right dtype is written without a copy."""
    code, dt = _code(array)
    a = _lib.as_array(array, dt)
    if a.ndim not in (1, 2):
        raise ValueError("wrinkle.npy.save: ndim = %d must be 1 or 2"
                         % a.ndim)
    shape = (ctypes.c_size_t * 2)(a.shape[0], a.shape[1] if a.ndim == 2
                                  else 1)
    _lib.wr_npy_write(_lib.fspath(path), code, a.ndim, shape,
                      ctypes.c_void_p(a.ctypes.data))


def info(path):
    """dtype and shape of a .npy file (wr_npy_info)."""
    code, ndim = ctypes.c_int(), ctypes.c_int()
    shape = (ctypes.c_size_t * 2)()
    _lib.wr_npy_info(_lib.fspath(path), ctypes.byref(code),
                     ctypes.byref(ndim), shape)
    shp = (shape[0],) if ndim.value == 1 else (shape[0], shape[1])
    return NpyInfo(_DTYPES[code.value], shp)


def load(path, out=None):
    """Read a float64 or complex128 .npy file.  ``out``: an optional
    C-contiguous array of the file's dtype and size to read into."""
    inf = info(path)
    code = COMPLEX128 if inf.dtype == np.complex128 else FLOAT64
    n = int(np.prod(inf.shape))
    if out is None:
        out = np.empty(inf.shape, dtype=inf.dtype)
    elif (out.dtype != inf.dtype or out.size != n
          or not out.flags.c_contiguous or not out.flags.writeable):
        raise ValueError("wrinkle.npy.load: out must be a writeable "
                         "C-contiguous %s array of %d elements"
                         % (inf.dtype, n))
    ndim = ctypes.c_int()
    shape = (ctypes.c_size_t * 2)()
    count = n * (2 if code == COMPLEX128 else 1)
    _lib.wr_npy_read(_lib.fspath(path), code, ctypes.byref(ndim), shape,
                     ctypes.c_void_p(out.ctypes.data), count)
    return out
