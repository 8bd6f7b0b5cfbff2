"""Bad input raises the right exception class carrying the C library's
message (wr_strerror text plus the wr_last_error detail)."""
import math

import numpy as np
import pytest

import wrinkle
from wrinkle import errors, scales, tft

P = wrinkle.Params(tau=6, bo=27, sqrt_bo_eps=0.01, r_out=12)


def test_strerror_matches_c():
    assert wrinkle.strerror(0) == "success"
    assert wrinkle.strerror(errors.EINVAL) == "invalid argument"
    assert wrinkle.strerror(999) == "unknown status"
    for code in range(1, 13):
        assert wrinkle.strerror(code) not in ("", "unknown status")


@pytest.mark.parametrize("kw, cls, text", [
    (dict(tau=-1), wrinkle.WrinkleValueError, "tau = -1 must be > 0"),
    (dict(bo=0), ValueError, "Bo = 0 must be > 0"),
    (dict(eps=math.nan), ValueError, "eps = nan is not finite"),
    (dict(stretch=-3), ValueError, "Y/gamma_in (stretch) = -3 must be > 0"),
    (dict(nu=0.7), ValueError, "Poisson ratio nu = 0.7 outside (-1, 0.5]"),
    (dict(r_out=0.5), ValueError, "R_out/R_in = 0.5 must be > 1"),
    (dict(r_out=math.nan), ValueError, "is not a number or +inf"),
    (dict(tau=13, r_out=12), ValueError, "no planar equilibrium"),
])
def test_params_rejections(kw, cls, text):
    with pytest.raises(cls) as ei:
        wrinkle.Params(**kw)
    e = ei.value
    assert isinstance(e, wrinkle.WrinkleError)
    assert text in str(e) and text in e.detail
    assert e.detail.startswith("wr_params_validate:")
    assert e.function == "wr_params_validate"
    assert str(e).startswith(e.reason)


def test_status_codes_and_classes():
    with pytest.raises(wrinkle.WrinkleValueError) as ei:
        wrinkle.Params(tau=13, r_out=12)
    assert ei.value.status == errors.EDOMAIN
    assert ei.value.status_name == "WR_EDOMAIN"
    assert ei.value.reason == "outside the domain of the model"
    with pytest.raises(wrinkle.WrinkleValueError) as ei:
        wrinkle.Params(tau=0)
    assert ei.value.status == errors.EINVAL
    assert errors.error_class(errors.ENOMEM) is wrinkle.WrinkleMemoryError
    assert issubclass(wrinkle.WrinkleMemoryError, MemoryError)
    assert issubclass(wrinkle.WrinkleIOError, OSError)
    assert errors.error_class(errors.EFAILED) is wrinkle.WrinkleError
    e = errors.error_class(errors.ENOMEM)(errors.ENOMEM, "out of memory",
                                          "grid: 1e12 bytes", "wr_x")
    assert str(e) == "out of memory: grid: 1e12 bytes"


def test_domain_errors_in_tft_and_scales():
    with pytest.raises(ValueError, match=r"wr_tft_eval: radius r = 13 "
                       r"outside the sheet \[1, 12\]"):
        tft.point(P, 13)
    with pytest.raises(ValueError, match="outside the sheet"):
        tft.fields(P, [2.0, 0.5])
    with pytest.raises(ValueError, match="wr_tft_extent"):
        tft.extent(P.replace(tau=1.5))
    with pytest.raises(ValueError, match="R_out/R_in = 0.5 must be > 1"):
        tft.tau_from_extent(2.0, 0.5)
    with pytest.raises(ValueError, match="wr_tft_energies_eval"):
        tft.energies(P.replace(r_out=math.inf))
    with pytest.raises(ValueError, match="Eq. 6"):
        tft.energy_eq6(P.replace(tau=1.5))
    with pytest.raises(ValueError) as ei:
        scales.ell_par(P, [2.0, 3.5])   # 3.5 is in the flat zone
    assert ei.value.status == errors.EDOMAIN
    with pytest.raises(ValueError):
        scales.bo_critical(1.5)
    with pytest.raises(ValueError):
        scales.ell_par_covariant(-1, 1, 1, 1, 1)
    with pytest.raises(ValueError):
        scales.pure_state(P, 2.4, 0)


def test_wrong_types_are_caught_before_c():
    with pytest.raises(TypeError):
        tft.fields("not params", [1.0])
    with pytest.raises(TypeError):
        wrinkle.Params(eps=1e-4, sqrt_bo_eps=0.01)
    with pytest.raises(AttributeError):
        P.tau = 3
    # wrong dtype arrays are converted, wrong layouts rejected by ndpointer
    f = np.asfortranarray(np.ones((3, 3)))
    with pytest.raises(Exception):
        wrinkle._lib.wr_m_bar_array(P._ref, 9, f, np.empty(9))
