"""10^4 create/evaluate/destroy cycles (and failing calls) do not grow the
resident memory of the process (/proc/self/statm)."""
import gc
import os

import numpy as np
import pytest

import wrinkle
from wrinkle import scales, tft

PAGE = os.sysconf("SC_PAGE_SIZE")


def _rss():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * PAGE


def _growth(fn, n=10_000):
    for _ in range(200):        # warm-up: caches, ctypes thunks, allocators
        fn()
    gc.collect()
    before = _rss()
    for _ in range(n):
        fn()
    gc.collect()
    return _rss() - before


@pytest.mark.skipif(not os.path.exists("/proc/self/statm"),
                    reason="needs /proc")
def test_no_growth_params_and_fields():
    r = np.linspace(1, 12, 64)

    def cycle():
        p = wrinkle.Params(tau=6, bo=27, sqrt_bo_eps=0.01, r_out=12)
        tft.fields(p, r)
        scales.ell_par_over_lambda(p, r[:10] * 0.25 + 1.0)
        tft.energies(p)
        scales.PureState(p, 2.4, 125).value(2.4, 0.1)
    assert _growth(cycle) < 2 * 2 ** 20


@pytest.mark.skipif(not os.path.exists("/proc/self/statm"),
                    reason="needs /proc")
def test_no_growth_on_errors():
    def cycle():
        try:
            wrinkle.Params(tau=-1)
        except ValueError as e:
            str(e)
    assert _growth(cycle) < 2 * 2 ** 20


@pytest.mark.skipif(not wrinkle.analysis.available(),
                    reason="library built without analysis")
def test_no_growth_analysis_handles():
    r = np.linspace(1, 2, 4)
    th = 2 * np.pi * np.arange(32) / 32
    f = np.cos(5 * th)[None, :] * np.ones((4, 1))

    def cycle():
        with wrinkle.analysis.Analysis(r, 32) as a:
            a.wrinkle_number(f)
            a.defects(f)
    assert _growth(cycle) < 2 * 2 ** 20


@pytest.mark.skipif(not wrinkle.gl.available(),
                    reason="library built without GL")
def test_no_growth_grid_gl_create_evaluate_destroy():
    p = wrinkle.Params()

    def cycle():
        with wrinkle.gl.Grid(nr=4, ntheta=16, r_min=2.0, r_max=2.4) as g, \
                wrinkle.gl.GL(g, p, carrier=120) as f:
            psi = f.init_slaved()
            f.energy_and_gradient(psi)
            f.defects(psi)
    assert _growth(cycle) < 2 * 2 ** 20


@pytest.mark.skipif(not wrinkle.gl.available(),
                    reason="library built without GL")
def test_no_growth_minimise_with_callback():
    p = wrinkle.Params()
    with wrinkle.gl.Grid(nr=4, ntheta=16, r_min=2.0, r_max=2.4) as g, \
            wrinkle.gl.GL(g, p, carrier=120) as f:
        psi = f.init_random(f.psi_scale, seed=1, add_to=f.init_slaved())

        def cycle():
            f.minimize(psi, max_evals=3, callback=lambda info: False)
        assert _growth(cycle, n=2000) < 2 * 2 ** 20


@pytest.mark.skipif(not wrinkle.relax.available(),
                    reason="library built without the relaxer")
def test_no_growth_relaxer_create_step_destroy():
    p = wrinkle.Params(tau=3, r_out=4, stretch=1e3)

    def cycle():
        with wrinkle.relax.Relaxer(p, nr=8, ntheta=8) as rx:
            rx.run(max_steps=1)
            rx.energy()
    assert _growth(cycle) < 2 * 2 ** 20
