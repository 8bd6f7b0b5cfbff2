#!/usr/bin/env python3
"""Does the Fig. 2I boundary at sqrt(Bo eps) = 0.01 move with the protocol?
(docs/figures.md, section (b'); issue 19 item 3.)

For each tau of docs/data/fig2i_soft_phase.json, the two cases that bracket
Bo_c (Bo_lo defect-free, Bo_hi defect-rich, both seeded: seed 1, the default
stopping rule) are relaxed again by `wrinkle relax --protocol lowest --seed 1`
(beforehand, one directory per case: DIR/t{tau}_{bo_lo|bo_hi}, with its
--json output beside it as DIR/t{tau}_{end}.json).  This script reads those
runs, measures each with `wrinkle analyze`, compares them with the seeded
cases of the sweep's table (docs/data/fig2i_soft_sweep_results.csv), prints
one line per case and writes the table as JSON:

    /usr/bin/python3 studies/fig2i_lowest.py --runs DIR --tool bin/wrinkle \
        --out docs/data/fig2i_soft_lowest.json

The boundary moves if a lowest state at Bo_hi is defect-free (the boundary
moves up) or one at Bo_lo is defect-rich (down).
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..")


def seeded_row(table, tau, bo):
    """The sweep's row of (tau, bo) (the seeded case)."""
    with open(table) as f:
        for r in csv.DictReader(f):
            if abs(float(r["tau"]) - tau) < 1e-9 and \
                    abs(float(r["bo"]) - bo) <= 1e-12 * bo:
                return r
    raise SystemExit("fig2i_lowest: no case tau %g, Bo %r in %s"
                     % (tau, bo, table))


def analyze(tool, d):
    out = subprocess.run([tool, "analyze", d, "--json"], check=True,
                         capture_output=True, text=True).stdout
    return json.loads(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", required=True)
    ap.add_argument("--tool", default=os.path.join(ROOT, "bin", "wrinkle"))
    ap.add_argument("--phase", default=os.path.join(
        ROOT, "docs", "data", "fig2i_soft_phase.json"))
    ap.add_argument("--table", default=os.path.join(
        ROOT, "docs", "data", "fig2i_soft_sweep_results.csv"))
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    with open(a.phase) as f:
        phase = json.load(f)
    rows, moved = [], []
    print("%4s %6s %9s | %-11s %16s | %-11s %16s %9s %5s %4s %6s %7s"
          % ("tau", "end", "Bo", "seeded", "E seeded", "lowest",
             "E lowest", "E lo - se", "kept", "def", "dm", "CPU s"))
    for p in phase["points"]:
        tau = p["tau"]
        for end in ("bo_lo", "bo_hi"):
            bo = p[end]
            name = "t%r_%s" % (tau, end)
            d = os.path.join(a.runs, name)
            with open(d + ".json") as f:
                rj = json.load(f)
            if rj["status"] != "converged":
                raise SystemExit("fig2i_lowest: %s is %s, not converged"
                                 % (d, rj["status"]))
            sr = seeded_row(a.table, tau, bo)
            an = analyze(a.tool, d)
            kept = min((s for s in rj["stages"] if s["tau"] == tau and
                        s["converged"]), key=lambda s: s["energy"])
            cpu = math.nan
            try:
                with open(d + ".err") as f:
                    for line in f:
                        if "User time (seconds)" in line:
                            cpu = float(line.split(":")[1])
            except OSError:
                pass
            row = dict(tau=tau, end=end, bo=bo, seeded_class=sr["class"],
                       seeded_energy=float(sr["energy"]),
                       seeded_defects=int(sr["n_defects"]),
                       seeded_dm=float(sr["dm"]),
                       seed_stage_energy=rj["stages"][0]["energy"],
                       lowest_class=rj["class"],
                       lowest_energy=rj["energy"]["total"],
                       kept_stage=kept["name"], steps=rj["steps"],
                       seconds=rj["seconds"], cpu_seconds=cpu,
                       defects=an["defects"], dm=an["dm"],
                       m_inner=an["m_inner"], m_outer=an["m_outer"])
            rows.append(row)
            if (end == "bo_hi") == (row["lowest_class"] == "defect-free"):
                moved.append(row)
            print("%4g %6s %9.4g | %-11s %16.12g | %-11s %16.12g %9.2e %5s "
                  "%4d %6g %7.1f" % (tau, end, bo, row["seeded_class"],
                                     row["seeded_energy"],
                                     row["lowest_class"],
                                     row["lowest_energy"],
                                     row["lowest_energy"] -
                                     row["seeded_energy"],
                                     kept["name"].split()[0], row["defects"],
                                     row["dm"], cpu))
    print("bracket ends whose class changes with lowest: %d of %d"
          % (len(moved), len(rows)))
    for r in moved:
        print("  tau %g %s Bo %.4g: seeded %s, lowest %s"
              % (r["tau"], r["end"], r["bo"], r["seeded_class"],
                 r["lowest_class"]))
    if a.out:
        tmp = a.out + ".tmp"
        with open(tmp, "w") as f:
            json.dump(dict(rows=rows, n_moved=len(moved)), f, indent=1)
            f.write("\n")
        os.replace(tmp, a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
