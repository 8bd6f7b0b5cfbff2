"""NumPy/SciPy side of the libwrinkle benchmarks (run by scripts/bench.sh
after the C programs): the GL energy + gradient of gl_numpy.py against the
C library's wr_gl_eval (called through the Python binding, interleaved in
the same process so that machine load affects both alike; ctypes adds a
few microseconds per call), their agreement, and the time for
scipy.optimize.minimize(method="L-BFGS-B") on the NumPy functional to reach
the energy target of bench/bench_gl_min.c from the same start field.

Same problem as bench/bench_gl_floor.c: grid [1, 3], default Lame
parameters, carrier 104, default options, Psi = slaved + 10% noise (seed
1), FFTW_MEASURE plans.

SciPy is given the same variable and energy scaling as wr_gl_minimize
(x = Psi / psi_scale, f = E / E_0 with E_0 = U_nonlin(0); gl.h), the same
memory (maxcor = 10), no tolerances of its own (ftol = gtol = 0) and is
stopped at the first evaluation with E <= E_t.

Writes $WR_BENCH_OUT/numpy.json (default build/bench/out).
"""
import json
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np
import scipy
import scipy.optimize

# The independent NumPy functional is the tests' reference (tests/python/reference/).
sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tests" / "python" / "reference"))
import wrinkle  # noqa: E402
from gl_numpy import from_binding  # noqa: E402

QUICK = os.environ.get("WR_BENCH_QUICK") == "1"
OUT = Path(os.environ.get("WR_BENCH_OUT") or "build/bench/out")
SIZES = [(64, 256), (128, 512), (256, 1024), (512, 2048)]


def stat(v):
    return dict(median=statistics.median(v), min=min(v), max=max(v),
                runs=len(v))


def make(nr, nt):
    g = wrinkle.gl.Grid(nr=nr, ntheta=nt, r_min=1.0, r_max=3.0,
                        plan_measure=True)
    # the published prefactors and the ring-averaged hoop term: the NumPy
    # functional implements them (not the library's default nonlocal hoop
    # term, which GLNumpy refuses), and the benchmark problem is the one of
    # earlier results (bench_common.h)
    gl = wrinkle.gl.GL(g, wrinkle.Params.default(), carrier=104, hoop="ring",
                       **wrinkle.gl.published_prefactors())
    return g, gl


def per_call(fn, tmin):
    """(wall, process CPU) seconds per call of fn, over enough calls to
    last about tmin.  Both sides are single-threaded, so the CPU time is
    the time on an otherwise idle core (less sensitive to machine load)."""
    t0 = time.perf_counter()
    fn()
    t1 = time.perf_counter() - t0
    calls = max(2, int(tmin / max(t1, 1e-9)) + 1)
    c0, t0 = time.process_time(), time.perf_counter()
    for _ in range(calls):
        fn()
    return ((time.perf_counter() - t0) / calls,
            (time.process_time() - c0) / calls)


def bench_eval(runs, tmin):
    rows = []
    print("GL energy+gradient: NumPy (numpy.fft) against the C library "
          "(median of %d interleaved runs)" % runs)
    print("%10s %12s %12s %8s %10s %12s %12s" % (
        "nr x nth", "numpy s", "C s", "ratio", "cpu ratio", "rel dE",
        "rel dgrad"))
    for nr, nt in SIZES[: 2 if QUICK else 4]:
        g, gl = make(nr, nt)
        psi = gl.init_slaved() + gl.init_random(0.1 * gl.psi_scale, seed=1)
        ref = from_binding(gl)
        out = g.zeros()
        ec, gc = gl.energy_and_gradient(psi)
        en, gn = ref.energy(psi)
        de = max(abs(a - b) / abs(a) for a, b in zip(ec, en))
        dg = float(np.max(np.abs(gc - gn)) / np.max(np.abs(gc)))
        tn, tc = [], []
        for _ in range(runs):
            tn.append(per_call(lambda: ref.energy(psi), tmin))
            tc.append(per_call(lambda: gl.energy_and_gradient(psi, out),
                               tmin))
        sn, sc = stat([t[0] for t in tn]), stat([t[0] for t in tc])
        snc, scc = stat([t[1] for t in tn]), stat([t[1] for t in tc])
        ratio = sn["median"] / sc["median"]
        print("%4dx%-5d %12.4g %12.4g %8.1f %10.1f %12.2g %12.2g"
              % (nr, nt, sn["median"], sc["median"], ratio,
                 snc["median"] / scc["median"], de, dg))
        rows.append(dict(nr=nr, ntheta=nt, numpy_eval_grad_s=sn,
                         c_eval_grad_s=sc, speedup=ratio,
                         numpy_eval_grad_cpu_s=snc, c_eval_grad_cpu_s=scc,
                         speedup_cpu=snc["median"] / scc["median"],
                         max_rel_diff_energy=de, max_rel_diff_gradient=dg))
        gl.close()
        g.close()
    return rows


