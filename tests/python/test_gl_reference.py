"""The NumPy reference functional of the benchmarks (bench/reference/
gl_numpy.py, written independently from gl.h's formulas) equals the C
library's wr_gl_eval to 1e-10 relative, energy terms and gradient, for the
default options and for every non-default option at once, on a small
grid with a noisy, modulated field."""
import sys

import numpy as np
import pytest

import wrinkle
from conftest import ROOT

sys.path.insert(0, str(ROOT / "tests" / "python" / "reference"))
from gl_numpy import from_binding  # noqa: E402

pytestmark = pytest.mark.skipif(not wrinkle.gl.available(),
                                reason="library without the GL module")

# the NumPy reference implements the published prefactors (Eq. 10, 16, 15);
# an option set may override the shear
# the reference has the local hoop forms only (not nonlocal)
PUBLISHED = dict(um_prefactor="eq10", psi_prefactor="eq16", shear="eq15",
                 hoop="ring", hoop_strain="expanded", um_form="covariant")
OPTIONS = [
    {},
    dict(um_form="exact", msq="carrier", hoop="pointwise",
         hoop_strain="exact", shear="si", weight_m=0.7, weight_psi=1.3,
         weight_nonlin=0.4),
    dict(um_form="exact", eta=1e-4),
]
if "none" in wrinkle.gl.SHEAR:          # WR_GL_SHEAR_NONE, where available
    OPTIONS.append(dict(shear="none", hoop_strain="exact"))


@pytest.mark.parametrize("opts", OPTIONS)
@pytest.mark.parametrize("ntheta,sector", [(64, 1), (45, 3)])
def test_numpy_reference_equals_c(opts, ntheta, sector):
    p = wrinkle.Params(tau=6, bo=27, sqrt_bo_eps=0.01)
    radii = 2.2 + 0.4 * np.linspace(0, 1, 20)**1.3      # non-uniform
    with wrinkle.gl.Grid(radii=radii, ntheta=ntheta, sector=sector) as g, \
            wrinkle.gl.GL(g, p, carrier=129, **dict(PUBLISHED, **opts)) as gl:
        psi = gl.init_slaved() + gl.init_random(0.3 * gl.psi_scale, seed=3)
        ec, gc = gl.energy_and_gradient(psi)
        en, gn = from_binding(gl).energy(psi)
        for a, b in zip(ec, en):
            assert abs(a - b) <= 1e-10 * abs(a)
        assert np.max(np.abs(gc - gn)) <= 1e-10 * np.max(np.abs(gc))


def test_reference_refuses_forms_it_lacks():
    # the library's default nonlocal hoop term and the SI prefactors are not
    # in the NumPy reference: it refuses them instead of pricing another form
    p = wrinkle.Params(tau=6, bo=27, sqrt_bo_eps=0.01)
    radii = 2.2 + 0.4 * np.linspace(0, 1, 20)
    with wrinkle.gl.Grid(radii=radii, ntheta=64) as g:
        with wrinkle.gl.GL(g, p, carrier=129, **dict(PUBLISHED, hoop="nonlocal")) as gl:
            with pytest.raises(ValueError, match="hoop"):
                from_binding(gl)
        with wrinkle.gl.GL(g, p, carrier=129, **dict(PUBLISHED, um_prefactor="si")) as gl:
            with pytest.raises(ValueError, match="um_prefactor"):
                from_binding(gl)
