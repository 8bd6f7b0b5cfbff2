"""Parameters of the Lamé set-up (docs/theory.md Sec. 1, paper Eq. 1;
include/wrinkle/params.h).

Library units: R_in = 1, gamma_in = 1; then B = eps, K = Bo, Y = stretch,
gamma_out = 1/tau, R_out = r_out (may be ``math.inf``); energies in units of
gamma_in R_in^2.

    >>> p = Params(tau=6, bond=27, sqrt_bo_eps=0.01, r_out=12)
    >>> p.eps                       # 1e-4 / 27
    >>> q = p.replace(tau=5)
    >>> s = Params(thickness=100e-9, young=3.4e9, poisson=0.33,
    ...            gamma_out=0.072, rho_g=9800, rin=2e-3, rout_m=20e-3, tau=6)
    >>> s.eps, s.units.length, s.units.energy   # 1.84e-7, R_in, gamma_in R_in^2
    >>> d = Dimensional(thickness=100e-9, young=3.4e9, gamma_out=0.07,
    ...                 rho_g=1000 * 9.81, r_in=2e-3, r_out=20e-3, tau=6)
    >>> d.params(), d.units()

SI input takes the names of the command line's SI options (--thickness,
--young, --poisson, --gamma-out, --rho-g, --rin, --rout-m, --tau or
--gamma-in; r_in and r_out_m are aliases); it cannot be mixed with the
dimensionless bond, eps, sqrt_bo_eps, stretch, r_out.  Plausibility
warnings (values off by the factor of a wrong unit, a density rho given for
rho g, parameters far outside the paper's regimes) are issued through
:func:`warnings.warn` as :class:`PlausibilityWarning` when SI input is
given (and by Relaxer and GL for their parameters), as `wrinkle` prints
them on stderr.
"""
import ctypes
import math
import os
import sys
import warnings as _warnings
from collections import namedtuple

from . import _lib

FIELDS = ("tau", "bo", "eps", "stretch", "r_out", "nu")

# The command line's names (--bond, --poisson, --rout) are the documented
# keywords; the C field names (bo, nu, r_out) stay as aliases.
ALIASES = {"bond": "bo", "poisson": "nu", "rout": "r_out"}
# The SI options (--thickness, --young, --gamma-out, --rho-g, --rin,
# --rout-m, --gamma-in) with their aliases; tau and poisson are shared.
SI_ALIASES = {"r_in": "rin", "r_out_m": "rout_m"}
SI_KEYWORDS = ("thickness", "young", "gamma_out", "rho_g", "rin", "rout_m",
               "gamma_in")
KEYWORDS = frozenset(FIELDS + ("sqrt_bo_eps",) + tuple(ALIASES) +
                     SI_KEYWORDS + tuple(SI_ALIASES))
# Dimensionless-only keywords: refused with SI input.
_DIMENSIONLESS = ("bond", "bo", "eps", "sqrt_bo_eps", "stretch", "r_out",
                  "rout")


class PlausibilityWarning(UserWarning):
    """A valid value far outside the paper's regimes, most often input in
    the wrong unit (wr_params_warnings, wr_dimensional_warnings)."""


def _user_stacklevel():
    """The stacklevel of the first frame outside this package, for
    warnings.warn called from the caller of this function."""
    here = os.path.dirname(os.path.abspath(__file__))
    f, level = sys._getframe(1), 1
    while f is not None and \
            os.path.dirname(os.path.abspath(f.f_code.co_filename)) == here:
        f, level = f.f_back, level + 1
    return level


def warn_all(messages):
    """Issue each plausibility message through warnings.warn
    (PlausibilityWarning), attributed to the caller's code."""
    level = _user_stacklevel()
    for m in messages:
        _warnings.warn(m, PlausibilityWarning, stacklevel=level)


