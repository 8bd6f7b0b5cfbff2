#!/usr/bin/env python3
"""Relax a Lamé sheet with the FvK relaxer (wrinkle.Relaxer), save the run
directory (the files of `wrinkle relax --out DIR`, with sheet.json and
run.json) and draw its figure with wrinkle.plot.run: the pattern seen from
above, zoomed to the wrinkled zone (Fig. 2A-D); m(r) against m_bar(r)
(Fig. 2E-H); ell_par/lambda, the buffer spacing, against Eq. 17 (Fig. 4B,
D); |Psi| with its defects; the energy history, titled converged or NOT
converged as the run ended; ring-averaged stresses against the TFT, the
residual tension-field state and the Lamé state.  `wrinkle plot DIR` draws
the same figure of any existing run without relaxing again.

Writes OUT/relax_pattern/ (the run), OUT/relax_pattern.png (the figure)
and OUT/relax_pattern.json (its numbers), and prints them.

    PYTHONPATH=python /usr/bin/python3 examples/relax_pattern.py --tau 6 \\
        --bond 30 --sqrt-bo-eps 0.03 --rout 12 --stretch 1e3 --seconds 300
"""
import argparse
import json
import os

import wrinkle
from wrinkle import plot
from wrinkle.rundir import json_ready


def parse(argv):
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    d = wrinkle.Params()      # the library's defaults (wr_params_default)
    ap.add_argument("--tau", type=float, default=6.0,
                    help="confinement gamma_in/gamma_out (default 6)")
    ap.add_argument("--bond", type=float, default=30.0,
                    help="Bond number K R_in^2/gamma_in (default 30)")
    e = ap.add_mutually_exclusive_group()
    e.add_argument("--eps", type=float,
                   help="bending B/(gamma_in R_in^2); or --sqrt-bo-eps")
    e.add_argument("--sqrt-bo-eps", type=float,
                   help="sqrt(Bo eps), eps = S^2/Bo (default 0.03)")
    ap.add_argument("--rout", type=float, default=12.0,
                    help="R_out/R_in (default 12)")
    ap.add_argument("--stretch", type=float, default=1e3,
                    help="Y/gamma_in (default 1e3)")
    ap.add_argument("--poisson", type=float, default=d.nu,
                    help="Poisson ratio nu (default %g, the library's)" % d.nu)
    ap.add_argument("--nr", type=int, default=120,
                    help="radial nodes (default 120; 0: the automatic grid "
                    "of wrinkle relax)")
    ap.add_argument("--ntheta", type=int, default=512,
                    help="angles (default 512; 0: automatic)")
    ap.add_argument("--seed", type=int, default=1, help="noise seed (1)")
    ap.add_argument("--max-steps", type=int, default=200000,
                    help="step cap (default 200000)")
    ap.add_argument("--seconds", type=float, default=300.0,
                    help="wall-clock cap in seconds (default 300); the run "
                    "stops earlier when force_inf <= 1e-4 and the relative "
                    "energy change over the last 1000 steps <= 1e-6")
    ap.add_argument("--out", default="out/examples",
                    help="output directory (default out/examples)")
    return ap.parse_args(argv)


def main(argv=None):
    a = parse(argv)
    bend = dict(eps=a.eps) if a.eps is not None else \
        dict(sqrt_bo_eps=0.03 if a.sqrt_bo_eps is None else a.sqrt_bo_eps)
    p = wrinkle.Params(tau=a.tau, bond=a.bond, rout=a.rout,
                       stretch=a.stretch, poisson=a.poisson, **bend)
    grid = {k: v for k, v in (("nr", a.nr), ("ntheta", a.ntheta)) if v}
    run_dir = os.path.join(a.out, "relax_pattern")
    with wrinkle.Relaxer(p, seed=a.seed, **grid) as rx:
        rx.run(max_steps=a.max_steps, max_seconds=a.seconds, progress=True)
        rx.save(run_dir, overwrite=True)
    summary = {}
    plot.run(run_dir, out=os.path.join(a.out, "relax_pattern.png"),
             summary=summary)
    plot.print_summary(summary)
    with open(os.path.join(a.out, "relax_pattern.json"), "w") as f:
        json.dump(json_ready(summary), f, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
