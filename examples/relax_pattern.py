#!/usr/bin/env python3
"""Relax a Lamé sheet with the FvK relaxer and draw the figures of the
paper for it (Fig. 2 pattern seen from above, m(r) with m_bar(r), ell_par /
lambda with Eq. 17 (Fig. 4), |Psi| with its defects, energy convergence,
ring-averaged stresses against the TFT), with the printed comparison of
`make demo` (which runs the default case of this script).

    PYTHONPATH=python python3 examples/relax_pattern.py --tau 6 --bond 30 \\
        --sqrt-bo-eps 0.03 --rout 12 --seconds 120 --out out/examples
"""
import argparse
import json
import os

import demo  # examples/demo.py: the relaxation, analysis and figure


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tau", type=float, default=demo.RELAX_CASE["tau"])
    ap.add_argument("--bond", type=float, default=demo.RELAX_CASE["bo"])
    ap.add_argument("--sqrt-bo-eps", type=float,
                    default=demo.RELAX_CASE["sqrt_bo_eps"])
    ap.add_argument("--rout", type=float, default=demo.RELAX_CASE["r_out"])
    ap.add_argument("--stretch", type=float,
                    default=demo.RELAX_CASE["stretch"])
    ap.add_argument("--nr", type=int, default=120)
    ap.add_argument("--ntheta", type=int, default=512)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--seconds", type=float, default=120.0)
    ap.add_argument("--out", default="out/examples")
    a = ap.parse_args(argv)
    case = dict(tau=a.tau, bo=a.bond, sqrt_bo_eps=a.sqrt_bo_eps,
                r_out=a.rout, stretch=a.stretch, nu=0.3)
    summary = {"figure_name": "relax_pattern.png"}
    demo.relax_part(a.out, a.seconds, a.nr, a.ntheta, summary, case, a.seed)
    with open(os.path.join(a.out, "relax_pattern.json"), "w") as f:
        json.dump(summary, f, indent=1, default=float)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
