"""The paper's own simulation case (Fig. 4C-D): tau 6, Bo 27, sqrt(Bo eps)
0.01, nu 0.3, R_out 12, Y/gamma_in 1e3, seed 5, relaxed by `wrinkle relax`
on two grids; this script compares the two relaxed sheets.

Run (from the repository root; each relax writes its JSON to stdout):
    bin/wrinkle relax --tau 6 --bond 27 --sqrt-bo-eps 0.01 --stretch 1e3 \\
        --rout 12 --seed 5 --converge both --out runs/auto --json > runs/auto.json
    bin/wrinkle relax ... --nr 501 --ntheta 1458 --out runs/fine --json \\
        > runs/fine.json
    /usr/bin/python3 examples/paper_case.py runs/auto runs/fine \\
        --figure docs/figures/paper_case.png

For each run it prints grid, steps, seconds, energy, L (measured, fit)
against the residual-compression extent (docs/theory.md Sec. 8.1) and the
TFT extent, m(r)/m_bar(r), resolved defects and the class, and the
measured ell_par/lambda (the buffer spacing, SI: "the size of a smectic
region corresponds to a half-wavelength of the modulation envelope";
rings with at least 6 buffers) against Eq. 17 as published (TFT L) and
with the residual-state extent L_residual; then the changes between the
two grids.  The figure has zeta(theta) at r = 2.4 (Fig. 4C), m(r) against
m_bar(r), and ell_par/lambda against r with Eq. 17 (Fig. 4D).
"""
import argparse
import json
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "python"))
import wrinkle  # noqa: E402
from wrinkle import analysis, case, relax, scales, tft  # noqa: E402


def params_of(run):
    d = json.load(open(run + ".json"))
    p = wrinkle.Params(tau=6.0, bo=27.0, eps=0.01 ** 2 / 27.0, stretch=1e3,
                       r_out=12.0, nu=0.3)
    return d, p


def measure_handle(run, p, r, z):
    """The run's checkpoint, or for a sweep's saved fields (zeta.npy,
    radii.npy and sheet.json, no checkpoint) a handle of the same grid
    holding zeta: wr_case_measure reads zeta only."""
    ck = os.path.join(run, "checkpoint.wrc")
    if os.path.exists(ck):
        return relax.Relaxer.from_checkpoint(ck)
    rx = relax.Relaxer(p, nr=r.size, ntheta=z.shape[1])
    try:
        if not np.allclose(rx.radii, r, rtol=1e-12, atol=0.0):
            raise ValueError("%s: no checkpoint.wrc, and its radii.npy is "
                             "not the relaxer's default grid of %d rings"
                             % (run, r.size))
        zero = np.zeros_like(z)
        rx.set_state(zero, zero, z)
    except Exception:
        rx.close()
        raise
    return rx


def measure(run, p):
    z = np.load(os.path.join(run, "zeta.npy"))
    r = np.load(os.path.join(run, "radii.npy")).reshape(-1)  # (nr,) or (nr, 1)
    # the case's extent and class (wr_case_measure on the run's checkpoint:
    # the summary over the rings r <= L_measured, at least 2)
    with measure_handle(run, p, r, z) as rx:
        cm = case.measure(rx)
    L, sm = cm.L_measured, cm.summary
    inside = cm.wrinkled & (r <= L) if np.isfinite(L) else cm.wrinkled
    ap = analysis.params_for_sheet(p)
    with analysis.Analysis(r, z.shape[1], **ap) as a:
        wn = a.wrinkle_number(z)
        zones = a.zones(z)
    mbar = scales.m_bar(p, r)
    # Eq. 17 exists inside the zone only (NaN beyond): as published (TFT L)
    # and with the residual-state extent
    eq17 = scales.ell_par_over_lambda_eq17(p, r)
    eq17_res = scales.ell_par_over_lambda_eq17(p, r, tft.extent_residual(p))
    return dict(z=z, r=r, L=L, L_fit=cm.L_fit, m=wn.m_acf, mbar=mbar,
                inside=inside, ell_par=zones.ell_par_over_lambda,
                zone_width=zones.zone_width_over_lambda,
                halfheight_width=zones.halfheight_width_over_lambda,
                n_buffers=zones.n_buffers, ell_par_eq17=eq17,
                ell_par_eq17_residual=eq17_res, summary=sm)


def ring_near(r, r0):
    return int(np.argmin(np.abs(r - r0)))


