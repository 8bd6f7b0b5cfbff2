#!/usr/bin/python3
"""Low-lying states of defect-rich sheets (docs/low_lying.md): several
converged states per case from the relaxation protocols (docs/relax.md,
"Protocols"), ranked by energy and measured with the library's pattern
analysis (docs/analysis.md), to test the paper's conjecture that lower
states gather their defects into fewer defect-rich zones and bring
ell_par closer to Eq. 17.

Cases: R_out 12, Y 1e3, nu 0.3 on their automatic grids, at
sqrt(Bo eps) = 0.03 (tau, Bo) = (4, 112), (5, 20), (6, 14), (7, 7.2), each
relaxed by `wrinkle relax --protocol SPEC --seed K` for (SPEC, K) in
STATES (seeds 1..5; ramp, anneal:2 and lowest from seed 1); and the
paper's case (tau 6, Bo 27, sqrt(Bo eps) 0.01) with the 8 states of
PAPER_STATES: seeds 1..5, and ramp, lowest (seeded=0) and the library's
lowest (seeded=1) from seed 5.  Three of them (seed 5, both lowest) are
taken over with --adopt from runs made beforehand (about 4, 12 and 13 CPU
minutes); the others are relaxed only if the case is named in --cases
(an adopted state is never relaxed).  `multistart:4` is not relaxed
again: its stages are the seeded runs from seeds 1..4 bit for bit
(tests/c/test_protocol.c), so its state is the lowest of those four and
its cost their sum.

Per state (over the rings r <= L_measured, the rule of `wrinkle relax`):
  dE            converged energy above the lowest state of the case
  ell/Eq17      median over the rings 1.5 <= r <= 0.9 L_residual with a
                buffer spacing (>= 6 buffers) of the buffer spacing
                ell_par/lambda (the paper's definition, physics.md 9.1)
                over Eq. 17 as published (TFT L); beside it the same with
                the residual-state extent L_residual (Eq17res) and the
                zone width (edge to edge of the smectic part) over Eq. 17
  zones         defect-rich zones: the resolved defects sorted by r, split
                where two consecutive radii are more than GAP_LAMBDA
                lambda_bar apart; a cluster of at least ZONE_MIN defects
                is a zone, smaller ones are stray defects; span/lambda
                is the zones' total radial extent over lambda_bar (the
                counts for the gaps GAPS_CHECKED are recorded too)
  m/m_bar       median, min and max of m(r)/m_bar(r) over the wrinkled
                rings
  L_measured    the extent (wr_analysis_extent, the sheet's flat floor)
CPU seconds: user + system time of the relaxation's process (os.wait4).

Resumable: a state whose run directory holds a converged run.json and
whose cpu.json exists is not relaxed again.  Writes OUT.json (every state),
OUT.txt (the tables), FIG (energy against ell_par / Eq. 17 and against
the number of zones) and, with --markdown, prints the tables of
docs/low_lying.md.

    OMP_NUM_THREADS=1 nice /usr/bin/python3 studies/low_lying.py \\
        --work /work/runs/lowlying --jobs 2 \\
        --cases tau4_bo112,tau5_bo20,tau6_bo14,tau7_bo7.2,paper \\
        --adopt paper/seed-s5=/work/runs/auto2 \\
        --adopt paper/lowest-s5=/work/runs/p19/lowest \\
        --adopt paper/lowest_seeded1-s5=/work/runs/s20/lowest \\
        --out docs/data/low_lying --figure docs/figures/low_lying.png \\
        --markdown

wrote the committed docs/data/low_lying.{json,txt} and
docs/figures/low_lying.png.  --analyze-only measures what is in --work
without relaxing anything.
"""
import argparse
import concurrent.futures
import json
import math
import os
import shutil
import subprocess
import sys
import time
from collections import namedtuple

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..")
sys.path.insert(0, os.path.join(ROOT, "python"))
import wrinkle  # noqa: E402
from wrinkle import rundir, tft  # noqa: E402

Case = namedtuple("Case", "name tau bo sqrt_bo_eps eps_arg states")

# (protocol spec, seed) of each state of a case
STATES = (("seed", 1), ("seed", 2), ("seed", 3), ("seed", 4),
          ("seed", 5), ("ramp", 1), ("anneal:2", 1), ("lowest", 1))
