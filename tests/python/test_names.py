"""One name table per enum (include/wrinkle/names.h, src/core/names.c): the
binding's keyword strings and the command-line tool's option values and
--help text are the library's tables, and no other source spells a copy of
a table."""
import ctypes
import re
import subprocess

import pytest

import wrinkle
from wrinkle import _lib, analysis, errors, gl, relax
from conftest import ROOT, tool_path


def c_names(enum):
    """Names read straight from wr_<enum>_name(0), (1), ... (ctypes)."""
    fn = getattr(_lib.lib, "wr_%s_name" % enum)
    out = []
    while True:
        s = fn(len(out))
        if s is None or (enum == "pattern_class" and s == b"unknown"):
            return out
        out.append(s.decode())


def test_every_enum_has_a_table_and_its_inverse():
    for enum in _lib.ENUMS:
        names = c_names(enum)
        assert names, enum
        assert list(_lib.NAMES[enum]) == names
        for k, n in enumerate(names):
            v = ctypes.c_int(-1)
            _lib.lib["wr_%s_from_name" % enum](n.upper().encode(),
                                               ctypes.byref(v))
            assert v.value == k
    with pytest.raises(errors.WrinkleError, match="not one of eq15, si, none"):
        _lib.lib.wr_gl_shear_from_name(b"eq16", ctypes.byref(ctypes.c_int()))


def test_binding_uses_the_library_tables():
    assert gl.SHEAR is _lib.NAMES["gl_shear"]
    assert list(gl.SHEAR) == ["eq15", "si", "none"]
    for attr, enum in (("UM_FORM", "gl_um_form"), ("MSQ", "gl_msq"),
                       ("HOOP", "gl_hoop"), ("HOOP_STRAIN", "gl_hoop_strain"),
                       ("BC", "gl_bc"), ("TERMS", "gl_term"),
                       ("UM_PREF", "gl_um_prefactor"),
                       ("PSI_PREF", "gl_psi_prefactor")):
        assert getattr(gl, attr) is _lib.NAMES[enum]
    assert relax.INTEGRATORS is _lib.NAMES["relax_integrator"]
    assert relax.INITS is _lib.NAMES["relax_init"]
    assert relax.PRECONDS is _lib.NAMES["relax_precond"]
    assert list(relax.STOPS.values()) == c_names("relax_stop")
    assert analysis.PATTERN_CLASSES is _lib.NAMES["pattern_class"]
    assert [errors.STATUS_NAMES[k] for k in range(13)] == c_names("status")
    with pytest.raises(ValueError, match="eq15, si, none"):
        _lib.enum_value("gl_shear", "eq16", "shear")


HELP_OPTIONS = {
    "gl": {"--hoop": "gl_hoop", "--hoop-strain": "gl_hoop_strain",
           "--um": "gl_um_form", "--msq": "gl_msq", "--shear": "gl_shear",
           "--bc": "gl_bc", "--um-pref": "gl_um_prefactor",
           "--psi-pref": "gl_psi_prefactor"},
    "relax": {"--integrator": "relax_integrator", "--init": "relax_init",
              "--precond": "relax_precond"},
    "render": {"--light": "light"},
}


@pytest.mark.skipif(tool_path() is None, reason="bin/wrinkle not built")
@pytest.mark.parametrize("command", sorted(HELP_OPTIONS))
def test_cli_help_lists_the_library_names(command):
    text = subprocess.run([tool_path(), command, "--help"], check=True,
                          capture_output=True, text=True).stdout
    for opt, enum in HELP_OPTIONS[command].items():
        m = re.search(r"\[%s ([\w|-]+)\]" % re.escape(opt), text)
        assert m, "%s --help lacks %s" % (command, opt)
        assert m.group(1).split("|") == c_names(enum), opt
        # and the tool accepts exactly these names (a bad one is refused
        # with the list)
    r = subprocess.run([tool_path(), command, list(HELP_OPTIONS[command])[0],
                        "no-such-name"], capture_output=True, text=True)
    assert r.returncode == 2
    assert ", ".join(c_names(list(HELP_OPTIONS[command].values())[0])) \
        in r.stderr


@pytest.mark.skipif(tool_path() is None, reason="bin/wrinkle not built")
def test_cli_json_uses_the_zone_names(cli):
    out = cli("tft", "--tau", 4, "--bond", 10, "--eps", 1e-5, "--rout", 10)
    zones = {p["zone"] for p in out["points"]}
    assert zones == set(c_names("zone"))


def test_no_source_copies_a_table():
    """A file that spells every name of an option table as string literals
    holds a copy of it (only src/core/names.c may)."""
    files = [p for pat in ("cli/*.c", "src/*/*.c", "mpi/*.c")
             for p in ROOT.glob(pat) if p.name != "names.c"]
    assert len(files) > 60, "the sources were not found"
    files += list((ROOT / "python" / "wrinkle").glob("*.py"))
    copies = []
    for enum in ("gl_um_form", "gl_msq", "gl_hoop", "gl_hoop_strain",
                 "gl_shear", "gl_bc", "gl_um_prefactor", "gl_psi_prefactor",
                 "relax_integrator", "relax_precond", "relax_init",
                 "relax_stop", "zone", "status", "dtype", "light"):
        names = c_names(enum)
        for f in files:
            text = f.read_text()
            if all('"%s"' % n in text for n in names):
                copies.append("%s: %s" % (f.relative_to(ROOT), enum))
    assert not copies, copies
