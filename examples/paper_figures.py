"""The paper's Figs. 2E-H, 2I and 4E redone from converged relaxed sheets
(docs/figures.md): reads a phase-diagram sweep run with --save-fields (the
table DIR/results.csv, DIR/phase.json and FIELDS/case-ID/{zeta,radii}.npy,
sheet.json) and writes three figures and their tables.

    /usr/bin/python3 examples/paper_figures.py SWEEP_DIR FIELDS_DIR \\
        [--also SWEEP_DIR2 FIELDS_DIR2 ...] [--figures docs/figures]
        [--data docs/data] [--tau-eh T] [--sections abc]
        [--tag NAME --label TEXT --baseline SWEEP_DIR0 FIELDS_DIR0 ...]

--also adds the cases of another sweep (e.g. one tau run on its own): the
boundary and the fit are then computed from all tables together.

(a) Fig. 2E-H (fig2eh_m_of_r.png, fig2eh.json): the top view and m(r)
    against m_bar(r) of the defect-free case of smallest Bo and the
    defect-rich case of largest Bo at tau = --tau-eh (default: the tau
    with the most cases).
(b) Fig. 2I (fig2i_phase.png, fig2i_phase.json): every converged case,
    Bo_c(tau) with its bracket [Bo_lo, Bo_hi] and the fit of phase.json
    (wr_phase_fit_power_law) against the paper's -3.4 +- 0.3 and the
    theory's -4.
(c) Fig. 4E (fig4e_ell_par.png, fig4e_ell_par.json): for every converged
    defect-rich case, the measured ell_par/lambda, the spacing of the
    buffers (SI: "the size of a smectic region corresponds to a
    half-wavelength of the modulation envelope"; wr_analysis_zones), against
    Eq. 17 as published (ell_par_eq17, TFT L) and beside it with the
    residual-state extent (ell_par_eq17_residual), at up to five radii
    evenly spread over the wrinkled rings with at least 6 buffers (rings
    with fewer have no value; their number is printed, and a case with
    fewer than two such rings is left out).
    With --sections c --tag NAME (e.g. lowest, for a sweep run with
    --protocol lowest) the files are fig4e_NAME_ell_par.{png,json}; with
    --baseline the same cases of another sweep (e.g. seeded starts) are
    drawn in grey and compared case by case (energy difference, class,
    defects, median measured/Eq. 17; the JSON's "comparison").
Every number printed is computed here from the files; nothing is typed in.
"""
import argparse
import csv
import json
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "python"))
import wrinkle  # noqa: E402
from wrinkle import plot, sweep, tft  # noqa: E402

sys.path.insert(0, HERE)
import paper_case  # noqa: E402  (its measure(): the same measurements)


def read_table(sweep, fields):
    with open(os.path.join(sweep, "results.csv")) as f:
        rows = list(csv.DictReader(f))
    for w in rows:
        for k in ("tau", "bo", "eps", "L_measured", "L_fit", "energy"):
            w[k] = float(w[k])
        w["id"] = int(w["id"])
        w["fields"] = fields
        w["sweep"] = sweep
    return rows


def case_params(w, fields):
    fields = w.get("fields", fields)
    sheet = wrinkle.rundir.read_sheet_json(
        os.path.join(fields, "case-%d" % w["id"]))
    if sheet is None:
        raise FileNotFoundError("case %d has no sheet.json in %s"
                                % (w["id"], fields))
    return sheet.params


_MEASURED = {}


def measure(w, fields):
    """paper_case.measure on the case's saved fields (zeta.npy, radii.npy,
    the layout of a relax directory), with the case's parameters; each
    case directory is measured once (fig_4e and its baseline comparison
    both ask)."""
    run = os.path.join(w.get("fields", fields), "case-%d" % w["id"])
    if run not in _MEASURED:
        p = case_params(w, fields)
        m = paper_case.measure(run, p)
        m["p"] = p
        _MEASURED[run] = m
    return _MEASURED[run]


def finite_or_none(x):
    x = float(x)
    return x if math.isfinite(x) else None


