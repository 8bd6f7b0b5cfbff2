"""The figures physicists expect from libwrinkle (matplotlib, Agg-safe).

Every function draws into ``ax`` if given (e.g. pyplot axes in a notebook),
otherwise into a new ``matplotlib.figure.Figure`` on an Agg canvas (no
pyplot, no display needed), and returns the figure.  ``save(fig, path)``
writes a PNG of exactly figsize x dpi pixels.

  pattern(zeta, r)                 the pattern seen from above (Fig. 2A-D)
  wrinkle_number(r, m, params)     m(r) with m_bar(r) (Fig. 2E-H)
  modulation_length(r, q, params)  ell_par/lambda vs r with Eq. 17 (Fig. 4B, D)
  amplitude(psi, r, defects)       |Psi| with the defects marked
  phase_diagram(tau, bo, rich)     defect-free/-rich with the fitted line (Fig. 2I)
  energy_convergence(step, E, F)   energy and max force during a run
  tft_fields(params)               TFT stresses, Phi^2, m_bar, Eq. 17 (overview)

Arrays are [nr][ntheta], theta fastest, theta_j = 2 pi j / ntheta unless
``theta`` is given; lengths in units of R_in.
"""
import math
import os

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from .params import as_params

DEFAULT_FIGSIZE = (6.0, 4.5)
DEFAULT_DPI = 100


