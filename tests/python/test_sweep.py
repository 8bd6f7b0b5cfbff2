"""wrinkle.sweep: grid, results table, resume, phase boundary and fit
through the binding (sweep.h)."""
import json

import pytest

from wrinkle import sweep


def test_sweep_binding(tmp_path):
    cases = sweep.grid([3, 4, 5], [0.1, 1, 10, 100], sqrt_bo_eps=0.01)
    assert len(cases) == 12 and cases[6].eps == pytest.approx(1e-5)
    p = tmp_path / "results.csv"
    assert sweep.read_table(p) == []
    for c in cases:
        bc = 20 * (c.tau - 2) ** -3.4
        row = sweep.Row(c.id, c.tau, c.bo, c.eps, 0, 10,
                        1 if c.bo > bc else 0, 0, 0, 0, 0.0, 30.0, 30.0,
                        30.0, 2.0, float("nan"), -1.0, 1e-5)
        sweep.add_row(p, row)
    rows = sweep.read_table(p)
    assert [r.id for r in rows] == list(range(12))
    assert sweep.pending(cases, rows[:9]) == [9, 10, 11]
    pts = sweep.phase_boundary(rows)
    assert all(q.bracketed for q in pts)
    fit = sweep.fit_power_law(pts)
    assert fit.npoints == 3
    sweep.write_phase_json(tmp_path / "phase.json", pts, fit)
    j = json.loads((tmp_path / "phase.json").read_text())
    assert j["paper_exponent"] == -3.4 and j["fit"]["npoints"] == 3


def test_status_names_and_unconverged(tmp_path):
    """The table names statuses; unconverged rows are left out of the
    boundary unless asked, and counted; an unbracketed Bo_c is NaN."""
    import math
    p = tmp_path / "results.csv"
    nan = float("nan")
    # tau 3: converged free at 1, rich at 2; unconverged rich at 0.5
    for i, (bo, cls, st) in enumerate([(0.5, 1, 8), (1, 0, 0), (2, 1, 0)]):
        sweep.add_row(p, sweep.Row(i, 3.0, bo, 1e-4 / bo, st, 10, cls, 0, 0,
                                   0, 0.0, 30.0, 30.0, 30.0, 2.0, nan, -1.0,
                                   1e-5))
    text = p.read_text()
    assert ",max_steps,no," in text and ",converged,yes," in text
    assert sweep.status_name(8) == "max_steps"
    assert sweep.status_value("max_steps") == 8
    assert sweep.status_value("converged") == 0
    with pytest.raises(ValueError, match="not one of converged, invalid"):
        sweep.status_value("maxsteps")
    rows = sweep.read_table(p)
    assert rows[0].status == 8 and math.isnan(rows[0].L_fit)
    (pt,) = sweep.phase_boundary(rows)
    assert (pt.n_cases, pt.n_unconverged) == (2, 1)
    assert pt.bo_c == pytest.approx(math.sqrt(2))
    (pt,) = sweep.phase_boundary(rows, include_unconverged=True)
    assert (pt.n_cases, pt.n_unconverged, pt.bracketed) == (3, 0, 1)
    (pt,) = sweep.phase_boundary(rows[1:2])
    assert not pt.bracketed and math.isnan(pt.bo_c) and math.isnan(pt.bo_hi)


def test_stop_column(tmp_path):
    """Each row records its relax stop (column stop, wr_relax_stop_name);
    Rows built without it record none, and a table of the old 19-column
    header still reads (stop none)."""
    p = tmp_path / "results.csv"
    nan = float("nan")
    stops = {v: k for k, v in sweep._lib.NAMES["relax_stop"].items()}
    both = sweep._lib.NAMES["relax_stop"]["force_and_energy"]
    sweep.add_row(p, sweep.Row(0, 3.0, 1.0, 1e-4, 0, 1200, 0, 0, 0, 0, 0.0,
                               30.0, 30.0, 30.0, 2.0, nan, -1.0, 1e-5, both))
    sweep.add_row(p, sweep.Row(1, 3.0, 2.0, 5e-5, 8, 300, 1, 0, 0, 0, 0.0,
                               30.0, 30.0, 30.0, 2.0, nan, -1.0, 1e-5))
    text = p.read_text()
    assert text.splitlines()[0].endswith(",force_inf,stop,protocol")
    assert ",converged,yes," in text and text.splitlines()[1].endswith(
        ",force_and_energy,seed")
    assert text.splitlines()[2].endswith(",none,seed")
    rows = sweep.read_table(p)
    assert [sweep.stop_name(r.stop) for r in rows] == ["force_and_energy",
                                                       "none"]
    assert stops[rows[0].stop] == "force_and_energy"
    assert rows[0].protocol == "seed"
    old = tmp_path / "old.csv"
    old.write_text("\n".join(text.splitlines()[:2]).replace(
        ",force_inf,stop,protocol", ",force_inf").replace(
            ",force_and_energy,seed", "")
        + "\n")
    (r,) = sweep.read_table(old)
    assert r.status == 0 and r.stop == sweep.NONE
