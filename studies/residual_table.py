#!/usr/bin/python3
"""Relaxed defect-free sheets against the residual tension-field state
(include/wrinkle/residual.h; docs/theory.md Sec. 8.1; physics.md 9.2).

Each sheet (R_out = 12, Y/gamma_in = 1e3, nu = 0.3) is relaxed with the FvK
relaxer from its Lame start plus seeded noise and an imposed pattern of M
wrinkles, zeta = amp (1 - ((r-1)/(L-1))^2) cos(M theta) for r < L (L the
residual extent; the `m:M` start of studies/relax_states.py), until the
force (1e-6) and the relative energy change (1e-8 over 1000 steps)
criteria both hold.  Its wrinkle number m is measured (wr_analysis: the
autocorrelation m(r) over the rings inside the measured extent; a
defect-free sheet has one m), and the residual state for that m gives
E_res.  Printed per sheet: E_FvK - U_dom against E_res - U_dom (U_dom =
U_dom_exact of the finite annulus, wr_tft_energies_eval), their
difference E_FvK - E_res, and term by term: bending + substrate against
int s Phi^2 dA, stretching + boundary work - U_dom against
U_stretch - W - U_dom; the measured extent against L_res.

    /usr/bin/python3 studies/residual_table.py [--json FILE] [--only K,...]

Exit 1 if a run does not converge.
"""
import argparse
import json
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "python"))
import wrinkle  # noqa: E402
from wrinkle import analysis, relax, tft  # noqa: E402

# (tau, Bo, sqrt(Bo eps), imposed m): physics.md 9.2's two sets and
# neighbours; m near m_bar(1.35) = 1.35 sqrt(Bo / sqrt(Bo eps)).
SHEETS = [
    (5.0, 12.0, 0.03, 27), (5.0, 12.0, 0.03, 26),
    (4.5, 6.0, 0.02, 24), (4.5, 6.0, 0.02, 22),
    (5.0, 8.0, 0.03, 22), (4.5, 6.0, 0.03, 19),
    (5.5, 10.0, 0.03, 25),
]


def measure(rx, p):
    """Measured extent, class, defects and wrinkle numbers of a relaxed
    sheet (as studies/relax_states.py)."""
    z = rx.zeta
    ap = analysis.params_for_sheet(p)
    with analysis.Analysis(rx.radii, rx.ntheta, **ap) as an:
        ext = an.extent(z)
    n = (max(2, int(np.searchsorted(rx.radii, ext.L_measured, side="right")))
         if np.isfinite(ext.L_measured) else rx.nr)
    with analysis.Analysis(rx.radii[:n], rx.ntheta, **ap) as an:
        sm = an.summarize(z[:n])
        wn = an.wrinkle_number(z[:n])
    m = wn.m_acf[np.isfinite(wn.m_acf)]
    return dict(L_measured=float(ext.L_measured), cls=str(sm.pattern),
                n_defects=int(sm.n_defects), m_median=float(np.median(m)),
                m_min=float(m.min()), m_max=float(m.max()))


def one(tau, bo, sbe, m_imp, a):
    p = wrinkle.Params(tau=tau, bo=bo, eps=sbe ** 2 / bo, stretch=1e3,
                       r_out=12.0, nu=0.3)
    L = tft.extent_residual(p)
    rx = relax.Relaxer(p, seed=1, zeta_noise=1e-4)
    s = rx.state()
    r, th = rx.radii, rx.theta
    prof = np.where(r < L, a.amp * (1 - ((r - 1) / (L - 1)) ** 2), 0.0)
    rx.set_state(s.u_r, s.u_theta,
                 s.zeta + prof[:, None] * np.cos(m_imp * th[None, :]))
    res = rx.run(max_steps=a.max_steps, max_seconds=a.max_seconds,
                 ftol=1e-6, etol=1e-8, require_both=True)
    info = measure(rx, p)
    grid = (rx.nr, rx.ntheta)
    rx.close()
    m = int(round(info["m_median"]))
    st = tft.residual(p, m=m)
    ud = tft.energies(p).u_dom_exact
    e = res.energy
    return dict(tau=tau, Bo=bo, sqrt_bo_eps=sbe, m_imposed=m_imp, m=m,
                grid=grid, status=res.status_name, converged=res.converged,
                steps=res.steps, seconds=res.seconds,
                force_inf=res.force_inf, energy_change=res.energy_change,
                E_fvk=e.total, U_dom=ud, E_res=st.energy, L_res=st.L,
                fvk_minus_udom=e.total - ud, res_minus_udom=st.energy - ud,
                fvk_bend_sub=e.bend + e.substrate, res_slaved=st.e_slaved,
                fvk_str_bd_minus_udom=e.stretch + e.boundary - ud,
                res_str_bd_minus_udom=st.u_stretch + st.e_boundary - ud,
                **info)


HEAD = ("%-16s %4s %-11s %-11s %5s %6s %6s | %10s %10s %10s %6s | %10s %10s "
        "| %10s %10s | %6s %6s")


def row(d):
    cfg = "%g %g %g" % (d["tau"], d["Bo"], d["sqrt_bo_eps"])
    mm = "%.2f-%.2f" % (d["m_min"], d["m_max"])
    return (("%-16s %4d %-11s %-11s %5d %6d %6.0f | %10.4e %10.4e %10.3e "
             "%6.3f | %10.4e %10.4e | %10.4e %10.4e | %6.4f %6.4f")
            % (cfg, d["m"], mm, d["cls"], d["n_defects"], d["steps"],
               d["seconds"], d["fvk_minus_udom"], d["res_minus_udom"],
               d["E_fvk"] - d["E_res"],
               d["res_minus_udom"] / d["fvk_minus_udom"], d["fvk_bend_sub"],
               d["res_slaved"], d["fvk_str_bd_minus_udom"],
               d["res_str_bd_minus_udom"], d["L_measured"], d["L_res"]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--amp", type=float, default=2e-3)
    ap.add_argument("--max-steps", type=int, default=200000)
    ap.add_argument("--max-seconds", type=float, default=400.0)
    ap.add_argument("--only", default="", help="indices into SHEETS")
    ap.add_argument("--json", default="")
    a = ap.parse_args()
    idx = ([int(k) for k in a.only.split(",")] if a.only
           else range(len(SHEETS)))
    print("R_out 12, Y/gamma_in 1e3, nu 0.3; ftol 1e-6, etol 1e-8 (both); "
          "energies in gamma_in R_in^2, U_dom = U_dom_exact")
    print(HEAD % ("tau Bo sqrtBoe", "m", "m(r) range", "class", "defs",
                  "steps", "sec", "E_FvK-Ud", "E_res-Ud", "E_FvK-Eres",
                  "ratio", "bend+sub", "int sPhi2", "str+bd-Ud", "res s+b-Ud",
                  "L_meas", "L_res"), flush=True)
    out, bad, t0 = [], 0, time.time()
    for k in idx:
        d = one(*SHEETS[k], a)
        out.append(d)
        bad += not d["converged"]
        print(row(d) + ("" if d["converged"] else "  NOT CONVERGED: "
                        + d["status"]), flush=True)
    print("total %.0f s wall" % (time.time() - t0))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(out, f, indent=1)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
