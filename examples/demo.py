#!/usr/bin/env python3
"""The flagship run behind `make demo` (scripts/demo.sh runs it after the
`wrinkle tft` report), through the Python binding.

1. TFT of the paper's defect-rich case tau = 6, Bo = 27, sqrt(Bo eps) = 0.01,
   R_out = 12 (checked bit for bit against `wrinkle tft --json`).
2. If the library has the relaxer: an FvK relaxation of a defect-rich sheet
   (tau = 6, Bo = 30, sqrt(Bo eps) = 0.03, R_out = 12, Y/gamma_in = 1e3,
   nu = 0.3; a coarser wrinkle than 1. so that it runs in minutes) with
   the preconditioned relaxer to convergence through the case layer
   (wrinkle.case.run_case, wr_case_run; the library's default rule:
   force_inf <= 1e-4 and a relative energy change <= 1e-6 over the last
   1000 steps; capped at --steps and 175 s, --seconds; the energy panel's
   title and summary.json's "converged" say whether it converged, exactly
   when the run returned WR_OK), then the paper's
   pattern analysis (wrinkle number, defects, class, ell_par/lambda) on the
   case's rings r <= L_measured (the summary rule of `wrinkle relax`;
   earlier versions of the demo used r <= 1.25 L_tft) and a comparison with the
   TFT extent L, m_bar(r), Eq. 17 and the TFT stresses.

Writes to --out (default out/demo):
  tft_fields.png      TFT stresses, Phi^2, m_bar(r), ell_par/lambda (Eq. 17)
  tft_radii.npy, tft_profiles.npy   radii; rows sigma_rr, sigma_tt, u_r,
                      Phi^2, m_bar, ell_par/lambda (NaN outside), (6, n)
  demo.png            the relaxed pattern, m(r) with m_bar, ell_par/lambda with
                      Eq. 17, |Psi| with defects, energy convergence, stresses
  relax/              zeta.npy u_r.npy u_theta.npy radii.npy psi.npy
                      sheet.vts energy.csv checkpoint.wrc sheet.json run.json
                      (Relaxer.save: `wrinkle plot out/demo/relax` draws it)
  summary.json        every number printed; "converged" (true/false; null
                      without the relaxer) and relax.stop (the criteria
                      that held, or the limit that ended the run)
"""
import argparse
import json
import math
import os
import time

import numpy as np

import wrinkle
from wrinkle import npy, plot, scales, tft


def compare_with_cli(report, path):
    """Count numbers of the CLI's JSON that the binding reproduces exactly."""
    if not os.path.exists(path):
        return None
    with open(path) as f:
        ref = json.load(f)
    n = bad = 0

    def cmp(a, b):
        nonlocal n, bad
        if isinstance(b, str):
            return
        n += 1
        ok = (not math.isfinite(a)) if b is None else a == b
        bad += not ok
    for k, v in ref.items():
        if k != "points":
            cmp(report[k], v)
    for a, b in zip(report["points"], ref["points"]):
        for k, v in b.items():
            cmp(a[k], v)
    return n, bad


def tft_part(p, out):
    rep = tft.report(p)
    L = rep["L"]
    r = np.linspace(1.0, p.r_out, 1101)
    f = tft.fields(p, r)
    pred = scales.predictions(p, r)
    prof = np.vstack([f.sigma_rr, f.sigma_tt, f.u_r, f.phi2, pred.m_bar,
                      pred.ell_par_over_lambda])
    npy.save(os.path.join(out, "tft_radii.npy"), r)
    npy.save(os.path.join(out, "tft_profiles.npy"), prof)
    fig = plot.tft_fields(p)
    png = plot.save(fig, os.path.join(out, "tft_fields.png"))
    rr = np.linspace(1.0, L, 2001)[1:-1]
    q = scales.ell_par_over_lambda(p, rr)
    i = int(np.argmax(q))
    print("TFT (Python binding, libwrinkle %s at %s)"
          % (wrinkle.library_version(), wrinkle.library_path))
    print("  wrinkled zone           1 < r < L = %.6f  (R_out = %g)"
          % (L, p.r_out))
    print("  threshold               tau_w = %.4f; tau - 2 = %.0f (tau_w - 2)"
          % (p.tau_threshold, (p.tau - 2) / (p.tau_threshold - 2)))
    print("  favoured wavelength     lambda_bar = %.6f R_in" % p.lambda_bar)
    print("  m_bar(1), m_bar(L)      %.2f, %.2f"
          % (scales.m_bar(p, 1.0), scales.m_bar(p, L)))
    print("  Eq. 17 max              ell_par/lambda = %.4f at r = %.4f"
          % (q[i], rr[i]))
    en = tft.energies(p)
    print("  energies                U_dom = %.8g < U_lame = %.8g"
          % (en.u_dom, en.u_lame))
    cmp = compare_with_cli(rep, os.path.join(out, "tft.json"))
    if cmp is not None:
        print("  binding vs wrinkle tft  %d of %d numbers identical"
              % (cmp[0] - cmp[1], cmp[0]))
    print("  figure                  %s" % png)
    print("  profiles                %s, %s"
          % (os.path.join(out, "tft_radii.npy"),
             os.path.join(out, "tft_profiles.npy")))
    return cmp is None or cmp[1] == 0