# the paper's case: seeds 1 to 5 (seed 5 the run of docs/paper_case.md),
# ramp from seed 5, the study's lowest (seeded=0) and the library's
# lowest (seeded=1) from seed 5
PAPER_STATES = (("seed", 1), ("seed", 2), ("seed", 3), ("seed", 4),
                ("seed", 5), ("ramp", 5), ("lowest", 5),
                ("lowest:seeded=1", 5))
# the study's `lowest` is the plan `lowest` had when it was made, ramp then
# kicks (the library's lowest now first relaxes the seeded start: seeded=1)
RUN_SPEC = {"lowest": "lowest:seeded=0"}
SHEET = ("--stretch", "1e3", "--poisson", "0.3", "--rout", "12")
CASES = (
    Case("tau4_bo112", 4.0, 112.0, 0.03, ("--sqrt-bo-eps", "0.03"), STATES),
    Case("tau5_bo20", 5.0, 20.0, 0.03, ("--sqrt-bo-eps", "0.03"), STATES),
    Case("tau6_bo14", 6.0, 14.0, 0.03, ("--sqrt-bo-eps", "0.03"), STATES),
    Case("tau7_bo7.2", 7.0, 7.2, 0.03, ("--sqrt-bo-eps", "0.03"), STATES),
    Case("paper", 6.0, 27.0, 0.01, ("--eps", "3.7037037037037037e-06"),
         PAPER_STATES),
)
WINDOW_RMIN, WINDOW_FRAC = 1.5, 0.9     # 1.5 <= r <= 0.9 L_residual
GAP_LAMBDA = 1.0                        # zone split: radial gap > lambda_bar
GAPS_CHECKED = (0.5, 1.0, 2.0)          # the zone counts also recorded
ZONE_MIN = 3                            # defects in a defect-rich zone
SAME_E = 1e-9                           # states closer in energy: the same
FIELDS = ("zeta.npy", "u_r.npy", "u_theta.npy", "radii.npy", "sheet.json",
          "energy.csv")


def tag(spec, seed):
    return "%s-s%d" % (spec.replace(":", "_").replace("=", ""), seed)


def params(case):
    return wrinkle.Params(tau=case.tau, bo=case.bo,
                          sqrt_bo_eps=case.sqrt_bo_eps, stretch=1e3,
                          r_out=12, nu=0.3)


def command(tool, case, spec, seed, out):
    return ([tool, "relax", "--tau", repr(case.tau), "--bond", repr(case.bo)]
            + list(case.eps_arg) + list(SHEET)
            + ["--seed", str(seed), "--protocol", RUN_SPEC.get(spec, spec),
               "--out", out,
               "--json", "--force"])


def done(d):
    """The state's run.json and cpu.json if it is relaxed and converged."""
    try:
        with open(os.path.join(d, "run.json")) as f:
            rj = json.load(f)
        with open(os.path.join(d, "cpu.json")) as f:
            cj = json.load(f)
    except (OSError, ValueError):
        return None
    return (rj, cj) if rj.get("status") == "converged" else None


def write_json(path, obj):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(obj, f, indent=1)
        f.write("\n")
    os.replace(tmp, path)


def relax(tool, case, spec, seed, d):
    """Relax one state with the tool; its CPU seconds from os.wait4."""
    cmd = command(tool, case, spec, seed, d)
    os.makedirs(d, exist_ok=True)
    log = open(os.path.join(d, "relax.log"), "w")
    t0 = time.time()
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=log)
    _, status, ru = os.wait4(p.pid, 0)
    p.returncode = os.waitstatus_to_exitcode(status)
    log.close()
    cpu = dict(command=" ".join(cmd), rc=p.returncode,
               cpu_user=ru.ru_utime, cpu_sys=ru.ru_stime,
               cpu=ru.ru_utime + ru.ru_stime, wall=time.time() - t0,
               source="relaxed by this script")
    write_json(os.path.join(d, "cpu.json"), cpu)
    print("%-12s %-10s seed %d: rc %d, %.1f s CPU, %.1f s wall"
          % (case.name, spec, seed, p.returncode, cpu["cpu"], cpu["wall"]),
          flush=True)
    return cpu


