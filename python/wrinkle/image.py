"""Grayscale images for pattern analysis (docs/theory.md Sec. 7; paper Fig. 2,
SI Sec. 7B; include/wrinkle/image.h): PGM read/write by the C library, PNG
(and any format matplotlib reads) through ``read_image``, Gaussian
background subtraction, and resampling onto a polar grid about the drop
centre (with the radial averaging of the paper's analysis), whose output
feeds :mod:`wrinkle.analysis`; synthetic photographs of a run
(``render``, docs/experiments.md), ``write_png``, the integration of a
slope image along each ring (``integrate_theta``), the drop's dark disk
(``dark_disk``: centre and radius) and ``photo_profile``, the polar profile
of ``wrinkle analyze-image`` with its defaults.

Images are float64 arrays img[height][width] (x fastest, y downward as
stored), intensities in [0, 1].

    >>> img = wrinkle.image.read_image("sheet.png")
    >>> flat = wrinkle.image.subtract_background(img, sigma_px=20)
    >>> polar = wrinkle.image.to_polar(flat, (cx, cy), r_px, ntheta=2048)
    >>> wrinkle.analysis.analyze(polar, r_px / r_in_px)

    >>> img = wrinkle.image.render(zeta, r, width=800, scale=133.2)
    >>> wrinkle.image.write_png("photo.png", img)
    >>> r_px, pol = wrinkle.image.photo_profile(
    ...     wrinkle.image.read_image("photo.png"), (399.5, 399.5), 145, 312,
    ...     ravg=4, integrate=True)
    >>> wrinkle.analysis.analyze(pol, r_px, highpass_kmin=8)
"""
import ctypes
import math
import os
import tempfile
from collections import namedtuple

import numpy as np

from . import _lib

_AVAILABLE = _lib.has("wr_pgm_read")

PgmInfo = namedtuple("PgmInfo", "width height maxval plain")

if _AVAILABLE:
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
    _to_polar_mean = _lib.declare("wr_image_to_polar_mean",
                                  [_lib.F64, ctypes.c_size_t, ctypes.c_size_t,
                                   ctypes.c_double, ctypes.c_double, _lib.F64,
                                   ctypes.c_size_t, ctypes.c_size_t,
                                   ctypes.c_double, _lib.F64_OUT])
    _blur = _lib.declare("wr_image_blur",
                         [_lib.F64, ctypes.c_size_t, ctypes.c_size_t,
                          ctypes.c_double, _lib.F64_OUT])

    class CRenderParams(ctypes.Structure):
        _fields_ = [("width", ctypes.c_size_t), ("height", ctypes.c_size_t),
                    ("cx", ctypes.c_double), ("cy", ctypes.c_double),
                    ("scale", ctypes.c_double), ("light", ctypes.c_int),
                    ("light_angle", ctypes.c_double),
                    ("contrast", ctypes.c_double),
                    ("background", ctypes.c_double),
                    ("dark", ctypes.c_double),
                    ("gradient", ctypes.c_double),
                    ("gradient_angle", ctypes.c_double),
                    ("blur_px", ctypes.c_double),
                    ("noise", ctypes.c_double),
                    ("seed", ctypes.c_ulonglong)]

    _render_default = _lib.declare("wr_render_params_default",
                                   [_P(CRenderParams)], None, status=False)
    _render = _lib.declare("wr_image_render",
                           [_lib.F64, ctypes.c_size_t, ctypes.c_size_t,
                            _lib.F64, _P(CRenderParams), _lib.F64_OUT])
    _integrate = _lib.declare("wr_polar_integrate_theta",
                              [_lib.F64, ctypes.c_size_t, ctypes.c_size_t,
                               _lib.F64, _lib.F64_OUT])

LIGHTS = _lib.NAMES["light"]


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


def _gaussian(fn, name, img, sigma_px, out):
    """fn(img, width, height, sigma_px, out) of the C library on 2-D img."""
    _need()
    a = _lib.as_array(img)
    if a.ndim != 2:
        raise ValueError("%s: image must be 2-D" % name)
    if out is None:
        out = np.empty_like(a)
    elif out.shape != a.shape or out.dtype != np.float64:
        raise ValueError("%s: out must match img" % name)
    fn(a, a.shape[1], a.shape[0], float(sigma_px), out)
    return out


def subtract_background(img, sigma_px, out=None):
    """img - G_sigma * img (Gaussian background removal of Fig. 2)."""
    return _gaussian(_background if _AVAILABLE else None,
                     "subtract_background", img, sigma_px, out)