def new_figure(figsize=DEFAULT_FIGSIZE, nrows=1, ncols=1, **kw):
    """A Figure on its own Agg canvas and its axes (array if several)."""
    fig = Figure(figsize=figsize, layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(nrows, ncols, squeeze=True, **kw)
    return fig, axes


def _fig_ax(ax, figsize, **kw):
    if ax is not None:
        return ax.figure, ax
    return new_figure(figsize, **kw)


def save(fig, path, dpi=DEFAULT_DPI):
    """Write fig as PNG (size figsize * dpi pixels) via a temporary file
    renamed over path; returns path."""
    path = os.fspath(path)
    d = os.path.dirname(path)
    if d:
        os.makedirs(d, exist_ok=True)
    tmp = path + ".tmp%d" % os.getpid()
    try:
        if fig.canvas is None or not isinstance(fig.canvas, FigureCanvasAgg):
            FigureCanvasAgg(fig)
        fig.savefig(tmp, dpi=dpi, format="png")
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return path


def _theta(ntheta, theta):
    if theta is None:
        return 2 * math.pi * np.arange(ntheta) / ntheta
    return np.asarray(theta, dtype=float)


def _edges(x):
    """Cell edges of a monotone vector of centres."""
    x = np.asarray(x, dtype=float)
    if x.size == 1:
        return np.array([x[0] - 0.5, x[0] + 0.5])
    mid = 0.5 * (x[1:] + x[:-1])
    return np.concatenate([[x[0] - (mid[0] - x[0])], mid,
                           [x[-1] + (x[-1] - mid[-1])]])


def _polar_mesh(r, theta):
    """Cartesian cell corners for a polar grid (closed in theta)."""
    re = np.clip(_edges(r), 0.0, None)
    n = theta.size
    dth = 2 * math.pi / n if n > 1 else 2 * math.pi
    te = np.concatenate([theta - 0.5 * dth, [theta[-1] + 0.5 * dth]])
    R, T = np.meshgrid(re, te, indexing="ij")
    return R * np.cos(T), R * np.sin(T)


def _stride(nr, ntheta, max_cells):
    """Decimation strides so that the mesh has at most ~max_cells cells."""
    s = max(1.0, math.sqrt(nr * ntheta / float(max_cells)))
    return max(1, int(round(s))), max(1, int(round(s)))


def _circles(ax, radii, **kw):
    t = np.linspace(0, 2 * math.pi, 361)
    for rr in radii:
        if rr is not None and np.isfinite(rr):
            ax.plot(rr * np.cos(t), rr * np.sin(t), **kw)


def _tft_L(params):
    if params is None:
        return None
    try:
        return as_params(params).extent
    except ValueError:
        return None


def zoom_radius(zeta, r, params=None, factor=1.2):
    """factor times the extent L_measured of the wrinkled zone of zeta as
    the library measures it (wr_analysis_extent, with the sheet's flat
    floor if params are given), or None where it finds no wrinkles (or
    cannot analyse the grid)."""
    from . import analysis
    z = np.ascontiguousarray(zeta, dtype=float)
    try:
        kw = analysis.params_for_sheet(params) if params is not None else {}
        with analysis.Analysis(r, z.shape[1], **kw) as a:
            L = a.extent(z).L_measured
    except (ValueError, NotImplementedError):
        return None
    return factor * L if math.isfinite(L) else None


_MARK_STYLES = [dict(color="C2", ls="-"), dict(color="C4", ls=":"),
                dict(color="C1", ls="-.")]


def pattern(zeta, r, theta=None, params=None, ax=None, cmap="RdBu_r",
            title=None, colorbar=True, max_cells=400_000, clip=99.0,
            figsize=(5.5, 5.0), r_max="auto", marks=None):
    """The deflection zeta(r, theta) seen from above, like the panels of
    Fig. 2A-D.  With params the inner edge r = 1 and the TFT extent L are
    drawn as circles; marks ({label: radius}) adds named circles (e.g. the
    measured extent) with a legend.  r_max: only the rings r <= r_max are
    drawn; "auto" (the default) zooms to the wrinkled zone, 1.2 times its
    measured extent (zoom_radius), the whole sheet where no wrinkles are
    found; None: the whole sheet.  The colour scale saturates at the
    clip-th percentile of |zeta| (100: the maximum), so that the pattern
    away from the largest amplitudes stays visible.  Large arrays are
    decimated to ~max_cells cells."""
    z = np.asarray(zeta, dtype=float)
    r = np.asarray(r, dtype=float)
    if z.ndim != 2 or z.shape[0] != r.size:
        raise ValueError("pattern: zeta must be [nr][ntheta] with nr = len(r)")
    if isinstance(r_max, str):
        if r_max != "auto":
            raise ValueError("pattern: r_max must be a radius, 'auto' or "
                             "None, not %r" % r_max)
        r_max = zoom_radius(z, r, params)
    if r_max is not None:
        keep = r <= float(r_max)
        keep[:2] = True            # at least two rings
        z, r = z[keep], r[keep]
    th = _theta(z.shape[1], theta)
    si, sj = _stride(z.shape[0], z.shape[1], max_cells)
    zs, rs, ths = z[::si, ::sj], r[::si], th[::sj]
    fig, ax = _fig_ax(ax, figsize)
    X, Y = _polar_mesh(rs, ths)
    lim = float(np.nanpercentile(np.abs(zs), clip)) or \
        float(np.nanmax(np.abs(zs))) or 1.0
    m = ax.pcolormesh(X, Y, zs, cmap=cmap, vmin=-lim, vmax=lim,
                      shading="flat", rasterized=True)
    L = _tft_L(params)
    _circles(ax, [1.0] if params is not None else [], color="k", lw=0.8)
    if L is not None and L <= r[-1]:
        _circles(ax, [L], color="k", lw=0.8, ls="--")
        ax.plot([], [], color="k", lw=0.8, ls="--", label="TFT L = %.3f" % L)
    for (label, rr), st in zip((marks or {}).items(), _MARK_STYLES * 4):
        if rr is not None and math.isfinite(rr) and rr <= r[-1]:
            _circles(ax, [rr], lw=1.0, **st)
            ax.plot([], [], lw=1.0, label=label, **st)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="upper right", fontsize="small", framealpha=0.8)
    ax.set_aspect("equal")
    ax.set_xlabel("x / R_in")
    ax.set_ylabel("y / R_in")
    ax.set_title(title or "pattern zeta(r, theta)")
    if colorbar:
        fig.colorbar(m, ax=ax, shrink=0.8, label="zeta / R_in")
    return fig