def time_v_cpu(path):
    """User + system seconds of a `/usr/bin/time -v` log, or None."""
    try:
        text = open(path).read()
    except OSError:
        return None
    got = {}
    for line in text.splitlines():
        for key in ("User time (seconds)", "System time (seconds)"):
            if line.strip().startswith(key + ":"):
                got[key] = float(line.split(":")[1])
    return sum(got.values()) if len(got) == 2 else None


def adopt(case, spec, seed, src, d):
    """Take over a run made beforehand: its fields, its JSON (SRC/run.json
    or SRC.json) and its CPU seconds (SRC.err, a /usr/bin/time -v log);
    the sheet and protocol must be the case's."""
    src = os.path.normpath(src)
    rj = None
    for cand in (os.path.join(src, "run.json"), src + ".json"):
        if os.path.isfile(cand):
            with open(cand) as f:
                rj = json.load(f)
            break
    if rj is None:
        raise SystemExit("low_lying: %s has no run.json (nor %s.json)"
                         % (src, src))
    got = rundir.read_sheet_json(src).params
    want = params(case)
    for k in ("tau", "bo", "eps", "stretch", "r_out", "nu"):
        a, b = getattr(got, k), getattr(want, k)
        if abs(a - b) > 1e-12 * abs(b):
            raise SystemExit("low_lying: %s has %s = %r, the case %r"
                             % (src, k, a, b))
    ran = rj.get("protocol", "seed")
    if ran.startswith("lowest") and "seeded=" not in ran:
        ran += ",seeded=0"  # written before the key existed
    if wrinkle.protocol.parse(ran) != \
            wrinkle.protocol.parse(RUN_SPEC.get(spec, spec)):
        raise SystemExit("low_lying: %s ran protocol %s, not %s"
                         % (src, rj.get("protocol", "seed"), spec))
    os.makedirs(d, exist_ok=True)
    for name in FIELDS:
        shutil.copyfile(os.path.join(src, name), os.path.join(d, name))
    write_json(os.path.join(d, "run.json"), rj)
    cpu = time_v_cpu(src + ".err")
    write_json(os.path.join(d, "cpu.json"), dict(
        command=None, rc=0, cpu=cpu, wall=None, seed=seed,
        source="adopted from %s (CPU: %s.err)" % (src, src)))


def zones_of(rs, lam, gap=GAP_LAMBDA):
    """Defect-rich zones of the defect radii rs: clusters of consecutive
    sorted radii no more than gap lam apart, those with at least
    ZONE_MIN defects; (list of (r_min, r_max, count), stray defects)."""
    rs = np.sort(np.asarray(rs, float))
    clusters, start = [], 0
    for i in range(1, rs.size + 1):
        if i == rs.size or rs[i] - rs[i - 1] > gap * lam:
            clusters.append(rs[start:i])
            start = i
    zones = [(float(c[0]), float(c[-1]), int(c.size)) for c in clusters
             if c.size >= ZONE_MIN]
    stray = int(sum(c.size for c in clusters if c.size < ZONE_MIN))
    return zones, stray


def fnum(x):
    return float(x) if x is not None and math.isfinite(x) else None


def stats(x):
    x = np.asarray(x, float)
    x = x[np.isfinite(x)]
    if not x.size:
        return dict(n=0, median=None, min=None, max=None)
    return dict(n=int(x.size), median=float(np.median(x)),
                min=float(x.min()), max=float(x.max()))


