"""studies/low_lying.py's own measures against hand-computed values: the
defect-rich zones (clusters of defect radii), Spearman's rank correlation
(with ties), the per-case ranking (energies above the lowest, states within
SAME_E counted once, multistart:4 as the lowest of seeds 1..4 with their
summed cost, the gain below the seeded state per CPU second), the kept
stage and the CPU seconds of a `/usr/bin/time -v` log."""
import math
import sys

import pytest

from conftest import ROOT

sys.path.insert(0, str(ROOT / "studies"))
import low_lying as ll  # noqa: E402


def test_zones_split_on_gaps_and_keep_clusters_of_three():
    rs = [2.06, 1.0, 1.3, 2.0, 1.05, 2.02, 1.0, 2.04]   # unsorted on purpose
    zones, stray = ll.zones_of(rs, 0.1)
    # gaps: 1.0-1.05 (0.05) joins, 1.05-1.3 (0.25) splits, 1.3-2.0 splits
    assert zones == [(1.0, 1.05, 3), (2.0, 2.06, 4)]
    assert stray == 1
    zones, stray = ll.zones_of(rs, 0.1, gap=3.0)        # 0.25 <= 0.3 joins
    assert zones == [(1.0, 1.3, 4), (2.0, 2.06, 4)]
    assert stray == 0
    zones, stray = ll.zones_of([1.0, 1.5], 0.1)         # two strays
    assert zones == [] and stray == 2
    assert ll.zones_of([], 0.1) == ([], 0)


def test_spearman_by_hand():
    assert ll.spearman([1, 2, 3, 4], [10, 20, 30, 40]) == pytest.approx(1)
    assert ll.spearman([1, 2, 3, 4], [4, 3, 2, 1]) == pytest.approx(-1)
    # ties: ranks (0..4) and (0.5, 0.5, 2, 3.5, 3.5): 9 / sqrt(10 * 9)
    assert ll.spearman([1, 2, 3, 4, 5], [1, 1, 2, 3, 3]) == pytest.approx(
        9 / math.sqrt(90), abs=1e-12)
    # non-finite pairs are left out; fewer than 4 pairs or a constant: None
    assert ll.spearman([1, 2, 3, 4, 5], [1, 2, math.nan, 3, 4]) == \
        pytest.approx(1)
    assert ll.spearman([1, 2, 3], [1, 2, 3]) is None
    assert ll.spearman([1, 2, 3, 4], [1, 1, 1, 1]) is None


def test_spearman_p_by_enumeration():
    """The permutation p-value counts the orderings with |rho| at least the
    observed one: for 4 pairs in order only the identity and the reversal
    reach |rho| = 1 (2 of 24); for 9 pairs it is sampled (20000 with a
    fixed seed) and 2 / 9! is below 1e-3; None where rho is None."""
    assert ll.spearman_p([1, 2, 3, 4], [10, 20, 30, 40]) == pytest.approx(
        2 / 24, abs=1e-15)
    assert ll.spearman_p([1, 2, 3, 4], [4, 3, 2, 1]) == pytest.approx(
        2 / 24, abs=1e-15)
    # 5 pairs, rho = 0.9 (ranks differ by one swap): |rho| >= 0.9 for the
    # 4 adjacent swaps of the identity and of the reversal, and the two
    # orderings themselves: 10 of 120
    assert ll.spearman([1, 2, 3, 4, 5], [1, 2, 3, 5, 4]) == pytest.approx(0.9)
    assert ll.spearman_p([1, 2, 3, 4, 5], [1, 2, 3, 5, 4]) == pytest.approx(
        10 / 120, abs=1e-15)
    assert ll.spearman_p(list(range(9)), list(range(9))) < 1e-3
    assert ll.spearman_p([1, 2, 3], [1, 2, 3]) is None


