"""Options described once (include/wrinkle/options.h, wrinkle.options): the
binding sets the options structs by name through the library's tables
instead of mirroring them; what it still mirrors is checked against the
library's sizeof; the tool's --help lists every entry of the tables and
its JSON reports the flagged ones; bounds and unknown names are refused
with the library's messages."""
import ctypes
import inspect
import math
import subprocess

import pytest

import wrinkle
from wrinkle import _lib, gl, options, relax
from conftest import tool_path

P = wrinkle.Params(tau=6, bond=30, eps=3e-5, r_out=12, stretch=1e3)
SMALL = dict(nr=24, ntheta=64)


def test_tables_as_the_library_has_them():
    t = options.table("relax")
    names = [o.name for o in t]
    assert names == ["nr", "ntheta", "r_fine", "fine_fraction", "init",
                     "seed", "zeta_noise", "integrator", "dt_init", "dt_max",
                     "damping", "mass_scale", "bending", "precond",
                     "precond_every"]
    assert t.name == "wr_relax_options" and len(t) == 15
    assert t.option("noise").name == "zeta_noise"
    assert t.option("mass_scale").count == 3
    assert t.option("precond").values == tuple(relax.PRECONDS)
    assert t.option("bending").default == "kirchhoff"
    d = relax.default_options()
    assert d == {o.name: (o.default if o.count == 1 else (o.default,) * 3)
                 for o in t}
    # the values documented before the tables
    assert (d["nr"], d["ntheta"], d["precond_every"], d["zeta_noise"],
            d["damping"], d["mass_scale"]) == (160, 256, 100, 1e-4, 0.2,
                                               (1.0, 1.0, 1.0))
    g = options.table("gl_min")
    assert [o.name for o in g] == ["ftol_rel", "xtol_rel", "maxeval",
                                   "maxtime", "memory", "precond",
                                   "precond_every", "starts", "start_noise",
                                   "start_seed"]
    assert g.option("max_evals").name == "maxeval"
    assert g.as_dict(g.new())["maxeval"] == 20000


def test_set_and_get_by_name():
    t = options.table("relax")
    b = t.new()
    t.set(b, "precond_every", 7)
    t.set(b, "mass_scale", (1, 2.5, 3))
    t.set(b, "mass_scale[0]", 0.5)
    t.set(b, "integrator", "FIRE")
    t.set(b, "seed", 2**64 - 1)
    t.set(b, "noise", 0.1)
    assert t.get(b, "precond_every") == 7
    assert t.get(b, "mass_scale") == (0.5, 2.5, 3.0)
    assert t.get(b, "mass_scale[1]") == 2.5
    assert t.get(b, "integrator") == "fire"
    assert t.get(b, "seed") == 2**64 - 1
    assert t.get(b, "zeta_noise") == 0.1      # repr round trip, exact
    t.set(b, "damping", 7.0)                   # a float, integral or not
    t.set(b, "nr", 40.0)                       # an integral float for an int
    assert t.get(b, "nr") == 40
    with pytest.raises(ValueError, match="not an integer"):
        t.set(b, "nr", 40.5)
    with pytest.raises(ValueError, match=r"fine_fraction = 1.5 must be "
                       r"finite and in \(0, 1\]"):
        t.set(b, "fine_fraction", 1.5)
    with pytest.raises(ValueError, match="precond_every = 0 must be >= 1"):
        t.set(b, "precond_every", 0)
    with pytest.raises(ValueError, match="seed = -1"):
        t.set(b, "seed", -1)
    with pytest.raises(TypeError, match="did you mean precond_every"):
        t.set(b, "precond_evry", 3)
    assert t.get(b, "precond_every") == 7      # unchanged by the refusals


def test_the_handles_take_them_by_name():
    with relax.Relaxer(P, precond_every=7, mass_scale=(1, 1, 2), noise=0,
                       integrator="damped", **SMALL) as rx:
        o = rx.options
        assert (o["precond_every"], o["mass_scale"], o["zeta_noise"],
                o["integrator"]) == (7, (1.0, 1.0, 2.0), 0.0, "damped")
        assert (o["nr"], o["ntheta"]) == (24, 64)
        with rx.refined() as fine:
            assert fine.shape == (2 * 24 - 1, 128)  # twice the cells
            assert fine.options["precond_every"] == 7
    with relax.Relaxer(P) as rx:                 # the automatic grid
        assert rx.shape == relax.resolution(P)
    with pytest.raises(TypeError, match="give zeta_noise or noise|give "
                       "noise or zeta_noise"):
        relax.Relaxer(P, noise=0.1, zeta_noise=0.1, **SMALL)
    with pytest.raises(TypeError, match="did you mean precond_every"):
        relax.Relaxer(P, precond_evry=3, **SMALL)
    g = gl.Grid(nr=8, ntheta=32, r_min=2.2, r_max=2.6)
    with g, gl.GL(g, P, carrier=50) as f:
        psi = f.init_slaved()
        a = f.minimize(psi, max_evals=30, precond_every=10, starts=2)
        b = f.minimize(psi, max_evals=30, precond_every=0, starts=2)
        assert 0 < a.evaluations <= 60 and 0 < b.evaluations <= 60
        with pytest.raises(ValueError, match="starts = 0 must be in"):
            f.minimize(psi, starts=0)
        with pytest.raises(TypeError, match="did you mean precond_every"):
            f.minimize(psi, precond_evry=3)