def fig_eh(rows, fields, tau, figdir, datadir):
    conv = [w for w in rows if w["converged"] == "yes" and w["tau"] == tau]
    free = sorted((w for w in conv if w["class"] == "defect-free"),
                  key=lambda w: w["bo"])
    rich = sorted((w for w in conv if w["class"] == "defect-rich"),
                  key=lambda w: w["bo"])
    if not free or not rich:
        print("(a) tau %g: no converged pair of classes" % tau)
        return None
    pick = [free[0], rich[-1]]
    fig, ax = plot.new_figure(nrows=2, ncols=2, figsize=(10.0, 9.0))
    out = []
    for k, w in enumerate(pick):
        m = measure(w, fields)
        plot.pattern(m["z"], m["r"], params=m["p"], ax=ax[0][k],
                     title="%s: tau %g, Bo %.4g" % (w["class"], w["tau"],
                                                    w["bo"]))
        lim = 1.15 * tft.extent(m["p"])
        ax[0][k].set_xlim(-lim, lim)
        ax[0][k].set_ylim(-lim, lim)
        ins = m["inside"]
        plot.wrinkle_number(m["r"][ins], m["m"][ins], params=m["p"],
                            ax=ax[1][k], title="m(r) against m_bar(r), %s"
                            % w["class"])
        ratio = m["m"][ins] / m["mbar"][ins]
        ok = np.isfinite(ratio)
        print("(a) case %d tau %g Bo %.6g %s: rings %d, m %g..%g, m/m_bar "
              "%.3f..%.3f, resolved defects %s, dm %s" % (
                  w["id"], w["tau"], w["bo"], w["class"], ins.sum(),
                  np.nanmin(m["m"][ins]), np.nanmax(m["m"][ins]),
                  ratio[ok].min(), ratio[ok].max(), w["n_defects"], w["dm"]))
        out.append(dict(id=w["id"], tau=w["tau"], bo=w["bo"], eps=w["eps"],
                        cls=w["class"], n_defects=int(w["n_defects"]),
                        dm=int(w["dm"]), L_measured=finite_or_none(m["L"]),
                        r=[float(x) for x in m["r"][ins]],
                        m=[finite_or_none(x) for x in m["m"][ins]],
                        m_bar=[float(x) for x in m["mbar"][ins]]))
    plot.save(fig, os.path.join(figdir, "fig2eh_m_of_r.png"))
    json.dump(dict(cases=out), open(os.path.join(datadir, "fig2eh.json"),
                                    "w"), indent=1)
    return out


def fig_i(rows, sweepdir, figdir, datadir):
    """The boundary and fit from the table itself (wr_phase_boundary,
    wr_phase_fit_power_law, converged cases only), as phase.json has them
    at the end of a sweep."""
    trows = []
    for d in sweepdir:
        trows += sweep.read_table(os.path.join(d, "results.csv"))
    points = sweep.phase_boundary(trows)
    try:
        pf = sweep.fit_power_law(points)
        fit = dict(exponent=pf.exponent, exponent_stderr=pf.exponent_stderr,
                   log_prefactor=pf.log_prefactor,
                   log_prefactor_stderr=pf.log_prefactor_stderr,
                   npoints=pf.npoints)
    except wrinkle.WrinkleError:
        fit = None
    if fit and not fit["npoints"]:
        fit = None
    conv = [w for w in rows if w["converged"] == "yes" and
            w["class"] in ("defect-free", "defect-rich")]
    if not conv:
        print("(b) no converged classified case: no figure")
        return [], None
    fig, ax = plot.new_figure(figsize=(6.5, 5.0))
    f3 = None
    if fit:
        f3 = (math.exp(fit["log_prefactor"]), fit["exponent"],
              fit["exponent_stderr"])
    plot.phase_diagram([w["tau"] for w in conv], [w["bo"] for w in conv],
                       [w["class"] == "defect-rich" for w in conv], fit=f3,
                       ax=ax, title="Fig. 2I at sqrt(Bo eps) = %.3g (converged "
                       "cases)" % math.sqrt(conv[0]["bo"] * conv[0]["eps"]))
    ph = dict(points=[{k: (finite_or_none(v) if isinstance(v, float) else v)
                       for k, v in q._asdict().items()} for q in points])
    pts = []
    for q in ph["points"]:
        lo, hi = q["bo_lo"], q["bo_hi"]
        ratio = hi / lo if lo and hi else None
        if lo and hi:
            ax.plot([q["tau"], q["tau"]], [lo, hi], "k-", lw=3, alpha=0.4)
        print("(b) tau %g: Bo_c %s in [%s, %s], ratio %s, cases %d, "
              "misclassified %d, unconverged %d" % (
                  q["tau"], q["bo_c"], lo, hi,
                  "%.3f" % ratio if ratio else None, q["n_cases"],
                  q["n_misclassified"], q["n_unconverged"]))
        pts.append(dict(q, bracket_ratio=ratio))
    if fit:
        print("(b) fit Bo_c = %.4g (tau - 2)^(%.3f +- %.3f) over %d taus; "
              "paper -3.4 +- 0.3 (%.1f sigma), theory -4 (%.1f sigma)" % (
                  f3[0], f3[1], f3[2], fit["npoints"],
                  abs(f3[1] + 3.4) / math.hypot(f3[2], 0.3),
                  abs(f3[1] + 4) / f3[2]))
    plot.save(fig, os.path.join(figdir, "fig2i_phase.png"))
    json.dump(dict(points=pts, fit=fit, cases=[
        dict(id=w["id"], sweep=w["sweep"], tau=w["tau"], bo=w["bo"],
             cls=w["class"], steps=int(w["steps"])) for w in conv]),
        open(os.path.join(datadir, "fig2i_phase.json"), "w"), indent=1)
    return pts, fit


