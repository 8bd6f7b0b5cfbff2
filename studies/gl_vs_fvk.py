#!/usr/bin/python3
"""Mesostructure of the GL minimiser's best state against the relaxed FvK
pattern at the same parameters (docs/gl.md, "GL against FvK"; issue 13).

For each relaxed run directory (checkpoint.wrc of `wrinkle relax --out` or
studies/relax_states.py) over the wrinkled rings r <= L_measured:
  FvK   the demodulated zeta (wrinkle.gl.from_relax, the run's own carrier)
        and its GL energy;
  local the GL minimum reached from that field (preconditioned L-BFGS);
  best  the lowest of a multistart from the slaved amplitude plus noise
        (--starts K, --start-noise A) and of the local minimum;
and for each the winding range (m(r) = m_a + winding), the number of GL
defects (plaquettes of net winding, wr_gl_defects) and the median
modulation length ell_par/lambda (lambda = 2 pi r / m_bar) over the rings
whose modulation contrast is at least 0.1, the rule of `wrinkle gl`.

    /usr/bin/python3 studies/gl_vs_fvk.py [--background tft|relax]
        [--starts 4] [--start-noise 0.3] [--max-evals 3000] [--json] DIR ...
"""
import argparse
import json
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "python"))
from wrinkle import analysis, gl, relax, scales  # noqa: E402


def describe(grid, f, psi, p):
    w = np.asarray(f.winding(psi), dtype=float)
    m = f.carrier + w
    d = f.defects(psi)
    mod = f.modulation_length(psi)
    lam = 2 * math.pi / scales.m_bar(p, grid.radii) * grid.radii
    ell = np.asarray(mod.ell, dtype=float) / lam
    # the CLI's rule: no length below contrast 0.1 (WR_GL_MIN_CONTRAST)
    ok = np.isfinite(ell) & (np.asarray(mod.contrast, dtype=float) >= 0.1)
    e = f.energy(psi)
    return dict(energy=e.total, U_m=e.u_m, U_psi=e.u_psi, U_nonlin=e.u_nonlin,
                m_min=float(m.min()), m_max=float(m.max()),
                defects=int(len(d)),
                ell_par_over_lambda_median=float(np.median(ell[ok]))
                if ok.any() else None, rings_with_length=int(ok.sum()))


def one(d, a):
    rx = relax.Relaxer.from_checkpoint(os.path.join(d, "checkpoint.wrc"))
    p = rx.params
    z = rx.zeta
    ap = analysis.params_for_sheet(p)
    with analysis.Analysis(rx.radii, rx.ntheta, **ap) as an:
        L = an.extent(z).L_measured
    if not math.isfinite(L):
        rx.close()
        return dict(dir=d, flat=True)
    g, f, psi, info = gl.from_relax(rx, rmax=L, background=a.background)
    out = dict(dir=d, carrier=info.carrier, L_measured=L,
               fvk=describe(g, f, psi, p))
    loc = f.minimize(psi, max_evals=a.max_evals)
    out["local"] = dict(describe(g, f, loc.psi, p), status=loc.status_name,
                        evaluations=loc.evaluations)
    start = f.init_slaved()
    best = f.minimize(start, max_evals=a.max_evals, starts=a.starts,
                      start_noise=a.start_noise)
    bpsi, bres, src = best.psi, best, "multistart"
    if loc.energy.total < best.energy.total:
        bpsi, bres, src = loc.psi, loc, "local"
    out["best"] = dict(describe(g, f, bpsi, p), status=bres.status_name,
                       from_=src, evaluations=best.evaluations)
    f.close()
    g.close()
    rx.close()
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--background", default="tft", choices=("tft", "relax"))
    ap.add_argument("--starts", type=int, default=4)
    ap.add_argument("--start-noise", type=float, default=0.3)
    ap.add_argument("--max-evals", type=int, default=3000)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("dirs", nargs="+")
    a = ap.parse_args()
    res = [one(d, a) for d in a.dirs]
    if a.json:
        print(json.dumps(res, indent=1))
        return 0
    for r in res:
        if r.get("flat"):
            print("%s: flat" % r["dir"])
            continue
        print("%s (carrier %d, rings r <= %.3f):" % (r["dir"], r["carrier"],
                                                    r["L_measured"]))
        for k in ("fvk", "local", "best"):
            s = r[k]
            ell = s["ell_par_over_lambda_median"]
            print("  %-5s E_GL %.6e  m %5.1f..%5.1f  defects %3d  "
                  "ell/lambda %s%s" % (
                      k, s["energy"], s["m_min"], s["m_max"], s["defects"],
                      "%.2f" % ell if ell is not None else "null",
                      "  (%s, %d evals)" % (s["status"], s["evaluations"])
                      if "status" in s else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
