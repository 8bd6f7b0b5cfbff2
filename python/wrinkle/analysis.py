"""Pattern analysis of a real field on a polar grid (docs/theory.md Sec. 7;
paper SI Sec. 7B, 7D; include/wrinkle/analysis.h): wrinkle number m(r),
the two-peak Fourier estimate of ell_par/lambda, demodulation to a complex
amplitude Psi, resolved defects (also inside buffers that cross the zone),
ell_par(r) as the spacing of the envelope's buffers (SI: "the size of a
smectic region corresponds to a half-wavelength of the modulation
envelope"), the zone and half-height widths, the extent of the wrinkled
zone (L_measured, L_fit), and the flat / defect-free / defect-rich
classification.  "No value" is NaN.

    >>> with wrinkle.analysis.Analysis(r, ntheta) as a:
    ...     m = a.wrinkle_number(zeta).m_acf
    ...     d = a.defects(zeta)      # record array: d.r, d.theta, d.sign, d[0].sign
    ...     s = a.summarize(zeta)    # s.pattern == "defect-rich"
    >>> with a.field(zeta) as fa:       # analysed once, measured many times
    ...     s, d = fa.summarize(), fa.defects()
    >>> res = wrinkle.analysis.analyze(zeta, r)   # everything at once
    >>> wrinkle.analysis.fourier_ell_par_over_lambda(55, 92)   # 1.986...

Images (wrinkle.image, re-exported here): read_image (PGM by the C reader,
PNG and other rasters through matplotlib), read_pgm, decode_pgm, write_pgm,
subtract_background, to_polar.

Fields are float64 [nr][ntheta] (theta_j = 2 pi j / ntheta); a C-contiguous
float64 array is passed without a copy.  The shape is checked here, so a
wrong-size array raises ValueError instead of reading past its end.
"""
import ctypes
from collections import namedtuple

import numpy as np

from . import _lib
from ._handle import Handle
from .image import (read_image, read_pgm, decode_pgm, write_pgm,  # noqa
                    subtract_background, to_polar, pgm_info)

_AVAILABLE = _lib.has("wr_analysis_create")