def wrinkle_number(r, m, params=None, ax=None, label="measured m(r)",
                   title=None, figsize=DEFAULT_FIGSIZE):
    """Wrinkle number m(r) (markers) with the favoured m_bar(r) (line) and
    the TFT extent L, like Fig. 2E-H."""
    from . import scales
    r = np.asarray(r, dtype=float)
    m = np.asarray(m, dtype=float)
    fig, ax = _fig_ax(ax, figsize)
    ax.plot(r, m, "o", ms=3, label=label)
    if params is not None:
        p = as_params(params)
        rr = np.linspace(max(1.0, float(np.nanmin(r))), float(np.nanmax(r)),
                         200)
        ax.plot(rr, scales.m_bar(p, rr), "-", color="C3",
                label=r"$\bar m(r) = r\,(K/B)^{1/4}$")
        L = _tft_L(p)
        if L is not None and rr[0] <= L <= rr[-1] * 1.5:
            ax.axvline(L, color="k", ls="--", lw=0.8, label="TFT extent L")
    ax.set_xlabel("r / R_in")
    ax.set_ylabel("wrinkle number m")
    ax.set_title(title or "wrinkle number")
    ax.legend(loc="best", fontsize="small")
    return fig


def modulation_length(r, ratio, params=None, ax=None, label="measured",
                      title=None, figsize=DEFAULT_FIGSIZE):
    """ell_par/lambda against r (markers; may be None: the measured buffer
    spacing, SI: "the size of a smectic region corresponds to a
    half-wavelength of the modulation envelope") with the Eq. 17 curve
    2 sqrt(Bo_a)/(3 + 1/ln(L/r)) over the wrinkled zone as published (TFT
    L, solid) and with the residual-state extent L_residual (dashed)
    (Fig. 4B, D).  Radii without a measurement (NaN) are left out, never
    drawn as 0."""
    from . import scales, tft
    fig, ax = _fig_ax(ax, figsize)
    if r is not None and ratio is not None:
        rr, q = np.asarray(r, float), np.asarray(ratio, float)
        ok = np.isfinite(rr) & np.isfinite(q)
        ax.plot(rr[ok], q[ok], "o", ms=4, label=label)
    if params is not None:
        p = as_params(params)
        L = _tft_L(p)
        if L is not None:
            rr = np.linspace(1.0, L, 400)[:-1]
            ax.plot(rr, scales.ell_par_over_lambda(p, rr), "-", color="C3",
                    label="Eq. 17 (TFT L)")
            try:
                L_res = tft.extent_residual(p)
            except Exception:  # no residual-state zone: the TFT curve only
                L_res = None
            if L_res is not None:
                ax.plot(rr, scales.ell_par_over_lambda_eq17(p, rr, L_res),
                        "--", color="C3", label="Eq. 17 with L_residual")
    ax.set_xlabel("r / R_in")
    ax.set_ylabel(r"$\ell_\parallel / \lambda$")
    ax.set_title(title or "buffer spacing (smectic region size)")
    ax.legend(loc="best", fontsize="small")
    return fig


def _defect_array(defects):
    if defects is None:
        return np.zeros((0, 3))
    names = getattr(getattr(defects, "dtype", None), "names", None)
    if names:   # structured arrays of wrinkle.analysis / wrinkle.gl
        sign = "sign" if "sign" in names else "charge"
        return np.column_stack([defects["r"], defects["theta"],
                                defects[sign]]).astype(float).reshape(-1, 3)
    d = np.asarray(defects, dtype=float)
    if d.size == 0:
        return np.zeros((0, 3))
    if d.ndim != 2 or d.shape[1] < 3:
        raise ValueError("defects must be rows (r, theta, sign)")
    return d[:, :3]


