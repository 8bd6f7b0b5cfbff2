"""Pattern analysis and images (include/wrinkle/analysis.h, image.h;
physics.md Sec. 7; paper SI Sec. 7B, 7D, Fig. 2): wrinkle number m(r) by the
paper's autocorrelation method and by the dominant mode, the two-peak
Fourier estimate of ell_par/lambda, demodulation to the complex amplitude
Psi, dislocations, ell_par/lambda from the envelope, the defect-free /
defect-rich class; PGM read/write, Gaussian background subtraction and
polar resampling, and PNG/any raster through ``analyze_image`` on an array.

    >>> with wrinkle.analysis.Analysis(r, ntheta) as a:
    ...     m = a.wrinkle_number(zeta).m_acf
    ...     defects = a.defects(zeta)
    ...     s = a.summarize(zeta)          # s.pattern == "defect-free"
    >>> wrinkle.analysis.fourier_ell_par_over_lambda(55, 92)   # 1.986...
"""
import ctypes
from collections import namedtuple

import numpy as np

from . import _lib

P = ctypes.POINTER
c_double, c_size_t, c_int, c_long = (ctypes.c_double, ctypes.c_size_t,
                                     ctypes.c_int, ctypes.c_long)


class _CParams(ctypes.Structure):
    _fields_ = [("highpass_kmin", c_size_t), ("ring_amp_frac", c_double),
                ("band_frac", c_double), ("envelope_hi", c_double),
                ("envelope_lo", c_double), ("two_peak_min_ratio", c_double),
                ("fourier_split", c_double),
                ("defect_rich_threshold", c_double)]


class _CPeaks(ctypes.Structure):
    _fields_ = [("k1", c_double), ("k2", c_double),
                ("ell_par_over_lambda", c_double)]


class _CDefect(ctypes.Structure):
    _fields_ = [("r", c_double), ("theta", c_double), ("sign", c_int),
                ("ir", c_size_t), ("jt", c_size_t)]


class _CSummary(ctypes.Structure):
    _fields_ = [("n_wrinkled", c_size_t), ("n_defects", c_size_t),
                ("net_charge", c_long), ("m_mean", c_double),
                ("m_inner", c_double), ("m_outer", c_double),
                ("defects_per_wrinkle", c_double), ("pattern", c_int)]


class _CPgmInfo(ctypes.Structure):
    _fields_ = [("width", c_size_t), ("height", c_size_t),
                ("maxval", ctypes.c_uint), ("plain", c_int)]


_lib.declare("wr_analysis_params_default", [P(_CParams)], None, status=False)
_lib.declare("wr_analysis_errmsg", [ctypes.c_void_p], ctypes.c_char_p,
             status=False)
_err = _lib.lib.wr_analysis_errmsg
_lib.declare("wr_analysis_create", [c_size_t, c_size_t, _lib.F64, P(_CParams),
                                    P(ctypes.c_void_p)])
_lib.declare("wr_analysis_destroy", [ctypes.c_void_p], None, status=False)
_lib.declare("wr_analysis_wrinkle_number",
             [ctypes.c_void_p, _lib.F64, _lib.F64_OUT_OPT, _lib.F64_OUT_OPT,
              _lib.F64_OUT_OPT], errmsg=_err)
_lib.declare("wr_fourier_ell_par_over_lambda", [c_double, c_double, P(c_double)])
_lib.declare("wr_analysis_fourier_peaks", [ctypes.c_void_p, _lib.F64,
                                           P(_CPeaks)], errmsg=_err)
_lib.declare("wr_analysis_demodulate", [ctypes.c_void_p, _lib.F64, c_long,
                                        _lib.C128_OUT, P(c_long)], errmsg=_err)
_lib.declare("wr_analysis_defects", [ctypes.c_void_p, _lib.F64, P(_CDefect),
                                     c_size_t, P(c_size_t)], errmsg=_err)