if _AVAILABLE:
    class CAnalysisParams(ctypes.Structure):
        _fields_ = [("highpass_kmin", ctypes.c_size_t),
                    ("ring_amp_frac", ctypes.c_double),
                    ("band_frac", ctypes.c_double),
                    ("envelope_hi", ctypes.c_double),
                    ("envelope_lo", ctypes.c_double),
                    ("two_peak_min_ratio", ctypes.c_double),
                    ("fourier_split", ctypes.c_double),
                    ("defect_rich_threshold", ctypes.c_double),
                    ("amp_floor", ctypes.c_double),
                    ("peak_snr", ctypes.c_double),
                    ("noise_rms", ctypes.c_double),
                    ("resolve_frac", ctypes.c_double),
                    ("resolve_snr", ctypes.c_double)]

    class CFourierPeaks(ctypes.Structure):
        _fields_ = [("k1", ctypes.c_double), ("k2", ctypes.c_double),
                    ("ell_par_over_lambda", ctypes.c_double)]

    class CSummary(ctypes.Structure):
        _fields_ = [("n_wrinkled", ctypes.c_size_t),
                    ("n_defects", ctypes.c_size_t),
                    ("net_charge", ctypes.c_long),
                    ("n_open_regions", ctypes.c_size_t),
                    ("m_mean", ctypes.c_double),
                    ("m_inner", ctypes.c_double),
                    ("m_outer", ctypes.c_double),
                    ("dm", ctypes.c_long),
                    ("defects_per_wrinkle", ctypes.c_double),
                    ("pattern", ctypes.c_int),
                    ("n_buffer_defects", ctypes.c_size_t)]

    class CExtent(ctypes.Structure):
        _fields_ = [("L_measured", ctypes.c_double),
                    ("L_fit", ctypes.c_double),
                    ("fit_slope", ctypes.c_double),
                    ("fit_rings", ctypes.c_size_t),
                    ("amp_max", ctypes.c_double),
                    ("threshold", ctypes.c_double)]

    # wr_defect {double r, theta; int sign; size_t ir, jt;} with C alignment:
    # a numpy structured array of this dtype is the C array itself.
    DEFECT_DTYPE = np.dtype([("r", np.float64), ("theta", np.float64),
                             ("sign", np.intc), ("ir", np.uintp),
                             ("jt", np.uintp)], align=True)
    FOURIER_DTYPE = np.dtype([("k1", np.float64), ("k2", np.float64),
                              ("ell_par_over_lambda", np.float64)])
    # wr_ring_zones {double ell_par, zone width, half-height width;
    # size_t n_buffers; int spacing_ok;} with C alignment
    ZONES_DTYPE = np.dtype([("ell_par_over_lambda", np.float64),
                            ("zone_width_over_lambda", np.float64),
                            ("halfheight_width_over_lambda", np.float64),
                            ("n_buffers", np.uintp),
                            ("spacing_ok", np.intc)], align=True)

    _P = ctypes.POINTER
    _A = ctypes.c_void_p
    _ERR = _lib.declare("wr_analysis_errmsg", [_A], ctypes.c_char_p,
                        status=False)
    _FERR = _lib.declare("wr_field_analysis_errmsg", [_A], ctypes.c_char_p,
                         status=False)

    _params_default = _lib.declare("wr_analysis_params_default",
                                   [_P(CAnalysisParams)], None, status=False)
    _create = _lib.declare("wr_analysis_create",
                           [ctypes.c_size_t, ctypes.c_size_t, _lib.F64,
                            _P(CAnalysisParams), _P(_A)])
    _destroy = _lib.declare("wr_analysis_destroy", [_A], None, status=False)
    _field_create = _lib.declare("wr_field_analysis_create",
                                 [_A, _lib.F64, _P(_A)])
    _field_destroy = _lib.declare("wr_field_analysis_destroy", [_A], None,
                                  status=False)
    _fourier_one = _lib.declare("wr_fourier_ell_par_over_lambda",
                                [ctypes.c_double, ctypes.c_double,
                                 _P(ctypes.c_double)])
    # Each measure's arguments after the object (and, for wr_analysis_*,
    # the field): wr_analysis_<name>(a, f, ...) and
    # wr_field_analysis_<name>(fa, ...).
    _MEASURE_ARGS = {
        "wrinkle_number": [_lib.F64_OUT_OPT] * 3,
        "fourier_peaks": [_lib.ndptr(FOURIER_DTYPE, writeable=True)],
        "demodulate": [ctypes.c_long, _lib.C128_OUT, _P(ctypes.c_long)],
        "defects": [_lib.ndptr(DEFECT_DTYPE, writeable=True, nullable=True),
                    ctypes.c_size_t, _P(ctypes.c_size_t)],
        "ell_par": [_lib.F64_OUT_OPT,
                    _lib.ndptr(np.uintp, writeable=True, nullable=True)],
        "summarize": [_P(CSummary)],
        "zones": [_lib.ndptr(ZONES_DTYPE, writeable=True)],
        "ring_amplitude": [_lib.F64_OUT_OPT,
                           _lib.ndptr(np.uint8, writeable=True,
                                      nullable=True)],
        "extent": [_P(CExtent)],
    }
    _PLAIN = {k: _lib.declare("wr_analysis_" + k, [_A, _lib.F64] + v,
                              errmsg=_ERR)
              for k, v in _MEASURE_ARGS.items()}
    _FIELD = {k: _lib.declare("wr_field_analysis_" + k, [_A] + v,
                              errmsg=_FERR)
              for k, v in _MEASURE_ARGS.items()}
    _extent_measure = _lib.declare(
        "wr_wrinkle_extent_measure",
        [ctypes.c_size_t, _lib.F64, _lib.F64, _lib.ndptr(np.float64,
                                                          nullable=True),
         _lib.ndptr(np.uint8, nullable=True), _P(CAnalysisParams),
         _P(CExtent)])
    _sheet_scale = _lib.declare("wr_sheet_amplitude_scale",
                                [_lib.PP, _P(ctypes.c_double)])
    _params_for_sheet = _lib.declare("wr_analysis_params_for_sheet",
                                     [_lib.PP, _P(CAnalysisParams)])
    _class_name = _lib.declare("wr_pattern_class_name", [ctypes.c_int],
                               ctypes.c_char_p, status=False)

DEFECT_FREE = 0
DEFECT_RICH = 1
FLAT = 2