def measure(case, spec, seed, d, rj, cj):
    """The numbers of one state (a dict)."""
    run = rundir.load(d)
    m = rundir.measure(run)
    p = run.params
    kw = wrinkle.analysis.params_for_sheet(p)
    n = m.r.size
    with wrinkle.analysis.Analysis(m.r, run.zeta.shape[1], **kw) as a:
        zw = a.zones(np.ascontiguousarray(run.zeta[:n])).zone_width_over_lambda
    lam = p.lambda_bar
    inwin = (m.r >= WINDOW_RMIN) & (m.r <= WINDOW_FRAC * m.L_residual)
    win = inwin & np.isfinite(m.ell_par) & np.isfinite(m.eq17)
    zones, stray = zones_of(m.defects.r, lam)
    sm = m.summary
    ok = np.isfinite(m.m)
    stages = [dict(name=s["name"], tau=s["tau"], energy=s["energy"],
                   steps=s["steps"], seconds=s["seconds"],
                   converged=s["converged"]) for s in rj.get("stages", [])]
    return dict(
        case=case.name, protocol=spec, canonical=rj.get("protocol", "seed"),
        seed=seed, dir=os.path.abspath(d), status=rj["status"],
        stop=rj.get("stop"), energy=rj["energy"]["total"],
        steps=rj["steps"], seconds_wall=rj["seconds"], cpu=cj.get("cpu"),
        cpu_source=cj.get("source"), stages=stages,
        kept_stage=kept_stage(stages, rj["energy"]["total"]),
        force_inf=rj.get("force_inf"), energy_change=rj.get("energy_change"),
        cls=sm.pattern if sm is not None else "flat",
        defects=int(sm.n_defects) if sm is not None else 0,
        net_charge=int(sm.net_charge) if sm is not None else 0,
        m_inner=fnum(sm.m_inner) if sm else None,
        m_outer=fnum(sm.m_outer) if sm else None,
        zones=len(zones), zone_defects=sum(z[2] for z in zones),
        stray_defects=stray,
        zone_list=[dict(r_min=a, r_max=b, defects=c) for a, b, c in zones],
        zone_span_over_lambda=sum(b - a for a, b, _ in zones) / lam,
        zones_by_gap={str(g): len(zones_of(m.defects.r, lam, g)[0])
                      for g in GAPS_CHECKED},
        defect_r=sorted(float(x) for x in m.defects.r),
        ell_over_eq17=stats(m.ell_par[win] / m.eq17[win]),
        ell_over_eq17_residual=stats(m.ell_par[win] / m.eq17_residual[win]),
        zone_width_over_eq17=stats(zw[win] / m.eq17[win]),
        ell_par_over_lambda=stats(m.ell_par[win]),
        eq17=stats(m.eq17[win]),
        window=[WINDOW_RMIN, WINDOW_FRAC * m.L_residual],
        window_rings=int(inwin.sum()),
        window_unbuffered=int(np.count_nonzero(inwin & (m.n_buffers == 0))),
        m_over_mbar=stats(m.m[ok] / m.m_bar[ok]),
        L_measured=fnum(m.L_measured), L_fit=fnum(m.L_fit),
        L_tft=fnum(m.L_tft), L_residual=fnum(m.L_residual),
        rings=int(n), nr=int(run.zeta.shape[0]),
        ntheta=int(run.zeta.shape[1]), lambda_bar=lam)


def kept_stage(stages, energy):
    """The name of the stage whose energy is the kept state's."""
    for s in stages:
        if s["converged"] and s["energy"] == energy:
            return s["name"]
    return None


def multistart(states):
    """multistart:4 from seed 1: the lowest converged of seeds 1..4."""
    seeds = [s for s in states if s["protocol"] == "seed" and
             1 <= s["seed"] <= 4]
    if len(seeds) < 4 or any(s["cpu"] is None for s in seeds):
        return None
    best = min(seeds, key=lambda s: s["energy"])
    return dict(protocol="multistart:4", seed=1, energy=best["energy"],
                cpu=sum(s["cpu"] for s in seeds),
                steps=sum(s["steps"] for s in seeds),
                state="seed-s%d" % best["seed"])


def _ranks(v):
    """Ranks 0..n-1 of v, ties given their mean rank."""
    order = np.argsort(v, kind="mergesort")
    r = np.empty(v.size)
    r[order] = np.arange(v.size, dtype=float)
    for u in np.unique(v):
        r[v == u] = r[v == u].mean()
    return r


