"""The experimentalist's round trip (docs/experiments.md): a synthetic
photograph of a relaxed, defect-rich run (tests/data/photo_run: `wrinkle
relax --tau 5 --bond 20 --eps 5e-5 --rout 6 --nr 40 --ntheta 512`, m 34
-> 44, 15 resolved defects), drawn with reflected light across the
wrinkles, the drop dark, a lighting gradient, blur and noise, read back
(PGM by `wrinkle analyze-image`, PNG by the Python binding) gives the
run's m(r) within 2% on every ring wrinkled in both, its resolved defect
count within 20% and ell_par within 15% (the median over the rings; each
ring but the innermost with a spacing, where the buffers appear), all
against `wrinkle analyze RUN --json`.

The reading follows the recipe of docs/experiments.md, the analyze-image
line that `wrinkle render` prints: the annulus clear of the drop and the
image's edge, radial averaging over +-4 pixels, the integration of the
slope along theta, --kmin 8 (a quarter of m = 34 at the drop: the
integration weighs mode k by 1/k, and with it the noise), then a second
pass out to the first pass's L_fit, where the wrinkles end in the noise.
Also: read straight, without the integration, the same image misses the
2% (the slope weighs the m = 49 family over the m = 34 one), which is why
the recipe integrates; and the tool's and the binding's images are the
same."""
import json
import math
import subprocess

import numpy as np
import pytest

from wrinkle import _lib, analysis, image
from conftest import ROOT, tool_path

RUN = ROOT / "tests" / "data" / "photo_run"
PX, VIEW = 800, 3.0

pytestmark = pytest.mark.skipif(tool_path() is None,
                                reason="bin/wrinkle not built")


def tool(*args, ok=(0,)):
    p = subprocess.run([tool_path(), *map(str, args)], capture_output=True,
                       text=True)
    assert p.returncode in ok, p.stderr
    return p


def tool_json(*args):
    return json.loads(tool(*args, "--json").stdout)


@pytest.fixture(scope="module")
def run():
    ref = tool_json("analyze", RUN)
    # the case is the one the test is about: defect-rich, with defects
    assert ref["class"] == "defect-rich" and ref["defects"] >= 10
    return ref


@pytest.fixture(scope="module")
def photo(tmp_path_factory):
    d = tmp_path_factory.mktemp("photo")
    out = d / "photo.pgm"
    geo = tool_json("render", RUN, "--out", out, "--px", PX, "--view", VIEW)
    assert geo["light"] == "hoop" and geo["integrate"] is True
    assert geo["analyze_kmin"] == 8   # m = 34 at the drop, over 4
    return out, geo


def _pairs(key_list):
    return np.array([[r, math.nan if v is None else v] for r, v in key_list])


def _at(rr, vv, x):
    """vv linearly between the two consecutive rings of rr about x (nan if
    x is outside or a ring between is missing)."""
    i = np.searchsorted(rr, x)
    if i == 0 or i >= len(rr):
        return math.nan
    step = np.median(np.diff(rr))
    if rr[i] - rr[i - 1] > 1.5 * step:
        return math.nan
    return vv[i - 1] + (vv[i] - vv[i - 1]) * (x - rr[i - 1]) / (rr[i] - rr[i - 1])


def compare(ref, r_px, m, ell, n_defects, scale):
    """Relative deviations of the image's m(r), defect count, ell_par from
    the run's: (worst m, defects, median ell, worst ell after the first
    ring with a spacing, rings compared)."""
    r = np.asarray(r_px) / scale
    ok = np.isfinite(m)
    rr, mm = r[ok], np.asarray(m)[ok]
    dm = []
    for x, v in _pairs(ref["m_of_r"]):
        w = _at(rr, mm, x)
        if math.isfinite(w):
            dm.append(w / v - 1)
    ok = np.isfinite(ell)
    re, ee = r[ok], np.asarray(ell)[ok]
    de = []
    run_ell = [(x, v) for x, v in _pairs(ref["ell_par_over_lambda"])
               if math.isfinite(v)]
    for x, v in run_ell:
        w = _at(re, ee, x)
        if math.isfinite(w):
            de.append((x, w / v - 1, w, v))
    worst_after = max(abs(d) for x, d, _, _ in de if x > run_ell[0][0])
    med = np.median([w for _, _, w, _ in de]) / np.median(
        [v for _, _, _, v in de]) - 1
    return (max(abs(d) for d in dm), n_defects / ref["defects"] - 1, med,
            worst_after, len(dm))


def analyze_image(path, geo, rout, *extra):
    return tool_json("analyze-image", path, "--center",
                     "%r,%r" % tuple(geo["center"]), "--rin",
                     geo["analyze_rin"], "--rout", rout, "--ravg",
                     geo["analyze_ravg"], "--kmin", geo["analyze_kmin"],
                     *extra)


