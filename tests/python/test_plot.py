"""Each wrinkle.plot figure renders headless to a non-empty PNG of exactly
figsize x dpi pixels."""
import numpy as np
import pytest

import wrinkle
from wrinkle import plot, scales
from conftest import png_size

P = wrinkle.Params(tau=6, bo=27, sqrt_bo_eps=0.01, r_out=12)
R = np.linspace(1.0, 3.2, 40)
TH = 2 * np.pi * np.arange(256) / 256


def _zeta():
    m = np.round(scales.m_bar(P, R) / 4)
    return np.cos(m[:, None] * TH[None, :]) * (3.3 - R)[:, None]


def _psi():
    return (R[:, None] - 2.0) + 1j * (np.sin(TH)[None, :])


FIGS = {
    "pattern": lambda: plot.pattern(_zeta(), R, params=P),
    "wrinkle_number": lambda: plot.wrinkle_number(R, scales.m_bar(P, R), P),
    "modulation_length": lambda: plot.modulation_length(
        R[:-5:5], scales.ell_par_over_lambda(P, R[:-5:5]), P),
    "amplitude": lambda: plot.amplitude(_psi(), R,
                                        defects=[[2.0, 0.0, 1],
                                                 [2.0, np.pi, -1]]),
    "amplitude_xy": lambda: plot.amplitude(_psi(), R, coords="xy",
                                           defects=np.zeros((0, 3))),
    "phase_diagram": lambda: plot.phase_diagram(
        [3, 3, 4, 4, 6, 6], [1, 100, 0.5, 50, 0.1, 10], [0, 1, 0, 1, 0, 1],
        fit=(5.0, -3.4, 0.3)),
    "energy_convergence": lambda: plot.energy_convergence(
        np.arange(50), 1 + np.exp(-np.arange(50) / 5),
        np.exp(-np.arange(50) / 7)),
    "tft_fields": lambda: plot.tft_fields(P),
}


@pytest.mark.parametrize("name", sorted(FIGS))
def test_renders_png_of_expected_size(tmp_path, name):
    fig = FIGS[name]()
    w, h = fig.get_size_inches()
    path = plot.save(fig, tmp_path / (name + ".png"), dpi=80)
    assert (tmp_path / (name + ".png")).stat().st_size > 5000
    assert png_size(path) == (round(w * 80), round(h * 80))


def test_draws_into_given_axes(tmp_path):
    fig, axs = plot.new_figure((8, 3), 1, 2)
    assert plot.wrinkle_number(R, R * 50, P, ax=axs[0]) is fig
    assert plot.modulation_length(None, None, P, ax=axs[1]) is fig
    assert png_size(plot.save(fig, tmp_path / "two.png", dpi=50)) == (400, 150)


def test_plot_rejects_bad_shapes():
    with pytest.raises(ValueError):
        plot.pattern(np.ones(5), R)
    with pytest.raises(ValueError):
        plot.amplitude(np.ones((3, 4)), R)
    with pytest.raises(ValueError):
        plot.amplitude(_psi(), R, coords="polar")


def test_pattern_zooms_to_the_wrinkled_zone():
    """pattern() draws the rings r <= 1.2 L_measured by default (a sheet to
    R_out = 8 wrinkled to r = 2: the axes end near 2.4, not 8);
    r_max=None draws the whole sheet."""
    r = np.linspace(1.0, 8.0, 141)
    z = np.where(r <= 2.0, 1e-3, 0.0)[:, None] * np.cos(20 * TH)[None, :]
    L = plot.zoom_radius(z, r) / 1.2
    assert 1.95 <= L <= 2.05          # the edge lies between 2.0 and 2.05
    half = plot.pattern(z, r).axes[0].get_xlim()[1]
    assert 1.2 * L <= half <= 1.2 * L + 0.2
    assert plot.pattern(z, r, r_max=None).axes[0].get_xlim()[1] >= 8.0
    with pytest.raises(ValueError):
        plot.pattern(z, r, r_max="whole")