class Reached(Exception):
    pass


def scipy_run(ref, psi0, xs, es, etarget, maxfun):
    """One L-BFGS-B run; (seconds, evaluations, best energy, reached)."""
    shape = psi0.shape
    state = dict(n=0, best=np.inf)

    def fun(x):
        psi = (x * xs).view(np.complex128).reshape(shape)
        (_, _, _, e), g = ref.energy(psi)
        state["n"] += 1
        state["best"] = min(state["best"], e)
        if e <= etarget:
            raise Reached
        return e / es, g.reshape(-1).view(np.float64) * (xs / es)

    x0 = (psi0 / xs).reshape(-1).view(np.float64).copy()
    c0, t0 = time.process_time(), time.perf_counter()
    reached = False
    try:
        scipy.optimize.minimize(fun, x0, jac=True, method="L-BFGS-B",
                                options=dict(maxcor=10, ftol=0.0, gtol=0.0,
                                             maxiter=10 * maxfun,
                                             maxfun=maxfun, maxls=20))
    except Reached:
        reached = True
    return (time.perf_counter() - t0, state["n"], state["best"], reached,
            time.process_time() - c0)


def scipy_case(ref, gl, c, runs):
    """SciPy from the start and to the target of one gl_min.json size c, with
    the scaling of wr_gl_minimize (x = Psi / psi_scale, f = E / E_0,
    E_0 = U_nonlin(0)): medians of runs runs as (seconds, cpu seconds,
    evaluations) stats, whether every run reached the target, and the best
    energy seen."""
    psi0 = np.load(c["start_npy"])
    xs = gl.psi_scale
    es = ref.energy(np.zeros_like(psi0), gradient=False)[0][2]
    es = es if es > 0 else 1.0
    res = [scipy_run(ref, psi0, xs, es, c["E_target"], 20000)
           for _ in range(runs)]
    return (stat([r[0] for r in res]), stat([r[4] for r in res]),
            stat([r[1] for r in res]), all(r[3] for r in res),
            min(r[2] for r in res))


def bench_min(runs):
    path = OUT / "gl_min.json"
    if not path.exists():
        print("no %s: skipping the SciPy minimisation" % path)
        return []
    cmin = json.loads(path.read_text())
    rows = []
    print("SciPy L-BFGS-B on the NumPy functional to the same target "
          "(median of %d runs)" % runs)
    print("%10s %10s %8s %12s %10s %8s %10s %8s" % (
        "nr x nth", "scipy s", "evals", "C s", "C evals", "ratio",
        "cpu ratio", "reached"))
    for c in cmin["sizes"]:
        nr, nt = c["nr"], c["ntheta"]
        g, gl = make(nr, nt)
        t, tcpu, ev, reached, best = scipy_case(from_binding(gl), gl, c, runs)
        ratio = t["median"] / c["seconds"]["median"]
        print("%4dx%-5d %10.4g %8d %12.4g %10d %8.1f %10.1f %8s"
              % (nr, nt, t["median"], ev["median"], c["seconds"]["median"],
                 c["evaluations"]["median"], ratio,
                 tcpu["median"] / c["cpu_seconds"]["median"], reached))
        rows.append(dict(nr=nr, ntheta=nt, E_target=c["E_target"],
                         scipy_seconds=t, scipy_evaluations=ev,
                         scipy_best_energy=best,
                         reached=reached, c_seconds=c["seconds"],
                         c_evaluations=c["evaluations"],
                         speedup_time_to_solution=ratio,
                         scipy_cpu_seconds=tcpu,
                         c_cpu_seconds=c.get("cpu_seconds"),
                         speedup_time_to_solution_cpu=(
                             tcpu["median"] / c["cpu_seconds"]["median"]
                             if "cpu_seconds" in c else None)))
        gl.close()
        g.close()
    return rows


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    runs = 3 if QUICK else 7
    ev = bench_eval(runs, 0.05 if QUICK else 0.3)
    mn = bench_min(1 if QUICK else 3)
    doc = dict(numpy_version=np.__version__, scipy_version=scipy.__version__,
               python_version=sys.version.split()[0],
               numpy_fft="numpy.fft (pocketfft)", eval=ev, minimize=mn)
    (OUT / "numpy.json").write_text(json.dumps(doc, indent=1) + "\n")


if __name__ == "__main__":
    main()
