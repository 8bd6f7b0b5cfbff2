#!/usr/bin/python3
"""Relaxation protocols against a known lower state (docs/relax.md,
"Protocols"; `make check-slow`): at tau 5, Bo 20, sqrt(Bo eps) 0.03,
R_out 12, Y 1e3, nu 0.3 on the automatic grid (144 x 288), the imposed
m = 34 start of studies/relax_states.py (zeta = A(r) cos(34 theta) added to
seed 1's start, A = 2e-3 (1 - ((r-1)/(L-1))^2) for r < L, L =
wr_tft_extent_residual) relaxes below seed 1's state (docs/gl.md, set C).
Each protocol named on the command line runs from seed 1 with the default
stopping rule; prints energy, steps, wall and CPU seconds per protocol
(CPU: time.process_time, one thread unless OMP_NUM_THREADS says more).
With --check, exits 1 unless `lowest` ends at or below the m = 34 state.

    OMP_NUM_THREADS=1 /usr/bin/python3 studies/protocol_states.py --check \\
        seed ramp anneal multistart lowest
"""
import argparse
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "python"))
import wrinkle  # noqa: E402
from wrinkle import tft  # noqa: E402

P = wrinkle.Params(tau=5, bo=20, eps=0.03 ** 2 / 20, stretch=1e3, r_out=12,
                   nu=0.3)


def imposed(m, amp=2e-3):
    """The imposed-m start relaxed with the default stopping rule."""
    L = tft.extent_residual(P)
    rx = wrinkle.Relaxer(P, seed=1)
    s = rx.state()
    r, th = rx.radii, rx.theta
    prof = np.where(r < L, amp * (1 - ((r - 1) / (L - 1)) ** 2), 0.0)
    rx.set_state(s.u_r, s.u_theta, s.zeta + prof[:, None] *
                 np.cos(m * th[None, :]))
    c0 = time.process_time()
    res = rx.run()
    rx.close()
    return res, time.process_time() - c0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--check", action="store_true")
    ap.add_argument("protocols", nargs="*", default=["lowest"])
    a = ap.parse_args()
    ref, cpu = imposed(34)
    print("%-40s %-10s E %.12g  %6d steps  %7.1f s wall  %7.1f s CPU"
          % ("imposed m = 34", ref.run_status, ref.energy.total, ref.steps,
             ref.seconds, cpu), flush=True)
    bad = not ref.converged
    got = {}
    for spec in a.protocols:
        c0 = time.process_time()
        rx, res = wrinkle.run_protocol(P, spec, seed=1)
        cpu = time.process_time() - c0
        rx.close()
        got[spec] = res
        print("%-40s %-10s E %.12g  %6d steps  %7.1f s wall  %7.1f s CPU  "
              "(%+.3g vs m = 34)" % (res.protocol, res.run_status,
                                      res.energy.total, res.steps,
                                      res.seconds, cpu,
                                      res.energy.total - ref.energy.total),
              flush=True)
        for s in res.stages:
            print("    %-16s tau %-7.4g E %.12g %6d steps %6.1f s %s"
                  % (s.name, s.tau, s.energy, s.steps, s.seconds,
                     "converged" if s.converged else s.stop), flush=True)
        bad |= not res.converged
    if a.check:
        low = got.get("lowest")
        if low is None:
            print("protocol_states: --check needs the lowest protocol",
                  file=sys.stderr)
            return 2
        if not low.energy.total <= ref.energy.total:
            print("protocol_states: lowest ended %.3g above the m = 34 state"
                  % (low.energy.total - ref.energy.total), file=sys.stderr)
            return 1
        print("protocol_states: lowest is %.3g below the m = 34 state"
              % (ref.energy.total - low.energy.total))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
