#!/usr/bin/python3
"""Metastable states of one sheet for the GL energy test (docs/gl.md,
"The energy test"; issue 13): relaxes the same parameters from several
starts and saves each state as `wrinkle relax --out DIR` would
(checkpoint.wrc included, for `wrinkle gl --from DIR` and
studies/gl_energy_test.py).

Starts: `seed:S` (the relaxer's Lame start plus seeded noise of amplitude
--noise, as `wrinkle relax --seed S`) and `m:M` (the same start with
zeta = A(r) cos(M theta) imposed, A(r) = --amp (1 - ((r-1)/(L-1))^2) for
r < L, L the residual-compression extent wr_tft_extent_residual: a
defect-free pattern of M wrinkles, to find the defect-free state at
parameters where the seeded runs go defect-rich).  Every run stops only
when the force (--ftol) and the energy (--etol over 1000 steps) criteria
both hold.

    /usr/bin/python3 studies/relax_states.py --tau 5 --bond 20 \\
        --sqrt-bo-eps 0.03 --out DIR seed:1 seed:2 m:32 m:36

Writes DIR/<start>/ (fields, checkpoint.wrc, run.json with status, steps,
energy, class and m(r)); prints one line per state.  Exit 1 if a run does
not converge.
"""
import argparse
import json
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "python"))
import wrinkle  # noqa: E402
from wrinkle import analysis, case, relax, tft  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--tau", type=float, required=True)
    ap.add_argument("--bond", type=float, required=True)
    ap.add_argument("--sqrt-bo-eps", type=float, required=True)
    ap.add_argument("--stretch", type=float, default=1e3)
    ap.add_argument("--rout", type=float, default=12.0)
    ap.add_argument("--noise", type=float, default=1e-4)
    ap.add_argument("--amp", type=float, default=2e-3)
    ap.add_argument("--ftol", type=float, default=1e-6)
    ap.add_argument("--etol", type=float, default=1e-8)
    ap.add_argument("--max-steps", type=int, default=60000)
    ap.add_argument("--max-seconds", type=float, default=900.0)
    ap.add_argument("--out", required=True)
    ap.add_argument("starts", nargs="+")
    a = ap.parse_args()
    p = wrinkle.Params(tau=a.tau, bo=a.bond,
                       eps=a.sqrt_bo_eps ** 2 / a.bond, stretch=a.stretch,
                       r_out=a.rout, nu=0.3)
    L = tft.extent_residual(p)
    os.makedirs(a.out, exist_ok=True)
    bad = 0
    for st in a.starts:
        kind, _, val = st.partition(":")
        if kind not in ("seed", "m") or not val.isdigit():
            print("relax_states: start %r is not seed:S or m:M" % st,
                  file=sys.stderr)
            return 2
        seed = int(val) if kind == "seed" else 1
        rx = relax.Relaxer(p, seed=seed, zeta_noise=a.noise)
        if kind == "m":
            s = rx.state()
            r = rx.radii
            th = rx.theta
            prof = np.where(r < L, a.amp * (1 - ((r - 1) / (L - 1)) ** 2), 0.0)
            z = prof[:, None] * np.cos(int(val) * th[None, :])
            rx.set_state(s.u_r, s.u_theta, z + s.zeta)
        res = rx.run(max_steps=a.max_steps, max_seconds=a.max_seconds,
                     ftol=a.ftol, etol=a.etol, require_both=True)
        d = os.path.join(a.out, st.replace(":", "-"))
        rx.save(d, overwrite=True)
        z = rx.zeta
        # the case's measures and class (wr_case_measure: the summary over
        # the rings r <= L_measured, at least 2)
        cm = case.measure(rx)
        sm = cm.summary
        n = cm.n_summary or rx.nr
        with analysis.Analysis(rx.radii[:n], rx.ntheta,
                               **analysis.params_for_sheet(p)) as an:
            wn = an.wrinkle_number(z[:n])
        info = dict(start=st, status=res.status_name, converged=res.converged,
                    steps=res.steps, seconds=res.seconds,
                    energy=res.energy.total, force_inf=res.force_inf,
                    energy_change=res.energy_change,
                    cls=str(sm.pattern), n_defects=int(sm.n_defects),
                    m_min=float(np.nanmin(wn.m_acf)),
                    m_max=float(np.nanmax(wn.m_acf)),
                    L_measured=float(cm.L_measured))
        json.dump(info, open(os.path.join(d, "run.json"), "w"), indent=1)
        print("%-8s %-10s steps %6d  E %.13g  dE/E %.2g  |F| %.2g  %s, %d "
              "defects, m %.4g..%.4g" % (st, res.status_name, res.steps,
                                          res.energy.total, res.energy_change,
                                          res.force_inf, info["cls"],
                                          info["n_defects"], info["m_min"],
                                          info["m_max"]), flush=True)
        bad += not res.converged
        rx.close()
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
