"""The example scripts and the demo run headless and write their figures;
the installed package (make install DESTDIR=...) imports and finds the
installed library."""
import os
import subprocess
import sys

import pytest

from conftest import ROOT, png_size, tool_path

import wrinkle

EXAMPLES = [("tft_fields.py", []), ("pure_state.py", [])]
if wrinkle.gl.available():
    EXAMPLES.append(("gl_annulus.py", ["--nr", "12", "--ntheta", "256",
                                       "--max-evals", "60"]))
if wrinkle.relax.available():
    EXAMPLES.append(("relax_pattern.py", ["--nr", "16", "--ntheta", "64",
                                          "--seconds", "1"]))
if tool_path():
    EXAMPLES.append(("photo_round_trip.py", ["--tool", tool_path()]))
if wrinkle.sweep is not None and tool_path():
    EXAMPLES.append(("phase_diagram.py", ["--tool", tool_path(),
                                          "--synthetic", "20,-3.4",
                                          "--taus", "3,4,5",
                                          "--bonds", "0.3,1,3,10,30"]))


def _env():
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT / "python")
    env["MPLBACKEND"] = "Agg"
    return env


@pytest.mark.parametrize("script, args", EXAMPLES,
                         ids=[e[0] for e in EXAMPLES])
def test_example_runs(tmp_path, script, args):
    r = subprocess.run([sys.executable, str(ROOT / "examples" / script),
                        "--out", str(tmp_path), *args], env=_env(),
                       cwd=str(ROOT),
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    pngs = list(tmp_path.glob("*.png"))
    assert pngs and all(p.stat().st_size > 5000 for p in pngs)


@pytest.mark.skipif(not wrinkle.relax.available(),
                    reason="library built without the relaxer")
def test_relax_pattern_is_a_user_of_plot_run(tmp_path):
    """examples/relax_pattern.py: the whole --help (its last sentence too),
    --poisson reaches the sheet (it was silently 0.3), the run directory
    has the sheet and the report, and no "nan" is printed where a measure
    has no value (it printed "Eq. 17 mean nan")."""
    script = str(ROOT / "examples" / "relax_pattern.py")
    h = subprocess.run([sys.executable, script, "--help"], env=_env(),
                       capture_output=True, text=True, timeout=60)
    assert h.returncode == 0
    assert "and OUT/relax_pattern.json (its numbers), and prints them." \
        in h.stdout and "--poisson" in h.stdout
    r = subprocess.run([sys.executable, script, "--out", str(tmp_path),
                        "--nr", "16", "--ntheta", "64", "--seconds", "1",
                        "--poisson", "0.4", "--eps", "2e-5"], env=_env(),
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    import re
    assert not re.search(r"\bnan\b", r.stdout, re.I), r.stdout
    ell = [x for x in r.stdout.splitlines() if x.startswith("ell_par ")]
    assert len(ell) == 1 and ("not measured: no ring with >= 6 buffers"
                              in ell[0] or "vs Eq. 17 mean" in ell[0])
    import json
    summ = json.loads((tmp_path / "relax_pattern.json").read_text())
    assert summ["params"]["nu"] == 0.4 and summ["params"]["eps"] == 2e-5
    sheet = wrinkle.rundir.read_sheet_json(tmp_path / "relax_pattern")
    assert sheet.params.nu == 0.4
    assert (tmp_path / "relax_pattern" / "run.json").exists()
    assert png_size(tmp_path / "relax_pattern.png") == (1600, 950)


def test_demo_script_writes_figure_and_profiles(tmp_path):
    r = subprocess.run([sys.executable, str(ROOT / "examples" / "demo.py"),
                        "--out", str(tmp_path), "--quick"], env=_env(),
                       cwd=str(ROOT), capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "L = 3.215390" in r.stdout
    assert png_size(tmp_path / "tft_fields.png") == (1000, 700)
    import numpy as np
    assert np.load(tmp_path / "tft_profiles.npy").shape == (6, 1101)
    import json
    summ = json.loads((tmp_path / "summary.json").read_text())
    if wrinkle.relax.available():
        rel = summ["relax"]
        assert summ["converged"] is (rel["status"] == "converged")
        assert rel["energy_title"].startswith(
            "converged" if summ["converged"] else "NOT converged")


def _demo_module():
    import importlib.util
    spec = importlib.util.spec_from_file_location(
        "wrinkle_demo", str(ROOT / "examples" / "demo.py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.skipif(not wrinkle.relax.available(),
                    reason="library built without the relaxer")
@pytest.mark.parametrize("steps, converged", [(20000, True), (300, False)])
def test_demo_says_converged_exactly_when_it_did(tmp_path, steps, converged):
    """examples/demo.py's relaxation part on a tiny case (24 x 32, about
    1200 steps to converge): the energy panel's title and summary's
    "converged" follow the run's status (WR_OK), not a name test; at 300
    steps the force is already below 1e-4 but the energy window is not
    full, and the demo says NOT converged."""
    import matplotlib
    matplotlib.use("Agg")
    demo = _demo_module()
    case = dict(tau=3.0, bo=5.0, eps=1e-3, r_out=3.0, nu=0.3)
    summ = {}
    fig = demo.relax_part(str(tmp_path), 60, 24, 32, summ, case=case,
                          steps=steps)
    rel = summ["relax"]
    assert summ["converged"] is converged
    assert rel["converged"] is converged
    assert rel["status"] == ("converged" if converged else "max_steps")
    assert rel["stop"] == ("force_and_energy" if converged else "steps")
    titles = [a.get_title() for a in fig.axes]
    want = [t for t in titles if "after %d steps" % rel["steps"] in t]
    assert len(want) == 1, titles
    assert want[0] == rel["energy_title"]
    if converged:
        assert want[0].startswith("converged (force and energy)")
    else:
        assert want[0].startswith("NOT converged (max_steps)")
        assert rel["force_inf"] <= 1e-4   # the old rule would have stopped
    assert (tmp_path / "demo.png").stat().st_size > 5000


def test_installed_package_imports(tmp_path):
    dest = tmp_path / "dest"
    r = subprocess.run(["make", "-s", "install", "DESTDIR=%s" % dest,
                        "PREFIX=/opt/wr"], cwd=str(ROOT),
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    # PREFIX/lib/python3.X/dist-packages (X of the Makefile's /usr/bin/python3)
    pkg = dest / ("opt/wr/lib/python%d.%d/dist-packages" % sys.version_info[:2])
    assert (pkg / "wrinkle" / "__init__.py").exists()
    env = {k: v for k, v in os.environ.items() if k != "WRINKLE_LIBRARY"}
    env["PYTHONPATH"] = str(pkg)
    r = subprocess.run([sys.executable, "-c",
                        "import wrinkle; print(wrinkle.library_path); "
                        "print(wrinkle.tft.extent(wrinkle.Params(tau=5)))"],
                       env=env, cwd=str(tmp_path), capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.split()
    assert lines[0] == str(dest / "opt/wr/lib/libwrinkle.so.0")
    assert float(lines[1]) == 2.5


@pytest.mark.skipif(not (wrinkle.relax.available() and tool_path()),
                    reason="needs the relaxer and the wrinkle tool")
def test_paper_figures_on_a_small_sweep(tmp_path):
    """examples/paper_figures.py on a real (tiny, short) sweep: it writes
    the figures the converged cases allow and says which it cannot, without
    failing."""
    fields = tmp_path / "fields"
    fields.mkdir()
    r = subprocess.run([tool_path(), "sweep", "--taus", "5,6", "--bonds",
                        "3,30", "--sqrt-bo-eps", "0.1", "--nr", "24",
                        "--ntheta", "64", "--rout", "6", "--max-steps", "400",
                        "--ftol", "1e-3", "--save-fields", str(fields),
                        "--out", str(tmp_path / "sw")],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    out = tmp_path / "figs"
    r = subprocess.run([sys.executable, str(ROOT / "examples" /
                                            "paper_figures.py"),
                        str(tmp_path / "sw"), str(fields), "--figures",
                        str(out), "--data", str(out)], env=_env(),
                       cwd=str(ROOT), capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "(b)" in r.stdout


@pytest.mark.skipif(not (wrinkle.relax.available() and tool_path()),
                    reason="needs the relaxer and the wrinkle tool")
def test_paper_figures_baseline_compares_case_by_case(tmp_path):
    """examples/paper_figures.py --sections c --tag T --baseline: files
    fig4e_T_ell_par.{png,json}; against a sweep of other seeds each case is
    paired with the baseline's case of the same (tau, Bo, eps), and its
    energy difference and classes are those of the two tables; a baseline
    holding a case twice, --tag without --sections c and a --tag that is
    not a file name are refused."""
    import csv
    import json
    sweeps = {}
    for name, seed in (("sw", "1"), ("base", "2")):
        fields = tmp_path / ("fields_" + name)
        fields.mkdir()
        r = subprocess.run([tool_path(), "sweep", "--taus", "6", "--bonds",
                            "3,30", "--sqrt-bo-eps", "0.1", "--nr", "24",
                            "--ntheta", "64", "--rout", "6", "--seed", seed,
                            "--max-steps", "3000", "--converge", "either",
                            "--ftol", "1e-3", "--save-fields", str(fields),
                            "--out", str(tmp_path / name)],
                           capture_output=True, text=True, timeout=300)
        assert r.returncode == 0, r.stderr
        sweeps[name] = [str(tmp_path / name), str(fields)]
    script = str(ROOT / "examples" / "paper_figures.py")
    out = tmp_path / "figs"
    r = subprocess.run([sys.executable, script, *sweeps["sw"], "--sections",
                        "c", "--tag", "again", "--baseline", *sweeps["base"],
                        "--figures", str(out), "--data", str(out)],
                       env=_env(), cwd=str(ROOT), capture_output=True,
                       text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    assert (out / "fig4e_again_ell_par.png").stat().st_size > 5000
    table = {n: {w["id"]: w for w in csv.DictReader(
        open(tmp_path / n / "results.csv"))} for n in sweeps}
    d = json.load(open(out / "fig4e_again_ell_par.json"))
    conv = [i for i, w in table["sw"].items() if w["converged"] == "yes"]
    assert conv and len(d["comparison"]) == len(conv)
    for c in d["comparison"]:
        w, b = table["sw"][str(c["id"])], table["base"][str(c["id_baseline"])]
        assert (w["tau"], w["bo"]) == (b["tau"], b["bo"])
        assert c["de"] == float(w["energy"]) - float(b["energy"])
        assert (c["cls"], c["cls_baseline"]) == (w["class"], b["class"])
    assert "%d cases compared" % len(conv) in r.stdout
    twice = subprocess.run([sys.executable, script, *sweeps["sw"],
                            "--sections", "c", "--baseline", *sweeps["base"],
                            "--baseline", *sweeps["base"], "--figures",
                            str(out), "--data", str(out)], env=_env(),
                           cwd=str(ROOT), capture_output=True, text=True,
                           timeout=300)
    assert twice.returncode != 0 and "twice" in twice.stderr
    for args, msg in ((["--tag", "x"], "--sections c"),
                      (["--sections", "c", "--tag", "../x"], "--tag")):
        bad = subprocess.run([sys.executable, script, *sweeps["sw"], *args],
                             env=_env(), cwd=str(ROOT), capture_output=True,
                             text=True, timeout=60)
        assert bad.returncode == 2 and msg in bad.stderr, bad.stderr


@pytest.mark.skipif(not (wrinkle.relax.available() and tool_path()),
                    reason="needs the relaxer and the wrinkle tool")
def test_paper_case_measure_without_checkpoint(tmp_path):
    """examples/paper_case.measure on a run directory without its
    checkpoint (a sweep's saved fields: zeta.npy, radii.npy, sheet.json)
    gives the same extent, class and measures as with it (wr_case_measure
    reads zeta only), and refuses radii that are not the default grid."""
    import shutil
    import numpy as np
    sys.path.insert(0, str(ROOT / "examples"))
    import paper_case
    run = tmp_path / "run"
    r = subprocess.run([tool_path(), "relax", "--tau", "6", "--bond", "20",
                        "--sqrt-bo-eps", "0.1", "--rout", "6", "--nr", "30",
                        "--ntheta", "96", "--max-steps", "300",
                        "--out", str(run)],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode in (0, 1), r.stderr  # 1: not converged, still written
    bare = tmp_path / "bare"
    bare.mkdir()
    for name in ("zeta.npy", "radii.npy", "sheet.json"):
        shutil.copyfile(run / name, bare / name)
    p = wrinkle.rundir.read_sheet_json(str(run)).params
    a = paper_case.measure(str(run), p)
    b = paper_case.measure(str(bare), p)
    assert (a["L"] == b["L"]) or (np.isnan(a["L"]) and np.isnan(b["L"]))
    assert a["L_fit"] == b["L_fit"] or (np.isnan(a["L_fit"]) and
                                        np.isnan(b["L_fit"]))
    assert np.array_equal(a["inside"], b["inside"])
    for x, y in zip(a["summary"], b["summary"]):  # NaN for a flat sheet
        assert x == y or (x != x and y != y)
    assert np.array_equal(a["ell_par"], b["ell_par"], equal_nan=True)
    n = np.load(bare / "radii.npy").size
    np.save(bare / "radii.npy", np.geomspace(1.0, 6.0, n))  # not the grid
    with pytest.raises(ValueError, match="default grid"):
        paper_case.measure(str(bare), p)
