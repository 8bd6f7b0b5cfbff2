#!/usr/bin/env python3
"""A synthetic photograph of a relaxed run read back as an experimentalist
would (docs/experiments.md): render the run with reflected light
(wrinkle.image.render: the slope across the wrinkles, the drop dark, a
lighting gradient, blur, noise), write it as PNG, find the drop's centre
and radius from its dark disk, analyse the annulus (radial averaging,
integration of the slope along theta, --kmin), a second pass out to the
first pass's L_fit, and compare m(r), the resolved defects and ell_par
with `wrinkle analyze RUN --json`.  Prints the comparison, and with
--sweep the same numbers for other choices (centre error, sigma, ravg,
kmin, noise, blur, light model, no integration); draws the figure.
With --sampling RUN..., only how far each run's own angular sampling moves
its m_acf (against its field resampled onto 4096 angles).

    PYTHONPATH=python /usr/bin/python3 examples/photo_round_trip.py \\
        [--run tests/data/photo_run] --out out/photo [--sweep]
"""
import argparse
import json
import math
import os
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "python"))

from wrinkle import analysis, image, plot  # noqa: E402

ROOT = os.path.normpath(os.path.join(HERE, ".."))


def run_reference(tool, run):
    """`wrinkle analyze RUN --json`: the run's own numbers."""
    p = subprocess.run([tool, "analyze", run, "--json"], capture_output=True,
                       text=True, check=True)
    return json.loads(p.stdout)


def at(rr, vv, x):
    """vv linearly between the two consecutive rings of rr about x (nan if
    outside or if a ring between them is missing)."""
    i = np.searchsorted(rr, x)
    if i == 0 or i >= len(rr):
        return math.nan
    if rr[i] - rr[i - 1] > 1.5 * np.median(np.diff(rr)):
        return math.nan
    return vv[i - 1] + (vv[i] - vv[i - 1]) * (x - rr[i - 1]) / (rr[i] - rr[i - 1])


def read_photo(img, center, rin, rout, ravg=4, integrate=True, kmin=8,
               sigma=None, two_pass=True):
    """The analysis of the annulus [rin, rout] pixels; with two_pass, a
    second one out to the first's L_fit.  Returns (r_px, Result, rout)."""
    def once(ro):
        rp, pol = image.photo_profile(img, center, rin, ro, sigma=sigma,
                                      ravg=ravg, integrate=integrate)
        return rp, analysis.analyze(pol, rp, highpass_kmin=kmin)
    rp, res = once(rout)
    if two_pass and math.isfinite(res.extent.L_fit) and \
            rin + 10 < res.extent.L_fit < rout:
        rout = math.floor(res.extent.L_fit)
        rp, res = once(rout)
    return rp, res, rout


def compare(ref, rp, res, scale):
    """Per ring of the run: (r, m_run, m_image, ell_run, ell_image), and
    the summary numbers."""
    r = np.asarray(rp) / scale
    m = res.wrinkle_number.m_acf
    ok = np.isfinite(m)
    ell = res.ell_par.ell_par_over_lambda
    oke = np.isfinite(ell)
    run_ell = {x: v for x, v in ref["ell_par_over_lambda"]}
    rows = []
    for x, v in ref["m_of_r"]:
        e = run_ell.get(x)
        rows.append((x, v, at(r[ok], m[ok], x),
                     math.nan if e is None else e, at(r[oke], ell[oke], x)))
    rows = np.array(rows)
    both = np.isfinite(rows[:, 1]) & np.isfinite(rows[:, 2])
    dm = np.abs(rows[both, 2] / rows[both, 1] - 1)
    be = np.isfinite(rows[:, 3]) & np.isfinite(rows[:, 4])
    first = np.argmax(np.isfinite(rows[:, 3])) if be.any() else 0
    after = be & (np.arange(len(rows)) > first)
    s = {"rings": int(both.sum()),
         "m_worst": float(dm.max()) if dm.size else math.nan,
         "defects_run": ref["defects"], "defects_image": res.summary.n_defects,
         "ell_median_run": float(np.median(rows[be, 3])) if be.any() else math.nan,
         "ell_median_image": float(np.median(rows[be, 4])) if be.any() else math.nan,
         "ell_worst_after_first": float(np.max(np.abs(
             rows[after, 4] / rows[after, 3] - 1))) if after.any() else math.nan,
         "L_fit_run": ref["L_fit"], "L_fit_image": res.extent.L_fit / scale,
         "m_inner_image": float(m[ok][0]) if ok.any() else math.nan}
    return rows, s