def amplitude(psi, r, theta=None, defects=None, ax=None, coords="rtheta",
              cmap="viridis", title=None, colorbar=True, max_cells=400_000,
              figsize=(6.5, 4.5)):
    """|Psi| of a complex amplitude on the polar grid with the defects
    (rows r, theta, sign, or a structured array with fields r, theta and
    sign or charge, as wrinkle.analysis / wrinkle.gl return) marked: + as red triangles up, - as blue down.
    coords="rtheta" draws the (theta, r) rectangle, "xy" the sheet."""
    a = np.abs(np.asarray(psi))
    r = np.asarray(r, dtype=float)
    if a.ndim != 2 or a.shape[0] != r.size:
        raise ValueError("amplitude: psi must be [nr][ntheta], nr = len(r)")
    th = _theta(a.shape[1], theta)
    d = _defect_array(defects)
    si, sj = _stride(a.shape[0], a.shape[1], max_cells)
    As, rs, ths = a[::si, ::sj], r[::si], th[::sj]
    fig, ax = _fig_ax(ax, figsize)
    if coords == "xy":
        X, Y = _polar_mesh(rs, ths)
        m = ax.pcolormesh(X, Y, As, cmap=cmap, shading="flat",
                          rasterized=True)
        dx, dy = d[:, 0] * np.cos(d[:, 1]), d[:, 0] * np.sin(d[:, 1])
        ax.set_aspect("equal")
        ax.set_xlabel("x / R_in")
        ax.set_ylabel("y / R_in")
    elif coords == "rtheta":
        m = ax.pcolormesh(_edges(ths), _edges(rs), As, cmap=cmap,
                          shading="flat", rasterized=True)
        dx, dy = d[:, 1], d[:, 0]
        ax.set_xlabel("theta")
        ax.set_ylabel("r / R_in")
    else:
        raise ValueError("amplitude: coords must be 'rtheta' or 'xy'")
    pos, neg = d[:, 2] > 0, d[:, 2] < 0
    if pos.any():
        ax.plot(dx[pos], dy[pos], "^", color="red", ms=6, mec="k", mew=0.5,
                label="+1 defect (%d)" % pos.sum())
    if neg.any():
        ax.plot(dx[neg], dy[neg], "v", color="deepskyblue", ms=6, mec="k",
                mew=0.5, label="-1 defect (%d)" % neg.sum())
    if pos.any() or neg.any():
        ax.legend(loc="upper right", fontsize="small")
    ax.set_title(title or "|Psi| and phase defects")
    if colorbar:
        fig.colorbar(m, ax=ax, shrink=0.8, label="|Psi|")
    return fig


def phase_diagram(tau, bo, defect_rich, fit=None, ax=None, title=None,
                  figsize=DEFAULT_FIGSIZE):
    """Cases in the (tau, Bo) plane, defect-free (open circles) and
    defect-rich (filled squares), with the fitted boundary
    Bo_c = A (tau - 2)^b (fit = (A, b) or (A, b, b_err)), like Fig. 2I.
    Bo on a log axis."""
    tau = np.asarray(tau, dtype=float)
    bo = np.asarray(bo, dtype=float)
    rich = np.asarray(defect_rich, dtype=bool)
    fig, ax = _fig_ax(ax, figsize)
    ax.plot(tau[~rich], bo[~rich], "o", mfc="none", mec="C0",
            label="defect-free")
    ax.plot(tau[rich], bo[rich], "s", color="C3", label="defect-rich")
    if fit is not None:
        A, b = float(fit[0]), float(fit[1])
        tt = np.linspace(max(2.0 + 1e-3, float(tau.min()) * 0.95),
                         float(tau.max()) * 1.05, 200)
        tt = tt[tt > 2]
        lab = r"$Bo_c = %.3g\,(\tau-2)^{%.2f}$" % (A, b)
        if len(fit) > 2:
            lab = r"$Bo_c = %.3g\,(\tau-2)^{%.2f \pm %.2f}$" % (A, b,
                                                              float(fit[2]))
        ax.plot(tt, A * (tt - 2.0) ** b, "k-", label=lab)
    ax.set_yscale("log")
    ax.set_xlabel(r"confinement $\tau$")
    ax.set_ylabel("Bond number Bo")
    ax.set_title(title or "phase diagram")
    ax.legend(loc="best", fontsize="small")
    return fig


def energy_convergence(step, energy, force=None, ax=None, e_final=None,
                       xlabel="iteration", title=None,
                       figsize=DEFAULT_FIGSIZE):
    """Energy during a minimisation or relaxation: E - E_final on a log
    axis (E_final defaults to the last value) and, if given, the max-norm
    force/gradient on a second log axis."""
    step = np.asarray(step, dtype=float)
    e = np.asarray(energy, dtype=float)
    fig, ax = _fig_ax(ax, figsize)
    ef = e[-1] if e_final is None else float(e_final)
    de = e - ef
    ok = de > 0
    if ok.any():
        ax.semilogy(step[ok], de[ok], "-", color="C0",
                    label=r"$E - E_{\rm final}$")
        ax.set_ylabel(r"$E - E_{\rm final}$", color="C0")
    else:
        ax.plot(step, e, "-", color="C0", label="E")
        ax.set_ylabel("E", color="C0")
    ax.set_xlabel(xlabel)
    if force is not None:
        f = np.asarray(force, dtype=float)
        ax2 = ax.twinx()
        fp = f > 0
        ax2.semilogy(step[fp], f[fp], "-", color="C1", label="max |force|")
        ax2.set_ylabel("max-norm force / gradient", color="C1")
    ax.set_title(title or "energy convergence (E_final = %.10g)" % ef)
    return fig


