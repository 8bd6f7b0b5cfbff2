"""wrinkle.analysis: the binding returns what the C tests pin (dislocation
field, paper example, classification) and agrees with `wrinkle analyze`."""
import numpy as np
import pytest

import wrinkle
from wrinkle import analysis as wa


def dislocation(nr=41, nt=512, m1=30, s=1, rd=1.512, thd=1.0):
    r = np.linspace(1, 2, nr)
    th = 2 * np.pi * np.arange(nt) / nt
    z = r[:, None] * np.exp(1j * th[None, :])
    z0 = rd * np.exp(1j * thd)
    f = np.tanh(abs(z - z0) / 0.05) * np.cos(m1 * th + s * np.angle(z - z0))
    return r, f


def test_paper_example():
    assert wa.fourier_ell_par_over_lambda(55, 92) == pytest.approx(147 / 74)
    with pytest.raises(wrinkle.WrinkleValueError):
        wa.fourier_ell_par_over_lambda(92, 55)


def test_dislocation():
    r, f = dislocation()
    with wa.Analysis(r, f.shape[1]) as a:
        wn = a.wrinkle_number(f)
        far = abs(r - 1.512) > 0.15
        want = np.where(r < 1.512, 30, 31)
        assert np.array_equal(wn.m_dom[far], want[far])
        d = a.defects(f)
        assert len(d) == 1 and d[0].sign == 1
        assert d[0].theta == pytest.approx(1.0, abs=0.04)
        s = a.summarize(f)
        assert s.pattern == "defect-free" and s.net_charge == 1
        psi, mu = a.demodulate(f)
        assert mu in (30, 31) and psi.shape == f.shape
    with wa.Analysis(r, f.shape[1], defect_rich_threshold=0.03) as a:
        assert a.summarize(f).pattern == "defect-rich"


def test_modulated():
    nt = 512
    th = 2 * np.pi * np.arange(nt) / nt
    f = np.tile(np.cos(60 * th) * np.cos(10 * th), (3, 1))
    with wa.Analysis([1, 1.1, 1.2], nt) as a:
        fp = a.fourier_peaks(f)
        assert np.all(fp.k1 == 50) and np.all(fp.k2 == 70)
        assert np.allclose(fp.ell_par_over_lambda, 3.0)
        ell, ns = a.ell_par(f)
        assert np.all(ns == 20) and np.allclose(ell, 3.0)


def test_errors():
    with pytest.raises(wrinkle.WrinkleValueError, match="strictly increasing"):
        wa.Analysis([1, 1], 64)
    with pytest.raises(TypeError):
        wa.Analysis([1, 2], 64, bogus=1)
    a = wa.Analysis([1, 2], 64)
    f = np.zeros((2, 64))
    f[1, 3] = np.nan
    with pytest.raises(wrinkle.WrinkleValueError, match=r"field\[1\]\[3\]"):
        a.wrinkle_number(f)
    with pytest.raises(ValueError):
        a.wrinkle_number(np.zeros((3, 64)))
    a.close()
    a.close()
    with pytest.raises(wrinkle.WrinkleFormatError, match="PPM"):
        wa.decode_pgm(b"P6\n1 1\n255\n\x00\x00\x00")


def test_image_round_trip(tmp_path):
    h, w = 200, 220
    y, x = np.mgrid[0:h, 0:w]
    th = np.arctan2(y - 100.0, x - 110.0)
    img = 0.3 + 0.2 * x / w + 0.3 * np.cos(24 * th)
    for ext in ("pgm", "png"):
        p = tmp_path / ("img." + ext)
        if ext == "pgm":
            wa.write_pgm(p, img, 65535)
        else:
            import matplotlib
            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
            plt.imsave(str(p), np.clip(img, 0, 1), cmap="gray", vmin=0, vmax=1)
        back = wa.read_image(p)
        assert back.shape == (h, w)
        bg = wa.subtract_background(back, 10.0)
        r = np.linspace(30, 90, 31)
        pol = wa.to_polar(bg, (110, 100), r, 512)
        with wa.Analysis(r, 512) as a:
            m = a.wrinkle_number(pol).m_acf
        assert np.all(abs(m - 24) <= 1)


def test_cli_agrees(tmp_path, cli):
    r, f = dislocation()
    np.save(tmp_path / "zeta.npy", f)
    np.save(tmp_path / "radii.npy", r)
    out = cli("analyze", tmp_path)
    with wa.Analysis(r, f.shape[1]) as a:
        m = a.wrinkle_number(f).m_acf
        d = a.defects(f)
    assert np.allclose([q[1] for q in out["m_of_r"]], m, rtol=1e-15)
    assert out["defects"] == len(d) == 1
    assert out["defect_positions"][0] == pytest.approx([d[0].r, d[0].theta, 1])