def _finite_ranks(x, y):
    """The ranks of the finite pairs of (x, y), or None with fewer than 4
    of them or a constant variable."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = np.isfinite(x) & np.isfinite(y)
    if ok.sum() < 4:
        return None
    a, b = _ranks(x[ok]), _ranks(y[ok])
    if a.std() == 0 or b.std() == 0:
        return None
    return a, b


def spearman(x, y):
    """Spearman's rank correlation of the finite pairs (ties averaged), or
    None with fewer than 4 pairs or a constant variable."""
    ab = _finite_ranks(x, y)
    return None if ab is None else float(np.corrcoef(*ab)[0, 1])


def spearman_p(x, y):
    """Two-sided permutation p-value of spearman(x, y): the fraction of
    the orderings of y (all of them for up to 8 pairs, else 20000 drawn
    with a fixed seed) whose |rho| is at least the observed one; None where
    spearman is None.  Permuting y permutes its ranks, so the ranks are
    taken once and every ordering's rho is one dot product."""
    import itertools
    ab = _finite_ranks(x, y)
    if ab is None:
        return None
    a, b = (v - v.mean() for v in ab)
    n = a.size
    if n <= 8:
        perms = np.array(list(itertools.permutations(range(n))))
    else:
        rng = np.random.default_rng(1)
        perms = np.array([rng.permutation(n) for _ in range(20000)])
    r = b[perms] @ a / (np.linalg.norm(a) * np.linalg.norm(b))
    r0 = float(np.corrcoef(a, b)[0, 1])
    return float(np.mean(np.abs(r) >= abs(r0) - 1e-12))


def med(d):
    return d["median"] if d["median"] is not None else math.nan


def case_summary(case, states):
    """The case's record: energies above its lowest state, the protocols'
    energies and CPU seconds (with multistart:4), their gain below the
    seeded state of the same seed per CPU second, the groups of states
    within SAME_E of each other, and Spearman's correlations of dE with the
    number of zones, of defects, with the zones' span and with ell/Eq17."""
    p = params(case)
    e0 = min(s["energy"] for s in states)
    group = None
    for s in sorted(states, key=lambda s: s["energy"]):
        if group is None or s["energy"] - group["energy"] > SAME_E:
            group = s
        s["same_as"] = tag(group["protocol"], group["seed"])
    for s in states:
        s["dE"] = s["energy"] - e0
        s["dE_rel"] = s["dE"] / abs(e0)
    rows = [dict(protocol=s["protocol"], seed=s["seed"], energy=s["energy"],
                 cpu=s["cpu"], steps=s["steps"], state=tag(s["protocol"],
                                                            s["seed"]))
            for s in states]
    ms = multistart(states)
    if ms:
        rows.append(ms)
    seeded = {s["seed"]: s["energy"] for s in states
              if s["protocol"] == "seed"}
    for r in rows:
        r["dE"] = r["energy"] - e0
        base = seeded.get(r["seed"])
        r["gain"] = base - r["energy"] if base is not None else None
        r["gain_per_cpu"] = (r["gain"] / r["cpu"] if r["gain"] is not None
                             and r["cpu"] else None)
    dE = [s["dE"] for s in states]
    measures = dict(
        zones=[s["zones"] for s in states],
        defects=[s["defects"] for s in states],
        span=[s["zone_span_over_lambda"] for s in states],
        ell_over_eq17=[med(s["ell_over_eq17"]) for s in states])
    corr = {k: spearman(dE, v) for k, v in measures.items()}
    corr_p = {k: spearman_p(dE, v) for k, v in measures.items()}
    return dict(name=case.name, tau=case.tau, bo=case.bo,
                sqrt_bo_eps=case.sqrt_bo_eps, eps=p.eps,
                lambda_bar=p.lambda_bar, L_tft=p.extent,
                L_residual=tft.extent_residual(p), e_lowest=e0,
                lowest=min(states, key=lambda s: s["energy"])["dir"],
                distinct_states=len({s["same_as"] for s in states}),
                protocols=rows, spearman_dE=corr, spearman_dE_p=corr_p), states


def fmt(x, f="%.3f"):
    return "-" if x is None or (isinstance(x, float) and not
                                math.isfinite(x)) else f % x