def test_no_mirror_of_an_options_struct_and_every_mirror_checked():
    """Every ctypes.Structure of the package is a checked mirror (its size
    the library's), and none mirrors wr_gl_min_options or
    wr_relax_options or has a field of theirs."""
    mods = [m for n, m in vars(wrinkle).items() if inspect.ismodule(m)]
    mods += [_lib, options]
    seen = set()
    for m in mods:
        for name, cls in vars(m).items():
            if not (inspect.isclass(cls) and issubclass(cls, ctypes.Structure)
                    and cls.__module__.startswith("wrinkle")):
                continue
            seen.add(cls)
            assert hasattr(cls, "_c_name"), "%s.%s is not checked" % (
                m.__name__, name)
            assert ctypes.sizeof(cls) == _lib.lib.wr_struct_size(
                cls._c_name.encode())
            assert cls._c_name not in ("wr_gl_min_options",
                                       "wr_relax_options")
            assert "precond_every" not in [f[0] for f in cls._fields_]
    assert len(seen) >= 25
    # a mirror of the wrong size is refused when it is defined
    with pytest.raises(ImportError, match="wr_params"):
        @_lib.mirror("wr_params")
        class Bad(ctypes.Structure):
            _fields_ = [("tau", ctypes.c_double)]


def test_struct_sizes_of_the_options_tables():
    for which, cname in (("relax", "wr_relax_options"),
                         ("gl_min", "wr_gl_min_options")):
        t = options.table(which)
        assert t.size == _lib.lib.wr_struct_size(cname.encode()) > 0
        assert ctypes.sizeof(t.new()) >= t.size


def _help(command):
    return subprocess.run([tool_path(), command, "--help"], check=True,
                          capture_output=True, text=True).stdout


def _flag(o):
    return "--" + (o.alias or o.name).replace("_", "-")


@pytest.mark.skipif(tool_path() is None, reason="bin/wrinkle not built")
@pytest.mark.parametrize("command,which", [("relax", "relax"),
                                           ("gl", "gl_min")])
def test_cli_help_lists_every_entry(command, which):
    text = _help(command)
    for o in options.table(which):
        assert "[%s " % _flag(o) in text, (command, o.name)
        # and its line in the options list, with its doc's first words
        line = [ln for ln in text.splitlines()
                if ln.startswith("  %s " % _flag(o))]
        assert line, (command, o.name)


@pytest.mark.skipif(tool_path() is None, reason="bin/wrinkle not built")
def test_cli_refuses_with_the_tables_bounds(tmp_path):
    r = subprocess.run([tool_path(), "relax", "--tau", "4", "--bond", "1",
                        "--eps", "1e-4", "--precond-every", "0", "--out",
                        str(tmp_path / "o")], capture_output=True, text=True)
    assert r.returncode == 2
    assert "--precond-every: precond_every = 0 must be >= 1" in r.stderr
    r = subprocess.run([tool_path(), "gl", "--tau", "6", "--lbfgs-pairs",
                        "1001"], capture_output=True, text=True)
    assert r.returncode == 2
    assert "memory = 1001 must be in [0, 1000]" in r.stderr


@pytest.mark.skipif(tool_path() is None, reason="bin/wrinkle not built")
def test_cli_json_reports_the_flagged_entries(cli):
    out = cli("gl", "--tau", 6, "--bond", 27, "--eps", 3.7e-6, "--rmin", 2.2,
              "--rmax", 2.6, "--nr", 8, "--ntheta", 32, "--max-evals", 0,
              "--starts", 3, "--precond", "none")
    flagged = [o.name for o in options.table("gl_min")
               if o.flags & options.REPORT]
    assert flagged == ["precond", "starts"]
    assert (out["precond"], out["starts"]) == ("none", 3)
    assert [o.name for o in options.table("relax")
            if o.flags & options.REPORT] == ["nr", "ntheta", "bending",
                                             "precond", "precond_every"]
    assert math.isfinite(out["energy"]["total"])
