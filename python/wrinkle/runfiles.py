"""The files of a relaxation's output directory that hold no fields, read
and written the way the command-line tool does (cli/cli_util.c,
cli/cmd_relax.c): sheet.json (the sheet's parameters, other keys such as
"si" kept as they are), run.json (the report `wrinkle relax --json` prints)
and energy.csv (the energy history).  The bottom of the run-directory
modules: Relaxer.save writes through it, wrinkle.rundir reads a whole run
with it (and re-exports its names).
"""
import json
import math
import os
from collections import namedtuple

import numpy as np

from .params import Params, as_params

# sheet.json's keys (cli_write_sheet_json) and the Params fields they hold.
SHEET_KEYS = (("tau", "tau"), ("Bo", "bo"), ("eps", "eps"),
              ("stretch", "stretch"), ("r_out", "r_out"), ("nu", "nu"))

# sheet.json's "si" object: the SI input of a sheet made from SI options
# (cli/si_options.c, Params.dimensional).
SI_KEYS = ("thickness", "young", "poisson", "gamma_out", "rho_g", "r_in",
           "r_out", "tau", "gamma_in")

Sheet = namedtuple("Sheet", "params extra")
Sheet.__doc__ = """sheet.json: params (Params) and extra (dict of the
other keys, in file order, e.g. an "si" object), kept for writing back."""

History = namedtuple("History", "step stretch bend substrate boundary total "
                     "force_inf dt")
History.__doc__ = """energy.csv as column arrays (the last row is the saved
state's step)."""

RunStatus = namedtuple("RunStatus", "known converged status stop steps "
                       "force_inf energy_change note")
RunStatus.__doc__ = """How the run ended, from run.json when it describes
the saved zeta (its zeta_max equals max |zeta| of zeta.npy): known (bool),
converged (True/False; None if not known), status ("converged",
"max_steps", "max_seconds", "interrupted"; None), stop, steps, force_inf,
energy_change (None where not known), note (why it is not known)."""


def _write_atomic(path, text):
    """text to path through a temporary file in its directory, synced and
    renamed (never a half-written file)."""
    tmp = "%s.tmp%d" % (path, os.getpid())
    try:
        with open(tmp, "w") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def _number(v):
    return "inf" if v == math.inf else float(v)


def write_sheet_json(directory, params, extra=None):
    """DIR/sheet.json as `wrinkle relax` writes it (the six keys first, in
    its order, so that `wrinkle analyze DIR` reads them; then, for params
    made from SI input, its "si" object, SI_KEYS), then the keys of extra
    (a dict, e.g. Sheet.extra of read_sheet_json) unchanged.  Returns the
    path."""
    p = as_params(params)
    d = {k: _number(getattr(p, f)) for k, f in SHEET_KEYS}
    dim = p.dimensional
    if dim is not None and "si" not in (extra or {}):
        d["si"] = {k: _number(getattr(dim, k)) for k in SI_KEYS}
    for k, v in (extra or {}).items():
        if k in d:
            raise ValueError("write_sheet_json: extra key %r is a sheet "
                             "parameter" % k)
        d[k] = v
    path = os.path.join(os.fspath(directory), "sheet.json")
    _write_atomic(path, json.dumps(d, allow_nan=False) + "\n")
    return path


def _read_object(directory, name, what):
    """(path, the JSON object of DIR/name), or (path, None) if there is no
    such file; ValueError naming it if it is not a JSON object."""
    path = os.path.join(os.fspath(directory), name)
    if not os.path.isfile(path):
        return path, None
    try:
        with open(path) as f:
            d = json.load(f)
    except ValueError as e:
        raise ValueError("%s: '%s' is not JSON (%s)" % (what, path, e)) \
            from None
    if not isinstance(d, dict):
        raise ValueError("%s: '%s' is not a JSON object" % (what, path))
    return path, d


def read_sheet_json(directory):
    """DIR/sheet.json as a Sheet (params, extra keys), or None if DIR has
    none.  ValueError naming the file and the key if it is malformed (a
    missing key, a value that is not a number or "inf", a sheet the
    library refuses)."""
    path, d = _read_object(directory, "sheet.json", "read_sheet_json")
    if d is None:
        return None
    kw = {}
    for k, f in SHEET_KEYS:
        v = d.get(k)
        if v == "inf":
            v = math.inf
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise ValueError("read_sheet_json: '%s' is malformed (no number "
                             "for %s)" % (path, k))
        kw[f] = float(v)
    try:
        p = Params(**kw)
    except ValueError as e:
        raise type(e)("read_sheet_json: '%s': %s" % (path, e)) from None
    keys = dict(SHEET_KEYS)
    return Sheet(p, {k: v for k, v in d.items() if k not in keys})


def read_run_json(directory):
    """DIR/run.json (the run's report) as a dict, or None if absent."""
    return _read_object(directory, "run.json", "read_run_json")[1]


def json_ready(v):
    """v with non-finite floats replaced by None (JSON null, as the CLI
    writes them), in nested dicts, lists and tuples."""
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: json_ready(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [json_ready(x) for x in v]
    return v


def write_run_json(directory, report):
    """DIR/run.json from a dict (non-finite numbers as null).  Returns the
    path."""
    path = os.path.join(os.fspath(directory), "run.json")
    _write_atomic(path, json.dumps(json_ready(report), allow_nan=False)
                  + "\n")
    return path


def read_history(directory):
    """DIR/energy.csv as a History, or None if absent."""
    path = os.path.join(os.fspath(directory), "energy.csv")
    if not os.path.isfile(path):
        return None
    with open(path) as f:
        head = f.readline().strip().split(",")
        if head != list(History._fields):
            raise ValueError("read_history: '%s' has the columns %s, not %s"
                             % (path, ",".join(head),
                                ",".join(History._fields)))
        try:
            rows = [[float(x) for x in line.split(",")] for line in f
                    if line.strip()]
        except ValueError as e:
            raise ValueError("read_history: '%s': %s" % (path, e)) from None
    a = np.array(rows, dtype=float).reshape(-1, len(History._fields))
    return History(*(a[:, k].copy() for k in range(a.shape[1])))
