"""wrinkle.case.run_case (include/wrinkle/case.h): its result equals
`wrinkle relax --json` on a small case (every reported number; the field
bit for bit), a flat sheet has L_measured NaN and class flat, bad input
raises with the library's message, the protocol and the stopping rule are
honoured."""
import math

import numpy as np
import pytest

import wrinkle
from wrinkle import case, errors

pytestmark = pytest.mark.skipif(not case.available(),
                                reason="no case layer in this build")

SMALL = dict(tau=4.0, bond=1.0, eps=1e-4, r_out=8.0, stretch=1e3, nr=24,
             ntheta=64)


def same(a, b):
    if b is None:
        return not math.isfinite(a)
    return a == b


def test_equals_cli(cli, tmp_path):
    d = cli("relax", "--tau", 4, "--bond", 1, "--eps", "1e-4", "--rout", 8,
            "--stretch", "1e3", "--nr", 24, "--ntheta", 64,
            "--out", tmp_path / "run")
    res, rx = case.run_case(relaxer=True, **SMALL)
    with rx:
        zeta = rx.zeta
    assert d["status"] == res.run_status == "converged"
    assert d["stop"] == res.stop
    assert d["steps"] == res.steps
    for k in ("stretch", "bend", "substrate", "boundary", "total"):
        assert d["energy"][k] == getattr(res.energy, k)
    for k in ("force_inf", "energy_change", "L_measured", "L_fit", "L_tft",
              "L_residual", "zeta_max"):
        assert same(getattr(res, k), d[k]), k
    assert d["class"] == res.pattern
    assert d["nr"] == res.nr and d["ntheta"] == res.ntheta
    assert d["protocol"] == res.protocol == "seed"
    assert [s["name"] for s in d["stages"]] == [s.name for s in res.stages]
    assert np.array_equal(np.array(d["m_of_r"]), res.m_of_r)
    assert np.array_equal(np.load(tmp_path / "run" / "zeta.npy"), zeta)
    # the summary rule: the rings r <= L_measured (at least 2)
    n = max(2, int(np.searchsorted(res.r, res.L_measured, side="right")))
    assert res.n_summary == n
    ap = wrinkle.analysis.params_for_sheet(res.params)
    with wrinkle.analysis.Analysis(res.r[:n], res.ntheta, **ap) as a:
        assert a.summarize(zeta[:n]) == res.summary


def test_flat():
    # tau below tau_w = 2 + 4 sqrt(Bo eps) = 2.12: the noise relaxes away
    res = case.run_case(tau=2.05, bond=27.0, sqrt_bo_eps=0.03, r_out=8.0,
                        stretch=1e3, nr=24, ntheta=64)
    assert res.measured
    assert math.isnan(res.L_measured) and math.isnan(res.L_fit)
    assert res.pattern == "flat"
    assert res.n_summary == 0 and res.summary.n_defects == 0
    assert res.m_of_r.shape == (0, 2)


@pytest.mark.parametrize("kw, word", [
    (dict(protocol="bogus"), "bogus"),
    (dict(levels=7), "levels"),
    (dict(protocol="ramp", levels=2), "levels"),
    (dict(r_out=math.inf), "finite"),
    (dict(tau=-1.0), "tau"),
    (dict(ftol=-1.0), "ftol"),
])
def test_bad_input(kw, word):
    args = dict(SMALL, **kw)
    with pytest.raises(errors.WrinkleError) as e:
        case.run_case(**args)
    assert word in str(e.value)


@pytest.mark.parametrize("bad", ["fine", -1, 1.5, True])
def test_bad_levels(bad):
    with pytest.raises(ValueError) as e:
        case.run_case(levels=bad, **SMALL)
    assert "levels" in str(e.value)


def test_auto_levels():
    # the default "auto" on a grid below twice the automatic one: one level,
    # the same run as levels=1
    a = case.run_case(**SMALL)
    b = case.run_case(levels=1, **SMALL)
    assert a.levels == b.levels == 1
    assert a.energy.total == b.energy.total and a.steps == b.steps


def test_auto_start():
    # the paper's case: automatic grid 251 x 729; a start there from grids
    # with (nr - 1) >= 2 (251 - 1) and ntheta >= 2 729, none from others
    p = wrinkle.Params(tau=6, bo=27, sqrt_bo_eps=0.01, stretch=1e3, r_out=12)
    assert case.auto_start(p, 1004, 2916) == (251, 729)
    assert case.auto_start(p, 501, 1458) == (251, 729)
    assert case.auto_start(p, 500, 1458) is None
    assert case.auto_start(p, 501, 1457) is None
    assert case.auto_start(p, 251, 729) is None


def test_unknown_option():
    with pytest.raises(TypeError):
        case.run_case(no_such_option=1, **SMALL)


def test_protocol():
    res = case.run_case(protocol="ramp:2", **SMALL)
    p = wrinkle.Params(tau=4.0, bo=1.0, eps=1e-4, r_out=8.0, stretch=1e3)
    rx, ref = wrinkle.run_protocol(p, "ramp:2", nr=24, ntheta=64)
    rx.close()
    assert res.protocol == ref.protocol == "ramp:steps=2,start=0.25"
    assert res.energy.total == ref.energy.total
    assert [s.name for s in res.stages] == [s.name for s in ref.stages]


def test_stopping_rule():
    both = case.run_case(**SMALL)
    either = case.run_case(converge="either", **SMALL)
    assert both.stop == "force_and_energy" and both.steps >= 1000
    assert either.stop == "force" and either.steps < 1000
    short = case.run_case(max_steps=50, **SMALL)
    assert not short.converged and short.run_status == "max_steps"
    assert short.steps == 50 and short.measured


def test_validate():
    assert case.validate(**SMALL) is None
    with pytest.raises(errors.WrinkleError) as e:
        case.validate(protocol="ramp:steps=0", **SMALL)
    assert "steps" in str(e.value)


def test_continue_case(tmp_path):
    ck = tmp_path / "ck.wrc"
    short = case.run_case(max_steps=300, checkpoint=ck, **SMALL)
    assert short.run_status == "max_steps" and ck.exists()
    rx = wrinkle.Relaxer.from_checkpoint(ck)
    res = case.continue_case(rx)
    assert rx.closed
    full = case.run_case(**SMALL)
    # a resumed run continues bit-identically: the same converged state
    assert res.converged and res.steps == full.steps
    assert res.energy.total == full.energy.total
    assert res.L_measured == full.L_measured and res.pattern == full.pattern
