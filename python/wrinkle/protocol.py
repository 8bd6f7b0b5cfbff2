"""Relaxation protocols (include/wrinkle/protocol.h; docs/relax.md
"Protocols"): paths through the FvK relaxer that look for low-lying
metastable states.  A protocol is a spec "NAME[:PARAMS]" (PROTOCOLS:
seed, ramp, anneal, multistart, lowest); every stage is relaxed to the
stopping rule and the lowest converged state at the target is kept.

    >>> p = wrinkle.Params(tau=6, bo=30, eps=3e-5, r_out=12, stretch=1e3)
    >>> rx, res = wrinkle.protocol.run_protocol(p, "lowest", nr=24, ntheta=64)
    >>> res.energy.total, [s.name for s in res.stages]

or, to checkpoint and resume mid-way, the handle:

    >>> with wrinkle.Protocol(p, "ramp:steps=3", nr=24, ntheta=64) as pr:
    ...     res = pr.run(max_seconds=10)
    ...     pr.checkpoint("ck.wrc")      # ck.wrc, ck.wrc.protocol, .best
    >>> pr = wrinkle.Protocol.from_checkpoint("ck.wrc"); pr.run()
"""
import ctypes
from collections import namedtuple

from . import _lib, errors
from ._handle import Handle
from .params import as_params
from . import relax as _relax

_AVAILABLE = _lib.has("wr_protocol_create")

Stage = namedtuple("Stage", "name tau energy steps seconds status stop "
                   "converged")

_d, _u, _i, _sz, _u64 = (ctypes.c_double, ctypes.c_uint, ctypes.c_int,
                         ctypes.c_size_t, ctypes.c_uint64)
_V, _P = ctypes.c_void_p, ctypes.POINTER

if _AVAILABLE:
    @_lib.mirror("wr_protocol_options")
    class COptions(ctypes.Structure):
        _fields_ = [("kind", _i), ("steps", _u), ("start", _d),
                    ("starts", _u), ("kicks", _u), ("amp", _d),
                    ("decay", _d), ("seeded", _u)]

    @_lib.mirror("wr_protocol_stage")
    class CStage(ctypes.Structure):
        _fields_ = [("name", ctypes.c_char * 48), ("tau", _d),
                    ("energy", _d), ("steps", _u64), ("seconds", _d),
                    ("status", _i), ("stop", _i), ("converged", _i)]

    D = _lib.declare
    _name = D("wr_protocol_name", [_i], ctypes.c_char_p, status=False)
    _doc = D("wr_protocol_doc", [_i], ctypes.c_char_p, status=False)
    _parse = D("wr_protocol_parse", [ctypes.c_char_p, _P(COptions)])
    _format = D("wr_protocol_format",
                [_P(COptions), ctypes.c_char_p, _sz])
    _create = D("wr_protocol_create", [_lib.PP, _V, _P(COptions), _P(_V)])
    _destroy = D("wr_protocol_destroy", [_V], None, status=False)
    _run = D("wr_protocol_run", [_V, _P(_relax.CRunOptions),
                                 _P(_relax.CResult)], status=False)
    _progress = D("wr_protocol_progress", [_V, _P(_sz), _P(_sz)])
    _stage = D("wr_protocol_stage_info", [_V, _sz, _P(CStage)])
    _get_options = D("wr_protocol_get_options", [_V, _P(COptions)])
    _take = D("wr_protocol_take_relaxer", [_V, _P(_V)])
    # borrowed; the binding hands out only owned handles (relaxer())
    _borrow = D("wr_protocol_relaxer", [_V], _V, status=False)
    _ck_write = D("wr_protocol_checkpoint_write", [_V, ctypes.c_char_p])
    _ck_read = D("wr_protocol_checkpoint_read", [ctypes.c_char_p, _P(_V)])
    _ck_exists = D("wr_protocol_checkpoint_exists", [ctypes.c_char_p], _i,
                   status=False)

    PROTOCOLS = {}
    while _name(len(PROTOCOLS)) is not None:
        k = len(PROTOCOLS)
        PROTOCOLS[_name(k).decode()] = _doc(k).decode()
else:
    PROTOCOLS = {}


def parse(spec):
    """The canonical form of a spec ("ramp:3" -> "ramp:steps=3,start=0.25");
    ValueError (WrinkleValueError) with the library's message if bad."""
    if not isinstance(spec, str):
        raise ValueError("protocol spec must be a str, not %r" % (spec,))
    o = COptions()
    _parse(spec.encode(), ctypes.byref(o))
    return _canonical(o)


def _canonical(o):
    buf = ctypes.create_string_buffer(160)
    _format(ctypes.byref(o), buf, len(buf))
    return buf.value.decode()


