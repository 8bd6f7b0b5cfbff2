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
                        1 if c.bo > bc else 0, 0, 0, 0.0, 30.0, 30.0, 30.0,
                        2.0, -1.0, 1e-5)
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