def line(label, s):
    d = s["defects_image"] / s["defects_run"] - 1
    e = s["ell_median_image"] / s["ell_median_run"] - 1
    return ("%-34s %5d %8.2f%% %7.2f %4d/%-3d %+7.1f%% %+7.1f%% %8.1f%%"
            % (label, s["rings"], 100 * s["m_worst"], s["m_inner_image"],
               s["defects_image"], s["defects_run"], 100 * d, 100 * e,
               100 * s["ell_worst_after_first"]))


HEADER = ("%-34s %5s %9s %7s %8s %8s %8s %9s"
          % ("reading", "rings", "m worst", "m(rin)", "defects", "d defect",
             "ell med", "ell ring"))


def figure(path, img, scale, center, rin, rout, rows, res, rp, straight,
           ref, s):
    import matplotlib
    matplotlib.use("Agg")
    fig, ax = plot.new_figure(figsize=(15.0, 4.8), ncols=3)
    a = ax[0]
    a.imshow(img, cmap="gray", vmin=0, vmax=1, interpolation="nearest")
    t = np.linspace(0, 2 * np.pi, 400)
    for rr, style in ((rin, "c--"), (rout, "c--")):
        a.plot(center[0] + rr * np.cos(t), center[1] + rr * np.sin(t), style,
               lw=1)
    d = res.defects
    a.plot(center[0] + d.r * np.cos(d.theta), center[1] + d.r * np.sin(d.theta),
           "o", mfc="none", mec="orange", ms=7, label="defects (image)")
    rd = np.array([p[0] for p in ref["defect_positions"]]) * scale
    td = np.array([p[1] for p in ref["defect_positions"]])
    a.plot(center[0] + rd * np.cos(td), center[1] + rd * np.sin(td), "+",
           color="red", ms=7, label="defects (run)")
    half = 1.15 * rout
    a.set_xlim(center[0] - half, center[0] + half)
    a.set_ylim(center[1] + half, center[1] - half)
    a.set_title("synthetic photograph (hoop light, noise, gradient)\n"
                "annulus %.0f-%.0f px analysed" % (rin, rout))
    a.legend(loc="lower right", fontsize=8)
    a.set_xlabel("x [px]")
    a.set_ylabel("y [px]")
    a = ax[1]
    a.plot(rows[:, 0], rows[:, 1], "k.-", label="run (wrinkle analyze)")
    a.plot(rp / scale, res.wrinkle_number.m_acf, "-", color="C0",
           label="image, integrated: worst %.1f%%" % (100 * s["m_worst"]))
    a.plot(straight[0] / scale, straight[1].wrinkle_number.m_acf, "--",
           color="C3", label="image read straight: worst %.1f%%"
           % (100 * straight[2]["m_worst"]))
    a.set_xlabel("r / R_in")
    a.set_ylabel("wrinkle number m (autocorrelation)")
    a.set_title("m(r): run against its photograph")
    a.legend(fontsize=8)
    a = ax[2]
    a.plot(rows[:, 0], rows[:, 3], "ks-", label="run")
    a.plot(rp / scale, res.ell_par.ell_par_over_lambda, "-", color="C0",
           label="image, integrated")
    a.set_xlabel("r / R_in")
    a.set_ylabel("ell_par / lambda (buffer spacing)")
    a.set_title("ell_par: median run %.2f, image %.2f"
                % (s["ell_median_run"], s["ell_median_image"]))
    a.legend(fontsize=8)
    fig.suptitle("Photograph round trip: defects %d (run) vs %d (image)"
                 % (s["defects_run"], s["defects_image"]))
    fig.tight_layout()
    plot.save(fig, path)


