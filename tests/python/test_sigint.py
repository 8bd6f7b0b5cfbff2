"""Ctrl-C during a long C call: a real SIGINT (os.kill from a timer thread)
while Relaxer.run() / GL.minimize() runs raises KeyboardInterrupt after the
library stopped cleanly through its monitor callback, with the result
attached and the object's state intact (it can run on).  Each run has a
time limit, so an ignored signal ends the run (and fails the test) instead
of hanging it."""
import math
import os
import signal
import threading

import numpy as np
import pytest

import wrinkle
from wrinkle import errors, gl, relax, scales


@pytest.fixture(autouse=True)
def _python_sigint_handler():
    """Python's own SIGINT handler, as an interactive interpreter has it.  A
    process started in the background by a shell (a CI job, `cmd &`)
    inherits SIGINT ignored, and Python then leaves it ignored."""
    old = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, old)


def _sigint_after(seconds):
    t = threading.Timer(seconds, os.kill, (os.getpid(), signal.SIGINT))
    t.start()
    return t


def test_default_handler_is_in_place():
    # the binding only takes over the default handler (not an application's)
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


@pytest.mark.skipif(not relax.available(), reason="no relaxer")
def test_ctrl_c_stops_relaxer_run_cleanly():
    p = wrinkle.Params(tau=3, bo=5, eps=1e-3, stretch=1e3, r_out=3)
    with relax.Relaxer(p, nr=24, ntheta=32, zeta_noise=1e-3) as rx:
        t = _sigint_after(0.5)
        with pytest.raises(KeyboardInterrupt) as ei:
            rx.run(max_steps=10**12, ftol=0, etol=0, max_seconds=60)
        t.join()
        r = ei.value.result
        assert "stopped cleanly" in str(ei.value)
        assert r.status == errors.ESTOPPED and r.stop == "monitor"
        assert r.steps > 0 and r.seconds < 60
        # the state the run reached is kept: its energy is the result's
        e = rx.energy()
        assert math.isclose(e.total, r.energy.total, rel_tol=1e-12)
        assert np.isfinite(rx.zeta).all()
        # and the relaxer runs on from it
        r2 = rx.run(max_steps=r.steps + 5, ftol=0, etol=0)
        assert r2.steps == r.steps + 5
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


@pytest.mark.skipif(not gl.available(), reason="no GL functional")
def test_ctrl_c_stops_gl_minimize_cleanly():
    P = wrinkle.Params(tau=6, bo=27, eps=3.7037037037037037e-06)
    g = gl.Grid(nr=64, ntheta=1024, r_min=2.2, r_max=2.6)
    m = int(round(float(scales.m_bar(P, 2.4))))
    f = gl.GL(g, P, carrier=m)
    psi0 = f.init_slaved()
    psi0 = f.init_random(0.5 * float(np.abs(psi0).max()), seed=3, add_to=psi0)
    t = _sigint_after(0.5)
    with pytest.raises(KeyboardInterrupt) as ei:
        f.minimize(psi0, ftol_rel=0, xtol_rel=0, max_evals=10**9, max_seconds=60)
    t.join()
    r = ei.value.result
    assert r.status == errors.ESTOPPED and r.iterations > 0
    assert r.seconds < 60
    # result.psi is the last iterate; the functional still evaluates
    e = f.energy(r.psi)
    assert math.isfinite(e.total)
    assert math.isclose(e.total, r.energy.total, rel_tol=1e-9)