def tft_fields(params, r=None, title=None, figsize=(10.0, 7.0)):
    """Overview of the TFT state and predictions: stresses sigma_rr and
    sigma_tt (with the exact Lamé state for comparison), wasted length
    Phi^2, favoured wrinkle number m_bar, and ell_par/lambda of Eq. 17."""
    from . import scales, tft
    p = as_params(params)
    rmax = p.r_out if np.isfinite(p.r_out) else 2.0 * max(p.tau, 2.0)
    if r is None:
        r = np.linspace(1.0, rmax, 600)
    r = np.asarray(r, dtype=float)
    f = tft.fields(p, r)
    L = _tft_L(p)
    fig, axs = new_figure(figsize, 2, 2)
    a = axs[0, 0]
    a.plot(r, f.sigma_rr, label=r"$\sigma_{rr}$ TFT")
    a.plot(r, f.sigma_tt, label=r"$\sigma_{\theta\theta}$ TFT")
    if np.isfinite(p.r_out):
        lm = tft.lame(p, r)
        a.plot(r, lm.sigma_tt, ":", color="C1",
               label=r"$\sigma_{\theta\theta}$ Lamé (unwrinkled)")
    a.axhline(0, color="k", lw=0.5)
    a.set_xlabel("r / R_in")
    a.set_ylabel(r"stress / $\gamma_{in}$")
    a.legend(fontsize="small")
    a = axs[0, 1]
    a.plot(r, f.phi2, color="C2")
    a.set_xlabel("r / R_in")
    a.set_ylabel(r"wasted length $\Phi^2$ (Eq. 5)")
    a = axs[1, 0]
    a.plot(r, scales.m_bar(p, r), color="C3")
    a.set_xlabel("r / R_in")
    a.set_ylabel(r"$\bar m(r)$")
    a = axs[1, 1]
    if L is not None:
        rr = np.linspace(1.0, L, 400)[:-1]
        a.plot(rr, scales.ell_par_over_lambda(p, rr), color="C4")
    a.set_xlabel("r / R_in")
    a.set_ylabel(r"$\ell_\parallel/\lambda$ (Eq. 17)")
    for a in axs.flat:
        if L is not None:
            a.axvline(L, color="k", ls="--", lw=0.7)
    fig.suptitle(title or (r"TFT: $\tau$ = %g, Bo = %g, $\sqrt{Bo\,\epsilon}$"
                           r" = %.3g, $R_{out}$ = %g, L = %s"
                           % (p.tau, p.bo, p.sqrt_bo_eps, p.r_out,
                              "%.4f" % L if L else "none")))
    return fig


# ---- the figure of a run directory (`wrinkle plot RUN_DIR`) ---------------

def status_title(st):
    """The energy panel's title of a rundir.RunStatus: "converged (...)"
    exactly when the run met its stopping rule (run.json's status
    "converged", WR_OK), "NOT converged (max_steps)" etc. otherwise, and
    "convergence not known (...)" when no run.json describes the saved
    state."""
    def g(x):
        return "n/a" if x is None or not math.isfinite(x) else "%.2g" % x
    if st.known:
        what = ("converged (%s)" % str(st.stop).replace("_", " ")
                if st.converged else "NOT converged (%s)" % st.status)
        return "%s after %d steps (force_inf %s, dE/E %s)" % (
            what, st.steps, g(st.force_inf), g(st.energy_change))
    steps = "?" if st.steps is None else "%d" % st.steps
    return "convergence not known (%s): %s steps, force_inf %s" % (
        st.note, steps, g(st.force_inf))


def _stats(x):
    x = np.asarray(x, float)
    x = x[np.isfinite(x)]
    if x.size == 0:
        return dict(n=0, mean=None, min=None, max=None)
    return dict(n=int(x.size), mean=float(x.mean()), min=float(x.min()),
                max=float(x.max()))


def _finite_or_none(x):
    return float(x) if x is not None and math.isfinite(x) else None