class ProtocolResult(_relax.RelaxResult):
    """A RelaxResult of the kept state (steps and seconds summed over the
    stages) with protocol (the canonical spec) and stages (Stage tuples:
    name, tau, energy, steps, seconds, status, stop, converged)."""

    def __init__(self, status, c, detail, protocol, stages):
        super().__init__(status, c, None, detail)
        self.protocol = protocol
        self.stages = stages

    def __repr__(self):
        return ("ProtocolResult(%s, status=%s, energy=%.12g, %d stages, "
                "steps=%d)" % (self.protocol, self.run_status,
                               self.energy.total, len(self.stages),
                               self.steps))


class Protocol(Handle):
    """A wr_protocol handle: params (finite r_out), spec "NAME[:PARAMS]",
    keyword options of Relaxer (nr, ntheta, seed, zeta_noise, ...; the
    automatic grid if nr/ntheta are not given)."""

    _destroy_fn = staticmethod(lambda h: _destroy(h))

    def __init__(self, params, spec="seed", **options):
        super().__init__()
        p = as_params(params)
        po = COptions()
        if not isinstance(spec, str):
            raise ValueError("Protocol: spec must be a str, not %r" % (spec,))
        _parse(spec.encode(), ctypes.byref(po))
        c = _relax.options_buffer(p, options, "Protocol")
        h = ctypes.c_void_p()
        _create(p._ref, c, ctypes.byref(po), ctypes.byref(h))
        self._set_handle(h)

    @classmethod
    def from_checkpoint(cls, path):
        """Resume a protocol checkpoint (path with path.protocol beside)."""
        self = cls.__new__(cls)
        Handle.__init__(self)
        h = ctypes.c_void_p()
        _ck_read(_lib.fspath(path), ctypes.byref(h))
        self._set_handle(h)
        return self

    @staticmethod
    def checkpoint_exists(path):
        return bool(_ck_exists(_lib.fspath(path)))

    @property
    def spec(self):
        o = COptions()
        _get_options(self._ptr(), ctypes.byref(o))
        return _canonical(o)

    def progress(self):
        """(stages planned, stages done)."""
        a, b = _sz(), _sz()
        _progress(self._ptr(), ctypes.byref(a), ctypes.byref(b))
        return a.value, b.value

    @property
    def stages(self):
        out = []
        for k in range(self.progress()[1]):
            s = CStage()
            _stage(self._ptr(), k, ctypes.byref(s))
            out.append(Stage(s.name.decode(), s.tau, s.energy, s.steps,
                             s.seconds, errors.STATUS_NAMES.get(s.status,
                                                                s.status),
                             _relax.STOPS.get(s.stop, s.stop),
                             bool(s.converged)))
        return out

    def run(self, max_steps=None, max_seconds=None, ftol=None, etol=None,
            checkpoint_every=0, checkpoint_path=None, require_both=True):
        """Run the remaining stages with the relaxer's run options
        (max_steps per stage, max_seconds for the call); returns a
        ProtocolResult (converged iff the kept state converged)."""
        o = _relax.run_options_struct(max_steps, max_seconds, ftol, etol,
                                      checkpoint_every, checkpoint_path,
                                      require_both)
        res = _relax.CResult()
        status = _run(self._ptr(), ctypes.byref(o), ctypes.byref(res))
        detail = _lib.last_error() if status else ""
        if status in (errors.EINVAL, errors.EDOMAIN, errors.ENOMEM,
                      errors.EIO):
            _lib.raise_status(status, "wr_protocol_run", detail)
        return ProtocolResult(status, res, detail, self.spec, self.stages)

    def checkpoint(self, path):
        """Write path (the current or kept relaxer), path.protocol and, if
        needed, path.best."""
        _ck_write(self._ptr(), _lib.fspath(path))

    def relaxer(self):
        """The Relaxer holding the result (the kept state once done); the
        protocol can only be closed afterwards."""
        h = ctypes.c_void_p()
        _take(self._ptr(), ctypes.byref(h))
        return _relax.Relaxer._from_handle(h)


def run_protocol(params, protocol="seed", max_steps=None, max_seconds=None,
                 ftol=None, etol=None, require_both=True, **options):
    """Relax params by protocol (a spec "NAME[:PARAMS]", see PROTOCOLS);
    options as for Relaxer.  Returns (Relaxer, ProtocolResult)."""
    with Protocol(params, protocol, **options) as pr:
        res = pr.run(max_steps=max_steps, max_seconds=max_seconds,
                     ftol=ftol, etol=etol, require_both=require_both)
        return pr.relaxer(), res
