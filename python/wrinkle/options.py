"""Options by name through the library's tables (include/wrinkle/options.h):
each options struct of libwrinkle (wr_gl_min_options, wr_relax_options) has
a table of its fields -- name, alias, type, default, bounds, one-line doc --
and the binding keeps the struct as an opaque buffer that it fills with
wr_option_set, as zstd's ZSTD_CCtx_setParameter does, instead of mirroring
the struct field by field.  Defaults, bounds, messages and the names
(field names, or the command line's spelling as alias) are the library's.

    >>> from wrinkle import options
    >>> t = options.table("relax")
    >>> [o.name for o in t][:3]
    ['nr', 'ntheta', 'r_fine']
    >>> buf = t.new(); t.set(buf, "damping", 0.5); t.get(buf, "damping")
    0.5
"""
import ctypes
import operator
import textwrap
from collections import namedtuple

from . import _lib

_P = ctypes.POINTER
_V = ctypes.c_void_p
_sz = ctypes.c_size_t
_c = ctypes.c_char_p

# wr_option_type
DOUBLE, INT, LONG, ULONG, SIZE, UINT64, ENUM = range(7)
# wr_option_info.flags
MIN_OPEN, MAX_OPEN, ZERO, REPORT = 1, 2, 4, 8

VALUE_NAME = ctypes.CFUNCTYPE(_c, ctypes.c_int)


@_lib.mirror("wr_option_info")
class CInfo(ctypes.Structure):
    _fields_ = [("name", _c), ("alias", _c), ("symbol", _c), ("doc", _c),
                ("type", ctypes.c_int), ("offset", _sz), ("count", _sz),
                ("default", ctypes.c_double), ("min", ctypes.c_double),
                ("max", ctypes.c_double), ("flags", ctypes.c_uint),
                ("value_name", VALUE_NAME)]


D = _lib.declare
_count = D("wr_option_count", [_V], _sz, status=False)
_at = D("wr_option_at", [_V, _sz], _P(CInfo), status=False)
_size = D("wr_option_table_size", [_V], _sz, status=False)
_tname = D("wr_option_table_name", [_V], _c, status=False)
_find = D("wr_option_find", [_V, _c, _P(_P(CInfo))], status=False)
_defaults = D("wr_option_defaults", [_V, _V])
_check = D("wr_option_check", [_V, _V])
_set = D("wr_option_set", [_V, _V, _c, _c])
_get = D("wr_option_get", [_V, _V, _c, _c, _sz])
D("wr_option_set_number", [_V, _V, _c, ctypes.c_double])
D("wr_option_get_number", [_V, _V, _c, _P(ctypes.c_double)])
_distance = D("wr_name_distance", [_c, _c], _sz, status=False)
# each struct's own _default and _set (the binding goes through the table
# functions above; these are the same for C callers)
for _s in ("gl_min_options", "relax_options"):
    D("wr_%s_default" % _s, [_V])
    D("wr_%s_set" % _s, [_V, _c, _c])


def distance(a, b):
    """wr_name_distance: the edit distance of the "did you mean"
    suggestions (insertions, deletions, substitutions, swaps)."""
    return _distance(a.encode(), b.encode())

Option = namedtuple("Option", "name alias symbol doc type count default min "
                    "max flags values")
Option.__doc__ = """One field of an options table: its name and alias (the
command line's spelling, or None), the value's symbol and a one-line doc,
its type (DOUBLE, INT, ...; ENUM: values is the tuple of its names), count
(elements of an array field), default, bounds min and max (+-inf: none;
flags MIN_OPEN, MAX_OPEN strict, ZERO: 0 accepted too, REPORT: a key of the
tool's JSON)."""


def _text(b):
    return b.decode() if b else None


def _option(c):
    values = ()
    if c.type == ENUM:
        names = []
        while c.value_name(len(names)) is not None:
            names.append(c.value_name(len(names)).decode())
        values = tuple(names)
        default = values[int(c.default)]
    elif c.type == DOUBLE:
        default = c.default
    else:
        default = int(c.default)
    return Option(_text(c.name), _text(c.alias), _text(c.symbol),
                  _text(c.doc), c.type, c.count, default, c.min, c.max,
                  c.flags, values)