def run_summary(run, meas, stress=None):
    """The numbers the figure of a run shows (a dict; no value: None):
    the sheet and grid, status (rundir.RunStatus fields and the energy
    panel's title), the extents, the pattern (class, defects over the
    rings r <= L_measured, as `wrinkle relax` classifies), m/m_bar,
    ell_par/lambda (the buffer spacing on rings with >= 6 buffers) with
    Eq. 17 at the same rings (TFT L and L_residual), and the median
    ring-mean hoop stress over 1.1 < r < 0.8 L_measured with Eq. 9's
    -2 sqrt(B K)."""
    p, st = run.params, run.status()
    sm = meas.summary
    ok = np.isfinite(meas.m)
    q = np.isfinite(meas.ell_par)
    hoop = None
    if stress is not None and stress.r is not None:
        w = (stress.r > 1.1) & (stress.r < 0.8 * meas.L_measured)
        hoop = float(np.median(stress.sigma_tt[w])) if w.any() else None
    f = _finite_or_none
    return {
        "run": run.path, "params": p.as_dict(), "nr": run.shape[0],
        "ntheta": run.shape[1], "status": st._asdict(),
        "energy_title": status_title(st),
        "L_measured": f(meas.L_measured), "L_fit": f(meas.L_fit),
        "L_tft": f(meas.L_tft), "L_residual": f(meas.L_residual),
        "rings": int(meas.r.size),
        "class": sm.pattern if sm is not None else "flat",
        "defects": int(sm.n_defects) if sm is not None else 0,
        "net_charge": int(sm.net_charge) if sm is not None else 0,
        "defects_per_wrinkle": f(sm.defects_per_wrinkle) if sm else None,
        "m_inner": f(sm.m_inner) if sm else None,
        "m_outer": f(sm.m_outer) if sm else None,
        "m_over_mbar": _stats(meas.m[ok] / meas.m_bar[ok]),
        "ell_par_over_lambda": _stats(meas.ell_par[q]),
        "eq17": _stats(meas.eq17[q]),
        "eq17_residual": _stats(meas.eq17_residual[q]),
        "hoop_stress_median": hoop,
        "hoop_stress_eq9": -2 * math.sqrt(p.eps * p.bo),
        "stresses": stress.note if stress is not None else "not computed",
    }


def _note(ax, text):
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center",
            va="center", fontsize="small", wrap=True)


def _stress_panel(ax, p, meas, stress):
    from . import tft
    if stress is None or stress.r is None:
        _note(ax, "stresses not available: %s"
              % (stress.note if stress is not None else "not computed"))
        ax.set_title("stresses")
        return
    r = stress.r
    ax.plot(r, stress.sigma_rr, "C0.", ms=3, label=r"$\sigma_{rr}$ relaxed")
    ax.plot(r, stress.sigma_tt, "C1.", ms=3,
            label=r"$\sigma_{\theta\theta}$ relaxed")
    f = tft.fields(p, r)
    ax.plot(r, f.sigma_rr, "C0-", lw=1, label=r"$\sigma_{rr}$ TFT")
    ax.plot(r, f.sigma_tt, "C1-", lw=1, label=r"$\sigma_{\theta\theta}$ TFT")
    ok = np.isfinite(meas.m)
    m = (meas.r[ok], meas.m[ok]) if ok.sum() >= 2 else None
    try:
        res = tft.residual(p, m=m, r=r)
        ax.plot(r, res.sigma_rr, "C0-.", lw=1)
        ax.plot(r, res.sigma_tt, "C1-.", lw=1,
                label="residual state (%s)" % ("measured m" if m else
                                               r"$\bar m$"))
    except ValueError:
        pass    # no residual tension-field state for this sheet
    lm = tft.lame(p, r)
    ax.plot(r, lm.sigma_tt, "C1:", lw=1, label=r"$\sigma_{\theta\theta}$ Lamé")
    for L, ls in ((meas.L_tft, "--"), (meas.L_measured, "-")):
        if math.isfinite(L):
            ax.axvline(L, color="k" if ls == "--" else "C2", ls=ls, lw=0.7)
    ends = [x for x in (meas.L_tft, meas.L_measured) if math.isfinite(x)]
    ax.set_xlim(1, min(p.r_out, 2.0 * max(ends + [1.5])))
    ax.set_xlabel("r / R_in")
    ax.set_ylabel(r"ring-averaged stress / $\gamma_{in}$")
    ax.legend(fontsize="x-small", loc="lower right")
    ax.set_title("stresses: relaxed vs TFT and residual state")