WrinkleNumber = namedtuple("WrinkleNumber", "m_acf m_dom m_carrier")
WrinkleNumber.__doc__ = """Per-ring wrinkle numbers: m_acf (the paper's
autocorrelation estimate), m_dom (dominant mode), m_carrier (band
centroid); NaN on flat rings."""
FourierPeaks = namedtuple("FourierPeaks", "k1 k2 ell_par_over_lambda")
FourierPeaks.__doc__ = """Two-peak estimate per ring (arrays of nr values;
NaN where a ring has no second peak)."""
EllPar = namedtuple("EllPar", "ell_par_over_lambda n_buffers")
EllPar.__doc__ = """ell_par/lambda per ring, the mean distance between
consecutive buffer centres in local wavelengths, k_c/N (SI: "the size of a
smectic region corresponds to a half-wavelength of the modulation
envelope"; NaN on rings with fewer than 6 buffers), and the buffer count
N per ring."""
Zones = namedtuple("Zones", "ell_par_over_lambda zone_width_over_lambda "
                   "halfheight_width_over_lambda n_buffers spacing_ok")
Zones.__doc__ = """Per ring (wr_analysis_zones): ell_par/lambda (the buffer
spacing k_c/N, NaN unless spacing_ok, i.e. N >= 6), the edge-to-edge zone
width (envelope >= 0.5 of the median zone peak) and the half-height width
of the zones (the measure called ell_par before; 2/3 of the spacing for
|cos n theta|), the buffer count N, spacing_ok (booleans).  Widths are NaN
on a ring without a buffer."""
RingAmplitude = namedtuple("RingAmplitude", "amp wrinkled")
Extent = namedtuple("Extent", "L_measured L_fit fit_slope fit_rings amp_max "
                    "threshold")
Extent.__doc__ = """Extent of the wrinkled zone (wr_wrinkle_extent):
L_measured (threshold), L_fit (slaved-shape fit, threshold-free), NaN where
there is none."""
Summary = namedtuple("Summary", "n_wrinkled n_defects net_charge "
                     "n_open_regions m_mean m_inner m_outer dm "
                     "defects_per_wrinkle pattern n_buffer_defects")
Result = namedtuple("Result", "r wrinkle_number fourier psi m_carrier "
                    "defects ell_par zones extent summary")
Result.__doc__ = """Everything analyze() measures: wrinkle_number
(WrinkleNumber), fourier (FourierPeaks), psi (complex [nr][ntheta]) with its
carrier m_carrier, defects (record array r, theta, sign, ir, jt; resolved
defects only), ell_par (EllPar), zones (Zones), extent (Extent), summary
(Summary)."""

PARAM_NAMES = ("highpass_kmin", "ring_amp_frac", "band_frac", "envelope_hi",
               "envelope_lo", "two_peak_min_ratio", "fourier_split",
               "defect_rich_threshold", "amp_floor", "peak_snr", "noise_rms",
               "resolve_frac", "resolve_snr")


def _need():
    if not _AVAILABLE:
        raise NotImplementedError("this build of libwrinkle (%s) has no "
                                  "pattern analysis" % _lib.path)


def available():
    """True if the loaded library has the analysis module."""
    return _AVAILABLE


def default_params():
    """The defaults of wr_analysis_params_default as a dict."""
    _need()
    c = CAnalysisParams()
    _params_default(ctypes.byref(c))
    return {k: getattr(c, k) for k in PARAM_NAMES}


def fourier_ell_par_over_lambda(k1, k2):
    """(k1 + k2) / (2 (k2 - k1)) for two dominant peaks 0 < k1 < k2
    (SI Sec. 7D: "the size of a smectic region corresponds to a
    half-wavelength of the modulation envelope"); the paper's k1 = 55,
    k2 = 92 gives 1.986."""
    _need()
    v = ctypes.c_double()
    _fourier_one(float(k1), float(k2), ctypes.byref(v))
    return v.value


def sheet_amplitude_scale(params):
    """sqrt(2) (eps/Bo)^(1/4) / sqrt(Y/gamma_in): the sheet's own amplitude
    scale (wr_sheet_amplitude_scale); "no wrinkles" is measured against it."""
    _need()
    from .params import as_params
    v = ctypes.c_double()
    _sheet_scale(as_params(params)._ref, ctypes.byref(v))
    return v.value