def report(name, d, m, L_res, L_tft):
    ratio = m["m"][m["inside"]] / m["mbar"][m["inside"]]
    w = m["ell_par"][m["inside"]]
    e = m["ell_par_eq17"][m["inside"]]
    er = m["ell_par_eq17_residual"][m["inside"]]
    ok = np.isfinite(w) & np.isfinite(e) & np.isfinite(er)
    print("%s: grid %d x %d, %d steps, %.1f s, status %s, energy %.10g, "
          "force_inf %.3g, energy change %s" % (
              name, d["nr"], d["ntheta"], d["steps"], d["seconds"],
              d["status"], d["energy"]["total"], d["force_inf"],
              d.get("energy_change")))
    print("  L_measured %.4f, L_fit %.4f; residual extent %.4f (%+.1f%%), "
          "TFT %.4f" % (m["L"], m["L_fit"], L_res,
                        100 * (m["L"] / L_res - 1), L_tft))
    print("  m(r)/m_bar(r) %.3f .. %.3f (m %g .. %g); class %s, resolved "
          "defects %d (net %d)" % (ratio.min(), ratio.max(),
                                   np.nanmin(m["m"][m["inside"]]),
                                   np.nanmax(m["m"][m["inside"]]),
                                   m["summary"].pattern,
                                   m["summary"].n_defects,
                                   m["summary"].net_charge))
    if ok.any():
        print("  ell_par/lambda (buffer spacing) median %.3f over %d rings "
              "with >= 6 buffers; ell_par_eq17 (TFT L) median %.3f, "
              "measured/ell_par_eq17 median %.3f; with L_residual median "
              "%.3f, measured/that %.3f" % (
                  np.median(w[ok]), ok.sum(), np.median(e[ok]),
                  np.median(w[ok] / e[ok]), np.median(er[ok]),
                  np.median(w[ok] / er[ok])))
        zw = m["zone_width"][m["inside"]]
        okz = ok & np.isfinite(zw)
        if okz.any():
            print("  beside it, the zone width (edge to edge of the smectic "
                  "part) median %.3f over %d rings, /ell_par_eq17 median %.3f"
                  % (np.median(zw[okz]), okz.sum(),
                     np.median(zw[okz] / e[okz])))
    else:
        print("  ell_par/lambda: no ring with >= 6 buffers (null)")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+", help="run directories (DIR and DIR.json)")
    ap.add_argument("--figure", help="write the figure here (PNG)")
    a = ap.parse_args()
    res = []
    for run in a.runs:
        d, p = params_of(run)
        res.append((run, d, p, measure(run, p)))
    p = res[0][2]
    L_res = tft.extent_residual(p)
    L_tft = tft.extent(p)
    for run, d, _, m in res:
        report(os.path.basename(run), d, m, L_res, L_tft)
    if len(res) >= 2:
        (_, d0, _, m0), (_, d1, _, m1) = res[0], res[-1]
        print("change between the grids: energy %.3g (relative), L_measured "
              "%+.4f, L_fit %+.4f" % (
                  d1["energy"]["total"] / d0["energy"]["total"] - 1,
                  m1["L"] - m0["L"], m1["L_fit"] - m0["L_fit"]))
        i0, i1 = ring_near(m0["r"], 2.4), ring_near(m1["r"], 2.4)
        print("  m at r = 2.4: %g and %g" % (m0["m"][i0], m1["m"][i1]))
    if a.figure:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(1, 3, figsize=(15, 4.2))
        for run, d, _, m in res:
            lab = "%d x %d" % (d["nr"], d["ntheta"])
            i = ring_near(m["r"], 2.4)
            th = np.linspace(0, 2 * np.pi, m["z"].shape[1], endpoint=False)
            ax[0].plot(th, m["z"][i], lw=0.7, label=lab)
            ins = m["inside"]
            ax[1].plot(m["r"][ins], m["m"][ins], ".", ms=3, label=lab)
            w = np.where(ins, m["ell_par"], np.nan)
            ax[2].plot(m["r"], w, ".", ms=3, label=lab)
        m = res[-1][3]
        ax[1].plot(m["r"], m["mbar"], "k-", lw=1, label=r"$\bar m(r)$")
        xmax = 1.1 * np.nanmax([x[3]["L"] for x in res])
        ax[1].set_xlim(1, xmax)
        ax[1].set_ylim(0, 1.2 * np.interp(xmax, m["r"], m["mbar"]))
        ax[2].plot(m["r"], m["ell_par_eq17"], "k-", lw=1,
                   label="Eq. 17 (TFT L)")
        ax[2].plot(m["r"], m["ell_par_eq17_residual"], "k--", lw=1,
                   label=r"Eq. 17 with $L_{residual}$")
        ax[2].set_xlim(1, 1.1 * np.nanmax([x[3]["L"] for x in res]))
        ax[0].set_xlabel(r"$\theta$")
        ax[0].set_ylabel(r"$\zeta(r = 2.4, \theta)$ / $R_{in}$")
        ax[0].set_title("Fig. 4C: deflection at r = 2.4")
        ax[1].set_xlabel("r / R_in")
        ax[1].set_ylabel("wrinkle number m(r)")
        ax[1].set_title(r"m(r) against $\bar m(r)$")
        ax[2].set_xlabel("r / R_in")
        ax[2].set_ylabel(r"$\ell_\parallel/\lambda$ (buffer spacing)")
        ax[2].set_title("Fig. 4D: buffer spacing against Eq. 17")
        for x in ax:
            x.legend(fontsize=8)
        fig.tight_layout()
        tmp = a.figure + ".tmp.png"
        fig.savefig(tmp, dpi=110)
        os.replace(tmp, a.figure)
        print("wrote %s" % a.figure)


if __name__ == "__main__":
    main()
