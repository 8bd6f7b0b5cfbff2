"""The relaxation protocols from Python (wrinkle.protocol, protocol.h):
the library's specs and errors, a protocol run against the CLI's JSON, and
a resume mid-protocol that matches an uninterrupted run bit for bit."""
import numpy as np
import pytest

import wrinkle
from wrinkle import protocol

P = wrinkle.Params(tau=6, bo=30, eps=3e-5, r_out=12, stretch=1e3, nu=0.3)
SMALL = dict(nr=24, ntheta=64)


def test_names_and_specs():
    assert list(protocol.PROTOCOLS) == ["seed", "ramp", "anneal",
                                        "multistart", "lowest"]
    assert protocol.parse("ramp:3") == "ramp:steps=3,start=0.25"
    assert protocol.parse("multistart") == "multistart:starts=4"
    for bad, msg in (("anneal:kicks=-1", "kicks = -1"),
                     ("nosuch", "unknown protocol"),
                     ("ramp:speed=2", "no parameter 'speed'")):
        with pytest.raises(ValueError, match=msg):
            protocol.parse(bad)
        with pytest.raises(ValueError):
            wrinkle.Protocol(P, bad, **SMALL)
    with pytest.raises(ValueError):
        protocol.parse(3)


def test_seed_equals_relaxer():
    rx, res = wrinkle.run_protocol(P, "seed", **SMALL)
    with wrinkle.Relaxer(P, **SMALL) as ref:
        r = ref.run()
        assert np.array_equal(rx.zeta, ref.zeta)
    assert res.converged and res.energy.total == r.energy.total
    assert [s.name for s in res.stages] == ["seed 1"]
    rx.close()


def test_matches_cli(cli, tmp_path):
    d = cli("relax", "--tau", 6, "--bond", 30, "--eps", 3e-5, "--stretch",
              1e3, "--rout", 12, "--nr", 24, "--ntheta", 64, "--protocol",
              "multistart:2", "--out", tmp_path / "c")
    rx, res = wrinkle.run_protocol(P, "multistart:2", **SMALL)
    assert d["protocol"] == res.protocol == "multistart:starts=2"
    assert [s["energy"] for s in d["stages"]] == \
        [s.energy for s in res.stages]
    assert d["energy"]["total"] == res.energy.total
    assert np.array_equal(np.load(tmp_path / "c" / "zeta.npy"), rx.zeta)
    rx.close()


def test_resume_bit_identical(tmp_path):
    rx0, ref = wrinkle.run_protocol(P, "anneal:kicks=1", **SMALL)
    pr = wrinkle.Protocol(P, "anneal:kicks=1", **SMALL)
    res = pr.run(max_steps=500)  # no stage converges: the lowest is kept
    assert pr.progress() == (2, 2) and not pr.stages[0].converged
    assert res.run_status == "max_steps" and not res.converged
    pr.close()
    pr = wrinkle.Protocol(P, "anneal:kicks=1", **SMALL)
    ck = tmp_path / "ck.wrc"
    n = 0
    while True:
        res = pr.run(max_seconds=0.3)
        if res.run_status != "max_seconds":
            break
        pr.checkpoint(ck)
        assert wrinkle.Protocol.checkpoint_exists(ck)
        pr.close()
        pr = wrinkle.Protocol.from_checkpoint(ck)
        n += 1
    assert res.converged and res.energy.total == ref.energy.total
    assert [s.energy for s in pr.stages] == [s.energy for s in ref.stages]
    with pr.relaxer() as rx:
        assert np.array_equal(rx.zeta, rx0.zeta)
    pr.close()
    rx0.close()