def _state(protocol, seed, energy, cpu, zones=1, defects=10, ratio=0.6,
           span=1.0):
    return dict(protocol=protocol, seed=seed, energy=energy, cpu=cpu,
                steps=100 * seed, dir="/x/%s-s%d" % (protocol, seed),
                zones=zones, defects=defects, zone_span_over_lambda=span,
                ell_over_eq17=dict(median=ratio))


def test_case_summary_ranks_groups_and_costs():
    case = ll.Case("t", 5.0, 20.0, 0.03, (), ())
    st = [_state("seed", 1, -1.0, 10.0), _state("seed", 2, -1.0 - 4e-9, 20.0),
          _state("seed", 3, -1.0 - 4.5e-9, 30.0),   # within 1e-9 of seed 2
          _state("seed", 4, -1.0 + 1e-7, 40.0),
          _state("ramp", 1, -1.0 - 1e-8, 50.0)]
    c, states = ll.case_summary(case, st)
    assert c["e_lowest"] == -1.0 - 1e-8
    by = {(s["protocol"], s["seed"]): s for s in states}
    assert by[("ramp", 1)]["dE"] == 0
    assert by[("seed", 1)]["dE"] == pytest.approx(1e-8, abs=1e-15)
    assert by[("seed", 2)]["same_as"] == "seed-s3"     # the lower of the two
    assert by[("seed", 3)]["same_as"] == "seed-s3"
    assert c["distinct_states"] == 4
    rows = {(r["protocol"], r["seed"]): r for r in c["protocols"]}
    ms = rows[("multistart:4", 1)]
    assert ms["state"] == "seed-s3" and ms["cpu"] == 100.0
    assert ms["energy"] == -1.0 - 4.5e-9 and ms["steps"] == 1000
    # gain below seed 1's state per CPU second: 1e-8 / 50 s, 4.5e-9 / 100 s
    assert rows[("ramp", 1)]["gain"] == pytest.approx(1e-8, abs=1e-15)
    assert rows[("ramp", 1)]["gain_per_cpu"] == pytest.approx(2e-10,
                                                               rel=1e-6)
    assert ms["gain_per_cpu"] == pytest.approx(4.5e-11, rel=1e-6)
    assert rows[("seed", 2)]["gain"] == 0
    # every measure is the same in all states: no correlation, no p-value
    assert c["spearman_dE"]["span"] is None
    assert c["spearman_dE_p"]["span"] is None


def test_case_summary_span_correlation():
    """rho(E, span/lambda) and its p-value: spans rising with the energy
    over 5 states give rho = 1 and p = 2/120."""
    case = ll.Case("t", 5.0, 20.0, 0.03, (), ())
    st = [_state("seed", k, -1.0 + 1e-7 * k, 10.0, span=0.5 * k)
          for k in range(1, 6)]
    c, _ = ll.case_summary(case, st)
    assert c["spearman_dE"]["span"] == pytest.approx(1.0)
    assert c["spearman_dE_p"]["span"] == pytest.approx(2 / 120, abs=1e-15)


def test_multistart_needs_four_seeds_with_cpu():
    st = [_state("seed", k, -1.0, 1.0) for k in (1, 2, 3)]
    assert ll.multistart(st) is None
    st.append(_state("seed", 4, -2.0, None))
    assert ll.multistart(st) is None


def test_kept_stage_and_time_log(tmp_path):
    stages = [dict(name="tau 2.15", energy=-0.5, converged=True),
              dict(name="tau 5", energy=-0.9, converged=True),
              dict(name="kick 1 a=0.5", energy=-0.9, converged=False)]
    assert ll.kept_stage(stages, -0.9) == "tau 5"
    assert ll.kept_stage(stages, -0.7) is None
    log = tmp_path / "run.err"
    log.write_text('\tCommand being timed: "x"\n'
                   "\tUser time (seconds): 736.81\n"
                   "\tSystem time (seconds): 3.77\n")
    assert ll.time_v_cpu(str(log)) == pytest.approx(740.58)
    assert ll.time_v_cpu(str(tmp_path / "none.err")) is None
