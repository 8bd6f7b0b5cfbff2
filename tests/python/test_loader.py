"""Loading the library, version agreement, and the import command of the
issue's "done when" list."""
import os
import re
import subprocess
import sys

import numpy as np
import pytest

import wrinkle
from wrinkle import _lib
from conftest import ROOT

PY = sys.executable


def _header_version():
    text = (ROOT / "include" / "wrinkle" / "version.h").read_text()
    parts = [re.search(r"#define WR_VERSION_%s (\d+)" % k, text).group(1)
             for k in ("MAJOR", "MINOR", "PATCH")]
    return ".".join(parts)


def test_versions_agree():
    assert wrinkle.__version__ == _header_version()
    assert wrinkle.library_version() == wrinkle.__version__
    major, minor, patch = map(int, wrinkle.__version__.split("."))
    assert _lib.lib.wr_version_number() == major * 10000 + minor * 100 + patch


def _run(code, env_extra, drop=("WRINKLE_LIBRARY",)):
    env = {k: v for k, v in os.environ.items() if k not in drop}
    env.update(env_extra)
    return subprocess.run([PY, "-c", code], env=env, capture_output=True,
                          text=True, cwd=str(ROOT))


REPO_LIB = ROOT / "lib" / "libwrinkle.so.0"


@pytest.mark.skipif(not REPO_LIB.exists(),
                    reason="lib/ not built (a SANITIZE=1 build lives in "
                           "build/sanitize/lib)")
def test_import_from_repository_after_make():
    r = _run("import wrinkle; print(wrinkle.__version__)",
             {"PYTHONPATH": "python"})
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == _header_version()
    r = _run("import wrinkle; print(wrinkle.library_path)",
             {"PYTHONPATH": "python"})
    assert r.stdout.strip() == str(REPO_LIB)


def test_wrinkle_library_variable_is_honoured(tmp_path):
    r = _run("import wrinkle", {"PYTHONPATH": "python",
                                "WRINKLE_LIBRARY": str(tmp_path / "no.so")})
    assert r.returncode != 0
    assert "WRINKLE_LIBRARY" in r.stderr
    so = os.environ.get("WRINKLE_LIBRARY") or str(ROOT / "lib" / "libwrinkle.so")
    r = _run("import wrinkle; print(wrinkle.library_path)",
             {"PYTHONPATH": "python", "WRINKLE_LIBRARY": so})
    assert r.returncode == 0 and r.stdout.strip() == so


def test_every_exported_function_is_declared():
    # every wr_* symbol exported by the library has argtypes and restype set
    out = subprocess.run(["nm", "-D", "--defined-only", _lib.path],
                         capture_output=True, text=True)
    if out.returncode != 0:
        pytest.skip("nm not available")
    names = sorted({l.split()[-1] for l in out.stdout.splitlines()
                    if l.split() and l.split()[-1].startswith("wr_")})
    missing = [n for n in names if getattr(_lib.lib, n).argtypes is None]
    assert not missing, "C functions without a binding: %s" % missing


def test_arrays_are_not_copied_when_layout_fits():
    a = np.linspace(1, 2, 5)
    assert _lib.as_array(a) is a
    assert _lib.as_array(a[::2]) is not a[::2]
    assert _lib.as_array(a[::2]).flags.c_contiguous
    z = np.zeros((2, 3), complex)
    assert _lib.as_array(z, np.complex128) is z
