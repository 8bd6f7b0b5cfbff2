"""Run directories (wrinkle.rundir) and their figure (wrinkle.plot.run,
`wrinkle plot`): sheet.json read and written as the CLI does (so `wrinkle
analyze` of a Python-made run gives the CLI's L_measured, bit for bit),
unknown keys kept; run.json equal to `wrinkle relax --json`; the energy
title follows run.json's status; the summary rule (rings r <= L_measured)
on a synthetic pattern of known extent; bad directories raise with the
file named."""
import json
import math
import os
import shutil
import subprocess

import numpy as np
import pytest

import wrinkle
from wrinkle import npy, plot, relax, rundir
from conftest import png_size, tool_path

pytestmark = pytest.mark.skipif(not relax.available(),
                                reason="library built without the relaxer")

# the case of test_relax.test_matches_cli_bit_for_bit (200 steps)
P = wrinkle.Params(tau=6, bo=30, eps=3e-5, r_out=12, stretch=1e3, nu=0.3)
CLI_ARGS = ["--tau", 6, "--bond", 30, "--eps", 3e-5, "--stretch", 1e3,
            "--rout", 12, "--nr", 24, "--ntheta", 64, "--max-steps", 200]
# converges in about 1200 steps (test_examples' tiny demo case)
CONV = wrinkle.Params(tau=3, bo=5, eps=1e-3, r_out=3, nu=0.3)


def _tool(*args):
    t = tool_path()
    if t is None:
        pytest.skip("bin/wrinkle not built")
    return subprocess.run([t, *map(str, args)], capture_output=True,
                          text=True)


def _analyze_L(d):
    p = _tool("analyze", d, "--json")
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)["L_measured"]


@pytest.fixture(scope="module")
def runs(tmp_path_factory, cli):
    """The same 200-step relaxation by `wrinkle relax` and by Relaxer.save
    (bit-identical states, test_relax), in two directories."""
    base = tmp_path_factory.mktemp("runs")
    ref = cli("relax", *CLI_ARGS, "--out", base / "cli")
    with relax.Relaxer(P, nr=24, ntheta=64) as rx:
        rx.run(max_steps=200)
        rx.save(base / "py")
    return base, ref


def test_sheet_json_round_trip_gives_the_cli_L_measured(runs):
    base, ref = runs
    cli_dir, py_dir = base / "cli", base / "py"
    s = rundir.read_sheet_json(cli_dir)
    assert s.params == P and s.extra == {}
    assert rundir.read_sheet_json(py_dir).params == P
    L = ref["L_measured"]
    assert math.isfinite(L)
    assert _analyze_L(cli_dir) == L
    assert _analyze_L(py_dir) == L          # 2.530 against 2.498 before
    # the test can fail: without sheet.json the flat floor is another
    # and so is L_measured
    bare = base / "bare"
    shutil.copytree(py_dir, bare)
    os.unlink(bare / "sheet.json")
    assert _analyze_L(bare) != L
    # written back by Python, read by the C reader: the same again
    rundir.write_sheet_json(bare, rundir.read_sheet_json(cli_dir).params)
    assert _analyze_L(bare) == L


def test_unknown_keys_pass_through(tmp_path):
    si = {"R_in": 0.002, "L": 0.0064, "thickness": 1e-7}
    rundir.write_sheet_json(tmp_path, P, extra={"si": si, "note": "x"})
    text = (tmp_path / "sheet.json").read_text()
    assert text.startswith('{"tau": 6.0, "Bo": 30.0, "eps": 3e-05, '
                           '"stretch": 1000.0, "r_out": 12.0, "nu": 0.3')
    s = rundir.read_sheet_json(tmp_path)
    assert s.params == P and s.extra == {"si": si, "note": "x"}
    rundir.write_sheet_json(tmp_path, s.params, s.extra)
    assert (tmp_path / "sheet.json").read_text() == text
    with pytest.raises(ValueError, match="sheet parameter"):
        rundir.write_sheet_json(tmp_path, P, extra={"tau": 5})


def test_infinite_r_out_is_written_as_the_cli_writes_it(tmp_path):
    rundir.write_sheet_json(tmp_path, P.replace(r_out=math.inf))
    assert '"r_out": "inf"' in (tmp_path / "sheet.json").read_text()
    assert rundir.read_sheet_json(tmp_path).params.r_out == math.inf


@pytest.mark.parametrize("text, match", [
    ('{"tau": 6, "Bo": 30, "eps": 3e-5, "stretch": 1e3, "r_out": 12}',
     "no number for nu"),
    ('{"tau": "six", "Bo": 30, "eps": 3e-5, "stretch": 1e3, "r_out": 12, '
     '"nu": 0.3}', "no number for tau"),
    ('{"tau": -1, "Bo": 30, "eps": 3e-5, "stretch": 1e3, "r_out": 12, '
     '"nu": 0.3}', "tau"),
    ('{"tau": 6,', "not JSON"),
    ('[1, 2]', "not a JSON object")])
