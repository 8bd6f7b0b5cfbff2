"""Brick-wall initial field for `wrinkle gl --in` (docs/gl.md, experiment iii).

K radial layers of the annulus [rmin, rmax], each with a constant winding
n_k = round(m_bar(c_k) - m_a) (c_k the layer centre, so m = m_a + n_k ~ m_bar)
and N_k lobes of about Eq. 17's length ell_par(c_k) (Lame fields,
ell_par/lambda_bar = 2 sqrt(Bo c^3) / (3 + 1/ln(L/c)), L = tau/2); the lobes
of neighbouring layers are staggered by half a lobe and the layers blended by
a radial partition of unity (sum of squares 1, ramps of width w), so that the
ring average of |Psi|^2 is the slaved (2 r Phi / m_a)^2 up to cross terms.
Grid as `wrinkle gl --nr N --ntheta M --rmin R0 --rmax R1` (uniform radii).

    /usr/bin/python3 examples/gl_brick_start.py --layers 8 --ramp 0.05 --out brick8.npy
    bin/wrinkle gl --tau 6 --bond 333 --eps 3.003003003e-7 --rmin 1 --rmax 3 \\
        --nr 128 --ntheta 1024 --in brick8.npy --json
"""
import argparse

import numpy as np


def brick(tau, bo, eps, stretch, rmin, rmax, nr, ntheta, carrier, layers, ramp):
    L = tau / 2.0
    r = np.linspace(rmin, rmax, nr)
    th = 2 * np.pi * np.arange(ntheta) / ntheta
    phi2 = np.where(r < L, np.log(L / r) / (stretch * r), 0.0)
    amp = 2 * r * np.sqrt(phi2) / carrier
    mfac = (bo / eps) ** 0.25
    lam = 2 * np.pi / mfac
    edges = np.linspace(rmin, rmax, layers + 1)
    cent = 0.5 * (edges[1:] + edges[:-1])
    ell17 = lam * 2 * np.sqrt(bo * cent**3) / (3 + 1 / np.log(L / cent))
    n = np.rint(mfac * cent - carrier).astype(int)
    lobes = 2 * np.maximum(1, np.rint(np.pi * cent / ell17)).astype(int)
    psi = np.zeros((nr, ntheta), complex)
    for k in range(layers):
        lo, hi = edges[k], edges[k + 1]
        t_lo = np.clip((r - (lo - ramp / 2)) / ramp, 0, 1) if k > 0 else 1.0
        t_hi = np.clip((r - (hi - ramp / 2)) / ramp, 0, 1) if k < layers - 1 else 0.0
        s = np.sin(np.pi / 2 * t_lo) * np.cos(np.pi / 2 * t_hi)
        shift = (np.pi / lobes[k]) * (k % 2)
        lobe = np.sqrt(2) * np.sin(lobes[k] * (th - shift) / 2)
        psi += s[:, None] * (lobe * np.exp(1j * n[k] * th))[None, :]
    return psi * amp[:, None], cent, n, lobes, ell17


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--tau", type=float, default=6.0)
    ap.add_argument("--bond", type=float, default=333.0)
    ap.add_argument("--eps", type=float, default=3.003003003e-7)
    ap.add_argument("--stretch", type=float, default=1e4)
    ap.add_argument("--rmin", type=float, default=1.0)
    ap.add_argument("--rmax", type=float, default=3.0)
    ap.add_argument("--nr", type=int, default=128)
    ap.add_argument("--ntheta", type=int, default=1024)
    ap.add_argument("--carrier", type=int, default=365)
    ap.add_argument("--layers", type=int, default=8)
    ap.add_argument("--ramp", type=float, default=0.05)
    ap.add_argument("--out", default="brick.npy")
    a = ap.parse_args()
    psi, cent, n, lobes, ell = brick(a.tau, a.bond, a.eps, a.stretch, a.rmin,
                                     a.rmax, a.nr, a.ntheta, a.carrier,
                                     a.layers, a.ramp)
    np.save(a.out, psi)
    print("layers at r =", np.round(cent, 3).tolist())
    print("windings n_k =", n.tolist())
    print("lobes N_k =", lobes.tolist(), "; Eq. 17 ell_par =", np.round(ell, 3).tolist())
    print("wrote", a.out, psi.shape, psi.dtype)


if __name__ == "__main__":
    main()