def _canonical(kw, who="Params"):
    """kw with the CLI's names mapped to the fields (bond -> bo, poisson ->
    nu, rout -> r_out); TypeError if a field is given twice."""
    out = {}
    for k, v in kw.items():
        f = ALIASES.get(k, k)
        if f in out:
            raise TypeError("%s: %s given twice (as %s)"
                            % (who, f, " and ".join(
                                n for n in kw if ALIASES.get(n, n) == f)))
        out[f] = v
    return out


def _default_c():
    c = _lib.CParams()
    _lib.wr_params_default(ctypes.byref(c))
    return c


class Params:
    """Dimensionless parameters (wr_params), immutable and validated.

    tau      confinement gamma_in/gamma_out (> 0)
    bond     Bond-like number K R_in^2/gamma_in (> 0; alias bo)
    eps      inverse bendability B/(gamma_in R_in^2) (> 0)
    stretch  Y/gamma_in (> 0)
    r_out    R_out/R_in (> 1, or math.inf; alias rout)
    poisson  Poisson ratio (-1 < nu <= 0.5; alias nu)

    The keywords are the command line's option names (--tau, --bond,
    --eps, --sqrt-bo-eps, --stretch, --rout, --poisson); the short field
    names bo, nu are accepted too, and are the attributes and as_dict()
    keys (bond and poisson are attributes as well).

    Unspecified fields take the library defaults (wr_params_default: tau = 6,
    Bo = 27, sqrt(Bo eps) = 0.01, stretch = 1e4, r_out = inf, nu = 0.3).
    ``sqrt_bo_eps`` may be given instead of ``eps`` (eps = s^2 / Bo).
    Invalid values raise :class:`wrinkle.WrinkleValueError` with the C
    library's message.
    """

    __slots__ = ("_c", "_si")

    def __init__(self, tau=None, bond=None, eps=None, stretch=None,
                 r_out=None, poisson=None, *, sqrt_bo_eps=None, bo=None,
                 nu=None, rout=None, validate=True, thickness=None,
                 young=None, gamma_out=None, rho_g=None, rin=None,
                 rout_m=None, gamma_in=None, r_in=None, r_out_m=None):
        object.__setattr__(self, "_si", None)
        si = dict(thickness=thickness, young=young, gamma_out=gamma_out,
                  rho_g=rho_g, rin=rin, rout_m=rout_m, gamma_in=gamma_in,
                  r_in=r_in, r_out_m=r_out_m)
        if any(v is not None for v in si.values()):
            dim = dict(bond=bond, bo=bo, eps=eps, sqrt_bo_eps=sqrt_bo_eps,
                       stretch=stretch, r_out=r_out, rout=rout)
            self._init_si(si, dim, tau, poisson, nu)
            return
        c = _default_c()
        both = [(bond, bo, "bond", "bo"), (poisson, nu, "poisson", "nu"),
                (r_out, rout, "r_out", "rout")]
        for a, b, na, nb in both:
            if a is not None and b is not None:
                raise TypeError("Params: give %s or %s, not both" % (na, nb))
        bo = bond if bond is not None else bo
        nu = poisson if poisson is not None else nu
        r_out = r_out if r_out is not None else rout
        given = dict(tau=tau, bo=bo, eps=eps, stretch=stretch, r_out=r_out,
                     nu=nu)
        if sqrt_bo_eps is not None:
            if eps is not None:
                raise TypeError("Params: give eps or sqrt_bo_eps, not both")
            b = c.bo if bo is None else float(bo)
            given["eps"] = float(sqrt_bo_eps) ** 2 / b if b != 0 else math.nan
        for k, v in given.items():
            if v is not None:
                setattr(c, k, float(v))
        object.__setattr__(self, "_c", c)
        if validate:
            _lib.wr_params_validate(ctypes.byref(c))

    def _init_si(self, si, dim, tau, poisson, nu):
        """Params from SI input (the keywords of the SI options)."""
        for k in _DIMENSIONLESS:
            if dim.get(k) is not None:
                raise TypeError(
                    "Params: %s is a dimensionless parameter; with SI input "
                    "(thickness, young, ...) give %s" % (
                        k, "the outer radius in metres as rout_m"
                        if k in ("r_out", "rout")
                        else "the SI quantities it follows from"))
        for alias, name in SI_ALIASES.items():
            if si[alias] is not None:
                if si[name] is not None:
                    raise TypeError("Params: give %s or %s, not both"
                                    % (name, alias))
                si[name] = si[alias]
        if poisson is not None and nu is not None:
            raise TypeError("Params: give poisson or nu, not both")
        missing = [k for k in ("thickness", "young", "gamma_out", "rho_g",
                               "rin") if si[k] is None]
        if missing:
            raise TypeError("Params: SI input needs %s as well"
                            % ", ".join(missing))
        if tau is not None and si["gamma_in"] is not None:
            raise TypeError("Params: give either tau or gamma_in, not both")
        if tau is None and si["gamma_in"] is None:
            raise TypeError("Params: SI input needs tau or gamma_in")
        nu = poisson if poisson is not None else nu
        d = Dimensional(si["thickness"], si["young"], si["gamma_out"],
                        si["rho_g"], si["rin"],
                        math.inf if si["rout_m"] is None else si["rout_m"],
                        0.3 if nu is None else nu, tau=tau,
                        gamma_in=si["gamma_in"], warn=False)
        c = d._convert()
        object.__setattr__(self, "_c", c)
        object.__setattr__(self, "_si", d)
        warn_all(d.warnings())

    @classmethod
    def default(cls):
        """wr_params_default()."""
        return cls()

    @classmethod
    def _from_c(cls, c, validate=True):
        return cls(**{k: getattr(c, k) for k in FIELDS}, validate=validate)

    @classmethod
    def from_dimensional(cls, **kw):
        """Params from SI input; keywords as :class:`Dimensional`."""
        return Dimensional(**kw).params()

    def __setattr__(self, name, value):
        raise AttributeError("Params is immutable; use replace(%s=...)" % name)

    tau = property(lambda s: s._c.tau, doc="gamma_in / gamma_out")
    bo = property(lambda s: s._c.bo, doc="K R_in^2 / gamma_in")
    eps = property(lambda s: s._c.eps, doc="B / (gamma_in R_in^2)")
    stretch = property(lambda s: s._c.stretch, doc="Y / gamma_in")
    r_out = property(lambda s: s._c.r_out, doc="R_out / R_in")
    nu = property(lambda s: s._c.nu, doc="Poisson ratio")
    bond = property(lambda s: s._c.bo, doc="K R_in^2 / gamma_in (= bo)")
    poisson = property(lambda s: s._c.nu, doc="Poisson ratio (= nu)")

    @property
    def sqrt_bo_eps(self):
        """sqrt(Bo eps) = sqrt(B K)/gamma_in (threshold is 2 + 4 of this)."""
        return math.sqrt(self.bo * self.eps)

    @property
    def bendability(self):
        """1 / eps."""
        return 1.0 / self.eps

    @property
    def dimensional(self):
        """The SI input (a Dimensional) these parameters were made from, or
        None."""
        return self._si

    @property
    def units(self):
        """The SI scales of the library units (Units: length R_in [m],
        tension gamma_in [N/m], energy gamma_in R_in^2 [J], ...) when made
        from SI input, else None."""
        return None if self._si is None else self._si.units()

    def si_input(self):
        """The SI keywords these parameters were made from (a dict for
        Params(**...)), or None."""
        d = self._si
        if d is None:
            return None
        out = dict(thickness=d.thickness, young=d.young, poisson=d.poisson,
                   gamma_out=d.gamma_out, rho_g=d.rho_g, rin=d.r_in)
        if not math.isinf(d.r_out):
            out["rout_m"] = d.r_out
        if d.tau > 0:
            out["tau"] = d.tau
        else:
            out["gamma_in"] = d.gamma_in
        return out

    def replace(self, **kw):
        """A copy with some fields changed (validated); keywords as for
        Params (bond or bo, poisson or nu, ...).  Parameters made from SI
        input change their SI values (tau, gamma_in, thickness, ...: Bo,
        eps, Y/gamma_in follow); the dimensionless fields cannot be
        replaced then."""
        if self._si is not None:
            d = self.si_input()
            kw = dict(kw)
            for alias, name in list(SI_ALIASES.items()) + [("nu", "poisson")]:
                if alias in kw:
                    kw[name] = kw.pop(alias)
            if "tau" in kw or "gamma_in" in kw:
                d.pop("tau", None)
                d.pop("gamma_in", None)
            d.update(kw)
            return Params(**d)
        d = self.as_dict()
        kw = _canonical(kw, "Params.replace")
        if "sqrt_bo_eps" in kw:
            d.pop("eps")
        d.update(kw)
        return Params(**d)

    def as_dict(self):
        return {k: getattr(self, k) for k in FIELDS}

    def warnings(self):
        """Plausibility warnings (wr_params_warnings): valid values far
        outside the paper's regimes, e.g. eps > 1e-2, Y/gamma_in < 10,
        lambda_bar > R_in; those of the SI input (wr_dimensional_warnings)
        when made from one; [] if none."""
        if self._si is not None:
            return self._si.warnings()
        return _lib.warning_list(_lib.wr_params_warnings, self._c)

    def validate(self):
        """Re-run wr_params_validate (raises on failure)."""
        _lib.wr_params_validate(ctypes.byref(self._c))

    @property
    def _ref(self):
        return ctypes.byref(self._c)

    def __repr__(self):
        if self._si is not None:
            return "Params(%s)" % ", ".join(
                "%s=%r" % kv for kv in self.si_input().items())
        return "Params(%s)" % ", ".join("%s=%r" % (k, getattr(self, k))
                                        for k in FIELDS)

    def __eq__(self, other):
        if not isinstance(other, Params):
            return NotImplemented
        return self.as_dict() == other.as_dict()

    def __hash__(self):
        return hash(tuple(getattr(self, k) for k in FIELDS))

    def __reduce__(self):
        if self._si is not None:
            return (_rebuild, (self.si_input(),))
        return (_rebuild, (self.as_dict(),))

    # Convenience access to the most used derived quantities, from the C
    # library directly (params is the bottom of the Python modules: scales
    # and tft build on it, it imports neither).
    def _scalar(self, fn):
        v = ctypes.c_double()
        fn(self._ref, ctypes.byref(v))
        return v.value

    @property
    def extent(self):
        """TFT extent L of the wrinkled zone (wr_tft_extent); ValueError if
        there is none (tft.extent)."""
        return self._scalar(_lib.wr_tft_extent)

    @property
    def lambda_bar(self):
        """Favoured wavelength 2 pi (B/K)^(1/4) (wr_lambda_bar)."""
        return self._scalar(_lib.wr_lambda_bar)

    @property
    def tau_threshold(self):
        """tau_w = 2 + 4 sqrt(Bo eps) (wr_tft_threshold)."""
        return self._scalar(_lib.wr_tft_threshold)