def test_malformed_sheet_json_is_named(tmp_path, text, match):
    (tmp_path / "sheet.json").write_text(text)
    with pytest.raises(ValueError, match=match) as ei:
        rundir.read_sheet_json(tmp_path)
    assert "sheet.json" in str(ei.value)


def test_no_sheet_json_is_none(tmp_path):
    assert rundir.read_sheet_json(tmp_path) is None
    assert rundir.read_run_json(tmp_path) is None


def test_python_run_json_is_the_cli_report(runs):
    base, ref = runs
    a = json.loads((base / "py" / "run.json").read_text())
    b = json.loads((base / "cli" / "run.json").read_text())
    assert b == ref                      # run.json is the --json report
    skip = {"seconds", "precond_seconds"}          # times
    for k in b:
        if k in ("warnings", "protocol", "stages"):
            continue                     # written by the CLI only
        assert k in a, k
        if k not in skip:
            assert a[k] == b[k], k


def test_save_removes_a_stale_run_json(tmp_path):
    with relax.Relaxer(P, nr=24, ntheta=64) as rx:
        rx.run(max_steps=5)
        rx.save(tmp_path / "r")
        assert (tmp_path / "r" / "run.json").exists()
        s = rx.state()
        rx.set_state(s.u_r, s.u_theta, 2 * s.zeta)   # no run's state
        rx.save(tmp_path / "r", overwrite=True)
        assert not (tmp_path / "r" / "run.json").exists()
        assert rx.report()["status"] is None
        st = rundir.load(tmp_path / "r").status()
        assert not st.known and st.note == "no run.json"
        assert plot.status_title(st).startswith(
            "convergence not known (no run.json)")


@pytest.mark.parametrize("maker", ["cli", "python"])
@pytest.mark.parametrize("steps, converged", [(20000, True), (300, False)])
def test_figure_of_a_run_says_how_it_ended(tmp_path, cli, maker, steps,
                                           converged):
    d = tmp_path / "run"
    if maker == "cli":
        cli("relax", "--tau", 3, "--bond", 5, "--eps", 1e-3, "--rout", 3,
            "--nr", 24, "--ntheta", 32, "--max-steps", steps, "--out", d)
    else:
        with relax.Relaxer(CONV, nr=24, ntheta=32) as rx:
            rx.run(max_steps=steps)
            rx.save(d)
    rep = json.loads((d / "run.json").read_text())
    assert (rep["status"] == "converged") is converged
    summ = {}
    fig = plot.run(d, out=tmp_path / "f.png", summary=summ)
    assert png_size(tmp_path / "f.png") == (1600, 950)
    assert not [f for f in os.listdir(tmp_path) if ".tmp" in f]
    st = summ["status"]
    assert st["known"] and st["converged"] is converged
    want = ("converged (force and energy) after %d steps" % rep["steps"]
            if converged else
            "NOT converged (max_steps) after %d steps" % rep["steps"])
    titles = [a.get_title() for a in fig.axes]
    assert sum(t.startswith(want) for t in titles) == 1, titles
    assert summ["energy_title"].startswith(want)
    # the figure's numbers are the run's: the CLI's rule
    assert summ["L_measured"] == rep["L_measured"]
    assert summ["class"] == rep["class"]
    assert summ["L_tft"] == rep["L_tft"]
    # a run.json of another zeta is not believed
    z = np.load(d / "zeta.npy")
    npy.save(d / "zeta.npy", 1.5 * z)
    st = rundir.load(d).status()
    assert not st.known and "not of this zeta.npy" in st.note


def _synthetic_run(d, r_wrinkled=2.0, m=20, nr=60, nt=128):
    """A pattern of known extent: zeta = a cos(m theta) on r <= r_wrinkled,
    flat beyond, on [1, 3]."""
    r = np.linspace(1.0, 3.0, nr)
    th = 2 * np.pi * np.arange(nt) / nt
    amp = np.where(r <= r_wrinkled, 1e-3, 0.0)
    z = amp[:, None] * np.cos(m * th)[None, :]
    os.makedirs(d, exist_ok=True)
    npy.save(os.path.join(d, "zeta.npy"), z)
    npy.save(os.path.join(d, "radii.npy"), r)
    rundir.write_sheet_json(d, wrinkle.Params(tau=4, bo=1, eps=1e-4,
                                              r_out=8, stretch=1e3))
    return r


