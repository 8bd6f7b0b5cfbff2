"""Merge the benchmark outputs of build/bench/out/*.json (bench/bench_*.c
and bench/reference/bench_numpy.py) with a description of the machine
into bench/results.json, and print the results table with the targets of
the benchmark issue (docs/bench.md explains each figure).

    python3 bench/collect.py [--out bench/results.json] [--markdown F]

--markdown writes the same table (and the targets) as Markdown to F, for
docs/bench.md.

The environment of scripts/bench.sh supplies WR_BENCH_LOAD_START (the
/proc/loadavg line before the run) and WR_BENCH_T0 (its start, Unix
seconds).
"""
import argparse
import datetime
import json
import os
import platform
import re
import subprocess
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def sh(*cmd):
    try:
        return subprocess.run(cmd, capture_output=True, text=True,
                              check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return None


def machine():
    cpu, fam, model, simd = None, None, None, []
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            k, _, v = (x.strip() for x in line.partition(":"))
            if k == "model name" and cpu is None:
                cpu = v
            elif k == "cpu family" and fam is None:
                fam = v
            elif k == "model" and model is None:
                model = v
            elif k == "flags" and not simd:
                simd = [f for f in ("sse2", "avx", "avx2", "fma", "avx512f")
                        if f in v.split()]
        mem = re.search(r"MemTotal:\s+(\d+)",
                        Path("/proc/meminfo").read_text())
        mem = int(mem.group(1)) * 1024 if mem else None
    except OSError:
        mem = None
    cc = sh(os.environ.get("CC", "cc"), "--version")
    cache = {}
    for idx in Path("/sys/devices/system/cpu/cpu0/cache").glob("index*"):
        try:
            lvl = (idx / "level").read_text().strip()
            typ = (idx / "type").read_text().strip()
            cache["L%s %s" % (lvl, typ.lower())] = \
                (idx / "size").read_text().strip()
        except OSError:
            pass
    if not cache:  # no sysfs (containers): getconf
        for k, lab in (("LEVEL1_DCACHE_SIZE", "L1 data"),
                       ("LEVEL2_CACHE_SIZE", "L2 unified"),
                       ("LEVEL3_CACHE_SIZE", "L3 unified")):
            v = sh("getconf", k)
            if v and v.isdigit() and int(v) > 0:
                cache[lab] = "%dK" % (int(v) // 1024)
    versions = {k: sh("pkg-config", "--modversion", k)
                for k in ("fftw3", "nlopt", "gsl", "zlib")}
    vh = (ROOT / "include/wrinkle/version.h").read_text()
    ver = ".".join(re.search(r"WR_VERSION_%s (\d+)" % k, vh).group(1)
                   for k in ("MAJOR", "MINOR", "PATCH"))
    return dict(
        cpu_model=cpu, cpu_family=fam, cpu_model_number=model, simd=simd,
        logical_cpus=os.cpu_count(), memory_bytes=mem,
        caches=dict(sorted(cache.items())),
        kernel=platform.release(), os=platform.platform(),
        compiler=cc.splitlines()[0] if cc else None,
        flags=dict(library="-std=c11 -O2 -fopenmp (Makefile OPT)",
                   bench="-std=c11 -O3 -fopenmp"),
        library_versions=versions, libwrinkle=ver,
        git_commit=sh("git", "-C", str(ROOT), "rev-parse", "HEAD"),
        git_dirty=bool(sh("git", "-C", str(ROOT), "status", "--porcelain",
                          "--untracked-files=no")),
        date=datetime.datetime.now(datetime.timezone.utc).isoformat(
            timespec="seconds"),
        load_start=os.environ.get("WR_BENCH_LOAD_START"),
        load_end=Path("/proc/loadavg").read_text().strip())


def load(out, name):
    p = out / ("%s.json" % name)
    return json.loads(p.read_text()) if p.exists() else None


def fmt(s, unit="", scale=1.0, prec=4):
    if s is None:
        return "n/a"
    if isinstance(s, dict):
        return "%.*g%s [%.*g, %.*g]" % (prec, s["median"] * scale, unit,
                                        prec, s["min"] * scale, prec,
                                        s["max"] * scale)
    return "%.*g%s" % (prec, s * scale, unit)


def floor_of(res, nr, nt):
    for s in (res.get("gl_floor") or {}).get("sizes", []):
        if (s["nr"], s["ntheta"]) == (nr, nt):
            return s
    return None


def table(res):
    rows, targets = [], []
    f = res.get("gl_floor")
    if f:
        for s in f["sizes"]:
            n = "%dx%d" % (s["nr"], s["ntheta"])
            rows.append(("GL eval+grad %s" % n, fmt(s["eval_grad_s"], " s")))
            rows.append(("  ns per grid point",
                         fmt(s["eval_grad_ns_per_point"], "", prec=3)))
            rows.append(("  FFT floor (4 FFTs)",
                         fmt(s["fft_floor_grad_s"], " s")))
            rows.append(("  eval / floor", fmt(s["ratio_grad"], "x", prec=3)))
            if "ratio_grad_cpu" in s:
                rows.append(("  eval / floor in CPU time",
                             fmt(s["ratio_grad_cpu"], "x", prec=3)))
            if (s["nr"], s["ntheta"]) == (256, 1024):
                targets.append(("GL eval within 2x of FFT floor at 256x1024",
                                s["ratio_grad"], "<= 2", s["ratio_grad"] <= 2))
        t = f["threads"]
        rows.append(("GL eval 1 thread 256x1024 (%s waiting)"
                     % t.get("wait_policy", "default"),
                     fmt(t["eval_grad_1_s"], " s")))
        rows.append(("GL eval 2 threads", fmt(t["eval_grad_2_s"], " s")))
        rows.append(("  speed-up (FFT floor: %.2fx)" % t["speedup_floor"],
                     fmt(t["speedup_eval"], "x", prec=3)))
        if "speedup_control" in t:
            rows.append(("  control: trivially parallel loop",
                         "%.3gx" % t["speedup_control"]))
        targets.append(("2-thread speed-up, GL evaluation", t["speedup_eval"],
                        ">= 1.6", t["speedup_eval"] >= 1.6))
        tp = res.get("gl_floor_threads_active")
        if tp:
            tp = tp["threads"]
            rows.append(("  with OMP_WAIT_POLICY=active", "%s / %s: %.3gx"
                         % (fmt(tp["eval_grad_1_s"], " s"),
                            fmt(tp["eval_grad_2_s"], " s"),
                            tp["speedup_eval"])))
    npy = res.get("numpy")
    if npy:
        for s in npy["eval"]:
            n = "%dx%d" % (s["nr"], s["ntheta"])
            rows.append(("NumPy eval+grad %s" % n,
                         fmt(s["numpy_eval_grad_s"], " s")))
            rows.append(("  C (same process) / speed-up",
                         "%s / %.3gx" % (fmt(s["c_eval_grad_s"], " s"),
                                         s["speedup"])))
            if "speedup_cpu" in s:
                rows.append(("  speed-up in CPU time",
                             "%.3gx" % s["speedup_cpu"]))
            fl = floor_of(res, s["nr"], s["ntheta"])
            if fl:
                rows.append(("  NumPy / C FFT floor (best possible)",
                             "%.3gx" % (s["numpy_eval_grad_s"]["median"] /
                                        fl["fft_floor_grad_s"]["median"])))
            rows.append(("  agreement (energy, gradient)",
                         "%.1e, %.1e" % (s["max_rel_diff_energy"],
                                         s["max_rel_diff_gradient"])))
        if npy["eval"]:
            worst = min(s["speedup"] for s in npy["eval"])
            targets.append(("C >= 10x faster than NumPy evaluation (worst "
                            "size)", worst, ">= 10", worst >= 10))
        for s in npy["minimize"]:
            n = "%dx%d" % (s["nr"], s["ntheta"])
            rows.append(("Time to E_t %s: C L-BFGS" % n,
                         "%s (%d evals)" % (fmt(s["c_seconds"], " s"),
                                            s["c_evaluations"]["median"])))
            fl = floor_of(res, s["nr"], s["ntheta"])
            if fl:
                per = s["c_seconds"]["median"] / s["c_evaluations"]["median"]
                ev = fl["eval_grad_s"]["median"]
                rows.append(("  C per evaluation: functional + NLopt",
                             "%.3g s + %.3g s" % (ev, per - ev)))
            rows.append(("  SciPy L-BFGS-B + NumPy",
                         "%s (%d evals)%s" % (
                             fmt(s["scipy_seconds"], " s"),
                             s["scipy_evaluations"]["median"],
                             "" if s["reached"] else " NOT REACHED")))
            rows.append(("  speed-up", fmt(s["speedup_time_to_solution"],
                                           "x", prec=3)))
            if s.get("speedup_time_to_solution_cpu"):
                rows.append(("  speed-up in CPU time", "%.3gx"
                             % s["speedup_time_to_solution_cpu"]))
        if npy["minimize"]:
            worst = min(s["speedup_time_to_solution"]
                        for s in npy["minimize"])
            targets.append(("C >= 10x faster time-to-solution than SciPy "
                            "(worst size)", worst, ">= 10", worst >= 10))
    gm = res.get("gl_min")
    for s in (gm or {}).get("sizes", []):
        if "seconds_none" not in s:
            continue
        n = "%dx%d" % (s["nr"], s["ntheta"])
        rows.append(("GL L-BFGS %s to E_t: preconditioned / plain" % n,
                     "%s (%d evals) / %s (%d evals): %.3gx" % (
                         fmt(s["seconds"], " s"), s["evaluations"]["median"],
                         fmt(s["seconds_none"], " s"),
                         s["evaluations_none"]["median"],
                         s["precond_speedup"])))
    gs = res.get("gl_scipy")
    for s in (gs or {}).get("minimize", []):
        n = "%dx%d" % (s["nr"], s["ntheta"])
        rows.append(("  SciPy L-BFGS-B (C functional) %s" % n,
                     "%s (%d evals)%s: preconditioned C %.3gx faster, "
                     "plain C %.3gx" % (
                         fmt(s["scipy_seconds"], " s"),
                         s["scipy_evaluations"]["median"],
                         "" if s["reached"] else " NOT REACHED",
                         s["ratio_time"], s.get("ratio_time_none", float("nan")))))
        if s["nr"] == 128 and s["ntheta"] == 512:
            targets.append(("preconditioned GL L-BFGS >= 10x faster than SciPy "
                            "L-BFGS-B, 128x512", s["ratio_time"], ">= 10",
                            s["ratio_time"] >= 10))
    rx = res.get("relax")
    if rx and rx.get("available"):
        for s in rx["sizes"]:
            n = "%dx%d" % (s["nr"], s["ntheta"])
            rows.append(("Relax %s steps/s" % n,
                         fmt(s["steps_per_second"], "", prec=4)))
            rows.append(("  time to converge", "%s (%d steps, %s)" % (
                fmt(s["converge_seconds"], " s"), s["converge_steps"],
                s["converge_stop"])))
        c = rx["compare"]
        rows.append(("FIRE vs damped %dx%d steps" % (c["nr"], c["ntheta"]),
                     "%d vs %d (%s)" % (c["fire_steps"], c["damped_steps"],
                                        c["damped_stop"])))
        rows.append(("  wall time", "%s vs %s" % (
            fmt(c["fire_seconds"], " s"), fmt(c["damped_seconds"], " s"))))
        targets.append(("FIRE >= 5x fewer steps than damped, %dx%d"
                        % (c["nr"], c["ntheta"]),
                        c["step_ratio"], ">= 5", c["step_ratio"] >= 5))
        cf = rx.get("compare_fine")
        if cf:
            lb = cf["step_ratio_is_lower_bound"]
            rows.append(("FIRE vs damped %dx%d steps" % (cf["nr"],
                                                         cf["ntheta"]),
                         "%d vs %s%d (%s)" % (cf["fire_steps"],
                                              "> " if lb else "",
                                              cf["damped_steps"],
                                              cf["damped_stop"])))
            targets.append(("FIRE >= 5x fewer steps than damped, %dx%d%s"
                            % (cf["nr"], cf["ntheta"],
                               " (lower bound)" if lb else ""),
                            cf["step_ratio"], ">= 5", cf["step_ratio"] >= 5))
        sc = rx["scaling"]
        rows.append(("Relax cost per step exponent in N",
                     "%.3f (CPU time %.3f) over N = %d..%d"
                     % (sc["exponent"], sc.get("exponent_cpu", float("nan")),
                        sc["n_min"], sc["n_max"])))
        targets.append(("per-step cost exponent", sc["exponent"], "<= 1.15",
                        sc["exponent"] <= 1.15))
        t = rx["threads"]
        wp = t.get("wait_policy", "default")
        rows.append(("Relax step 1 / 2 threads %dx%d, plain FIRE (%s waiting)"
                     % (t["nr"], t["ntheta"], wp),
                     "%s / %s" % (fmt(t["step_1_s"], " s"),
                                  fmt(t["step_2_s"], " s"))))
        rows.append(("  speed-up", fmt(t["speedup"], "x", prec=3)))
        targets.append(("2-thread speed-up, relaxer step (%s)" % wp,
                        t["speedup"], ">= 1.6", t["speedup"] >= 1.6))
        if "precond_speedup" in t:
            rows.append(("  default relaxer (P, damped) 1 / 2 threads",
                         "%s / %s: %.3gx"
                         % (fmt(t["precond_step_1_s"], " s"),
                            fmt(t["precond_step_2_s"], " s"),
                            t["precond_speedup"])))
        tp = res.get("relax_threads_active")
        if tp and tp.get("available"):
            tp = tp["threads"]
            rows.append(("  with OMP_WAIT_POLICY=active", "%s / %s: %.3gx"
                         % (fmt(tp["step_1_s"], " s"), fmt(tp["step_2_s"], " s"),
                            tp["speedup"])))
    elif rx is not None:
        rows.append(("Relaxer", "not in this build"))
    m = res.get("memory")
    if m:
        for k in ("gl", "relax"):
            if k in m:
                rows.append(("Peak RSS per point, %s (slope)" % k,
                             "%.0f bytes" % m[k]["slope_bytes_per_point"]))
    return rows, targets


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--in", dest="inp", default=os.environ.get(
        "WR_BENCH_OUT") or str(ROOT / "build/bench/out"))
    ap.add_argument("--out", default=str(ROOT / "bench/results.json"))
    ap.add_argument("--markdown", default=None)
    a = ap.parse_args()
    inp = Path(a.inp)
    res = dict(machine=machine())
    for name in ("gl_floor", "numpy", "gl_min", "gl_scipy", "relax", "memory",
                 "gl_floor_threads_active", "relax_threads_active"):
        v = load(inp, name)
        if v is not None:
            res[name] = v
    t0 = os.environ.get("WR_BENCH_T0")
    if t0:
        res["machine"]["bench_seconds"] = round(time.time() - float(t0), 1)
    if "numpy" in res:
        for k in ("numpy_version", "scipy_version", "python_version"):
            res["machine"][k] = res["numpy"].get(k)
    rows, targets = table(res)
    res["targets"] = [dict(target=t, value=v, goal=g, met=bool(ok))
                      for t, v, g, ok in targets]
    Path(a.out).write_text(json.dumps(res, indent=1) + "\n")
    mc = res["machine"]
    print("\n== libwrinkle %s benchmarks on %s (%d CPUs), %s"
          % (mc["libwrinkle"], mc["cpu_model"], mc["logical_cpus"],
             mc["compiler"]))
    print("   load before: %s; after: %s" % (mc["load_start"], mc["load_end"]))
    print("   figures: median [min, max] over repeated runs\n")
    w = max(len(r[0]) for r in rows) if rows else 10
    for k, v in rows:
        print("%-*s  %s" % (w, k, v))
    print("\nTargets:")
    for t, v, g, ok in targets:
        print("  %-55s %8.3g  (%s)  %s" % (t, v, g, "met" if ok else
                                           "MISSED"))
    print("\nwrote %s" % a.out)
    if a.markdown:
        Path(a.markdown).write_text(markdown(mc, rows, targets))
        print("wrote %s" % a.markdown)


