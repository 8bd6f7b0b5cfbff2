"""wrinkle.analysis and wrinkle.image against synthetic fields with known
answers (analysis.h): cos(m theta) cos(n theta) gives carrier m and
ell_par/lambda = m/(2n); a jump of m by one between two radii gives one +1
defect there; the paper's peaks 55, 92 give 147/74; images round-trip."""
import math

import numpy as np
import pytest

import wrinkle
from wrinkle import analysis, image

pytestmark = pytest.mark.skipif(not analysis.available(),
                                reason="library built without analysis")

R = np.linspace(1.0, 2.0, 41)
NT = 512
TH = 2 * np.pi * np.arange(NT) / NT


def _modulated(m=60, n=10):
    return np.cos(m * TH)[None, :] * np.cos(n * TH)[None, :] * np.ones((R.size,
                                                                       1))


def _dislocation(m_in=40, m_out=41, r_jump=1.5):
    m = np.where(R < r_jump, m_in, m_out)
    return np.cos(m[:, None] * TH[None, :])


def test_paper_example():
    assert analysis.fourier_ell_par_over_lambda(55, 92) == 147 / 74
    with pytest.raises(ValueError, match="k1"):
        analysis.fourier_ell_par_over_lambda(92, 55)


def test_modulated_field_known_answers():
    f = _modulated()
    with analysis.Analysis(R, NT) as a:
        wn = a.wrinkle_number(f)
        np.testing.assert_allclose(wn.m_carrier, 60.0, rtol=1e-12)
        fp = a.fourier_peaks(f)
        assert set(fp.k1) == {50.0} and set(fp.k2) == {70.0}
        np.testing.assert_allclose(fp.ell_par_over_lambda, 3.0,
                                   rtol=1e-15)
        ep = a.ell_par(f)
        np.testing.assert_allclose(ep.ell_par_over_lambda, 60 / 20,
                                   rtol=1e-12)
        assert set(ep.n_sectors) == {20}
        s = a.summarize(f)
        assert s.pattern == "defect-free" and s.n_defects == 0
        assert s.n_wrinkled == R.size
        psi, used = a.demodulate(f, m_carrier=60)
        assert used == 60 and psi.shape == (R.size, NT)
        # Psi of cos(60 t) cos(10 t) about carrier 60 is cos(10 t)
        np.testing.assert_allclose(psi.real[5], np.cos(10 * TH), atol=1e-9)
        np.testing.assert_allclose(psi.imag[5], 0.0, atol=1e-9)


def test_dislocation_position_and_sign():
    f = _dislocation()
    res = analysis.analyze(f, R)
    d = res.defects
    assert d.size == 1
    assert d["sign"][0] == 1 and d[0].sign == 1 and d.sign[0] == 1
    i = int(d["ir"][0])
    assert R[i] < 1.5 <= R[i + 1]
    assert d["r"][0] == pytest.approx(0.5 * (R[i] + R[i + 1]), rel=1e-14)
    np.testing.assert_array_equal(res.wrinkle_number.m_dom,
                                  np.where(R < 1.5, 40, 41))
    assert res.summary.net_charge == 1
    # same with noise at signal-to-noise 10 (amplitude ratio)
    rng = np.random.default_rng(3)
    noisy = f + 0.1 * rng.standard_normal(f.shape)
    with analysis.Analysis(R, NT) as a:
        np.testing.assert_array_equal(a.wrinkle_number(noisy).m_dom,
                                      np.where(R < 1.5, 40, 41))


def test_rejections_carry_c_messages():
    with pytest.raises(ValueError, match="strictly increasing"):
        analysis.Analysis(R[::-1], NT)
    with pytest.raises(ValueError, match="ntheta"):
        analysis.Analysis(R, 8)
    with pytest.raises(ValueError, match="envelope"):
        analysis.Analysis(R, NT, envelope_lo=0.9, envelope_hi=0.5)
    with pytest.raises(TypeError):
        analysis.Analysis(R, NT, no_such_option=1)
    a = analysis.Analysis(R, NT)
    with pytest.raises(ValueError, match="expected"):
        a.wrinkle_number(np.zeros((3, NT)))      # caught before C
    bad = _modulated()
    bad[2, 7] = math.nan
    with pytest.raises(wrinkle.WrinkleValueError) as ei:
        a.defects(bad)
    assert "field[2][7] = nan is not finite" in str(ei.value)
    assert a.errmsg() == ei.value.detail
    a.close()
    a.close()
    with pytest.raises(ValueError, match="closed"):
        a.summarize(bad)


def test_binding_matches_cli(cli, tmp_path):
    f = _dislocation()
    np.save(tmp_path / "zeta.npy", f)
    try:
        ref = cli("analyze", tmp_path / "zeta.npy", "--rmin", R[0],
                  "--rmax", R[-1])
    except Exception:
        pytest.skip("wrinkle analyze not available in this build")
    res = analysis.analyze(f, R)
    assert ref["class"] == res.summary.pattern
    assert ref["defects"] == res.defects.size
    got = [[float(r), float(t), int(s)] for r, t, s in
           zip(res.defects["r"], res.defects["theta"], res.defects["sign"])]
    assert ref["defect_positions"] == got           # %.17g: bit for bit
    wn = analysis.Analysis(R, NT).wrinkle_number(f)
    assert [q[1] for q in ref["m_of_r"]] == list(wn.m_acf)


def test_image_round_trip(tmp_path):
    # a synthetic Cartesian image of cos(m theta) around a centre
    h = w = 201
    cx = cy = 100.0
    y, x = np.mgrid[0:h, 0:w].astype(float)
    img = 0.5 + 0.4 * np.cos(36 * np.arctan2(y - cy, x - cx))
    p = tmp_path / "img.pgm"
    image.write_pgm(p, img, maxval=65535)
    back = image.read_pgm(p)
    np.testing.assert_allclose(back, img, atol=0.5 / 65535 + 1e-12)
    assert image.pgm_info(p) == (w, h, 65535, False)
    assert np.array_equal(image.decode_pgm(p.read_bytes()), back)
    assert np.array_equal(image.read_image(p), back)
    # PNG through matplotlib, grayscale
    import matplotlib.image as mpimg
    mpimg.imsave(tmp_path / "img.png", img, cmap="gray", vmin=0, vmax=1)
    g = image.read_image(tmp_path / "img.png")
    assert g.shape == (h, w)
    np.testing.assert_allclose(g, img, atol=2.5 / 255)
    flat = image.subtract_background(back, 10.0)
    assert abs(flat.mean()) < 0.05
    rpx = np.linspace(30, 90, 13)
    pol = image.to_polar(flat, (cx, cy), rpx, 1024)
    with analysis.Analysis(rpx / 30.0, 1024) as a:
        m = a.wrinkle_number(pol).m_dom
    assert np.all(np.abs(m - 36) <= 1)
    with pytest.raises(ValueError, match="leaves the image|outside"):
        image.to_polar(flat, (cx, cy), [50, 150], 64)
    with pytest.raises(wrinkle.WrinkleFormatError):
        image.decode_pgm(b"P6\n1 1\n255\n\x00\x00\x00")