WINDOW_RMIN, WINDOW_FRAC = 1.5, 0.9  # docs/low_lying.md's window
PAIR_TOL = 0.005  # per-case medians closer than this count as unchanged


def window_median(m):
    """The median of measured/ell_par_eq17 over the rings 1.5 <= r <= 0.9
    L_residual with a buffer spacing (the window of docs/low_lying.md,
    which keeps the inner edge and the zone's end, where Eq. 17 falls to
    0, out), with its ring count; None without such a ring."""
    lres = tft.extent_residual(m["p"])
    r = m["r"]
    sel = ((r >= WINDOW_RMIN) & (r <= WINDOW_FRAC * lres) &
           np.isfinite(m["ell_par"]) & np.isfinite(m["ell_par_eq17"]))
    if not sel.any():
        return None
    q = m["ell_par"][sel] / m["ell_par_eq17"][sel]
    return dict(median=float(np.median(q)), rings=int(sel.sum()))


def picked_rings(m, nradii):
    """Up to nradii rings evenly spread over the wrinkled rings with a
    buffer spacing and both Eq. 17 values, or None if fewer than two."""
    ins = np.flatnonzero(m["inside"])
    okr = ins[np.isfinite(m["ell_par"][ins]) &
              np.isfinite(m["ell_par_eq17"][ins]) &
              np.isfinite(m["ell_par_eq17_residual"][ins])]
    if okr.size < 2:
        return okr, None
    k = min(nradii, okr.size)
    return okr, okr[np.linspace(0, okr.size - 1, k).round().astype(int)]


def median_ratio(m, pick):
    q = m["ell_par"][pick] / m["ell_par_eq17"][pick]
    q = q[np.isfinite(q)]
    return float(np.median(q)) if q.size else math.nan