def image_numbers(js):
    r = [x for x, _ in js["m_of_r"]]
    m = [v for _, v in js["m_of_r"]]
    ell = {x: v for x, v in js["ell_par_over_lambda"]}
    e = [math.nan if ell.get(x) is None else ell[x] for x in r]
    return r, m, e, js["defects"]


def test_pgm_round_trip(run, photo):
    out, geo = photo
    first = analyze_image(out, geo, geo["analyze_rout"], "--integrate")
    rout = math.floor(first["L_fit"])
    assert geo["analyze_rin"] + 50 < rout < geo["analyze_rout"]
    js = analyze_image(out, geo, rout, "--integrate")
    wm, dd, med, we, n = compare(run, *image_numbers(js), geo["scale"])
    assert n >= 10
    assert wm <= 0.02, wm
    assert abs(dd) <= 0.20, dd
    assert abs(med) <= 0.15, med
    assert we <= 0.15, we
    # read straight, the slope image's m(r) misses the 2%
    js = analyze_image(out, geo, rout)
    wm_straight = compare(run, *image_numbers(js), geo["scale"])[0]
    assert wm_straight > 0.05, wm_straight


def test_png_round_trip(run, photo, tmp_path):
    _, geo = photo
    z = np.load(RUN / "zeta.npy")
    r = np.load(RUN / "radii.npy")
    img = image.render(z, r, width=PX, scale=geo["scale"])
    png = tmp_path / "photo.png"
    image.write_png(png, img)
    back = image.read_image(png)
    np.testing.assert_allclose(back, img, rtol=0, atol=0.5 / 255 + 1e-6)  # float32
    # the drop's disk gives the centre and R_in to within a pixel
    cx, cy, rd = image.dark_disk(back)
    assert abs(cx - geo["center"][0]) < 1 and abs(cy - geo["center"][1]) < 1
    assert abs(rd - geo["r_in_px"]) < 1

    def numbers(rout):
        rp, pol = image.photo_profile(back, geo["center"], geo["analyze_rin"],
                                      rout, ravg=geo["analyze_ravg"],
                                      integrate=True)
        res = analysis.analyze(pol, rp, highpass_kmin=geo["analyze_kmin"])
        return rp, res

    _, res = numbers(geo["analyze_rout"])
    rp, res = numbers(math.floor(res.extent.L_fit))
    wm, dd, med, we, n = compare(run, rp, res.wrinkle_number.m_acf,
                                 res.ell_par.ell_par_over_lambda,
                                 res.summary.n_defects, geo["scale"])
    assert n >= 10
    assert wm <= 0.02, wm
    assert abs(dd) <= 0.20, dd
    assert abs(med) <= 0.15, med
    assert we <= 0.15, we


def test_binding_and_tool_draw_the_same_image(photo):
    out, geo = photo
    z = np.load(RUN / "zeta.npy")
    r = np.load(RUN / "radii.npy")
    img = image.render(z, r, width=PX, scale=geo["scale"])
    np.testing.assert_array_equal(image.read_pgm(out),
                                  np.rint(img * 255) / 255)


def test_render_refuses_bad_input(tmp_path):
    p = tool("render", RUN, ok=(2,))
    assert "--out IMG.pgm are required" in p.stderr
    p = tool("render", RUN, "--out", tmp_path / "a.pgm", "--light", "sun",
             ok=(2,))
    assert "hoop, lamp, tilt, height" in p.stderr
    p = tool("render", RUN, "--out", tmp_path / "a.pgm", "--contrast", "1.5",
             ok=(2,))
    assert "contrast = 1.5 must be in [0, 1]" in p.stderr
    p = tool("render", RUN, "--out", tmp_path / "a.pgm", "--view", "0",
             ok=(2,))
    assert "--view must be > 0" in p.stderr
    p = tool("render", tmp_path, "--out", tmp_path / "a.pgm", ok=(1,))
    assert "zeta.npy" in p.stderr
    p = tool("render", RUN, "--out", tmp_path / "no" / "a.pgm", ok=(2,))
    assert not (tmp_path / "no").exists()
    with pytest.raises(ValueError, match="hoop, lamp, tilt, height"):
        image.render(np.zeros((2, 8)), [1, 2], light="sun")
    with pytest.raises(ValueError, match="nr = len"):
        image.render(np.zeros((3, 8)), [1, 2])
    with pytest.raises(Exception, match="noise = 2"):
        image.render(np.zeros((2, 8)), [1, 2], noise=2)
    assert image.render_defaults()["light"] == "hoop"
    assert image.LIGHTS is _lib.NAMES["light"]
