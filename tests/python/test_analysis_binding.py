"""wrinkle.analysis and wrinkle.image against synthetic fields with known
answers (analysis.h): cos(m theta) cos(n theta) gives carrier m and
ell_par/lambda = m/(2n) (the buffer spacing); beats cos k1 t + cos k2 t give
(k1 + k2)/(2 (k2 - k1)); a jump of m by one between two radii gives one +1
defect there; dislocations inside buffers that cross the zone are found
with their sign; the paper's peaks 55, 92 give 147/74; images round-trip."""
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
        # ell_par: the node spacing 60/20 (20 buffers)
        np.testing.assert_allclose(ep.ell_par_over_lambda, 60 / 20,
                                   rtol=1e-12)
        z = a.zones(f)
        assert np.array_equal(z.ell_par_over_lambda, ep.ell_par_over_lambda)
        # zone and half-height widths: |cos(10 t)| >= 1/2 over 2/3 of a lobe
        np.testing.assert_allclose(z.halfheight_width_over_lambda,
                                   2 / 3 * 60 / 20, rtol=0.01)
        np.testing.assert_allclose(z.zone_width_over_lambda,
                                   2 / 3 * 60 / 20, rtol=0.01)
        assert set(ep.n_buffers) == {20} and z.spacing_ok.all()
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


def _issue12_field(kind, duty=0.5, noise=0.0, seed=0):
    """issue 12's fields on 41 rings over [1, 2], 512 angles: amplitude
    lobes cos(72 t) cos(3 t + 0.2 (r - 1)); six sectors of duty d on
    m = 72 (tanh edges lambda/4 wide); a ring of four dislocations at
    r0 = 1.5 (m 60 -> 64) inside an amplitude dip; noise sigma absolute."""
    Rg, T = np.meshgrid(R, TH, indexing="ij")
    lam = 2 * np.pi / 72
    if kind == "lobes":
        f = np.cos(72 * T) * np.cos(3 * T + 0.2 * (Rg - 1))
    elif kind == "sectors":
        dt = np.angle(np.exp(6j * T)) / 6
        A = 0.5 * (1 + np.tanh((duty * np.pi / 6 - abs(dt)) / (lam / 4)))
        f = A * np.cos(72 * T)
    else:
        z = Rg * np.exp(1j * T)
        ph, A = 60 * T, 1 - 0.6 * np.exp(-((Rg - 1.5) / 0.08) ** 2)
        for k in range(4):
            zk = 1.5 * np.exp(1j * (0.3 + k * np.pi / 2))
            ph = ph + np.angle(z - zk)
            A = A * np.tanh(abs(z - zk) / 0.03)
        f = A * np.cos(ph)
    if noise:
        f = f + noise * np.random.default_rng(seed).standard_normal(f.shape)
    return np.ascontiguousarray(f)


@pytest.mark.parametrize("noise", [0.0, 0.05])
@pytest.mark.parametrize("kind,duty,width", [("lobes", 0, 8.0),
                                              ("sectors", 0.4, 4.8),
                                              ("sectors", 0.5, 6.0),
                                              ("sectors", 0.6, 7.2),
                                              ("sectors", 0.9, 10.8)])
def test_issue12_defect_free_patterns(kind, duty, width, noise):
    """0 defects, class defect-free, zone widths (12 d for sectors, 8 = the
    half-height width of the |cos| lobes) within 10%, ell_par = the buffer
    spacing 72/6 = 12 within 2%."""
    f = _issue12_field(kind, duty, noise, seed=int(100 * duty) + 1)
    res = analysis.analyze(f, R)
    assert res.defects.size == 0
    assert res.summary.pattern == "defect-free"
    assert res.summary.n_defects == 0 and res.summary.dm == 0
    np.testing.assert_allclose(res.zones.zone_width_over_lambda, width,
                               rtol=0.10)
    np.testing.assert_allclose(res.zones.halfheight_width_over_lambda, width,
                               rtol=0.10)
    np.testing.assert_allclose(res.zones.ell_par_over_lambda, 12, rtol=0.02)
    np.testing.assert_allclose(res.ell_par.ell_par_over_lambda, 12, rtol=0.02)
    assert set(res.zones.n_buffers) == {6}


@pytest.mark.parametrize("noise", [0.0, 0.05])
def test_issue12_dislocation_ring(noise):
    f = _issue12_field("ring", noise=noise, seed=9)
    res = analysis.analyze(f, R)
    d = res.defects
    assert d.size == 4 and set(d.sign) == {1}
    assert np.all(abs(d.r - 1.5) <= R[1] - R[0])
    want = 0.3 + np.arange(4) * np.pi / 2
    np.testing.assert_allclose(np.sort(d.theta), want, atol=3 * 2 * np.pi / NT)
    s = res.summary
    assert (s.n_defects, s.net_charge, s.dm) == (4, 4, 4)
    assert s.pattern == "defect-rich"