_lib.declare("wr_analysis_ell_par", [ctypes.c_void_p, _lib.F64,
                                     _lib.F64_OUT, P(c_size_t)], errmsg=_err)
_lib.declare("wr_analysis_summarize", [ctypes.c_void_p, _lib.F64,
                                       P(_CSummary)], errmsg=_err)
_lib.declare("wr_pattern_class_name", [c_int], ctypes.c_char_p, status=False)
_lib.declare("wr_pgm_decode", [ctypes.c_char_p, c_size_t, P(_CPgmInfo),
                               _lib.F64_OUT_OPT, c_size_t])
_lib.declare("wr_pgm_read", [ctypes.c_char_p, P(_CPgmInfo), _lib.F64_OUT_OPT,
                             c_size_t])
_lib.declare("wr_pgm_write", [ctypes.c_char_p, c_size_t, c_size_t,
                              ctypes.c_uint, _lib.F64])
_lib.declare("wr_image_subtract_background", [_lib.F64, c_size_t, c_size_t,
                                              c_double, _lib.F64_OUT])
_lib.declare("wr_image_to_polar", [_lib.F64, c_size_t, c_size_t, c_double,
                                   c_double, _lib.F64, c_size_t, c_size_t,
                                   _lib.F64_OUT])

WrinkleNumber = namedtuple("WrinkleNumber", "m_acf m_dom m_carrier")
FourierPeaks = namedtuple("FourierPeaks", "k1 k2 ell_par_over_lambda")
Defect = namedtuple("Defect", "r theta sign ir jt")
Summary = namedtuple("Summary", "n_wrinkled n_defects net_charge m_mean "
                     "m_inner m_outer defects_per_wrinkle pattern")


def default_params():
    """The C defaults (analysis.h) as a dict."""
    p = _CParams()
    _lib.lib.wr_analysis_params_default(ctypes.byref(p))
    return {k: getattr(p, k) for k, _ in _CParams._fields_}


def fourier_ell_par_over_lambda(k1, k2):
    """(k1 + k2) / (2 (k2 - k1)) (SI Sec. 7D)."""
    v = c_double()
    _lib.lib.wr_fourier_ell_par_over_lambda(float(k1), float(k2),
                                            ctypes.byref(v))
    return v.value


class Analysis:
    """Analysis of real fields f[nr, ntheta] at radii r (wr_analysis).
    Keyword arguments override the defaults of ``default_params()``."""

    def __init__(self, r, ntheta, **params):
        self._h = None
        self.r = _lib.as_array(r).copy()
        self.ntheta = int(ntheta)
        p = _CParams()
        _lib.lib.wr_analysis_params_default(ctypes.byref(p))
        for k, v in params.items():
            if k not in dict(_CParams._fields_):
                raise TypeError("Analysis: unknown parameter %r" % k)
            setattr(p, k, v)
        h = ctypes.c_void_p()
        _lib.lib.wr_analysis_create(self.r.size, self.ntheta, self.r,
                                    ctypes.byref(p), ctypes.byref(h))
        self._h = h

    def close(self):
        if self._h is not None:
            _lib.lib.wr_analysis_destroy(self._h)
            self._h = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        self.close()

    def _field(self, f):
        a = _lib.as_array(f)
        if a.shape != (self.r.size, self.ntheta):
            raise ValueError("Analysis: field shape %s, expected %s"
                             % (a.shape, (self.r.size, self.ntheta)))
        if self._h is None:
            raise ValueError("Analysis: closed")
        return a

    def wrinkle_number(self, f):
        a = self._field(f)
        out = [np.empty(self.r.size) for _ in range(3)]
        _lib.lib.wr_analysis_wrinkle_number(self._h, a, *out)
        return WrinkleNumber(*out)

    def fourier_peaks(self, f):
        a = self._field(f)
        buf = (_CPeaks * self.r.size)()
        _lib.lib.wr_analysis_fourier_peaks(self._h, a, buf)
        return FourierPeaks(*(np.array([getattr(b, k) for b in buf])
                              for k in FourierPeaks._fields))

    def demodulate(self, f, m_carrier=0):
        """(Psi[nr, ntheta] complex, m_a used)."""
        a = self._field(f)
        psi = np.empty(a.shape, np.complex128)
        mu = c_long()
        _lib.lib.wr_analysis_demodulate(self._h, a, int(m_carrier), psi,
                                        ctypes.byref(mu))
        return psi, mu.value

    def defects(self, f):
        a = self._field(f)
        n = c_size_t()
        _lib.lib.wr_analysis_defects(self._h, a, None, 0, ctypes.byref(n))
        buf = (_CDefect * max(n.value, 1))()
        _lib.lib.wr_analysis_defects(self._h, a, buf, n.value, ctypes.byref(n))
        return [Defect(d.r, d.theta, d.sign, d.ir, d.jt)
                for d in buf[:n.value]]

    def ell_par(self, f):
        """(ell_par/lambda per ring, sector counts)."""
        a = self._field(f)
        v = np.empty(self.r.size)
        ns = (c_size_t * self.r.size)()
        _lib.lib.wr_analysis_ell_par(self._h, a, v, ns)
        return v, np.array(ns[:], dtype=np.int64)

    def summarize(self, f):
        a = self._field(f)
        s = _CSummary()
        _lib.lib.wr_analysis_summarize(self._h, a, ctypes.byref(s))
        name = _lib.lib.wr_pattern_class_name(s.pattern).decode()
        return Summary(s.n_wrinkled, s.n_defects, s.net_charge, s.m_mean,
                       s.m_inner, s.m_outer, s.defects_per_wrinkle, name)


