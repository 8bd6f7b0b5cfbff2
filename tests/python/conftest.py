"""Shared fixtures of the Python binding's tests: the repository root, the
command-line tool (its JSON is the reference the binding must equal), and
a PNG size reader."""
import json
import math
import os
import struct
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def tool_path():
    t = os.environ.get("WRINKLE_TOOL") or str(ROOT / "bin" / "wrinkle")
    return t if os.path.exists(t) else None


@pytest.fixture(scope="session")
def cli():
    """Run `bin/wrinkle ARGS --json` and return the parsed object."""
    t = tool_path()
    if t is None:
        pytest.skip("bin/wrinkle not built")

    def run(*args, ok=(0, 1)):
        """Exit status 1 with a JSON report is a run that did not converge
        (e.g. `wrinkle relax` at --max-steps): still a valid reference."""
        p = subprocess.run([t, *map(str, args), "--json"],
                           capture_output=True, text=True)
        if p.returncode not in ok or not p.stdout.strip():
            raise RuntimeError("%s failed (%d): %s"
                               % (" ".join(map(str, args[:1])), p.returncode,
                                  p.stderr.strip()))
        return json.loads(p.stdout)
    return run


def same(a, b, rtol=0.0):
    """Binding value a equals CLI JSON value b (null = non-finite); the
    CLI prints %.17g, which round-trips doubles exactly, so rtol = 0."""
    if b is None:
        return not math.isfinite(a)
    if rtol == 0.0:
        return a == b
    return math.isclose(a, b, rel_tol=rtol, abs_tol=0.0)


def png_size(path):
    """(width, height) from a PNG's IHDR chunk."""
    with open(path, "rb") as f:
        head = f.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    return struct.unpack(">II", head[16:24])