def blur(img, sigma_px, out=None):
    """G_sigma * img: the Gaussian filter of subtract_background
    (wr_image_blur), an optical point-spread function."""
    return _gaussian(_blur if _AVAILABLE else None, "blur", img, sigma_px,
                     out)


def to_polar(img, center, r_px, ntheta, ravg=0):
    """Bilinear resampling onto the polar grid about center = (cx, cy)
    pixels: out[i][j] = img(cx + r_i cos theta_j, cy + r_i sin theta_j);
    with ravg = n > 0 the mean over the rings r_i - n .. r_i + n pixels
    (wr_image_to_polar_mean: the paper's radial averaging)."""
    cx, cy = center
    _need()
    a = _lib.as_array(img)
    if a.ndim != 2:
        raise ValueError("to_polar: image must be 2-D")
    r = _lib.as_array(np.reshape(r_px, -1))
    out = np.empty((r.size, int(ntheta)))
    if ravg:
        _to_polar_mean(a, a.shape[1], a.shape[0], float(cx), float(cy), r,
                       r.size, int(ntheta), float(ravg), out)
    else:
        _to_polar(a, a.shape[1], a.shape[0], float(cx), float(cy), r, r.size,
                  int(ntheta), out)
    return out


def _polar_field(fn, name, f, r):
    """f[nr][ntheta] and r[nr] as C arrays (ValueError if they disagree)."""
    _need()
    a = _lib.as_array(f)
    rr = _lib.as_array(np.reshape(r, -1))
    if a.ndim != 2 or a.shape[0] != rr.size:
        raise ValueError("%s: %s must be (nr, ntheta) with nr = len(r) = %d, "
                         "got shape %s" % (fn, name, rr.size, a.shape))
    return a, rr


def render_defaults():
    """wr_render_params_default as a dict of render()'s keywords."""
    _need()
    c = CRenderParams()
    _render_default(ctypes.byref(c))
    return {"width": c.width, "height": c.height, "center": (c.cx, c.cy),
            "scale": c.scale, "light": _lib.enum_name("light", c.light),
            "light_angle": c.light_angle, "contrast": c.contrast,
            "background": c.background, "dark": c.dark,
            "gradient": c.gradient, "gradient_angle": c.gradient_angle,
            "blur": c.blur_px, "noise": c.noise, "seed": c.seed}


def render(zeta, r, width=None, height=None, center=None, scale=None,
           light=None, light_angle=None, contrast=None, background=None,
           dark=None, gradient=None, gradient_angle=None, blur=None,
           noise=None, seed=None):
    """A synthetic photograph img[height][width] of zeta[nr][ntheta] at radii
    r (wr_image_render; the model, its parameters and their checks are in
    include/wrinkle/image.h and docs/experiments.md):
    I = background g (1 + contrast S / max|S|) on the sheet, dark g in the
    drop r < r[0], background g beyond the field; S by light (a name of
    LIGHTS): hoop (the slope across radial wrinkles, (1/r) dzeta/dtheta),
    lamp (the slope along (cos light_angle, sin light_angle)), tilt
    (-|grad zeta|^2) or height (zeta); g the lighting gradient; then a
    Gaussian blur of
    `blur` pixels, white noise of rms `noise` (from `seed`), clipping to
    [0, 1].  center: pixel (x, y) of r = 0 (default the image's middle);
    scale: pixels per unit of r; angles in radians.  Unset keywords take
    the C defaults (render_defaults())."""
    z, rr = _polar_field("render", "zeta", zeta, r)
    c = CRenderParams()
    _render_default(ctypes.byref(c))
    if width is not None:
        c.width = int(width)
        c.height = int(width) if height is None else int(height)
    elif height is not None:
        c.height = int(height)
    if center is None:
        c.cx, c.cy = 0.5 * (c.width - 1), 0.5 * (c.height - 1)
    else:
        c.cx, c.cy = float(center[0]), float(center[1])
    for key, field in (("scale", "scale"), ("light_angle", "light_angle"),
                       ("contrast", "contrast"), ("background", "background"),
                       ("dark", "dark"), ("gradient", "gradient"),
                       ("gradient_angle", "gradient_angle"),
                       ("blur", "blur_px"), ("noise", "noise")):
        v = locals()[key]
        if v is not None:
            setattr(c, field, float(v))
    if light is not None:
        c.light = _lib.enum_value("light", light, "light")
    if seed is not None:
        if int(seed) < 0:
            raise ValueError("render: seed must be >= 0, got %r" % (seed,))
        c.seed = int(seed)
    img = np.empty((c.height, c.width))
    _render(z, z.shape[0], z.shape[1], rr, ctypes.byref(c), img)
    return img


