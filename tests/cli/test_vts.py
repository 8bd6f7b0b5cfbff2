"""Check the outputs of `wrinkle relax` with real readers: the .vts loads in
VTK's XML structured-grid reader with the expected extent, points and
point data (equal to the .npy fields), and the .npy files load in numpy.
Usage: /usr/bin/python3 tests/cli/test_vts.py OUTDIR NR NTHETA"""
import sys

import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy


def main(out, nr, nt):
    z = np.load(f"{out}/zeta.npy")
    ur = np.load(f"{out}/u_r.npy")
    ut = np.load(f"{out}/u_theta.npy")
    r = np.load(f"{out}/radii.npy")
    assert z.shape == ur.shape == ut.shape == (nr, nt), z.shape
    assert r.shape == (nr,) and r[0] == 1.0 and np.all(np.diff(r) > 0)
    assert np.isfinite(z).all() and np.abs(z).max() > 0
    rd = vtk.vtkXMLStructuredGridReader()
    rd.SetFileName(f"{out}/sheet.vts")
    rd.Update()
    g = rd.GetOutput()
    assert g.GetDimensions() == (nt + 1, nr, 1), g.GetDimensions()
    assert g.GetNumberOfPoints() == (nt + 1) * nr
    pd = g.GetPointData()
    for name, ref in (("zeta", z), ("u_r", ur), ("u_theta", ut)):
        a = vtk_to_numpy(pd.GetArray(name)).reshape(nr, nt + 1)
        assert np.array_equal(a[:, :nt], ref), name
        assert np.array_equal(a[:, nt], ref[:, 0]), name + " (seam)"
    rad = vtk_to_numpy(pd.GetArray("radius")).reshape(nr, nt + 1)
    assert np.array_equal(rad[:, 0], r)
    pts = vtk_to_numpy(g.GetPoints().GetData()).reshape(nr, nt + 1, 3)
    th = 2 * np.pi * np.arange(nt) / nt
    x = (r[:, None] + ur) * np.cos(th) - ut * np.sin(th)
    assert np.allclose(pts[:, :nt, 0], x, rtol=0, atol=1e-14)
    assert np.array_equal(pts[:, :nt, 2], z)
    hist = np.genfromtxt(f"{out}/energy.csv", delimiter=",", names=True)
    assert hist.dtype.names[:6] == ("step", "stretch", "bend", "substrate",
                                    "boundary", "total")
    tot = hist["stretch"] + hist["bend"] + hist["substrate"] + hist["boundary"]
    assert np.allclose(tot, hist["total"], rtol=1e-12, atol=1e-15)
    print(f"test_vts: {out}/sheet.vts loads in VTK {vtk.vtkVersion.GetVTKVersion()}"
          f" ({g.GetNumberOfPoints()} points), .npy and .csv consistent")


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]), int(sys.argv[3]))
