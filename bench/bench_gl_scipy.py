"""SciPy L-BFGS-B against libwrinkle's minimiser (gl.h wr_gl_minimize,
NLopt's L-BFGS) on the same functional: the C energy + exact gradient
(wr_gl_eval through the Python binding) is the objective of both, so the
comparison is minimiser against minimiser (bench/reference/bench_numpy.py
compares with SciPy on the NumPy reimplementation of the functional).

Problem, start field and energy target are those of bench/bench_gl_min.c
(read from $WR_BENCH_OUT/gl_min.json and its gl_min_psi0_<nr>x<nt>.npy):
grid [1, 3], default Lame parameters, carrier 104, default options,
slaved + 10% noise without its ring Nyquist modes; target E_t = E* + 1e-6
|E*| (E* the higher of the two C methods' final energies).  SciPy gets the
scaling of wr_gl_minimize without a preconditioner (x = Psi / psi_scale,
f = E / E_0, E_0 = U_nonlin(0)), memory maxcor = 10, no tolerances of its
own, and stops at the first evaluation with E <= E_t.  The ratio is
SciPy's time over the C time with the preconditioner (the default) and
without it.  Time to solution: wall and process CPU seconds, median of 3
runs (1 with WR_BENCH_QUICK=1).

    PYTHONPATH=python WRINKLE_LIBRARY=lib/libwrinkle.so \\
        /usr/bin/python3 bench/bench_gl_scipy.py

Writes $WR_BENCH_OUT/gl_scipy.json (default build/bench/out).
"""
import json
import os
import sys
from pathlib import Path

import numpy as np
import scipy

sys.path.insert(0, str(Path(__file__).resolve().parent / "reference"))
import wrinkle  # noqa: E402
from bench_numpy import OUT, QUICK, make, scipy_case  # noqa: E402


class CFunctional:
    """The C functional with the call signature scipy_run expects."""

    def __init__(self, gl):
        self.gl = gl
        self.grad = gl.grid.zeros()

    def energy(self, psi, gradient=True):
        if not gradient:
            e = self.gl.energy(psi)
            return (e.u_m, e.u_psi, e.u_nonlin, e.total), None
        e, g = self.gl.energy_and_gradient(psi, out=self.grad)
        return (e.u_m, e.u_psi, e.u_nonlin, e.total), g


def main():
    path = OUT / "gl_min.json"
    if not path.exists():
        print("bench_gl_scipy: no %s (run build/bench/bench_gl_min first)"
              % path, file=sys.stderr)
        return 1
    cmin = json.loads(path.read_text())
    runs = 1 if QUICK else 3
    rows = []
    print("SciPy L-BFGS-B on the C functional against wr_gl_minimize, time to "
          "the same energy (median of %d runs; C with and without its "
          "preconditioner)" % runs)
    print("%10s %10s %8s %10s %8s %10s %10s %10s %8s" % (
        "nr x nth", "scipy s", "evals", "C s", "C evals", "ratio",
        "cpu ratio", "ratio none", "reached"))
    for c in cmin["sizes"]:
        nr, nt = c["nr"], c["ntheta"]
        g, gl = make(nr, nt)
        t, tc, ev, reached, best = scipy_case(CFunctional(gl), gl, c, runs)
        ratio = t["median"] / c["seconds"]["median"]
        cratio = tc["median"] / c["cpu_seconds"]["median"] \
            if "cpu_seconds" in c else float("nan")
        rnone = t["median"] / c["seconds_none"]["median"] \
            if "seconds_none" in c else float("nan")
        print("%4dx%-5d %10.4g %8d %10.4g %8d %10.2f %10.2f %10.2f %8s" % (
            nr, nt, t["median"], ev["median"], c["seconds"]["median"],
            c["evaluations"]["median"], ratio, cratio, rnone, reached))
        rows.append(dict(nr=nr, ntheta=nt, E_target=c["E_target"],
                         scipy_seconds=t, scipy_cpu_seconds=tc,
                         scipy_evaluations=ev, reached=reached,
                         scipy_best_energy=best,
                         c_seconds=c["seconds"],
                         c_cpu_seconds=c.get("cpu_seconds"),
                         c_evaluations=c["evaluations"],
                         c_seconds_none=c.get("seconds_none"),
                         c_evaluations_none=c.get("evaluations_none"),
                         ratio_time=ratio, ratio_cpu=cratio,
                         ratio_time_none=rnone))
        gl.close()
        g.close()
    doc = dict(scipy_version=scipy.__version__, numpy_version=np.__version__,
               functional="C (wr_gl_eval via the Python binding)",
               preconditioner="C side: linear (default) and none; SciPy: "
               "none", minimize=rows)
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / "gl_scipy.json").write_text(json.dumps(doc, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