def sampling(tool, run, m_fine=4096, work="."):
    """The run's own m_acf against that of its field resampled by its
    Fourier series onto m_fine angles (the same sheet floor): how far the
    run's angular sampling moves the autocorrelation's m."""
    z = np.load(os.path.join(run, "zeta.npy"))
    nt = z.shape[1]
    F = np.fft.rfft(z, axis=1)
    if nt % 2 == 0:
        F[:, -1] *= 0.5
    fine = os.path.join(work, "zeta_%d.npy" % m_fine)
    np.save(fine, np.fft.irfft(F, n=m_fine, axis=1) * m_fine / nt)
    with open(os.path.join(run, "sheet.json")) as f:
        sh = json.load(f)
    a = run_reference(tool, run)
    p = subprocess.run([tool, "analyze", fine, "--radii",
                        os.path.join(run, "radii.npy"), "--sheet",
                        "%r,%r,%r" % (sh["Bo"], sh["eps"], sh["stretch"]),
                        "--json"], capture_output=True, text=True, check=True)
    b = json.loads(p.stdout)
    mb = dict((round(x, 9), v) for x, v in b["m_of_r"])
    d = [(abs(mb[round(x, 9)] / v - 1), x) for x, v in a["m_of_r"]
         if round(x, 9) in mb]
    worst, at_r = max(d)
    print("%s: %d angles, m %.2f -> %.2f, %d defects; m_acf on %d angles "
          "differs by at most %.1f%% (r = %.4f), defects %d"
          % (run, nt, a["m_inner"], a["m_outer"], a["defects"], m_fine,
             100 * worst, at_r, b["defects"]))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--run", default=os.path.join(ROOT, "tests", "data",
                                                  "photo_run"))
    ap.add_argument("--out", default="out/examples")
    ap.add_argument("--tool", default=os.environ.get("WRINKLE_TOOL") or
                    os.path.join(ROOT, "bin", "wrinkle"),
                    help="the wrinkle tool (default $WRINKLE_TOOL, else "
                         "bin/wrinkle)")
    ap.add_argument("--px", type=int, default=800)
    ap.add_argument("--view", type=float, default=3.0)
    ap.add_argument("--kmin", type=int, default=8)
    ap.add_argument("--sweep", action="store_true",
                    help="also read the photograph with other choices")
    ap.add_argument("--sampling", nargs="+", metavar="RUN",
                    help="only compare each run's m_acf with that of its "
                         "field resampled onto 4096 angles")
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    if a.sampling:
        for run in a.sampling:
            sampling(a.tool, run, work=a.out)
        return 0
    z = np.load(os.path.join(a.run, "zeta.npy"))
    r = np.load(os.path.join(a.run, "radii.npy"))
    ref = run_reference(a.tool, a.run)
    scale = 0.5 * (a.px - 1) / a.view
    img = image.render(z, r, width=a.px, scale=scale)
    png = os.path.join(a.out, "photo.png")
    image.write_png(png, img)
    photo = image.read_image(png)
    cx, cy, rd = image.dark_disk(photo)
    print("photograph %s: %d x %d px, %.4g px per R_in; dark disk: centre "
          "(%.2f, %.2f), radius %.2f px (true (%.1f, %.1f), %.2f)"
          % (png, a.px, a.px, scale, cx, cy, rd, 0.5 * (a.px - 1),
             0.5 * (a.px - 1), scale * r[0]))
    def outer(c, ravg=4):
        """The largest ring inside the image about c, averaged over +-ravg."""
        return math.floor(min(c[0], c[1], a.px - 1 - c[0], a.px - 1 - c[1])
                          - 1 - ravg)
    # as `wrinkle render` suggests: clear of the blurred drop and the edge
    rin = math.ceil(rd + 3 * 1 + 2 + 4)
    rout = outer((cx, cy))
    rp, res, rout2 = read_photo(photo, (cx, cy), rin, rout, kmin=a.kmin)
    rows, s = compare(ref, rp, res, scale)
    print("annulus %d - %d px, second pass to L_fit = %d px (%.4f R_in; "
          "run L_fit %.4f)" % (rin, rout, rout2, s["L_fit_image"],
                                s["L_fit_run"]))
    print("%8s %8s %8s %7s %8s %8s %7s" % ("r/R_in", "m run", "m image", "dm",
                                            "ell run", "ell img", "d ell"))
    for x, m1, m2, e1, e2 in rows:
        if math.isfinite(m1) or math.isfinite(m2):
            print("%8.4f %8.3f %8.3f %+6.2f%% %8.3f %8.3f %+6.1f%%"
                  % (x, m1, m2, 100 * (m2 / m1 - 1), e1, e2,
                     100 * (e2 / e1 - 1)))
    print(HEADER)
    print(line("recipe (dark-disk centre)", s))
    rps, ress, _ = read_photo(photo, (cx, cy), rin, rout2, integrate=False,
                              kmin=a.kmin, two_pass=False)
    _, ss = compare(ref, rps, ress, scale)
    print(line("read straight (no --integrate)", ss))
    if a.sweep:
        c0 = (0.5 * (a.px - 1), 0.5 * (a.px - 1))
        cases = [("true centre", dict(center=c0)),
                 ("centre off by 2 px", dict(center=(c0[0] + 2, c0[1]))),
                 ("centre off by 5 px", dict(center=(c0[0] + 5, c0[1]))),
                 ("sigma 6 px", dict(sigma=6)), ("sigma 60 px", dict(sigma=60)),
                 ("no background subtraction", dict(sigma=0)),
                 ("ravg 0", dict(ravg=0)), ("ravg 8", dict(ravg=8)),
                 ("kmin 3", dict(kmin=3)), ("kmin 12", dict(kmin=12)),
                 ("one pass to the image edge", dict(two_pass=False))]
        for label, kw in cases:
            center = kw.pop("center", (cx, cy))
            kw.setdefault("kmin", a.kmin)
            ro = outer(center, kw.get("ravg", 4))
            ri = rin + kw.get("ravg", 4) - 4
            p, rs, _ = read_photo(photo, center, ri, ro, **kw)
            print(line(label, compare(ref, p, rs, scale)[1]))
        renders = [("noise 0.01", dict(noise=0.01)),
                   ("noise 0.05", dict(noise=0.05)),
                   ("blur 3 px", dict(blur=3)),
                   ("gradient 1", dict(gradient=1)),
                   ("lamp light from +x", dict(light="lamp")),
                   ("tilt light", dict(light="tilt")),
                   ("height (grayscale map)", dict(light="height"))]
        for label, kw in renders:
            im = image.render(z, r, width=a.px, scale=scale, **kw)
            integ = kw.get("light", "hoop") in ("hoop", "lamp")
            ri = rin + (math.ceil(3 * kw["blur"]) - 3 if "blur" in kw else 0)
            p, rs, _ = read_photo(im, (cx, cy), ri, rout, integrate=integ,
                                  kmin=a.kmin)
            print(line(label, compare(ref, p, rs, scale)[1]))
    fig = os.path.join(a.out, "experiments_photo.png")
    figure(fig, photo, scale, (cx, cy), rin, rout2, rows, res, rp,
           (rps, ress, ss), ref, s)
    print("figure %s" % fig)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