def params_for_sheet(params):
    """Analysis parameters (dict) with the flat floor of the sheet
    (wr_analysis_params_for_sheet): pass them as Analysis(r, nt, **d)."""
    _need()
    from .params import as_params
    c = CAnalysisParams()
    _params_for_sheet(as_params(params)._ref, ctypes.byref(c))
    return {k: getattr(c, k) for k in PARAM_NAMES}


def wrinkle_extent(r, amp, m=None, wrinkled=None, **params):
    """Extent of the wrinkled zone from a ring amplitude profile
    (wr_wrinkle_extent_measure): the one L_measured definition, and the
    threshold-free L_fit.  Returns Extent (NaN where there is none)."""
    _need()
    r = np.ascontiguousarray(r, dtype=np.float64).reshape(-1)
    amp = np.ascontiguousarray(amp, dtype=np.float64).reshape(-1)
    if amp.size != r.size:
        raise ValueError("wrinkle_extent: %d amplitudes for %d radii"
                         % (amp.size, r.size))
    mm = None if m is None else np.ascontiguousarray(m, dtype=np.float64)
    ww = None if wrinkled is None else np.ascontiguousarray(wrinkled,
                                                            dtype=np.uint8)
    for name, x in (("m", mm), ("wrinkled", ww)):
        if x is not None and x.size != r.size:
            raise ValueError("wrinkle_extent: %s has %d entries for %d radii"
                             % (name, x.size, r.size))
    c = CAnalysisParams()
    _params_default(ctypes.byref(c))
    for k, v in params.items():
        if k not in PARAM_NAMES:
            raise TypeError("wrinkle_extent: unknown parameter %s" % k)
        setattr(c, k, type(getattr(c, k))(v))
    e = CExtent()
    _extent_measure(r.size, r, amp, mm, ww, ctypes.byref(c), ctypes.byref(e))
    return Extent(e.L_measured, e.L_fit, e.fit_slope, e.fit_rings,
                  e.amp_max, e.threshold)


def pattern_class_name(c):
    """The class name of c, one of PATTERN_CLASSES (wr_pattern_class_name;
    "unknown" for other values)."""
    _need()
    return _class_name(int(c)).decode()


PATTERN_CLASSES = _lib.NAMES["pattern_class"]


# The measures, each from call(name, *args), which runs the C measure
# `name` on an analysed field (FieldAnalysis) or on a plan and a field
# (Analysis) with the outputs args.

def _wrinkle_number(nr, call):
    outs = [np.empty(nr) for _ in range(3)]
    call("wrinkle_number", *outs)
    return WrinkleNumber(*outs)


def _fourier_peaks(nr, call):
    out = np.zeros(nr, dtype=FOURIER_DTYPE)
    call("fourier_peaks", out)
    return FourierPeaks(*(out[k].copy() for k in FOURIER_DTYPE.names))


def _demodulate(shape, call, m_carrier):
    psi = np.empty(shape, dtype=np.complex128)
    used = ctypes.c_long()
    call("demodulate", int(m_carrier), psi, ctypes.byref(used))
    return psi, used.value


def _defects(call):
    count = ctypes.c_size_t()
    call("defects", None, 0, ctypes.byref(count))
    out = np.zeros(count.value, dtype=DEFECT_DTYPE)
    if count.value:
        call("defects", out, out.size, ctypes.byref(count))
    return out[:count.value].view(np.recarray)


def _zones(nr, call):
    out = np.zeros(nr, dtype=ZONES_DTYPE)
    call("zones", out)
    return Zones(out["ell_par_over_lambda"].copy(),
                 out["zone_width_over_lambda"].copy(),
                 out["halfheight_width_over_lambda"].copy(),
                 out["n_buffers"].copy(), out["spacing_ok"] != 0)


def _ring_amplitude(nr, call):
    amp = np.empty(nr)
    w = np.empty(nr, dtype=np.uint8)
    call("ring_amplitude", amp, w)
    return RingAmplitude(amp, w.astype(bool))


def _extent(call):
    e = CExtent()
    call("extent", ctypes.byref(e))
    return Extent(e.L_measured, e.L_fit, e.fit_slope, e.fit_rings,
                  e.amp_max, e.threshold)


def _ell_par(nr, call):
    out = np.empty(nr)
    ns = np.empty(nr, dtype=np.uintp)
    call("ell_par", out, ns)
    return EllPar(out, ns)


