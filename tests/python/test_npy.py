"""wrinkle.npy against numpy.save / numpy.load, and its rejections."""
import numpy as np
import pytest

import wrinkle
from wrinkle import npy


def test_round_trip_both_ways(tmp_path):
    rng = np.random.default_rng(1)
    a = rng.standard_normal((7, 16))
    z = a + 1j * rng.standard_normal((7, 16))
    v = rng.standard_normal(5)
    for x in (a, z, v):
        p = tmp_path / "x.npy"
        npy.save(p, x)
        assert np.array_equal(np.load(p), x)       # C writes, numpy reads
        np.save(tmp_path / "y.npy", x)
        y = npy.load(tmp_path / "y.npy")            # numpy writes, C reads
        assert y.dtype == x.dtype and np.array_equal(y, x)
        assert npy.info(p) == (x.dtype, x.shape)
    # ints are stored as float64; a non-contiguous view is copied first
    npy.save(tmp_path / "i.npy", np.arange(6).reshape(2, 3))
    assert np.load(tmp_path / "i.npy").dtype == np.float64
    npy.save(tmp_path / "s.npy", a[:, ::2])
    assert np.array_equal(np.load(tmp_path / "s.npy"), a[:, ::2])
    out = np.empty((7, 16), dtype=complex)
    assert npy.load(_w(tmp_path, z),
                    out=out) is out
    assert np.array_equal(out, z)


def _w(d, x):
    p = d / "w.npy"
    np.save(p, x)
    return p


def test_rejections(tmp_path):
    with pytest.raises(wrinkle.WrinkleIOError) as ei:
        npy.load(tmp_path / "missing.npy")
    assert isinstance(ei.value, OSError)
    assert "missing.npy" in str(ei.value)
    with pytest.raises(OSError):
        npy.save(tmp_path / "no" / "dir" / "x.npy", np.ones(3))
    bad = tmp_path / "bad.npy"
    bad.write_bytes(b"not a numpy file at all")
    with pytest.raises(wrinkle.WrinkleFormatError):
        npy.info(bad)
    np.save(tmp_path / "f.npy", np.asfortranarray(np.ones((3, 4))))
    with pytest.raises(wrinkle.WrinkleFormatError, match="Fortran"):
        npy.load(tmp_path / "f.npy")
    np.save(tmp_path / "i8.npy", np.arange(4))
    with pytest.raises(wrinkle.WrinkleFormatError, match="dtype"):
        npy.load(tmp_path / "i8.npy")
    with pytest.raises(ValueError):
        npy.save(tmp_path / "3d.npy", np.ones((2, 2, 2)))
    np.save(tmp_path / "ok.npy", np.ones(4))
    with pytest.raises(ValueError, match="out must be"):
        npy.load(tmp_path / "ok.npy", out=np.empty(3))