class Table:
    """The options table of one struct: iterate for its Options; new() is
    a buffer at the defaults, set/get/update/as_dict read and write it by
    name (the field's or its alias)."""

    def __init__(self, function):
        self._t = D(function, [], _V, status=False)()
        self.name = _tname(self._t).decode()
        self.size = _size(self._t)
        # the struct as an opaque blob of its size and alignment (8: its
        # doubles and 64-bit integers), also as a field of a mirrored struct
        self.blob = ctypes.c_uint64 * ((self.size + 7) // 8)
        self.options = tuple(_option(_at(self._t, k).contents)
                             for k in range(_count(self._t)))
        self._by_name = {}
        for o in self.options:
            self._by_name[o.name] = o
            if o.alias:
                self._by_name[o.alias] = o

    def __iter__(self):
        return iter(self.options)

    def __len__(self):
        return len(self.options)

    def __contains__(self, name):
        return name in self._by_name

    def option(self, name, who=None):
        """The Option of a name or alias; TypeError (the library's
        message, with the nearest names) for another name."""
        if name in self._by_name:
            return self._by_name[name]
        p = _P(CInfo)()
        _find(self._t, str(name).encode(), ctypes.byref(p))
        raise TypeError("%s%s" % ("%s: " % who if who else "",
                                  _lib.last_error()))

    def new(self):
        """A buffer holding the struct at its defaults (wr_option_defaults),
        to pass where the C functions take the struct."""
        buf = self.blob()
        _defaults(self._t, buf)
        return buf

    def set(self, buf, name, value):
        """Set one option (a name, alias or "name[i]") from a Python value:
        numbers, a name of an enum, a sequence for an array field; refused
        values raise the library's ValueError (naming the option and its
        bounds)."""
        o = self.option(name.split("[")[0])
        _set(self._t, buf, name.encode(), _as_text(o, value).encode())

    def get(self, buf, name):
        """One option as a Python value: float, int, an enum's name, or a
        tuple for an array field."""
        o = self.option(name.split("[")[0])
        out = ctypes.create_string_buffer(64 * max(o.count, 1) + 64)
        _get(self._t, buf, name.encode(), out, len(out))
        parts = out.value.decode().split(",")
        conv = {DOUBLE: float, ENUM: str}.get(o.type, int)
        vals = tuple(conv(p) for p in parts)
        return vals if len(vals) > 1 or "[" not in name and o.count > 1 \
            else vals[0]

    def update(self, buf, options, who=None):
        """Set every (name, value) of the dict options; TypeError for an
        unknown name or for two names of one option (a field and its
        alias)."""
        seen = {}
        for name, value in options.items():
            o = self.option(name.split("[")[0], who)
            if o.name in seen and "[" not in name:
                raise TypeError("%s: give %s or %s, not both"
                                % (who or self.name, seen[o.name], name))
            seen[o.name] = name
            self.set(buf, name, value)
        return buf

    def check(self, buf):
        """wr_option_check: every field within its bounds."""
        _check(self._t, buf)

    def as_dict(self, buf):
        """{name: value} of every option of buf."""
        return {o.name: self.get(buf, o.name) for o in self.options}

    def doc(self, indent="    "):
        """One paragraph per option, "name=SYM (alias): doc (default)",
        for docstrings."""
        lines = []
        for o in self.options:
            sym = "|".join(o.values) if o.values else ",".join(
                [o.symbol or "X"] * o.count)
            head = "%s=%s%s" % (o.name, sym,
                                " (%s)" % o.alias if o.alias else "")
            lines.append(textwrap.fill(
                "%s: %s (default %r)" % (head, o.doc, o.default), 76,
                initial_indent=indent, subsequent_indent=indent + "    "))
        return "\n".join(lines)


def _as_text(o, value):
    """A Python value as the text wr_option_set takes for option o."""
    if isinstance(value, (bytes, str)):
        return value.decode() if isinstance(value, bytes) else value
    if o.count > 1 and hasattr(value, "__len__"):
        return ",".join(_as_text(o._replace(count=1), v) for v in value)
    if o.type == DOUBLE:
        return repr(float(value))
    if isinstance(value, float) and value.is_integer():
        return str(int(value))
    try:
        return str(operator.index(value))
    except TypeError:
        return repr(value)  # refused by the library ("not an integer")


_TABLES = {}
_FUNCTIONS = {"gl_min": "wr_gl_min_options_table",
              "relax": "wr_relax_options_table"}


def table(which):
    """The Table of "gl_min" (wr_gl_min_options) or "relax"
    (wr_relax_options)."""
    if which not in _TABLES:
        _TABLES[which] = Table(_FUNCTIONS[which])
    return _TABLES[which]
