"""Reference NumPy implementation of libwrinkle's discrete Ginzburg-Landau
energy and its exact gradient (include/wrinkle/gl.h, which defines the
sums; docs/theory.md Secs. 4-5; paper Eqs. 10, 15, 16), written the way a
physicist would in a notebook: whole-array NumPy expressions and numpy.fft,
no loops over grid points, no tuning.  It is the competitor of the C
library in bench/ and an independent check of its numbers
(tests/python/test_gl_reference.py).

Inputs are plain arrays: radii r (nr,), number of angles ntheta, sector k,
the background at the radii (sigma_rr, phi2 = Phi^2, sigma_tt_abs, m_bar),
the moduli B, Y and the options of gl.h.  The trapezoid weights, the
spectral d_theta and every coefficient are computed here from those, not
taken from the library.

Gradient convention (gl.h): grad = dE/dRe Psi + i dE/dIm Psi.  Every term
is a pointwise function of Psi and D Psi (D = d_theta) plus radial
differences; dE/dPsi goes into P, dE/d(D Psi) into T, and since D is real
and skew-symmetric grad = P - D T.
"""
import numpy as np


class GLNumpy:
    """The discrete GL functional on a polar grid, NumPy version."""

    def __init__(self, r, ntheta, sector, sigma_rr, phi2, sigma_tt_abs,
                 m_bar, B, Y, carrier, um_form="covariant", msq="mbar",
                 hoop="ring", hoop_strain="expanded", shear="eq15", eta=0.0,
                 weights=(1.0, 1.0, 1.0)):
        # the forms implemented here; anything else (the library's nonlocal
        # hoop term, say) would be priced as another form without a word
        for name, v, ok in (("um_form", um_form, ("covariant", "exact")),
                            ("hoop", hoop, ("ring", "pointwise")),
                            ("hoop_strain", hoop_strain,
                             ("expanded", "exact"))):
            if v not in ok:
                raise ValueError("GLNumpy: %s = %r is not implemented (%s)"
                                 % (name, v, ", ".join(ok)))
        r = np.asarray(r, float)
        self.nt, self.ma = int(ntheta), float(carrier)
        self.opts = dict(um_form=um_form, hoop=hoop, hoop_strain=hoop_strain)
        self.weights = weights
        h = np.diff(r)
        w = np.zeros_like(r)                     # trapezoid weights
        w[:-1] += h / 2
        w[1:] += h / 2
        q = 2 * np.pi / self.nt
        n = np.fft.fftfreq(self.nt, 1.0 / self.nt)
        if self.nt % 2 == 0:
            n[self.nt // 2] = 0.0                # odd derivative: no Nyquist
        self.ikn = 1j * sector * n
        mbar = np.asarray(m_bar, float)
        phi2 = np.asarray(phi2, float)
        M2 = mbar**2 if msq == "mbar" else self.ma**2
        col = lambda a: np.asarray(a, float)[:, None]   # noqa: E731
        self.c_m = col(0.5 * B * w * q * M2 / r**3)
        self.q_m = col(mbar - self.ma)
        sr = r * np.asarray(sigma_rr, float)
        self.c_rad = col(0.25 * q * (sr[:-1] + sr[1:]) / h)
        self.c_th = col(2.0 * w * q * np.asarray(sigma_tt_abs, float) / r)
        ring = hoop == "ring"
        self.c_hoop = col(0.5 * Y * w * r * (2 * np.pi if ring else q))
        self.kap = col(1.0 / (4 * r**2))
        self.phi2 = col(phi2)
        f = {"eq15": 1.0, "si": 0.5, "none": 0.0}[shear]
        self.c_sh = col(f * 0.5 * Y * w * q * self.ma**2 / (4 * r**3))
        if eta <= 0:
            s = np.max(2 * r * np.sqrt(phi2) / mbar)
            eta = 1e-3 * (s if s > 0 else 1.0)
        self.eta2 = eta**2

    def dtheta(self, f):
        return np.fft.ifft(self.ikn * np.fft.fft(f, axis=1), axis=1)

    def energy(self, psi, gradient=True):
        """(u_m, u_psi, u_nonlin, total) and, if gradient, the gradient of
        the weighted total (else None)."""
        o, ma = self.opts, self.ma
        d = self.dtheta(psi)
        rho = psi.real**2 + psi.imag**2
        J = (np.conj(psi) * d).imag
        P = np.zeros_like(psi)
        T = np.zeros_like(psi)
        wm, wp, wn = self.weights

        # U_m (Eq. 10)
        if o["um_form"] == "covariant":
            Z = d - 1j * self.q_m * psi
            u_m = np.sum(self.c_m * np.abs(Z)**2)
            G = 2 * wm * self.c_m * Z
            T += G
            P += 1j * self.q_m * G
        else:
            u = J - self.q_m * rho
            den = rho + self.eta2
            u_m = np.sum(self.c_m * u**2 / den)
            a = 2 * wm * self.c_m * u / den
            b = wm * self.c_m * u**2 / den**2
            P += a * (-1j * d - 2 * self.q_m * psi) - 2 * b * psi
            T += a * 1j * psi

        # U_psi (Eq. 16): radial differences + azimuthal term
        dr = psi[1:] - psi[:-1]
        u_psi = np.sum(self.c_rad * np.abs(dr)**2) + \
            np.sum(self.c_th * np.abs(d)**2)
        G = 2 * wp * self.c_rad * dr
        P[1:] += G
        P[:-1] -= G
        T += 2 * wp * self.c_th * d

        # U_nonlin (Eq. 15): hoop + shear
        if o["hoop_strain"] == "expanded":
            S = ma**2 * rho
        else:
            Zh = d + 1j * ma * psi
            S = np.abs(Zh)**2
        if o["hoop"] == "ring":
            H = self.kap[:, 0] * S.mean(axis=1) - self.phi2[:, 0]
            hoop = np.sum(self.c_hoop[:, 0] * H**2)
            fS = (2 * wn * self.c_hoop[:, 0] * H * self.kap[:, 0]
                  / self.nt)[:, None]
        else:
            H = self.kap * S - self.phi2
            hoop = np.sum(self.c_hoop * H**2)
            fS = 2 * wn * self.c_hoop * H * self.kap
        if o["hoop_strain"] == "expanded":
            P += fS * 2 * ma**2 * psi
        else:
            T += fS * 2 * Zh
            P += fS * 2 * (-1j * ma) * Zh
        u_nl = hoop + np.sum(self.c_sh * J**2)
        a = 2 * wn * self.c_sh * J
        P += a * (-1j * d)
        T += a * (1j * psi)

        total = wm * u_m + wp * u_psi + wn * u_nl
        grad = P - self.dtheta(T) if gradient else None
        return (u_m, u_psi, u_nl, total), grad


def from_binding(gl, **options):
    """GLNumpy with the radii, background and options of a wrinkle.GL
    (Python binding) object; only the input arrays are taken from it."""
    g, bg = gl.grid, gl.background()
    o = gl.options
    o.update(options)
    # the reference has the published prefactors only (Eq. 10, 16)
    for k, v in (("um_prefactor", "eq10"), ("psi_prefactor", "eq16")):
        if o.get(k, v) != v:
            raise ValueError("from_binding: %s = %r; the NumPy reference "
                             "implements %r only" % (k, o[k], v))
    p = gl.params
    return GLNumpy(g.radii, g.ntheta, g.sector, bg.sigma_rr, bg.phi2,
                   bg.sigma_tt_abs, bg.m_bar, p.eps, p.stretch, o["carrier"],
                   um_form=o["um_form"], msq=o["msq"], hoop=o["hoop"],
                   hoop_strain=o["hoop_strain"], shear=o["shear"],
                   eta=o["eta"], weights=(o["weight_m"], o["weight_psi"],
                                          o["weight_nonlin"]))