def markdown(mc, rows, targets):
    out = ["Machine: %s (family %s model %s, %s), %d logical CPUs (caches "
           "%s), %s; FFTW %s, NLopt %s, "
           "GSL %s, NumPy %s, SciPy %s, Python %s; commit %s, %s; load "
           "average before %s, after %s; whole run %s s."
           % (mc["cpu_model"], mc["cpu_family"], mc["cpu_model_number"],
              "/".join(mc["simd"]), mc["logical_cpus"],
              ", ".join("%s %s" % kv for kv in mc["caches"].items()),
              mc["compiler"],
              mc["library_versions"]["fftw3"], mc["library_versions"]["nlopt"],
              mc["library_versions"]["gsl"], mc.get("numpy_version"),
              mc.get("scipy_version"), mc.get("python_version"),
              (mc["git_commit"] or "?")[:10],
              mc["date"], " ".join(mc["load_start"].split()[:3])
              if mc["load_start"] else "?",
              " ".join(mc["load_end"].split()[:3]),
              mc.get("bench_seconds", "?")), "",
           "| figure | median [min, max] |", "|---|---|"]
    out += ["| %s | %s |" % (k.strip() if not k.startswith("  ")
                             else "&nbsp;&nbsp;" + k.strip(), v)
            for k, v in rows]
    out += ["", "| target | value | goal | |", "|---|---|---|---|"]
    out += ["| %s | %.3g | %s | %s |" % (t, v, g, "met" if ok else "**missed**")
            for t, v, g, ok in targets]
    return "\n".join(out) + "\n"


if __name__ == "__main__":
    main()