def run_figure(run, meas, stress=None, figsize=(16.0, 9.5)):
    """The six panels of a run (rundir.Run, rundir.Measures,
    rundir.Stresses): the pattern zoomed to the wrinkled zone; m(r) with
    m_bar(r); ell_par/lambda (buffer spacing) with Eq. 17; |Psi| with the
    defects; the energy history titled by how the run ended
    (status_title); ring-averaged stresses against TFT, the residual
    tension-field state at the measured m(r) and the Lamé state."""
    p = run.params
    fig, axs = new_figure(figsize, 2, 3)
    Lm = meas.L_measured
    zoom = 1.2 * Lm if math.isfinite(Lm) else None
    pattern(run.zeta, run.radii, params=p, ax=axs[0, 0], r_max=zoom,
            marks={"L_measured = %.3f" % Lm: Lm,
                   "L_residual = %.3f" % meas.L_residual: meas.L_residual},
            title="zeta from above" + (" (r <= %.2f)" % zoom if zoom else
                                       ", no wrinkles found"))
    ok = np.isfinite(meas.m)
    a = axs[0, 1]
    if ok.any():
        wrinkle_number(meas.r[ok], meas.m[ok], p, ax=a,
                       label="m(r), autocorrelation",
                       title="wrinkle number (rings r <= L_measured)")
    else:
        _note(a, "no wrinkled ring")
        a.set_title("wrinkle number")
    q = np.isfinite(meas.ell_par)
    a = axs[0, 2]
    modulation_length(meas.r[q] if q.any() else None,
                      meas.ell_par[q] if q.any() else None, p, ax=a,
                      label="buffer spacing (>= 6 buffers)",
                      title="ell_par / lambda against Eq. 17")
    if not q.any():
        _note(a, "no ring with >= 6 buffers:\nell_par not measured")
    sm = meas.summary
    a = axs[1, 0]
    if meas.r.size:
        amplitude(meas.psi, meas.r, defects=meas.defects, ax=a,
                  title="|Psi| (m_a = %d): %d defects, %s"
                  % (meas.m_carrier, sm.n_defects, sm.pattern))
    else:
        _note(a, "no wrinkles: no amplitude")
        a.set_title("|Psi|")
    a = axs[1, 1]
    h = run.history
    title = status_title(run.status())
    if h is not None and h.step.size:
        energy_convergence(h.step, h.total, h.force_inf, ax=a, xlabel="step",
                           title=title)
    else:
        _note(a, "no energy.csv")
        a.set_title(title)
    _stress_panel(axs[1, 2], p, meas, stress)
    for a in (axs[0, 1], axs[0, 2]):
        if math.isfinite(Lm):
            a.axvline(Lm, color="C2", lw=0.8, label="L_measured")
            a.legend(loc="best", fontsize="small")
    fig.suptitle(r"%s: $\tau$ = %g, Bo = %g, $\sqrt{Bo\,\epsilon}$ = %.3g, "
                 r"$R_{out}$ = %g, Y/$\gamma_{in}$ = %g, $\nu$ = %g; "
                 "grid %d x %d" % (os.path.basename(os.path.normpath(
                     run.path)), p.tau, p.bo, p.sqrt_bo_eps, p.r_out,
                     p.stretch, p.nu, run.shape[0], run.shape[1]))
    return fig


def run(directory, out=None, dpi=DEFAULT_DPI, summary=None):
    """The paper-style figure of an existing run directory (`wrinkle relax
    --out DIR`, Relaxer.save; files in wrinkle.rundir): run_figure of its
    files, measured by the library (rundir.measure: the rule of `wrinkle
    relax`, the summary over the rings r <= L_measured).  out: a PNG to
    write (through a temporary file).  summary: a dict to fill with
    run_summary's numbers.  Returns the figure."""
    from . import rundir
    rn = rundir.load(directory)
    meas = rundir.measure(rn)
    stress = rundir.stresses(rn)
    fig = run_figure(rn, meas, stress)
    if summary is not None:
        summary.update(run_summary(rn, meas, stress))
    if out is not None:
        save(fig, out, dpi=dpi)
        if summary is not None:
            summary["figure"] = os.fspath(out)
    return fig