def test_issue12_flat_sheet_and_nan():
    """Noise 1e-4 only: flat; every missing value is NaN (Python), dm None;
    the plot leaves NaN radii out."""
    f = np.ascontiguousarray(
        1e-4 * np.random.default_rng(4).standard_normal((R.size, NT)))
    res = analysis.analyze(f, R)
    assert res.summary.pattern == "flat" and res.summary.n_wrinkled == 0
    assert res.summary.dm is None
    for v in (res.summary.m_inner, res.summary.m_outer, res.summary.m_mean,
              res.summary.defects_per_wrinkle, res.extent.L_measured,
              res.extent.L_fit):
        assert math.isnan(v)
    for arr in (res.wrinkle_number.m_acf, res.wrinkle_number.m_dom,
                res.fourier.k1, res.zones.zone_width_over_lambda,
                res.zones.halfheight_width_over_lambda,
                res.zones.ell_par_over_lambda, res.ell_par.ell_par_over_lambda):
        assert np.all(np.isnan(arr))
    # an unmodulated wrinkled ring: no zone (NaN), never m
    g = np.ascontiguousarray(np.cos(40 * TH)[None, :] * np.ones((R.size, 1)))
    z = analysis.Analysis(R, NT).zones(g)
    assert np.all(np.isnan(z.zone_width_over_lambda))
    assert np.all(np.isnan(z.ell_par_over_lambda)) and set(z.n_buffers) == {0}
    assert not z.spacing_ok.any()
    # not plotted
    from wrinkle import plot
    fig = plot.modulation_length(R, z.ell_par_over_lambda)
    line = fig.axes[0].lines[0]
    assert len(line.get_xdata()) == 0
    fig2 = plot.modulation_length(R[:3], np.array([1.0, np.nan, 2.0]))
    assert list(fig2.axes[0].lines[0].get_ydata()) == [1.0, 2.0]


@pytest.mark.parametrize("k1,k2", [(55, 92), (40, 50), (60, 72), (35, 60),
                                   (100, 130)])
def test_beats_two_families(k1, k2):
    """cos k1 t + cos k2 t with noise 0.03: ell_par/lambda within 6% of
    (k1 + k2)/(2 (k2 - k1)) (independently: the envelope |2 cos((k2 - k1)
    t/2)| has k2 - k1 nodes, the carrier is (k1 + k2)/2); before, 55/92
    gave NaN (the band locked on 55)."""
    rng = np.random.default_rng(k1)
    f = (np.cos(k1 * TH) + np.cos(k2 * TH))[None, :] * np.ones((R.size, 1))
    f = np.ascontiguousarray(f + 0.03 * rng.standard_normal(f.shape))
    want = (k1 + k2) / (2 * (k2 - k1))
    with analysis.Analysis(R, NT) as a:
        ep = a.ell_par(f)
        np.testing.assert_allclose(ep.ell_par_over_lambda, want, rtol=0.06)
        assert set(ep.n_buffers) == {k2 - k1}
        np.testing.assert_allclose(a.fourier_peaks(f).ell_par_over_lambda,
                                   want, rtol=1e-15)


@pytest.mark.parametrize("s", [1, -1])
def test_dislocations_in_buffers(s):
    """Six dislocations at r = 1.5, one in each of six radial buffers of
    amplitude 0.1 crossing the zone, noise 0.02: six found within one ring
    spacing of 1.5, sign s, net charge = dm = 6 s (m 60 -> 66 for s = +1)."""
    r = np.linspace(0.9, 2.1, 49)
    Rr, T = np.meshgrid(r, TH, indexing="ij")
    z = Rr * np.exp(1j * T)
    tk = 0.3 + np.arange(6) * np.pi / 3
    lam = 2 * np.pi / 60
    A = np.ones_like(Rr)
    ph = np.zeros_like(Rr)
    core = np.ones_like(Rr)
    for t in tk:
        d = np.abs(np.angle(np.exp(1j * (T - t))))
        A -= 0.9 * 0.5 * (1 + np.tanh((0.1 - d) / (lam / 4)))
        zk = 1.5 * np.exp(1j * t)
        ph += np.angle(z - zk)
        core *= np.tanh(np.abs(z - zk) / 0.03)
    phase = 60 * T + ph if s > 0 else 66 * T - ph
    f = A * core * np.cos(phase)
    f = np.ascontiguousarray(
        f + 0.02 * np.random.default_rng(5).standard_normal(f.shape))
    res = analysis.analyze(f, r)
    d = res.defects
    assert d.size == 6 and set(d.sign) == {s}
    assert np.all(abs(d.r - 1.5) <= r[1] - r[0])
    off = np.angle(np.exp(1j * (np.sort(d.theta)[:, None] - tk[None, :])))
    assert np.all(np.min(abs(off), axis=1) < 0.1)
    sm = res.summary
    assert sm.n_buffer_defects == 6 and sm.net_charge == sm.dm == 6 * s