def _rebuild(d):
    return Params(**d)


Units = namedtuple("Units", "length tension energy bending stretching")
Units.__doc__ = """SI scales of the library units (wr_units):
length = R_in [m], tension = gamma_in [N/m], energy = gamma_in R_in^2 [J], bending = B [J],
stretching = Y [N/m]."""


class Dimensional:
    """Dimensional (SI) description of an experiment (wr_dimensional).

    thickness [m], young [Pa], gamma_out [N/m], rho_g [N/m^3] (rho g: water
    9.8e3, not its density 1000), r_in [m], r_out [m] (default inf),
    poisson (default 0.3), and exactly one of tau or gamma_in [N/m].
    With warn=True (the default) the plausibility warnings of a description
    that converts are issued through warnings.warn (PlausibilityWarning);
    warnings() returns them.  params() gives the dimensionless parameters
    (a Params that remembers this SI input: .units, .dimensional).
    """

    __slots__ = ("thickness", "young", "poisson", "gamma_out", "rho_g",
                 "r_in", "r_out", "tau", "gamma_in")

    def __init__(self, thickness, young, gamma_out, rho_g, r_in,
                 r_out=math.inf, poisson=0.3, tau=None, gamma_in=None,
                 warn=True):
        self.thickness = float(thickness)
        self.young = float(young)
        self.poisson = float(poisson)
        self.gamma_out = float(gamma_out)
        self.rho_g = float(rho_g)
        self.r_in = float(r_in)
        self.r_out = float(r_out)
        self.tau = 0.0 if tau is None else float(tau)
        self.gamma_in = 0.0 if gamma_in is None else float(gamma_in)
        if warn:
            try:
                msgs = self.warnings()
            except ValueError:
                msgs = []  # params() names what does not convert
            warn_all(msgs)

    def _c(self):
        return _lib.CDimensional(**{k: getattr(self, k)
                                    for k in self.__slots__})

    def _convert(self):
        out = _lib.CParams()
        _lib.wr_params_from_dimensional(ctypes.byref(self._c()),
                                        ctypes.byref(out))
        return out

    def params(self):
        """wr_params_from_dimensional, as a Params made from this SI input."""
        self._convert()  # raises with the library's message
        p = Params.__new__(Params)
        object.__setattr__(p, "_c", self._convert())
        object.__setattr__(p, "_si", Dimensional(
            *(getattr(self, k) for k in self.__slots__), warn=False))
        return p

    def warnings(self):
        """Plausibility warnings of the SI input and of the converted
        parameters (wr_dimensional_warnings): values off by the factors of
        a wrong unit (nm, mm, GPa, mN/m) are named; [] if none."""
        return _lib.warning_list(_lib.wr_dimensional_warnings, self._c())

    def units(self):
        """wr_units_from_dimensional."""
        out = _lib.CUnits()
        _lib.wr_units_from_dimensional(ctypes.byref(self._c()),
                                       ctypes.byref(out))
        return Units(out.length, out.tension, out.energy, out.bending,
                     out.stretching)

    def __repr__(self):
        return "Dimensional(%s)" % ", ".join(
            "%s=%r" % (k, getattr(self, k)) for k in self.__slots__)