def table(cases):
    out = []
    for c, states in cases:
        out.append("# %s: tau %g, Bo %g, sqrt(Bo eps) %g, lambda_bar %.4f, "
                   "L_tft %.4f, L_residual %.4f, grid %d x %d; lowest "
                   "E %.12g" % (c["name"], c["tau"], c["bo"],
                                c["sqrt_bo_eps"], c["lambda_bar"],
                                c["L_tft"], c["L_residual"],
                                states[0]["nr"], states[0]["ntheta"],
                                c["e_lowest"]))
        out.append("%-15s %4s %-14s %12s %6s %7s %5s %7s %7s %7s %4s %3s "
                   "%5s %5s %5s %5s %6s  %s" % (
                       "protocol", "seed", "kept stage", "dE", "steps",
                       "CPU s", "def", "ell/17", "res17", "zw/17", "nwin",
                       "zn", "zdef", "stray", "m/mb", "mb_lo", "L_meas", "same as"))
        for s in sorted(states, key=lambda s: s["energy"]):
            out.append("%-15s %4d %-14s %12.4e %6d %7s %5d %7s %7s %7s %4d "
                       "%3d %5d %5d %5s %5s %6.4f  %s" % (
                           s["protocol"], s["seed"], s["kept_stage"] or "-",
                           s["dE"], s["steps"], fmt(s["cpu"], "%.1f"),
                           s["defects"], fmt(s["ell_over_eq17"]["median"]),
                           fmt(s["ell_over_eq17_residual"]["median"]),
                           fmt(s["zone_width_over_eq17"]["median"]),
                           s["ell_over_eq17"]["n"], s["zones"],
                           s["zone_defects"], s["stray_defects"],
                           fmt(s["m_over_mbar"]["median"]),
                           fmt(s["m_over_mbar"]["min"]), s["L_measured"],
                           s["same_as"]))
        out.append("  %d distinct states (energies more than %g apart)"
                   % (c["distinct_states"], SAME_E))
        out.append("  per protocol: dE above the case's lowest; gain below "
                   "the seeded state of the same seed, per CPU s:")
        for r in c["protocols"]:
            out.append("    %-14s seed %d  dE %.4e  CPU %7s  steps %5d  "
                       "gain %10s  gain/CPU s %10s%s" % (
                           r["protocol"], r["seed"], r["dE"],
                           fmt(r["cpu"], "%.1f"), r["steps"],
                           fmt(r["gain"], "%.3e"),
                           fmt(r["gain_per_cpu"], "%.3e"),
                           "  (= %s)" % r["state"]
                           if r["protocol"] == "multistart:4" else ""))
        cr = c["spearman_dE"]
        cp = c["spearman_dE_p"]
        out.append("  Spearman(dE, zones) %s, (dE, defects) %s, "
                   "(dE, span/lambda) %s, (dE, ell/Eq17) %s" % (
                       fmt(cr["zones"], "%.2f"), fmt(cr["defects"], "%.2f"),
                       fmt(cr["span"], "%.2f"),
                       fmt(cr["ell_over_eq17"], "%.2f")))
        out.append("  their permutation p-values: %s, %s, %s, %s" % tuple(
            fmt(cp[k], "%.3f") for k in ("zones", "defects", "span",
                                          "ell_over_eq17")))
        out.append("")
    return "\n".join(out)


def case_label(c):
    """The case's key in the markdown tables: "tau, Bo" (and the softness
    when it is not 0.03)."""
    lab = "%g, %g" % (c["tau"], c["bo"])
    return lab if c["sqrt_bo_eps"] == 0.03 else lab + " (%g)" % c["sqrt_bo_eps"]


def g3(x):
    return "-" if x is None else "%.3g" % x


def markdown(cases):
    """The tables of docs/low_lying.md (tests/docs/claims.py reads the
    same cells back from the JSON)."""
    out = ["| case | state | kept stage | E - E_lowest | CPU s | defects | "
           "zones | in zones | span/lambda | ell/Eq17 | rings | ell/Eq17 (L_res) | "
           "zone width/Eq17 | m/m_bar | m/m_bar min | L_measured |",
           "|---" * 16 + "|"]
    for c, states in cases:
        for s in sorted(states, key=lambda s: s["energy"]):
            e, er, zw = (s["ell_over_eq17"], s["ell_over_eq17_residual"],
                         s["zone_width_over_eq17"])
            out.append("| %s | %s s%d | %s | %s | %s | %d | %d | %d | %.2f | "
                       "%s | %d | %s | %s | %s | %s | %.4f |" % (
                           case_label(c), s["protocol"], s["seed"],
                           s["kept_stage"] or "-", g3(s["dE"]),
                           fmt(s["cpu"], "%.1f"), s["defects"], s["zones"],
                           s["zone_defects"], s["zone_span_over_lambda"],
                           fmt(e["median"]), e["n"],
                           fmt(er["median"]), fmt(zw["median"]),
                           fmt(s["m_over_mbar"]["median"]),
                           fmt(s["m_over_mbar"]["min"]), s["L_measured"]))
    names = ("seed", "multistart:4", "ramp", "anneal:2", "lowest")
    out += ["", "| protocol (seed 1) | " + " | ".join(
        "%s: E - E_lowest | CPU s" % case_label(c) for c, _ in cases
        if c["sqrt_bo_eps"] == 0.03) + " |",
        "|---" * (1 + 2 * sum(c["sqrt_bo_eps"] == 0.03 for c, _ in cases))
        + "|"]
    for name in names:
        cells = []
        for c, _ in cases:
            if c["sqrt_bo_eps"] != 0.03:
                continue
            r = next((r for r in c["protocols"] if r["protocol"] == name
                      and r["seed"] == 1), None)
            cells += ["-", "-"] if r is None else [g3(r["dE"]),
                                                   fmt(r["cpu"], "%.1f")]
        out.append("| `%s` | %s |" % (name, " | ".join(cells)))
    return "\n".join(out)