RELAX_CASE = dict(tau=6.0, bo=30.0, sqrt_bo_eps=0.03, r_out=12.0,
                  stretch=1e3, nu=0.3)


def _stats(x):
    x = np.asarray(x, float)
    x = x[np.isfinite(x)]
    if x.size == 0:
        return dict(n=0, mean=math.nan, min=math.nan, max=math.nan)
    return dict(n=int(x.size), mean=float(x.mean()), min=float(x.min()),
                max=float(x.max()))


def convergence_title(res):
    """The energy panel's title of a RelaxResult (plot.status_title, as
    `wrinkle plot` titles it): "converged" exactly when the run met its
    stopping rule (res.converged, status WR_OK), with the criteria that
    held; else "NOT converged" and what ended the run."""
    from wrinkle.rundir import RunStatus
    return plot.status_title(RunStatus(
        True, res.converged, res.run_status, res.stop, res.steps,
        res.force_inf, res.energy_change, ""))


def relax_part(out, seconds, nr, ntheta, summary, case=None, seed=1,
               steps=10 ** 7):
    """Relax case (Params keywords; default RELAX_CASE) for at most `steps`
    steps and `seconds` seconds (or to convergence: force_inf <= 1e-4 and
    relative energy change <= 1e-6 over 1000 steps), analyse, compare with
    the predictions, print, draw out/demo.png; fills summary["converged"]
    and summary["relax"]; returns the figure."""
    from wrinkle import analysis
    from wrinkle.case import run_case
    q = wrinkle.Params(**(case or RELAX_CASE))
    L = tft.extent(q)
    print()
    print("FvK relaxation: tau = %g, Bo = %g, sqrt(Bo eps) = %g, R_out = %g, "
          "Y/gamma_in = %g, nu = %g" % (q.tau, q.bo, q.sqrt_bo_eps, q.r_out,
                                        q.stretch, q.nu))
    print("  grid %d x %d (stretched in r), preconditioned, at most %d steps "
          "and %g s" % (nr, ntheta, steps, seconds))
    # the case layer (wr_case_run): relaxation, extent, class by the one
    # summary rule (rings r <= L_measured), as `wrinkle relax --json`
    res, rx = run_case(q, nr=nr, ntheta=ntheta, seed=seed,
                       max_steps=steps, max_seconds=seconds, ftol=1e-4,
                       etol=1e-6, converge="both", progress=True,
                       relaxer=True)
    with rx:
        rdir = rx.save(os.path.join(out, "relax"), overwrite=True)
        r, zeta = rx.radii, rx.zeta
        sheet = analysis.params_for_sheet(q)
        hist = rx.history()
        st = rx.stresses()
    e = res.energy
    print("  %d steps in %.1f s, %s, stop: %s (force_inf = %.3g, ftol 1e-4; "
          "relative energy change over 1000 steps %.2g, etol 1e-6)"
          % (res.steps, res.seconds, res.run_status, res.stop, res.force_inf,
             res.energy_change))
    print("  energy %.8g = stretch %.6g + bend %.4g + substrate %.4g + "
          "boundary %.6g" % (e.total, e.stretch, e.bend, e.substrate,
                             e.boundary))
    L_res = res.L_residual
    print("  wrinkled zone           L_measured = %.4f, L_fit = %.4f "
          "(wr_analysis_extent)  vs TFT L = %.4f (%+.1f%%), residual-"
          "corrected L = %.4f (%+.1f%%)"
          % (res.L_measured, res.L_fit, L, 100 * (res.L_measured / L - 1),
             L_res, 100 * (res.L_measured / L_res - 1)))
    # the paper's analysis on the case's rings (r <= L_measured, at least
    # 2; all rings if flat) with the sheet's flat floor (flat rings: m =
    # NaN, Psi = 0, no defects); the class and defect count are the case's
    n = res.n_summary or r.size
    rw, zw = r[:n], np.ascontiguousarray(zeta[:n])
    with analysis.Analysis(rw, zw.shape[1], **sheet) as an:
        wn = an.wrinkle_number(zw)
        d = an.defects(zw)
        ep = an.ell_par(zw)
        psi, m_used = an.demodulate(zw)
    sm = res.summary
    npy.save(os.path.join(rdir, "psi.npy"), psi)
    L_an = float(res.r[res.wrinkled].max()) if res.wrinkled.any() else 1.0
    print("  outermost wrinkled ring %.4f (analysis: rms above 5%% of the "
          "largest and the sheet's floor)  vs TFT L (%+.1f%%)"
          % (L_an, 100 * (L_an / L - 1)))
    mb = scales.m_bar(q, rw)
    band = (rw >= 1.3) & (rw <= 2.6) & (wn.m_acf > 0)
    ratio = wn.m_acf[band] / mb[band]
    rs = _stats(ratio)
    print("  wrinkle number          m(r)/m_bar(r) over 1.3 <= r <= 2.6: mean "
          "%.3f, range [%.3f, %.3f] (%d rings)" % (rs["mean"], rs["min"],
                                                   rs["max"], rs["n"]))
    print("  m, innermost/outermost  %g, %g  (m_bar: %.1f, %.1f)"
          % (sm.m_inner, sm.m_outer, scales.m_bar(q, 1.0),
             scales.m_bar(q, L_an)))
    print("  defects                 %d (net charge %+d), %.3f per wrinkle: "
          "%s" % (sm.n_defects, sm.net_charge, sm.defects_per_wrinkle,
                  sm.pattern))
    # the buffer spacing (SI: "the size of a smectic region corresponds to
    # a half-wavelength of the modulation envelope"), on rings with >= 6
    # buffers (NaN on the others), against Eq. 17 as published (TFT L)
    # and with the residual-state extent L_residual
    inner = (rw > 1.0) & (rw < 0.9 * L) & np.isfinite(ep.ell_par_over_lambda)
    eq17 = np.where(inner, scales.ell_par_over_lambda_eq17(q, rw), np.nan)
    eq17r = np.where(inner, scales.ell_par_over_lambda_eq17(q, rw, L_res),
                     np.nan)
    qm, qe = _stats(ep.ell_par_over_lambda[inner]), _stats(eq17[inner])
    qr = _stats(eq17r[inner])
    print("  ell_par/lambda          buffer spacing mean %.3g (range "
          "%.3g-%.3g, %d rings) vs ell_par_eq17 mean %.3g (range %.3g-%.3g),"
          " with L_residual %.3g (range %.3g-%.3g)"
          % (qm["mean"], qm["min"], qm["max"], qm["n"], qe["mean"],
             qe["min"], qe["max"], qr["mean"], qr["min"], qr["max"]))
    wz = (st.r > 1.1) & (st.r < 0.8 * res.L_measured)
    lm = tft.lame(q, st.r)
    hoop = float(np.median(st.sigma_tt[wz])) if wz.any() else math.nan
    hoop9 = -2 * math.sqrt(q.eps * q.bo)
    print("  hoop stress             ring-mean sigma_tt over 1.1 < r < 0.8 "
          "L_measured: median %.4f; Eq. 9 residual -2 sqrt(B K) = %.4f, TFT "
          "0, unwrinkled Lame state down to %.3f" % (hoop, hoop9,
                                                    lm.sigma_tt.min()))
    vts = os.path.join(rdir, "sheet.vts")
    try:
        import vtk
        rd = vtk.vtkXMLStructuredGridReader()
        rd.SetFileName(vts)
        rd.Update()
        npts = rd.GetOutput().GetNumberOfPoints()
        print("  outputs                 %s (.npy, energy.csv, checkpoint); "
              "sheet.vts read by VTK: %d points" % (rdir, npts))
    except ImportError:
        npts = None
        print("  outputs                 %s (.npy, sheet.vts, energy.csv, "
              "checkpoint)" % rdir)
    # the figure
    fig, axs = plot.new_figure((16, 9.5), 2, 3)
    zoom = r <= 1.25 * L
    plot.pattern(zeta[zoom], r[zoom], params=q, ax=axs[0, 0], r_max=None,
                 title="relaxed zeta (tau %g, Bo %g)" % (q.tau, q.bo))
    plot.wrinkle_number(rw[wn.m_acf > 0], wn.m_acf[wn.m_acf > 0], q,
                        ax=axs[0, 1], label="m(r), autocorrelation")
    plot.modulation_length(rw[inner], ep.ell_par_over_lambda[inner], q,
                           ax=axs[0, 2], label="buffer spacing (>= 6 buffers)")
    plot.amplitude(psi, rw, defects=d, ax=axs[1, 0],
                   title="|Psi| (m_a = %d) and defects" % m_used)
    energy_title = convergence_title(res)
    plot.energy_convergence(np.append(hist.step, res.steps),
                            np.append(hist.total, e.total),
                            np.append(hist.force_inf, res.force_inf),
                            ax=axs[1, 1], xlabel="step", title=energy_title)
    a = axs[1, 2]
    a.plot(st.r, st.sigma_rr, "C0.", ms=3, label=r"$\sigma_{rr}$ relaxed")
    a.plot(st.r, st.sigma_tt, "C1.", ms=3,
           label=r"$\sigma_{\theta\theta}$ relaxed")
    f = tft.fields(q, st.r)
    a.plot(st.r, f.sigma_rr, "C0-", label=r"$\sigma_{rr}$ TFT")
    a.plot(st.r, f.sigma_tt, "C1-", label=r"$\sigma_{\theta\theta}$ TFT")
    a.plot(st.r, lm.sigma_tt, "C1:", label=r"$\sigma_{\theta\theta}$ Lamé")
    a.axvline(L, color="k", ls="--", lw=0.7)
    a.set_xlim(1, min(q.r_out, 2.5 * L))
    a.set_xlabel("r / R_in")
    a.set_ylabel(r"ring-averaged stress / $\gamma_{in}$")
    a.legend(fontsize="small")
    a.set_title("stresses: relaxed vs TFT")
    png = plot.save(fig, os.path.join(out, summary.get("figure_name",
                                                      "demo.png")))
    print("  figure                  %s" % png)
    summary["converged"] = bool(res.converged)
    summary["relax"] = dict(
        params=q.as_dict(), nr=int(r.size), ntheta=int(zeta.shape[1]),
        steps=int(res.steps), seconds=res.seconds, converged=res.converged,
        status=res.run_status, stop=res.stop, status_code=res.status,
        force_inf=res.force_inf, energy_change=res.energy_change,
        energy_title=energy_title,
        energy=e._asdict(), L_measured=res.L_measured, L_fit=res.L_fit,
        L_tft=L, L_residual=L_res,
        L_analysis=L_an, summary_rings=int(res.n_summary),
        zeta_max=res.zeta_max, m_over_mbar=rs, defects=int(sm.n_defects),
        net_charge=int(sm.net_charge), pattern=sm.pattern,
        defects_per_wrinkle=sm.defects_per_wrinkle,
        ell_par_over_lambda_measured=qm, ell_par_over_lambda_eq17=qe,
        ell_par_over_lambda_eq17_residual=qr,
        hoop_stress_median=hoop, hoop_stress_eq9=hoop9,
        vts_points=npts, figure=png)
    return fig


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tau", type=float, default=6.0)
    ap.add_argument("--bond", type=float, default=27.0)
    ap.add_argument("--eps", type=float, default=1e-4 / 27)
    ap.add_argument("--rout", type=float, default=12.0)
    ap.add_argument("--out", default="out/demo")
    ap.add_argument("--quick", action="store_true",
                    help="small, fast version (for the tests)")
    env = os.environ.get
    ap.add_argument("--steps", type=int,
                    default=int(env("WRINKLE_DEMO_STEPS", 200000)),
                    help="relaxation step cap (the run stops at "
                    "convergence: force_inf <= 1e-4 and relative energy "
                    "change <= 1e-6 over the last 1000 steps)")
    ap.add_argument("--seconds", type=float,
                    default=float(env("WRINKLE_DEMO_SECONDS", 175)),
                    help="wall-clock cap of the relaxation")
    ap.add_argument("--nr", type=int, default=120)
    ap.add_argument("--ntheta", type=int, default=512)
    ap.add_argument("--no-relax", action="store_true")
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    t0 = time.time()
    p = wrinkle.Params(tau=a.tau, bo=a.bond, eps=a.eps, r_out=a.rout)
    ok = tft_part(p, a.out)
    summary = {"tft": tft.report(p), "converged": None}
    if wrinkle.relax.available() and not a.no_relax:
        if a.quick:
            a.seconds, a.nr, a.ntheta = min(a.seconds, 3.0), 24, 128
        relax_part(a.out, a.seconds, a.nr, a.ntheta, summary,
                   steps=a.steps)
    else:
        print("(no relaxer in this build: TFT part only)")
    with open(os.path.join(a.out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1, default=float,
                  allow_nan=True)
    print("demo finished in %.1f s" % (time.time() - t0))
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
