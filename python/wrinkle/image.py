"""Grayscale images for pattern analysis (docs/theory.md Sec. 7; paper Fig. 2,
SI Sec. 7B; include/wrinkle/image.h): PGM read/write by the C library, PNG
(and any format matplotlib reads) through ``read_image``, Gaussian
background subtraction, and resampling onto a polar grid about the drop
centre, whose output feeds :mod:`wrinkle.analysis`.

Images are float64 arrays img[height][width] (x fastest, y downward as
stored), intensities in [0, 1].

    >>> img = wrinkle.image.read_image("sheet.png")
    >>> flat = wrinkle.image.subtract_background(img, sigma_px=20)
    >>> polar = wrinkle.image.to_polar(flat, (cx, cy), r_px, ntheta=2048)
    >>> wrinkle.analysis.analyze(polar, r_px / r_in_px)
"""
import ctypes
import os
from collections import namedtuple

import numpy as np

from . import _lib

_AVAILABLE = _lib.has("wr_pgm_read")

PgmInfo = namedtuple("PgmInfo", "width height maxval plain")

if _AVAILABLE:
    @_lib.mirror("wr_pgm_info")
    class CPgmInfo(ctypes.Structure):
        _fields_ = [("width", ctypes.c_size_t), ("height", ctypes.c_size_t),
                    ("maxval", ctypes.c_uint), ("plain", ctypes.c_int)]

    _P = ctypes.POINTER
    _decode = _lib.declare("wr_pgm_decode",
                           [ctypes.c_char_p, ctypes.c_size_t, _P(CPgmInfo),
                            _lib.F64_OUT_OPT, ctypes.c_size_t])
    _read = _lib.declare("wr_pgm_read",
                         [ctypes.c_char_p, _P(CPgmInfo), _lib.F64_OUT_OPT,
                          ctypes.c_size_t])
    _write = _lib.declare("wr_pgm_write",
                          [ctypes.c_char_p, ctypes.c_size_t, ctypes.c_size_t,
                           ctypes.c_uint, _lib.F64])
    _background = _lib.declare("wr_image_subtract_background",
                               [_lib.F64, ctypes.c_size_t, ctypes.c_size_t,
                                ctypes.c_double, _lib.F64_OUT])
    _to_polar = _lib.declare("wr_image_to_polar",
                             [_lib.F64, ctypes.c_size_t, ctypes.c_size_t,
                              ctypes.c_double, ctypes.c_double, _lib.F64,
                              ctypes.c_size_t, ctypes.c_size_t,
                              _lib.F64_OUT])


def available():
    """True if the loaded library has the image module."""
    return _AVAILABLE


def _need():
    if not _AVAILABLE:
        raise NotImplementedError("this build of libwrinkle (%s) has no "
                                  "image module" % _lib.path)


def _info(c):
    return PgmInfo(c.width, c.height, c.maxval, bool(c.plain))


def pgm_info(path):
    """Header of a PGM file (wr_pgm_read with no data)."""
    _need()
    c = CPgmInfo()
    _read(_lib.fspath(path), ctypes.byref(c), None, 0)
    return _info(c)


def read_pgm(path):
    """Read a P5/P2 PGM as float64 [height][width] in [0, 1]."""
    _need()
    inf = pgm_info(path)
    img = np.empty((inf.height, inf.width))
    c = CPgmInfo()
    _read(_lib.fspath(path), ctypes.byref(c), img, img.size)
    return img


def decode_pgm(data):
    """Parse PGM bytes held in memory (wr_pgm_decode)."""
    _need()
    b = bytes(data)
    c = CPgmInfo()
    _decode(b, len(b), ctypes.byref(c), None, 0)
    img = np.empty((c.height, c.width))
    _decode(b, len(b), ctypes.byref(c), img, img.size)
    return img


def write_pgm(path, img, maxval=255):
    """Write img[height][width] (clamped to [0, 1]) as binary P5."""
    _need()
    a = _lib.as_array(img)
    if a.ndim != 2:
        raise ValueError("write_pgm: image must be 2-D, got shape %s"
                         % (a.shape,))
    _write(_lib.fspath(path), a.shape[1], a.shape[0], int(maxval), a)


def read_image(path):
    """A grayscale image in [0, 1] from PGM (C reader) or PNG/JPEG/...
    (matplotlib; colour is converted to luminance 0.299 R + 0.587 G +
    0.114 B, alpha dropped)."""
    p = os.fspath(path)
    with open(p, "rb") as f:
        magic = f.read(2)
    if len(magic) == 2 and magic[:1] == b"P" and magic[1:].isdigit():
        return read_pgm(p)   # Netpbm: the C reader accepts P5/P2, names others
    import matplotlib.image as mpimg
    raw = np.asarray(mpimg.imread(p))
    a = raw.astype(np.float64)
    if raw.dtype.kind in "iu":
        a /= float(np.iinfo(raw.dtype).max)
    if a.ndim == 3:
        rgb = a[..., :3]
        a = rgb @ np.array([0.299, 0.587, 0.114]) if rgb.shape[-1] == 3 \
            else rgb[..., 0]
    return np.ascontiguousarray(a)


def subtract_background(img, sigma_px, out=None):
    """img - G_sigma * img (Gaussian background removal of Fig. 2)."""
    _need()
    a = _lib.as_array(img)
    if a.ndim != 2:
        raise ValueError("subtract_background: image must be 2-D")
    if out is None:
        out = np.empty_like(a)
    elif out.shape != a.shape or out.dtype != np.float64:
        raise ValueError("subtract_background: out must match img")
    _background(a, a.shape[1], a.shape[0], float(sigma_px), out)
    return out


def to_polar(img, center, r_px, ntheta):
    """Bilinear resampling onto the polar grid about center = (cx, cy)
    pixels: out[i][j] = img(cx + r_i cos theta_j, cy + r_i sin theta_j)."""
    cx, cy = center
    _need()
    a = _lib.as_array(img)
    if a.ndim != 2:
        raise ValueError("to_polar: image must be 2-D")
    r = _lib.as_array(np.reshape(r_px, -1))
    out = np.empty((r.size, int(ntheta)))
    _to_polar(a, a.shape[1], a.shape[0], float(cx), float(cy), r, r.size,
              int(ntheta), out)
    return out
