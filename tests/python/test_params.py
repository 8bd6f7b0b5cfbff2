"""wrinkle.Params and wrinkle.Dimensional against wr_params_default and
the conversion formulas of params.h computed independently."""
import math
import pickle

import pytest

import wrinkle


def test_defaults_equal_c():
    p = wrinkle.Params()
    assert p.as_dict() == dict(tau=6.0, bo=27.0, eps=1e-4 / 27.0,
                               stretch=1e4, r_out=math.inf, nu=0.3)
    assert p == wrinkle.Params.default()
    assert p.sqrt_bo_eps == pytest.approx(0.01, rel=1e-15)


def test_sqrt_bo_eps_replace_pickle():
    p = wrinkle.Params(tau=5, bo=30, sqrt_bo_eps=0.03, r_out=12)
    assert p.eps == pytest.approx(0.03 ** 2 / 30, rel=1e-15)
    q = p.replace(bo=3, sqrt_bo_eps=0.01)
    assert q.bo == 3 and q.eps == pytest.approx(1e-4 / 3, rel=1e-15)
    assert q.tau == 5 and p.bo == 30
    assert pickle.loads(pickle.dumps(p)) == p
    assert hash(p) == hash(wrinkle.Params(**p.as_dict()))
    assert "tau=5.0" in repr(p)


def test_from_dimensional_formulas():
    t, E, nu, g_out, rho_g, r_in, r_out = 100e-9, 3.4e9, 0.34, 0.072, 9810., \
        2e-3, 20e-3
    for kw in (dict(tau=6.0), dict(gamma_in=6.0 * g_out)):
        p = wrinkle.Params.from_dimensional(
            thickness=t, young=E, poisson=nu, gamma_out=g_out, rho_g=rho_g,
            r_in=r_in, r_out=r_out, **kw)
        g_in = 6.0 * g_out
        B = E * t ** 3 / (12 * (1 - nu * nu))
        assert p.tau == pytest.approx(6.0, rel=1e-15)
        assert p.eps == pytest.approx(B / (g_in * r_in ** 2), rel=1e-14)
        assert p.bo == pytest.approx(rho_g * r_in ** 2 / g_in, rel=1e-14)
        assert p.stretch == pytest.approx(E * t / g_in, rel=1e-14)
        assert p.r_out == pytest.approx(10.0, rel=1e-15)
        assert p.nu == nu
    d = wrinkle.Dimensional(thickness=t, young=E, poisson=nu, gamma_out=g_out,
                            rho_g=rho_g, r_in=r_in, r_out=r_out, tau=6.0)
    u = d.units()
    assert u.length == r_in
    assert u.tension == pytest.approx(6 * g_out, rel=1e-15)
    assert u.energy == pytest.approx(6 * g_out * r_in ** 2, rel=1e-15)
    assert u.bending == pytest.approx(E * t ** 3 / (12 * (1 - nu * nu)),
                                      rel=1e-13)
    assert u.stretching == pytest.approx(E * t, rel=1e-13)
    assert wrinkle.units_from_dimensional(
        thickness=t, young=E, poisson=nu, gamma_out=g_out, rho_g=rho_g,
        r_in=r_in, r_out=r_out, tau=6.0) == u


@pytest.mark.parametrize("kw, text", [
    (dict(), "give exactly one of tau"),
    (dict(tau=6, gamma_in=0.4), "give exactly one of tau"),
    (dict(tau=6, thickness=-1), "thickness = -1 must be > 0"),
    (dict(tau=6, r_out=1e-3), "must exceed R_in"),
    (dict(tau=6, poisson=1.5), "Poisson ratio 1.5 outside (-1, 1)"),
])
def test_dimensional_rejections(kw, text):
    base = dict(thickness=1e-7, young=3e9, gamma_out=0.07, rho_g=9810,
                r_in=2e-3, r_out=2e-2)
    base.update(kw)
    with pytest.raises(ValueError) as ei:
        wrinkle.Params.from_dimensional(**base)
    assert text in str(ei.value)
    assert ei.value.function == "wr_params_from_dimensional"


def test_plausibility_warnings_name_the_value():
    from wrinkle.params import Dimensional, Params
    ok = Dimensional(thickness=100e-9, young=3.4e9, gamma_out=0.07,
                     rho_g=9810, r_in=2e-3, r_out=20e-3, poisson=0.34, tau=5)
    assert ok.warnings() == []
    gpa = Dimensional(thickness=100e-9, young=3.4, gamma_out=0.07,
                      rho_g=9810, r_in=2e-3, r_out=20e-3, poisson=0.34, tau=5)
    w = gpa.warnings()
    assert any("Young's modulus = 3.4 Pa" in m for m in w)
    assert any("Y/gamma_in = 9.71429e-07 < 10" in m for m in w)
    mm = Dimensional(thickness=100e-9, young=3.4e9, gamma_out=0.07,
                     rho_g=9810, r_in=2, r_out=20, poisson=0.34, tau=5)
    assert any("R_in = 2 m" in m for m in mm.warnings())
    p = Params(tau=4, bo=10, eps=0.05, stretch=5, r_out=10)
    assert [m.split(" ")[0] for m in p.warnings()] == ["eps", "Y/gamma_in",
                                                      "lambda_bar"]
    assert Params().warnings() == []


def test_cli_names_are_the_keywords():
    """One set of names: the CLI's --bond, --poisson, --rout, --sqrt-bo-eps
    as keywords; the short field names bo, nu stay as aliases."""
    from wrinkle.params import Params
    p = Params(tau=6, bond=27, sqrt_bo_eps=0.01, rout=12, poisson=0.25)
    assert p == Params(tau=6, bo=27, sqrt_bo_eps=0.01, r_out=12, nu=0.25)
    assert (p.bond, p.poisson, p.bo, p.nu) == (27, 0.25, 27, 0.25)
    assert p.replace(bond=3).bo == 3 and p.replace(poisson=0.1).nu == 0.1
    assert p.replace(bond=30, sqrt_bo_eps=0.03).eps == 0.03 ** 2 / 30
    with pytest.raises(TypeError):
        Params(bond=1, bo=2)
    with pytest.raises(TypeError):
        p.replace(bond=1, bo=2)
    from wrinkle.params import as_params
    assert as_params(dict(tau=6, bond=27, eps=1e-5)).bo == 27