MARKERS = {"seed": "o", "ramp": "s", "anneal:2": "^", "lowest": "*",
           "lowest:seeded=1": "D"}
# legend names: the study's lowest is the plan without the seeded stage
NAMES = {"lowest": "lowest:seeded=0", "lowest:seeded=1": "lowest (seeded=1)"}


def figure(cases, path):
    """Left: (E - E_lowest)/|E_lowest| against ell/Eq17, one point per
    state (colour: case, marker: protocol); states without a ring of >= 6
    buffers in the window are drawn in a strip at the right.  Right: the
    same energies against the number of defect-rich zones."""
    import matplotlib
    matplotlib.use("Agg")
    from wrinkle import plot
    fig, axes = plot.new_figure(figsize=(13.0, 6.5), ncols=2)
    colours = matplotlib.colormaps["tab10"]
    floor = 1e-10
    xs = [med(s["ell_over_eq17"]) for _, st in cases for s in st]
    x_none = np.nanmax(xs) + 0.06 if np.isfinite(xs).any() else 1.0
    for k, (c, states) in enumerate(cases):
        for s in states:
            y = max(s["dE_rel"], floor)
            x = med(s["ell_over_eq17"])
            for ax, xx in ((axes[0], x if math.isfinite(x) else x_none),
                           (axes[1], s["zones"] + 0.07 * (k - 2))):
                ax.plot(xx, y, MARKERS.get(s["protocol"], "x"),
                        color=colours(k), ms=12 if s["protocol"] == "lowest"
                        else 9 if s["protocol"] == "lowest:seeded=1" else 7, mfc="none" if s["protocol"] == "seed"
                        else colours(k), ls="none")
    axes[0].axvline(x_none - 0.03, color="0.6", lw=0.8)
    axes[0].text(x_none, 0.98, "no ring\nwith >= 6\nbuffers", ha="center",
                 va="top", fontsize="x-small",
                 transform=axes[0].get_xaxis_transform())
    for ax in axes:
        ax.axhline(floor, color="0.8", lw=0.8, zorder=0)
    for k, (c, _) in enumerate(cases):
        axes[0].plot([], [], "o", color=colours(k), label="tau %g, Bo %g, "
                     "sqrt(Bo eps) %g" % (c["tau"], c["bo"],
                                          c["sqrt_bo_eps"]))
    for name, mk in MARKERS.items():
        axes[1].plot([], [], mk, color="k", mfc="none" if name == "seed"
                     else "k", label=NAMES.get(name, name))
    for ax in axes:
        ax.set_yscale("log")
        ax.set_ylabel(r"$(E - E_\mathrm{lowest})/|E_\mathrm{lowest}|$ "
                      r"(each case's lowest drawn at %g)" % floor)
    axes[0].set_xlabel(r"median buffer spacing $\ell_\parallel/\lambda$ "
                       r"over Eq. 17 ($1.5 \leq r \leq 0.9 L_\mathrm{res}$)")
    axes[0].set_title("energy against ell_par / Eq. 17, one point per state")
    axes[1].set_xlabel("defect-rich zones (>= %d resolved defects, radial "
                       "gaps <= %g lambda_bar)" % (ZONE_MIN, GAP_LAMBDA))
    axes[1].set_title("energy against the number of defect-rich zones")
    axes[0].legend(fontsize="small", title="case (colour)", ncol=2,
                   loc="upper center", bbox_to_anchor=(0.5, -0.13))
    axes[1].legend(fontsize="small", title="protocol (marker; seed open)",
                   ncol=3, loc="upper center", bbox_to_anchor=(0.5, -0.13))
    plot.save(fig, path)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--work", required=True, help="run directories")
    ap.add_argument("--tool", default=os.path.join(ROOT, "bin", "wrinkle"))
    ap.add_argument("--jobs", type=int, default=1,
                    help="relaxations at a time (default 1)")
    ap.add_argument("--cases", default=",".join(c.name for c in CASES
                                                if c.name != "paper"),
                    help="comma-separated case names to relax (default: "
                         "all but the paper's case, which is adopted)")
    ap.add_argument("--adopt", action="append", default=[],
                    metavar="CASE/TAG=DIR",
                    help="take over a finished run (e.g. "
                         "paper/lowest-s5=/work/runs/p19/lowest)")
    ap.add_argument("--states", help="comma-separated tags to relax (e.g. "
                    "seed-s1,lowest-s2; default all)")
    ap.add_argument("--analyze-only", action="store_true")
    ap.add_argument("--out", help="OUT.json and OUT.txt")
    ap.add_argument("--figure")
    ap.add_argument("--markdown", action="store_true",
                    help="also print the tables of docs/low_lying.md")
    a = ap.parse_args()
    byname = {c.name: c for c in CASES}
    for item in a.adopt:  # first: an adopted state is not relaxed
        key, _, src = item.partition("=")
        cname, _, t = key.partition("/")
        c = byname.get(cname)
        match = [(sp, sd) for sp, sd in (c.states if c else ())
                 if tag(sp, sd) == t]
        if not match or not src:
            ap.error("--adopt %r: expected CASE/TAG=DIR with a state of the "
                     "case (e.g. paper/seed-s5=DIR)" % item)
        d = os.path.join(a.work, cname, t)
        if not done(d):
            adopt(c, match[0][0], match[0][1], src, d)
    todo = []
    for name in a.cases.split(","):
        if name not in byname:
            ap.error("unknown case %r (cases: %s)" % (name, ", ".join(byname)))
        c = byname[name]
        for spec, seed in c.states:
            d = os.path.join(a.work, c.name, tag(spec, seed))
            if a.states and tag(spec, seed) not in a.states.split(","):
                continue
            if not done(d):
                todo.append((c, spec, seed, d))
    if todo and not a.analyze_only:
        print("low_lying: %d relaxations to run, %d at a time"
              % (len(todo), a.jobs), flush=True)
        with concurrent.futures.ThreadPoolExecutor(a.jobs) as ex:
            list(ex.map(lambda t: relax(a.tool, *t), todo))
    cases = []
    for c in CASES:
        states = []
        for spec, seed in c.states:
            d = os.path.join(a.work, c.name, tag(spec, seed))
            got = done(d)
            if got:
                states.append(measure(c, spec, seed, d, *got))
            else:
                print("low_lying: %s %s seed %d: not relaxed or not "
                      "converged (%s)" % (c.name, spec, seed, d))
        if states:
            cases.append(case_summary(c, states))
    if not cases:
        return 1
    text = table(cases)
    print(text)
    if a.out:
        write_json(a.out + ".json", dict(
            description="studies/low_lying.py: states of each case from "
                        "the relaxation protocols (docs/low_lying.md)",
            window=dict(r_min=WINDOW_RMIN, frac_L_residual=WINDOW_FRAC),
            zones=dict(gap_lambda_bar=GAP_LAMBDA, min_defects=ZONE_MIN),
            cases=[dict(c, states=s) for c, s in cases]))
        with open(a.out + ".txt.tmp", "w") as f:
            f.write(text + "\n")
        os.replace(a.out + ".txt.tmp", a.out + ".txt")
    if a.markdown:
        print(markdown(cases))
    if a.figure:
        figure(cases, a.figure)
    return 0


if __name__ == "__main__":
    sys.exit(main())