def compare_baseline(rows, base, fields, nradii):
    """Per case of rows (matched to base by tau and Bo): the energy above
    or below the baseline's state, the class and defects of both, and the
    median measured/Eq. 17 of each over its own picked rings."""
    def key(w):  # the sheet: tau, Bo and the softness
        return tuple("%.12g" % w[k] for k in ("tau", "bo", "eps"))
    bmap = {}
    for w in base:
        if key(w) in bmap:
            raise SystemExit("paper_figures: the baselines hold tau %g, Bo "
                             "%g, eps %g twice" % (w["tau"], w["bo"], w["eps"]))
        bmap[key(w)] = w
    out, unmatched = [], 0
    for w in rows:
        b = bmap.get(key(w))
        if b is None or w["converged"] != "yes" or b["converged"] != "yes":
            unmatched += 1
            continue
        de = w["energy"] - b["energy"]
        rec = dict(id=w["id"], sweep=w["sweep"], id_baseline=b["id"],
                   sweep_baseline=b["sweep"], tau=w["tau"], bo=w["bo"],
                   eps=w["eps"], energy=finite_or_none(w["energy"]),
                   energy_baseline=finite_or_none(b["energy"]),
                   de=finite_or_none(de),
                   de_rel=finite_or_none(de / abs(b["energy"]))
                   if b["energy"] != 0 else None,
                   cls=w["class"], cls_baseline=b["class"],
                   n_defects=int(w["n_defects"]),
                   n_defects_baseline=int(b["n_defects"]))
        for tag, x, fl in (("", w, fields), ("_baseline", b, b["fields"])):
            q, wq = math.nan, None
            if x["class"] == "defect-rich":
                m = measure(x, fl)
                _, pick = picked_rings(m, nradii)
                if pick is not None:
                    q = median_ratio(m, pick)
                wq = window_median(m)
            rec["ratio" + tag] = finite_or_none(q)
            rec["window" + tag] = wq["median"] if wq else None
        out.append(rec)
        fr = lambda v, f="%.3f": f % v if v is not None else "none"
        print("(c) tau %g Bo %.5g: E %.10f, %s (%s relative) from the "
              "baseline's; %s (%d defects) against %s (%d); median "
              "measured/ell_par_eq17 %s against %s" % (
                  w["tau"], w["bo"], w["energy"], fr(rec["de"], "%+.3g"),
                  fr(rec["de_rel"], "%+.2g"), w["class"], rec["n_defects"],
                  b["class"], rec["n_defects_baseline"], fr(rec["ratio"]),
                  fr(rec["ratio_baseline"])))
    n_lower = sum(r["de"] is not None and r["de"] < 0 for r in out)
    n_same = sum(r["de"] == 0 for r in out)
    print("(c) %d cases compared (%d without a converged match in the "
          "baseline): %d lower than the baseline's state, %d equal, %d "
          "higher; %d changed class" % (
              len(out), unmatched, n_lower, n_same,
              len(out) - n_lower - n_same,
              sum(r["cls"] != r["cls_baseline"] for r in out)))
    paired = {}
    for key, what in (("window", "in the window %g <= r <= %g L_residual"
                       % (WINDOW_RMIN, WINDOW_FRAC)),):
        both = [r for r in out if r[key] is not None and
                r[key + "_baseline"] is not None]
        if not both:
            continue
        q = np.array([r[key] for r in both])
        q0 = np.array([r[key + "_baseline"] for r in both])
        paired[key] = dict(cases=len(both), median=float(np.median(q)),
                           median_baseline=float(np.median(q0)),
                           tolerance=PAIR_TOL,
                           higher=int(np.sum(q > q0 + PAIR_TOL)),
                           lower=int(np.sum(q < q0 - PAIR_TOL)))
        pw = paired[key]
        print("(c) %s, the %d cases with a spacing there in both: median "
              "over cases %.3f against the baseline's %.3f; %d higher, %d "
              "lower, %d within %g" % (what, pw["cases"], pw["median"],
                                       pw["median_baseline"], pw["higher"],
                                       pw["lower"], pw["cases"] - pw["higher"]
                                       - pw["lower"], PAIR_TOL))
    both = [r for r in out if r["ratio"] is not None and
            r["ratio_baseline"] is not None]
    if both:
        q = np.array([r["ratio"] for r in both])
        q0 = np.array([r["ratio_baseline"] for r in both])
        paired.update(cases=len(both), median=float(np.median(q)),
                      median_baseline=float(np.median(q0)),
                      tolerance=PAIR_TOL,
                      higher=int(np.sum(q > q0 + PAIR_TOL)),
                      lower=int(np.sum(q < q0 - PAIR_TOL)))
        print("(c) the %d cases with a buffer spacing in both: median over "
              "cases of the per-case median (its 5 radii) measured/ell_par_eq17 %.3f "
              "against the baseline's %.3f; %d higher, %d lower, %d within "
              "%g" % (len(both), paired["median"],
                      paired["median_baseline"], paired["higher"],
                      paired["lower"], len(both) - paired["higher"]
                      - paired["lower"], PAIR_TOL))
    small = sum(r["de_rel"] is not None and -1e-6 < r["de_rel"] < 0
                for r in out)
    print("(c) of the %d lower states, %d are lower by less than 1e-6 of "
          "|E|, the stopping rule's relative energy tolerance"
          % (n_lower, small))
    return out, paired or None


