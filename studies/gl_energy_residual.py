#!/usr/bin/python3
"""The GL energy test on the residual tension-field background (docs/gl.md,
"The energy test on the residual state"; physics.md Sec. 9.2-9.3).

The residual state (include/wrinkle/residual.h) at a sheet's measured
wrinkle number m prices the axisymmetric part of a relaxed defect-free
sheet: stretching and boundary work of the state with hoop stress -s(r) and
the bending and substrate energy of slaved wrinkles, int s Phi^2 dA (which
holds C_bar and the U_m of a uniform m).  What the GL corrections U_psi +
U_nonlin must explain is the remainder E_FvK - E_res.  Each sheet
(R_out = 12, Y/gamma_in = 1e3, nu = 0.3, the relaxer's defaults, imposed m
as in studies/residual_table.py, force 1e-6 and relative energy change
1e-8) is saved to WORK/<name>; Psi is its zeta demodulated at the carrier
m on the relaxer's radii in [1, 1.05 L_measured]; the GL background is the
residual state at those radii (sigma_rr, Phi^2, |sigma_tt| = s(r) in the
zone, m_bar = m).  Printed per sheet: E_FvK - E_res and, for each hoop
form (exact hoop strain, no shear term, exact U_m) and U_psi prefactor,
U_psi + U_nonlin and its ratio to E_FvK - E_res.

    /usr/bin/python3 studies/gl_energy_residual.py [--work DIR] [--json FILE]
"""
import argparse
import json
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "python"))
sys.path.insert(0, HERE)
import wrinkle  # noqa: E402
from wrinkle import gl, relax, tft  # noqa: E402
from gl_response import relaxed  # noqa: E402
from residual_table import measure  # noqa: E402

# (name, tau, Bo, sqrt(Bo eps), imposed m)
SHEETS = [
    ("A", 4.5, 6.0, 0.02, 24), ("B", 5.0, 12.0, 0.03, 27),
    ("C", 5.5, 10.0, 0.03, 25), ("D", 4.5, 6.0, 0.03, 19),
    ("E", 5.0, 12.0, 0.02, 33), ("F", 5.0, 8.0, 0.03, 22),
    ("G", 4.5, 2.0, 0.01, 19), ("H", 5.0, 3.0, 0.01, 23),
]
FORMS = [(h, p) for h in ("ring", "pointwise", "nonlocal")
         for p in ("si", "eq16")]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--work", default="gl-response-runs")
    ap.add_argument("--json", default="")
    a = ap.parse_args()
    out = []
    print("E_FvK - E_res against U_psi + U_nonlin on the residual background "
          "(exact hoop strain, no shear term, exact U_m)")
    print("%-5s %-16s %4s %-12s %10s | %s" % (
        "sheet", "tau Bo sqrtBoe", "m", "class", "E_FvK-Eres",
        " ".join("%18s" % ("%s/%s" % f) for f in FORMS)))
    for name, tau, bo, sbe, m_imp in SHEETS:
        t0 = time.time()
        path = os.path.join(a.work, name)
        relaxed(tau, bo, sbe, m_imp, path)
        with relax.Relaxer.from_checkpoint(
                os.path.join(path, "checkpoint.wrc")) as rx:
            p = rx.params
            info = measure(rx, p)
            m = int(round(info["m_median"]))
            e_fvk = rx.energy().total
            res = tft.residual(p, m=m)
            rmax = 1.05 * info["L_measured"]
            g, g0, psi, dm = gl.from_relax(rx, rmax=rmax, carrier=m)
        with g, g0:
            r = g.radii
            st = tft.residual(p, m=m, r=r)
            stt = np.where(st.zone, st.s, np.abs(st.sigma_tt))
            bg = dict(B=p.eps, K=p.bo, Y=p.stretch, sigma_rr=st.sigma_rr,
                      phi2=st.phi2, sigma_tt_abs=stt, m_bar=float(m),
                      nu=p.nu, r_out=p.r_out)
            terms = {}
            for hoop, pp in FORMS:
                with gl.GL.from_background(g, bg, m, hoop=hoop,
                                           hoop_strain="exact",
                                           shear="none", um_form="exact",
                                           psi_prefactor=pp) as f:
                    e = f.energy(psi)
                    terms["%s/%s" % (hoop, pp)] = dict(
                        U_m=e.u_m, U_psi=e.u_psi, U_nonlin=e.u_nonlin)
        rem = e_fvk - res.energy
        d = dict(sheet=name, tau=tau, Bo=bo, sqrt_bo_eps=sbe, m=m,
                 cls=info["cls"], n_defects=info["n_defects"],
                 L_measured=info["L_measured"], L_res=res.L, E_fvk=e_fvk,
                 E_res=res.energy, remainder=rem, carrier=dm.carrier,
                 captured=dm.captured, gl_grid=[len(r), g.ntheta],
                 terms=terms, seconds=time.time() - t0)
        out.append(d)
        print("%-5s %-16s %4d %-12s %10.4e | %s" % (
            name, "%g %g %g" % (tau, bo, sbe), m, info["cls"], rem,
            " ".join("%9.3e %7.3f" % (
                t["U_psi"] + t["U_nonlin"],
                (t["U_psi"] + t["U_nonlin"]) / rem)
                for t in (terms["%s/%s" % f] for f in FORMS))))
        sys.stdout.flush()
    if a.json:
        with open(a.json + ".tmp", "w") as fh:
            json.dump(out, fh, indent=1)
        os.replace(a.json + ".tmp", a.json)


if __name__ == "__main__":
    main()