def _summarize(call):
    s = CSummary()
    call("summarize", ctypes.byref(s))
    return Summary(s.n_wrinkled, s.n_defects, s.net_charge,
                   s.n_open_regions, s.m_mean, s.m_inner, s.m_outer,
                   s.dm if s.n_wrinkled else None,
                   s.defects_per_wrinkle, pattern_class_name(s.pattern),
                   s.n_buffer_defects)


class Analysis(Handle):
    """A wr_analysis object (the plan) for fields of shape (len(r), ntheta).

    Keyword parameters override the defaults (see default_params()).
    Each measure method takes a field and analyses it anew; for several
    measures of one field, analyse it once with field(f) (FieldAnalysis)
    or take everything with analyze(f).
    Create/close call the FFTW planner (not thread-safe); the methods use
    the object's own scratch: one thread at a time per object.
    """

    _destroy_fn = staticmethod(lambda p: _destroy(p))

    def __init__(self, r, ntheta, **params):
        _need()
        super().__init__()
        self.r = np.array(r, dtype=np.float64).reshape(-1)
        self.nr = self.r.size
        self.ntheta = int(ntheta)
        unknown = set(params) - set(PARAM_NAMES)
        if unknown:
            raise TypeError("Analysis: unknown parameter(s) %s"
                            % ", ".join(sorted(unknown)))
        c = CAnalysisParams()
        _params_default(ctypes.byref(c))
        for k, v in params.items():
            setattr(c, k, type(getattr(c, k))(v))
        self.params = {k: getattr(c, k) for k in PARAM_NAMES}
        h = ctypes.c_void_p()
        _create(self.nr, self.ntheta, self.r, ctypes.byref(c),
                ctypes.byref(h))
        self._set_handle(h)

    def errmsg(self):
        """The object's last detail message (wr_analysis_errmsg)."""
        return _ERR(self._ptr()).decode()

    def _field(self, f):
        a = _lib.as_array(f)
        if a.shape != (self.nr, self.ntheta):
            raise ValueError("Analysis: field shape %s, expected (%d, %d)"
                             % (a.shape, self.nr, self.ntheta))
        return a

    def _plain(self, f):
        """call(name, *args): wr_analysis_<name>(a, f, *args)."""
        a = self._field(f)
        h = self._ptr()
        return lambda name, *args: _PLAIN[name](h, a, *args)

    def field(self, f):
        """The field f analysed once (FieldAnalysis), for several measures."""
        return FieldAnalysis(self, f)

    def wrinkle_number(self, f):
        """m(r) by the paper's autocorrelation method, the dominant mode
        and the carrier (wr_analysis_wrinkle_number)."""
        return _wrinkle_number(self.nr, self._plain(f))

    def fourier_peaks(self, f):
        """Two-peak estimate per ring (FourierPeaks of arrays k1, k2,
        ell_par_over_lambda = (k1 + k2) / (2 (k2 - k1)); SI: "the size of a
        smectic region corresponds to a half-wavelength of the modulation
        envelope"; NaN where the spectrum has no two dominant peaks)."""
        return _fourier_peaks(self.nr, self._plain(f))

    def demodulate(self, f, m_carrier=0):
        """Complex amplitude Psi [nr][ntheta] (Eq. 12) and the carrier used
        (m_carrier = 0: the dominant mode of the ring-summed spectrum)."""
        return _demodulate((self.nr, self.ntheta), self._plain(f), m_carrier)

    def defects(self, f):
        """Defects as a numpy record array with fields r, theta, sign, ir,
        jt, ordered by ring, then angle (d.sign, d["sign"], d[0].sign);
        the C array is filled in place, no per-defect Python objects."""
        return _defects(self._plain(f))

    def zones(self, f):
        """Buffers and zones per ring (Zones): ell_par/lambda as the buffer
        spacing (SI: "the size of a smectic region corresponds to a
        half-wavelength of the modulation envelope"; NaN where the ring has
        fewer than 6 buffers), zone and half-height widths, buffer count,
        spacing_ok."""
        return _zones(self.nr, self._plain(f))

    def ring_amplitude(self, f):
        """High-passed rms per ring and the wrinkled flags (booleans)."""
        return _ring_amplitude(self.nr, self._plain(f))

    def extent(self, f):
        """L_measured and L_fit of the field (wr_analysis_extent)."""
        return _extent(self._plain(f))

    def ell_par(self, f):
        """ell_par/lambda per ring: the mean distance between consecutive
        buffer centres in local wavelengths (SI: "the size of a smectic
        region corresponds to a half-wavelength of the modulation
        envelope"; NaN on rings with fewer than 6 buffers), and the number
        of buffers per ring (EllPar)."""
        return _ell_par(self.nr, self._plain(f))

    def summarize(self, f):
        """Classification and the numbers it rests on; pattern is the
        class name (one of PATTERN_CLASSES; flat if no ring is wrinkled);
        dm is None for a flat field."""
        return _summarize(self._plain(f))

    def analyze(self, f, m_carrier=0):
        """Every measurement of this object on one field (Result), from
        the field analysed once."""
        with self.field(f) as fa:
            return fa.analyze(m_carrier)