def fig_4e(rows, fields, figdir, datadir, nradii=5, tag="", label="",
           base=None, base_name="baseline"):
    rich = [w for w in rows if w["converged"] == "yes" and
            w["class"] == "defect-rich"]
    fig, ax = plot.new_figure(figsize=(6.0, 5.5))
    out, allm, alle, aller, allz, win = [], [], [], [], [], []
    basepts = []
    for w in (b for b in (base or []) if b["converged"] == "yes" and
              b["class"] == "defect-rich"):
        m = measure(w, w["fields"])
        _, pick = picked_rings(m, nradii)
        if pick is not None:
            basepts.append((m["ell_par_eq17"][pick], m["ell_par"][pick]))
    for k, (e17, meas) in enumerate(basepts):
        ok = np.isfinite(meas) & np.isfinite(e17)
        ax.plot(e17[ok], meas[ok], "o", ms=6, mfc="none", color="0.6",
                label="%s (%d cases)" % (base_name, len(basepts)) if k == 0
                else None)
    import matplotlib
    colours = matplotlib.colormaps["tab10" if len(rich) <= 10 else "tab20"]
    for w in rich:
        m = measure(w, fields)
        okr, pick = picked_rings(m, nradii)
        ins = np.flatnonzero(m["inside"])
        if pick is None:
            print("(c) case %d tau %g Bo %.5g: %d of %d wrinkled rings have "
                  ">= 6 buffers: left out" % (w["id"], w["tau"], w["bo"],
                                              okr.size, ins.size))
            continue
        wq = window_median(m)
        if wq is not None:
            win.append(dict(id=w["id"], tau=w["tau"], bo=w["bo"],
                            n_defects=int(w["n_defects"]), **wq))
        meas = m["ell_par"][pick]
        e17 = m["ell_par_eq17"][pick]
        e17r = m["ell_par_eq17_residual"][pick]
        zw = m["zone_width"][pick]
        ok = np.isfinite(meas) & np.isfinite(e17)
        allz += list((zw / e17)[ok & np.isfinite(zw)])
        allm += list(meas[ok])
        alle += list(e17[ok])
        aller += list(e17r[ok])
        ax.plot(e17[ok], meas[ok], "o", ms=4, color=colours(len(out)),
                label="tau %g, Bo %.3g" % (w["tau"], w["bo"]))
        out.append(dict(id=w["id"], tau=w["tau"], bo=w["bo"],
                        r=[float(x) for x in m["r"][pick]],
                        ell_par=[finite_or_none(x) for x in meas],
                        ell_par_eq17=[finite_or_none(x) for x in e17],
                        ell_par_eq17_residual=[finite_or_none(x)
                                               for x in e17r],
                        zone_width=[finite_or_none(x) for x in zw]))
        print("(c) case %d tau %g Bo %.5g (%d of %d wrinkled rings with >= 6 "
              "buffers): measured/ell_par_eq17 at r = %s: %s" % (
            w["id"], w["tau"], w["bo"], okr.size, ins.size,
            " ".join("%.3f" % x for x in m["r"][pick]),
            " ".join("%.3f" % (a / b) if math.isfinite(a / b) else "nan"
                     for a, b in zip(meas, e17))))
    allm, alle, aller = np.array(allm), np.array(alle), np.array(aller)
    if allm.size:
        lim = [0.5 * min(allm.min(), alle.min()),
               2.0 * max(allm.max(), alle.max())]
        ax.plot(lim, lim, "k--", lw=1, label="measured = Eq. 17")
        ax.set_xscale("log")
        ax.set_yscale("log")
        for name, e in (("ell_par_eq17 (TFT L)", alle),
                        ("ell_par_eq17_residual (L_residual)", aller)):
            q = allm / e
            print("(c) %d cases, %d points: measured/%s median %.3f, "
                  "quartiles %.3f..%.3f" % (len(out), allm.size, name,
                                            np.median(q),
                                            np.percentile(q, 25),
                                            np.percentile(q, 75)))
        if allz:
            q = np.array(allz)
            print("(c) beside it, the zone width (edge to edge of the smectic "
                  "part, %d points) / ell_par_eq17 (TFT L): median %.3f, "
                  "quartiles %.3f..%.3f" % (q.size, np.median(q),
                                            np.percentile(q, 25),
                                            np.percentile(q, 75)))
    if win:
        q = np.array([x["median"] for x in win])
        print("(c) in the window %g <= r <= %g L_residual (docs/low_lying.md): "
              "per-case median measured/ell_par_eq17 %s; median over the %d "
              "cases %.3f" % (WINDOW_RMIN, WINDOW_FRAC, " ".join(
                  "%.3f" % x for x in q), q.size, np.median(q)))
        qd = np.array([x["median"] for x in win if x["n_defects"] > 0])
        if qd.size:
            print("(c) in the window, the %d cases with resolved defects: "
                  "median %.3f; the %d defect-rich by the change of m alone: "
                  "%s" % (qd.size, np.median(qd), q.size - qd.size, " ".join(
                      "%.3f" % x["median"] for x in win
                      if x["n_defects"] == 0) or "none"))
    ax.set_xlabel(r"Eq. 17 $\ell_\parallel/\lambda$ (TFT $L$)")
    ax.set_ylabel(r"measured buffer spacing $\ell_\parallel/\lambda$")
    ax.set_title("Fig. 4E%s%sdefect-rich cases, up to 5 radii each"
                 % (label, ": " if len(label) <= 20 else "\n"))
    ax.legend(fontsize="x-small", ncol=2)
    plot.save(fig, os.path.join(figdir, "fig4e%s_ell_par.png" % tag))
    comparison, paired = (compare_baseline(rows, base, fields, nradii)
                          if base else (None, None))
    extra = dict(comparison=comparison, paired=paired) if base else {}
    json.dump(dict(extra, cases=out, median_ratio=finite_or_none(
        np.median(allm / alle)) if allm.size else None,
        median_ratio_residual=finite_or_none(
            np.median(allm / aller)) if allm.size else None,
        median_ratio_zone_width=finite_or_none(
            np.median(allz)) if allz else None,
        window=dict(r_min=WINDOW_RMIN, frac_L_residual=WINDOW_FRAC,
                    cases=win, median=float(np.median(
                        [x["median"] for x in win])) if win else None,
                    median_with_defects=float(np.median(
                        [x["median"] for x in win if x["n_defects"] > 0]))
                    if any(x["n_defects"] > 0 for x in win) else None),
        points=int(allm.size)),
        open(os.path.join(datadir, "fig4e%s_ell_par.json" % tag), "w"),
        indent=1)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("sweep")
    ap.add_argument("fields")
    ap.add_argument("--figures", default="docs/figures")
    ap.add_argument("--data", default="docs/data")
    ap.add_argument("--tau-eh", type=float, default=None)
    ap.add_argument("--also", nargs=2, action="append", default=[],
                    metavar=("SWEEP", "FIELDS"))
    ap.add_argument("--sections", default="abc",
                    help="which of (a), (b), (c) to make (default abc)")
    ap.add_argument("--tag", default="",
                    help="(c) only: written as fig4e_TAG_ell_par.{png,json} "
                         "and titled 'Fig. 4E, TAG states'")
    ap.add_argument("--baseline", nargs=2, action="append", default=[],
                    metavar=("SWEEP", "FIELDS"),
                    help="(c) only: a sweep of the same cases (e.g. seeded "
                         "starts) drawn in grey and compared case by case "
                         "(repeat it for the sweeps of --also)")
    ap.add_argument("--label", help="(c) the title's note (default: "
                    "'TAG states')")
    ap.add_argument("--baseline-name", default="baseline",
                    help="(c) the baseline's legend entry")
    a = ap.parse_args()
    if set(a.sections) - set("abc") or not a.sections:
        ap.error("--sections: letters of abc, not %r" % a.sections)
    if a.tag and not a.tag.replace("_", "").replace("-", "").isalnum():
        ap.error("--tag %r: letters, digits, - and _ only" % a.tag)
    if (a.tag or a.baseline or a.label) and set(a.sections) != {"c"}:
        ap.error("--tag and --baseline belong to section (c): add "
                 "--sections c")
    rows = read_table(a.sweep, a.fields)
    for sw, fl in a.also:
        rows += read_table(sw, fl)
    base = [w for sw, fl in a.baseline for w in read_table(sw, fl)] or None
    os.makedirs(a.figures, exist_ok=True)
    os.makedirs(a.data, exist_ok=True)
    taus = sorted({w["tau"] for w in rows})
    tau = a.tau_eh if a.tau_eh is not None else max(
        taus, key=lambda t: sum(w["tau"] == t for w in rows))
    if "a" in a.sections:
        fig_eh(rows, a.fields, tau, a.figures, a.data)
    if "b" in a.sections:
        fig_i(rows, [a.sweep] + [sw for sw, _ in a.also], a.figures, a.data)
    if "c" in a.sections:
        fig_4e(rows, a.fields, a.figures, a.data,
               tag="_" + a.tag if a.tag else "",
               label=", " + a.label if a.label else
               ", %s states" % a.tag if a.tag else "", base=base,
               base_name=a.baseline_name)
    return 0


if __name__ == "__main__":
    sys.exit(main())
