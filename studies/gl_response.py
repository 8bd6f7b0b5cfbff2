#!/usr/bin/python3
"""The quadratic-response test of the GL functional (docs/gl.md; physics.md
Sec. 9.3 (c)): relaxed defect-free sheets against `wrinkle gl --response`.

Each sheet (R_out = 12, Y/gamma_in = 1e3, nu = 0.3) is relaxed from its
Lame start, seeded noise and an imposed pattern of M wrinkles (as
studies/residual_table.py) until force (1e-6) and relative energy change
(1e-8 over 1000 steps) both hold, saved to WORK/<name>, and measured with

    bin/wrinkle gl --response WORK/<name> --modes ... --json

(the amplitude modulation zeta (1 + a cos n theta)/sqrt(1 + a^2/2), a =
0.02, in-plane field re-eliminated exactly; the same factor on the
demodulated Psi; background of the relaxed sheet).  Printed per sheet and
mode: c_fvk, its check at 2a, and c_gl/c_fvk for the hoop forms ring,
pointwise, nonlocal with the U_m forms covariant and exact (SI
prefactors), plus the nonlocal form with the published U_psi prefactor.

    /usr/bin/python3 studies/gl_response.py [--work DIR] [--json FILE]
        [--perturb amplitude|phase]

--perturb phase: Psi -> Psi e^{i a sin n theta} instead (the local wrinkle
number modulated; tests U_m, the azimuthal U_psi and the phase part of the
hoop strain).
"""
import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..")
sys.path.insert(0, os.path.join(ROOT, "python"))
import wrinkle  # noqa: E402
from wrinkle import relax, tft  # noqa: E402

# (name, tau, Bo, sqrt(Bo eps), imposed m, modes, radial band or None)
SHEETS = [
    ("A", 4.5, 6.0, 0.02, 24, "1,2,3,4,6", None),
    ("A_band", 4.5, 6.0, 0.02, 24, "1,2,3,4,6", (1.2, 1.9)),
    ("B", 5.0, 12.0, 0.03, 27, "1,2,3,4,6", None),
    ("C", 5.5, 10.0, 0.03, 25, "1,2,3,4,6", None),
    ("D", 4.5, 6.0, 0.03, 19, "1,2,3,4", None),
    ("E", 5.0, 12.0, 0.02, 33, "1,2,3,4,6,8", None),
    ("G", 4.5, 2.0, 0.01, 19, "1,2,3,4", None),
    ("H", 5.0, 3.0, 0.01, 23, "1,2,3,4,5", None),
]
# (hoop, U_m form, U_m prefactor, U_psi prefactor); hoop strain exact, no
# shear term (the defaults)
FORMS = [("ring", "covariant", "si", "si"), ("pointwise", "covariant", "si", "si"),
         ("nonlocal", "covariant", "si", "si"), ("nonlocal", "exact", "si", "si"),
         ("nonlocal", "covariant", "si", "eq16"),
         ("nonlocal", "exact", "eq10", "si")]


def relaxed(tau, bo, sbe, m_imp, path):
    if os.path.exists(os.path.join(path, "checkpoint.wrc")):
        return None
    p = wrinkle.Params(tau=tau, bo=bo, eps=sbe ** 2 / bo, stretch=1e3,
                       r_out=12.0, nu=0.3)
    L = tft.extent_residual(p)
    with relax.Relaxer(p, seed=1, zeta_noise=1e-4) as rx:
        s = rx.state()
        r, th = rx.radii, rx.theta
        prof = np.where(r < L, 2e-3 * (1 - ((r - 1) / (L - 1)) ** 2), 0.0)
        rx.set_state(s.u_r, s.u_theta,
                     s.zeta + prof[:, None] * np.cos(m_imp * th[None, :]))
        res = rx.run(max_steps=200000, max_seconds=900, ftol=1e-6,
                     etol=1e-8, require_both=True)
        if not res.converged:
            raise SystemExit("%s: not converged (%s)" % (path, res.stop))
        rx.save(path, overwrite=True)
        return dict(steps=res.steps, seconds=res.seconds, grid=rx.shape)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--work", default="gl-response-runs")
    ap.add_argument("--json", default="")
    ap.add_argument("--tool", default=os.path.join(ROOT, "bin", "wrinkle"))
    ap.add_argument("--perturb", default="amplitude",
                    choices=("amplitude", "phase"))
    a = ap.parse_args()
    out = []
    print("c_gl/c_fvk per mode (%s perturbation); forms hoop/U_m form/U_m "
          "prefactor/U_psi prefactor (exact hoop strain, no shear term); "
          "a = 0.02; background: the relaxed sheet" % a.perturb)
    print("%-7s %3s %10s %10s | %s" % ("sheet", "n", "c_fvk", "c_fvk(2a)",
                                       " ".join("%22s" % "/".join(f)
                                                for f in FORMS)))
    for name, tau, bo, sbe, m, modes, band in SHEETS:
        path = os.path.join(a.work, name.split("_")[0])
        t0 = time.time()
        info = relaxed(tau, bo, sbe, m, path)
        cmd = [a.tool, "gl", "--response", path, "--modes", modes,
               "--perturb", a.perturb, "--json"]
        if band:
            cmd += ["--rband", "%g,%g" % band]
        d = json.loads(subprocess.run(cmd, check=True, capture_output=True,
                                      text=True).stdout)
        d.update(sheet=name, tau=tau, Bo=bo, sqrt_bo_eps=sbe, m_imposed=m,
                 relax=info, seconds=time.time() - t0)
        out.append(d)
        for r in d["response"]:
            ratios = []
            for f in FORMS:
                v = [x for x in r["variants"]
                     if (x["hoop"], x["um_form"], x["um"], x["psi"]) == f and
                     x["hoop_strain"] == "exact" and x["shear"] == "none"]
                ratios.append(v[0]["ratio"])
            print("%-7s %3d %10.4e %10.4e | %s" % (
                name, r["n"], r["c_fvk"], r["c_fvk_2a"],
                " ".join("%22.3f" % x for x in ratios)))
        print("  %s: tau %g, Bo %g, sqrt(Bo eps) %g, carrier %d, GL grid %s, "
              "band %s, in-plane residual %.1e" % (
                  name, tau, bo, sbe, d["carrier"], d["gl_grid"],
                  d["rband"], d["inplane_residual"]))
    if a.json:
        with open(a.json + ".tmp", "w") as f:
            json.dump(out, f, indent=1)
        os.replace(a.json + ".tmp", a.json)


if __name__ == "__main__":
    main()