class FieldAnalysis(Handle):
    """One field analysed once (wr_field_analysis): the spectra, carriers
    and flat tests of every ring at creation; the analytic signals,
    envelopes and the defect search on the first measure that needs them,
    then kept.  The measure methods take no field and give exactly what
    the Analysis method of the same name gives for it.  The field is not
    kept (it may change afterwards); the Analysis stays open while this
    is.  One thread at a time per FieldAnalysis; distinct ones (of one
    Analysis too) may run in parallel.

    >>> with wrinkle.analysis.Analysis(r, ntheta) as a, a.field(zeta) as fa:
    ...     m = fa.wrinkle_number().m_acf
    ...     s = fa.summarize()          # the defect search runs here, once
    ...     d = fa.defects()            # ... and is read here
    """

    _destroy_fn = staticmethod(lambda p: _field_destroy(p))

    def __init__(self, analysis, f):
        _need()
        super().__init__()
        a = analysis._field(f)
        h = ctypes.c_void_p()
        _field_create(analysis._ptr(), a, ctypes.byref(h))
        self._set_handle(h)
        self._keep = [analysis]
        analysis._attach(self)
        self.r = analysis.r
        self.nr = analysis.nr
        self.ntheta = analysis.ntheta

    def errmsg(self):
        """The object's last detail message (wr_field_analysis_errmsg)."""
        return _FERR(self._ptr()).decode()

    def _call(self, name, *args):
        _FIELD[name](self._ptr(), *args)

    def wrinkle_number(self):
        """WrinkleNumber: m_acf, m_dom, m_carrier per ring."""
        return _wrinkle_number(self.nr, self._call)

    def fourier_peaks(self):
        """FourierPeaks: the two-peak estimate per ring."""
        return _fourier_peaks(self.nr, self._call)

    def demodulate(self, m_carrier=0):
        """Psi [nr][ntheta] and the carrier used (0: automatic)."""
        return _demodulate((self.nr, self.ntheta), self._call, m_carrier)

    def defects(self):
        """Defects as a record array (r, theta, sign, ir, jt)."""
        return _defects(self._call)

    def zones(self):
        """Zones: buffers and zones per ring."""
        return _zones(self.nr, self._call)

    def ring_amplitude(self):
        """RingAmplitude: high-passed rms per ring and wrinkled flags."""
        return _ring_amplitude(self.nr, self._call)

    def extent(self):
        """Extent: L_measured and L_fit."""
        return _extent(self._call)

    def ell_par(self):
        """EllPar: buffer spacing per ring and the buffer count."""
        return _ell_par(self.nr, self._call)

    def summarize(self):
        """Summary: the classification and the numbers it rests on."""
        return _summarize(self._call)

    def analyze(self, m_carrier=0):
        """Every measurement (Result)."""
        psi, used = self.demodulate(m_carrier)
        return Result(self.r.copy(), self.wrinkle_number(),
                      self.fourier_peaks(), psi, used, self.defects(),
                      self.ell_par(), self.zones(), self.extent(),
                      self.summarize())


def analyze(f, r, m_carrier=0, **params):
    """Analyse one real field f[nr][ntheta] at radii r (Result)."""
    a = np.asarray(f)
    with Analysis(r, a.shape[1] if a.ndim == 2 else 0, **params) as an:
        return an.analyze(a, m_carrier)