def test_extent_one_definition_and_fit():
    """wrinkle_extent on the slaved profile: L_fit = L and slope 2/Y;
    Analysis.extent of the field zeta = amp(r) cos(m t) gives the same
    L_measured as wrinkle_extent of its ring amplitudes; the sheet scale."""
    r = np.linspace(1, 4, 200)
    L, Y, m = 2.7, 1e3, 50
    amp = np.where(r < L, np.sqrt(2 * r * np.log(np.maximum(L / r, 1)) / Y)
                   / m, 0.0)
    e = analysis.wrinkle_extent(r, amp, np.full(r.size, m))
    assert e.L_fit == pytest.approx(L, rel=1e-10)
    assert e.fit_slope == pytest.approx(2 / Y, rel=1e-9)
    f = np.ascontiguousarray(np.sqrt(2) * amp[:, None]
                             * np.cos(m * TH)[None, :])
    with analysis.Analysis(r, NT) as a:
        ex = a.extent(f)
        ra = a.ring_amplitude(f)
    np.testing.assert_allclose(ra.amp, amp, rtol=1e-12, atol=1e-18)
    e2 = analysis.wrinkle_extent(r, ra.amp, wrinkled=ra.wrinkled)
    assert ex.L_measured == e2.L_measured
    assert abs(ex.L_measured - e.L_measured) < r[1] - r[0]
    assert ex.L_fit == pytest.approx(L, rel=1e-6)
    p = wrinkle.Params(tau=6, bo=30, eps=3e-5, stretch=1e3, r_out=12)
    s = analysis.sheet_amplitude_scale(p)
    assert s == pytest.approx(math.sqrt(2) * (1e-6) ** 0.25 / math.sqrt(1e3),
                              rel=1e-14)
    assert analysis.params_for_sheet(p)["amp_floor"] == pytest.approx(0.05 * s)
    with pytest.raises(ValueError):
        analysis.wrinkle_extent(r, -amp)


def _same(x, y):
    """Equal field by field, NaN where NaN (bit for bit for floats)."""
    if isinstance(x, tuple):
        assert type(x) is type(y)
        for u, v in zip(x, y):
            _same(u, v)
    elif isinstance(x, np.ndarray) and x.dtype.names:
        for k in x.dtype.names:
            _same(x[k], y[k])
    else:
        np.testing.assert_array_equal(x, y)


def test_field_analysis_is_the_plain_measures():
    """Analysed once (a.field(f)), every measure equals the field-taking
    one, asked in any order; the field is not kept; known answers of the
    dislocation (one +1 defect at r = 1.5, m 40 -> 41)."""
    f = np.ascontiguousarray(_dislocation())
    names = ("wrinkle_number", "fourier_peaks", "defects", "zones",
             "ring_amplitude", "extent", "ell_par", "summarize")
    with analysis.Analysis(R, NT) as a:
        want = {k: getattr(a, k)(f) for k in names}
        want["demodulate"] = a.demodulate(f, 41)
        g = f.copy()
        with a.field(g) as fa:
            g[:] = 0.0                      # not read again
            got = {k: getattr(fa, k)() for k in reversed(names)}
            got["demodulate"] = fa.demodulate(41)
            assert fa.errmsg() == ""
            with pytest.raises(wrinkle.WrinkleValueError, match="m_carrier"):
                fa.demodulate(NT)
            assert "m_carrier" in fa.errmsg()
            res = fa.analyze()
        for k in want:
            _same(want[k], got[k])
        _same(res, a.analyze(f))
    assert res.summary.n_defects == 1 and res.defects.sign[0] == 1
    assert abs(res.defects.r[0] - 1.5) <= R[1] - R[0]
    np.testing.assert_array_equal(res.wrinkle_number.m_dom,
                                  np.where(R < 1.5, 40, 41))


def test_field_analysis_keeps_its_plan_and_rejects():
    a = analysis.Analysis(R, NT)
    fa = a.field(_modulated())
    a.close()                               # deferred: fa uses the plan
    assert not a.closed
    assert fa.summarize().pattern == "defect-free"
    fa.close()
    assert a.closed
    with pytest.raises(ValueError, match="closed"):
        fa.zones()
    with analysis.Analysis(R, NT) as b:
        with pytest.raises(ValueError, match="expected"):
            b.field(np.zeros((3, NT)))
        bad = _modulated()
        bad[4, 9] = math.inf
        with pytest.raises(wrinkle.WrinkleValueError,
                           match=r"field\[4\]\[9\]"):
            b.field(bad)