def integrate_theta(polar, r):
    """out_i = r_i * integral of polar_i dtheta, zero mean per ring
    (wr_polar_integrate_theta): a profile of the slope across the wrinkles
    back to the height, so that mode k is not weighted by k."""
    a, rr = _polar_field("integrate_theta", "polar", polar, r)
    out = np.empty_like(a)
    _integrate(a, a.shape[0], a.shape[1], rr, out)
    return out


def write_png(path, img):
    """Write img[height][width] (clipped to [0, 1]) as an 8-bit grayscale
    PNG (Pillow, matplotlib's image library), each sample rounded to the
    nearest of 256 levels as write_pgm does with maxval 255; written to a
    temporary file in the same directory and renamed, so an existing file
    is never left half-written."""
    a = np.asarray(img, dtype=np.float64)
    if a.ndim != 2:
        raise ValueError("write_png: image must be 2-D, got shape %s"
                         % (a.shape,))
    if not np.all(np.isfinite(a)):
        raise ValueError("write_png: image has non-finite values")
    from PIL import Image
    levels = np.rint(np.clip(a, 0, 1) * 255).astype(np.uint8)
    p = os.fspath(path)
    d = os.path.dirname(os.path.abspath(p))
    fd, tmp = tempfile.mkstemp(prefix=".tmp-", suffix=".png", dir=d)
    try:
        with os.fdopen(fd, "wb") as f:
            Image.fromarray(levels, mode="L").save(f, format="PNG")
        os.replace(tmp, p)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def dark_disk(img, level=None):
    """Centre (cx, cy) and radius (pixels) of the drop's dark disk: the
    connected region of pixels below `level` (default halfway between the
    image's 1st and 50th percentiles) that holds the darkest part of the
    image, its centroid and the radius sqrt(area / pi) of a disk of its
    area.  A starting point for analyze-image's --center and --rin."""
    a = np.asarray(img, dtype=np.float64)
    if a.ndim != 2:
        raise ValueError("dark_disk: image must be 2-D")
    if level is None:
        lo, mid = np.percentile(a, [1, 50])
        level = 0.5 * (lo + mid)
    mask = a < level
    if not mask.any():
        raise ValueError("dark_disk: no pixel below level %g" % level)
    from scipy import ndimage
    lab, n = ndimage.label(mask)
    dark = np.unravel_index(np.argmin(np.where(mask, a, np.inf)), a.shape)
    sel = lab == lab[dark]
    ys, xs = np.nonzero(sel)
    return float(xs.mean()), float(ys.mean()), math.sqrt(sel.sum() / math.pi)


def photo_profile(img, center, rin, rout, sigma=None, nr=None, ntheta=None,
                  ravg=0, integrate=False):
    """The polar profile that `wrinkle analyze-image` analyses, with its
    defaults: background subtracted with sigma (default (rout - rin) / 8;
    0: none), nr rings from rin to rout pixels (default one per pixel),
    ntheta angles (default the power of two >= 2 pi rout, at least 64),
    radial averaging over +-ravg pixels, and with integrate=True each ring
    integrated along theta.  Returns (r_px, polar) for
    wrinkle.analysis.analyze(polar, r_px)."""
    a = np.asarray(img, dtype=np.float64)
    if not (rin >= 0 and rout > rin + 1):
        raise ValueError("photo_profile: need 0 <= rin and rout > rin + 1 "
                         "(got %g, %g)" % (rin, rout))
    n = int(nr) if nr else int(math.floor(rout - rin)) + 1
    nt = int(ntheta) if ntheta else 64
    while not ntheta and nt < 2 * math.pi * rout and nt < (1 << 22):
        nt *= 2
    s = (rout - rin) / 8 if sigma is None else float(sigma)
    if s < 0:
        raise ValueError("photo_profile: sigma must be >= 0, got %g" % s)
    if s > 0:
        a = subtract_background(a, s)
    r = rin + (rout - rin) * np.arange(n) / (n - 1)
    pol = to_polar(a, center, r, nt, ravg=ravg)
    if r[0] == 0:
        r[0] = 1e-3 * (r[1] - r[0])
    if integrate:
        pol = integrate_theta(pol, r)
    return r, pol