def units_from_dimensional(**kw):
    """Units of a Dimensional description (keywords as Dimensional)."""
    return Dimensional(**kw).units()


def si_report(units, lengths=(), energies=()):
    """The SI values of `wrinkle`'s JSON "si" object: {key: x R_in} for
    (key, x) in lengths (units of R_in, NaN stays NaN) and {key: e gamma_in
    R_in^2} for (key, e) in energies; dicts of energies are scaled key by
    key.  units: a Units (Params.units)."""
    out = {}
    for k, x in lengths:
        out[k] = float(x) * units.length
    for k, e in energies:
        if isinstance(e, dict):
            out[k] = {a: float(b) * units.energy for a, b in e.items()}
        else:
            out[k] = float(e) * units.energy
    return out


def si_json(p, lengths=(), energies=()):
    """The whole "si" object of `wrinkle`'s JSON for Params p made from SI
    input (input, units, then si_report(lengths, energies)), or None."""
    d, u = p.dimensional, p.units
    if d is None:
        return None
    out = {"input": {"thickness": d.thickness, "young": d.young,
                     "poisson": d.poisson, "gamma_out": d.gamma_out,
                     "gamma_in": u.tension, "rho_g": d.rho_g,
                     "r_in": d.r_in, "r_out": d.r_out},
           "units": {"length": u.length, "tension": u.tension,
                     "energy": u.energy}}
    out.update(si_report(u, lengths, energies))
    return out


def as_params(p):
    """Accept a Params, a dict of fields, or None (defaults)."""
    if isinstance(p, Params):
        return p
    if p is None:
        return Params()
    if isinstance(p, dict):
        return Params(**_canonical(p))
    raise TypeError("expected wrinkle.Params, got %s" % type(p).__name__)