def print_summary(s):
    """Print run_summary's numbers, one line per panel (what `wrinkle
    plot` prints)."""
    def g(x, fmt="%.4g"):
        return "-" if x is None else fmt % x
    p = s["params"]
    print("run       %s: tau %g, Bo %g, eps %g, R_out %g, Y/gamma_in %g, "
          "nu %g; grid %d x %d" % (s["run"], p["tau"], p["bo"], p["eps"],
                                   p["r_out"], p["stretch"], p["nu"],
                                   s["nr"], s["ntheta"]))
    print("status    %s" % s["energy_title"])
    print("extent    L_measured %s, L_fit %s; TFT L %s, residual-state L %s"
          % (g(s["L_measured"], "%.4f"), g(s["L_fit"], "%.4f"),
             g(s["L_tft"], "%.4f"), g(s["L_residual"], "%.4f")))
    print("pattern   %s: %d defects (net charge %+d) on the %d rings r <= "
          "L_measured; m %s -> %s" % (s["class"], s["defects"],
                                      s["net_charge"], s["rings"],
                                      g(s["m_inner"]), g(s["m_outer"])))
    mm = s["m_over_mbar"]
    print("m/m_bar   mean %s, range %s-%s (%d rings)"
          % (g(mm["mean"], "%.3f"), g(mm["min"], "%.3f"),
             g(mm["max"], "%.3f"), mm["n"]))
    e, q, qr = s["ell_par_over_lambda"], s["eq17"], s["eq17_residual"]
    if e["n"]:
        print("ell_par   buffer spacing / lambda mean %s (%d rings with >= 6 "
              "buffers) vs Eq. 17 mean %s (TFT L), %s (L_residual)"
              % (g(e["mean"], "%.3g"), e["n"], g(q["mean"], "%.3g"),
                 g(qr["mean"], "%.3g")))
    else:
        print("ell_par   not measured: no ring with >= 6 buffers")
    if s["hoop_stress_median"] is not None:
        print("hoop      ring-mean sigma_tt over 1.1 < r < 0.8 L_measured: "
              "median %.4f; Eq. 9 -2 sqrt(B K) = %.4f, TFT 0"
              % (s["hoop_stress_median"], s["hoop_stress_eq9"]))
    else:
        print("hoop      not measured (stresses: %s)" % s["stresses"])
    if "figure" in s:
        print("figure    %s" % s["figure"])


DEFAULT_RUN_FIGURE = "plot.png"


def main(argv=None, prog="python3 -m wrinkle.plot"):
    """`wrinkle plot RUN_DIR [--out FILE.png] [--json]`: draw the figure of
    a run directory (run()), print its numbers (text, or run_summary's
    dict as JSON); errors as one line "wrinkle: plot: ..." and exit 1."""
    import argparse
    import json
    import sys
    ap = argparse.ArgumentParser(
        prog=prog, description="The paper-style figure of a relaxation's "
        "output directory (wrinkle relax --out DIR, Relaxer.save).")
    ap.add_argument("run_dir", metavar="RUN_DIR")
    ap.add_argument("--out", metavar="FILE.png",
                    help="the figure (default RUN_DIR/%s)"
                    % DEFAULT_RUN_FIGURE)
    ap.add_argument("--json", action="store_true",
                    help="print the figure's numbers as JSON")
    a = ap.parse_args(argv)
    out = a.out or os.path.join(a.run_dir, DEFAULT_RUN_FIGURE)
    summary = {}
    try:
        run(a.run_dir, out=out, summary=summary)
    except (OSError, ValueError, ArithmeticError, MemoryError) as e:
        msg = str(e)
        if isinstance(e, OSError) and e.filename and e.strerror:
            msg = "%s: %s" % (e.filename, e.strerror)
        sys.stderr.write("wrinkle: plot: %s\n" % " ".join(msg.split()))
        return 1
    if a.json:
        from .rundir import json_ready
        print(json.dumps(json_ready(summary), allow_nan=False))
    else:
        print_summary(summary)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