def test_measure_uses_the_rings_inside_L_measured(tmp_path):
    r = _synthetic_run(tmp_path / "s")
    run = rundir.load(tmp_path / "s")
    assert run.u_r is None and run.history is None and run.checkpoint is None
    m = rundir.measure(run)
    last = r[r <= 2.0][-1]               # 1.98305 (nr = 60 on [1, 3])
    assert abs(m.L_measured - last) <= r[1] - r[0]
    assert np.all(m.r <= m.L_measured) and m.r.size == np.sum(r <= m.L_measured)
    assert np.allclose(m.m[np.isfinite(m.m)], 20, atol=1e-6)
    assert m.summary.pattern == "defect-free" and m.defects.size == 0
    assert abs(plot.zoom_radius(run.zeta, r, run.params)
               - 1.2 * m.L_measured) < 1e-12
    summ = {}
    fig = plot.run(tmp_path / "s", summary=summ)    # out=None: no file
    assert not (tmp_path / "s" / "plot.png").exists()
    assert summ["stresses"] == "no checkpoint.wrc"
    assert "convergence not known (no run.json)" in summ["energy_title"]
    assert summ["ell_par_over_lambda"]["n"] == 0      # no buffers: no value
    assert summ["ell_par_over_lambda"]["mean"] is None
    assert fig.axes


def test_bad_directories_raise_naming_the_file(tmp_path):
    with pytest.raises(FileNotFoundError, match="does not exist"):
        rundir.load(tmp_path / "missing")
    (tmp_path / "file").write_text("x")
    with pytest.raises(NotADirectoryError, match="is not a directory"):
        rundir.load(tmp_path / "file")
    (tmp_path / "empty").mkdir()
    with pytest.raises(FileNotFoundError, match="holds no zeta.npy"):
        rundir.load(tmp_path / "empty")
    _synthetic_run(tmp_path / "s")
    npy.save(tmp_path / "s" / "radii.npy", np.linspace(1, 3, 7))
    with pytest.raises(ValueError, match="7 radii but zeta.npy has 60"):
        rundir.load(tmp_path / "s")
    _synthetic_run(tmp_path / "t")
    os.unlink(tmp_path / "t" / "sheet.json")
    with pytest.raises(FileNotFoundError, match="neither sheet.json nor"):
        rundir.load(tmp_path / "t")
    (tmp_path / "t" / "zeta.npy").write_bytes(b"not an npy file")
    with pytest.raises(ValueError, match="zeta.npy"):
        rundir.load(tmp_path / "t")


def test_main_prints_one_line_errors(tmp_path, capsys):
    assert plot.main([str(tmp_path / "missing")]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert err.startswith("wrinkle: plot: run directory ") and \
        "does not exist" in err
    _synthetic_run(tmp_path / "s")
    assert plot.main([str(tmp_path / "s"), "--json"]) == 0
    j = json.loads(capsys.readouterr().out)
    assert j["figure"] == str(tmp_path / "s" / "plot.png")
    assert png_size(tmp_path / "s" / "plot.png") == (1600, 950)


def test_si_run_directory_equals_the_cli(tmp_path, cli):
    """A sheet made from SI options: Relaxer.save writes sheet.json with
    the CLI's "si" input object and run.json with its "si" results, so
    that `wrinkle analyze` and `wrinkle plot` of either directory read the
    same sheet."""
    args = ["--thickness", "100e-9", "--young", "3.4e9", "--poisson", "0.33",
            "--gamma-out", "0.072", "--rho-g", "9800", "--rin", "2e-3",
            "--tau", "6"]
    ref = cli("relax", *args, "--nr", 24, "--ntheta", 64, "--max-steps", 60,
              "--converge", "either", "--out", tmp_path / "cli")
    with relax.Relaxer(thickness=100e-9, young=3.4e9, poisson=0.33,
                       gamma_out=0.072, rho_g=9800, rin=2e-3, tau=6, nr=24,
                       ntheta=64) as rx:
        rx.run(max_steps=60, converge="either")
        rx.save(tmp_path / "py")
    a = json.loads((tmp_path / "py" / "sheet.json").read_text())
    b = json.loads((tmp_path / "cli" / "sheet.json").read_text())
    assert a == b and set(b["si"]) == set(rundir.SI_KEYS)
    ra = json.loads((tmp_path / "py" / "run.json").read_text())
    assert ra["si"] == ref["si"] and ra["L_measured"] == ref["L_measured"]
    assert _analyze_L(tmp_path / "py") == _analyze_L(tmp_path / "cli") \
        == ref["L_measured"]
    s = rundir.read_sheet_json(tmp_path / "py")
    assert s.extra == {"si": b["si"]}
