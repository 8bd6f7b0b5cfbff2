"""Array helpers shared by the modules: radii in any shape go to C as one
contiguous float64 vector (no copy when they already are one) and come back
in the caller's shape; scalars give scalars."""
import ctypes

import numpy as np

from . import _lib


def radii(r):
    """(flat C-contiguous float64 view or copy, original shape, is_scalar)."""
    a = np.asarray(r, dtype=np.float64)
    shape = a.shape
    flat = _lib.as_array(a.reshape(-1))
    return flat, shape, a.ndim == 0


def shaped(out, shape, scalar):
    out = out.reshape(shape)
    return out[()] if scalar else out


def vectorize_scalar(fn, p, r, *extra):
    """Apply a C scalar function fn(params, r, *extra, double *out) over r."""
    flat, shape, scalar = radii(r)
    out = np.empty(flat.size)
    v = ctypes.c_double()
    ref = ctypes.byref(v)
    for i, x in enumerate(flat):
        fn(p._ref, float(x), *extra, ref)
        out[i] = v.value
    return shaped(out, shape, scalar)


def array_call(fn, p, r):
    """Call a C array function fn(params, n, r, out) over r."""
    flat, shape, scalar = radii(r)
    out = np.empty(flat.size)
    fn(p._ref, flat.size, flat, out)
    return shaped(out, shape, scalar)