def read_pgm(path):
    """Image of a PGM file as float64 [height, width] in [0, 1]."""
    info = _CPgmInfo()
    _lib.lib.wr_pgm_read(_lib.fspath(path), ctypes.byref(info), None, 0)
    img = np.empty((info.height, info.width))
    _lib.lib.wr_pgm_read(_lib.fspath(path), ctypes.byref(info), img, img.size)
    return img


def decode_pgm(data):
    """Image of PGM bytes (the strict C parser)."""
    info = _CPgmInfo()
    _lib.lib.wr_pgm_decode(data, len(data), ctypes.byref(info), None, 0)
    img = np.empty((info.height, info.width))
    _lib.lib.wr_pgm_decode(data, len(data), ctypes.byref(info), img, img.size)
    return img


def write_pgm(path, img, maxval=255):
    """Write img[height, width] (clamped to [0, 1]) as binary P5."""
    a = _lib.as_array(img)
    _lib.lib.wr_pgm_write(_lib.fspath(path), a.shape[1], a.shape[0],
                          int(maxval), a)


def read_image(path):
    """Any raster matplotlib reads (PNG, 8 or 16 bit) or a PGM, as float64
    grayscale [height, width] in [0, 1] (colour is averaged over RGB)."""
    if str(path).lower().endswith((".pgm", ".pnm")):
        return read_pgm(path)
    import matplotlib.image as mpimg
    a = np.asarray(mpimg.imread(str(path)), dtype=np.float64)
    if a.ndim == 3:
        a = a[..., :3].mean(axis=2)
    if a.max() > 1.0:  # integer formats read as 0..255
        a = a / 255.0
    return np.ascontiguousarray(a)


def subtract_background(img, sigma_px):
    a = _lib.as_array(img)
    out = np.empty_like(a)
    _lib.lib.wr_image_subtract_background(a, a.shape[1], a.shape[0],
                                          float(sigma_px), out)
    return out


def to_polar(img, center, r_px, ntheta):
    a = _lib.as_array(img)
    r = _lib.as_array(r_px)
    out = np.empty((r.size, int(ntheta)))
    _lib.lib.wr_image_to_polar(a, a.shape[1], a.shape[0], float(center[0]),
                               float(center[1]), r, r.size, int(ntheta), out)
    return out
