#!/usr/bin/env python3
"""The flagship run behind `make demo` (scripts/demo.sh runs it after the
`wrinkle tft` report): the paper's defect-rich case tau = 6, Bo = 27,
sqrt(Bo eps) = 0.01, R_out = 12 through the Python binding.

Writes to --out (default out/demo):
  tft_fields.png      TFT stresses, Phi^2, m_bar(r), ell_par/lambda (Eq. 17)
  tft_radii.npy       radii (float64, n)
  tft_profiles.npy    rows sigma_rr, sigma_tt, u_r, Phi^2, m_bar,
                      ell_par/lambda (NaN outside the wrinkled zone), (6, n)
and prints a summary, including a check that the binding reproduces the
numbers of `wrinkle tft --json` (out/demo/tft.json) bit for bit.
"""
import argparse
import json
import math
import os
import time

import numpy as np

import wrinkle
from wrinkle import npy, plot, scales, tft


def compare_with_cli(report, path):
    """Count numbers of the CLI's JSON that the binding reproduces exactly."""
    if not os.path.exists(path):
        return None
    with open(path) as f:
        ref = json.load(f)
    n = bad = 0

    def cmp(a, b):
        nonlocal n, bad
        if isinstance(b, str):
            return
        n += 1
        ok = (not math.isfinite(a)) if b is None else a == b
        bad += not ok
    for k, v in ref.items():
        if k != "points":
            cmp(report[k], v)
    for a, b in zip(report["points"], ref["points"]):
        for k, v in b.items():
            cmp(a[k], v)
    return n, bad


def tft_part(p, out):
    rep = tft.report(p)
    L = rep["L"]
    r = np.linspace(1.0, p.r_out, 1101)
    f = tft.fields(p, r)
    pred = scales.predictions(p, r)
    prof = np.vstack([f.sigma_rr, f.sigma_tt, f.u_r, f.phi2, pred.m_bar,
                      pred.ell_par_over_lambda])
    npy.save(os.path.join(out, "tft_radii.npy"), r)
    npy.save(os.path.join(out, "tft_profiles.npy"), prof)
    fig = plot.tft_fields(p)
    png = plot.save(fig, os.path.join(out, "tft_fields.png"))
    rr = np.linspace(1.0, L, 2001)[1:-1]
    q = scales.ell_par_over_lambda(p, rr)
    i = int(np.argmax(q))
    print("TFT (Python binding, libwrinkle %s at %s)"
          % (wrinkle.library_version(), wrinkle.library_path))
    print("  wrinkled zone           1 < r < L = %.6f  (R_out = %g)"
          % (L, p.r_out))
    print("  threshold               tau_w = %.4f; tau - 2 = %.0f (tau_w - 2)"
          % (p.tau_threshold, (p.tau - 2) / (p.tau_threshold - 2)))
    print("  favoured wavelength     lambda_bar = %.6f R_in" % p.lambda_bar)
    print("  m_bar(1), m_bar(L)      %.2f, %.2f"
          % (scales.m_bar(p, 1.0), scales.m_bar(p, L)))
    print("  Eq. 17 max              ell_par/lambda = %.4f at r = %.4f"
          % (q[i], rr[i]))
    en = tft.energies(p)
    print("  energies                U_dom = %.8g < U_lame = %.8g"
          % (en.u_dom, en.u_lame))
    cmp = compare_with_cli(rep, os.path.join(out, "tft.json"))
    if cmp is not None:
        print("  binding vs wrinkle tft  %d of %d numbers identical"
              % (cmp[0] - cmp[1], cmp[0]))
    print("  figure                  %s" % png)
    print("  profiles                %s, %s"
          % (os.path.join(out, "tft_radii.npy"),
             os.path.join(out, "tft_profiles.npy")))
    return cmp is None or cmp[1] == 0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tau", type=float, default=6.0)
    ap.add_argument("--bond", type=float, default=27.0)
    ap.add_argument("--eps", type=float, default=1e-4 / 27)
    ap.add_argument("--rout", type=float, default=12.0)
    ap.add_argument("--out", default="out/demo")
    ap.add_argument("--quick", action="store_true",
                    help="small, fast version (for the tests)")
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    t0 = time.time()
    p = wrinkle.Params(tau=a.tau, bo=a.bond, eps=a.eps, r_out=a.rout)
    ok = tft_part(p, a.out)
    print("demo finished in %.1f s" % (time.time() - t0))
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
