"""The registry of the documentation test (tests/docs/doccheck.py): every
command shown in README.md and docs/*.md, how it is checked, and the numbers
written beside it with where each comes from.

An entry is one shown command (`match`: the start of the command as shown,
continuation lines joined) of one doc, of kind
- "run": run by the test (`command`, default the shown one), output JSON or text;
- "json": checked through the committed JSON of its last run (`json`), re-run
  by `make check-docs-slow` when `command` is given;
- "skip": not run, with the reason.
A claim is a regular expression whose group 1 is a number (or a word) written
in the doc, unique in that doc, and a getter that takes the same quantity from
the entry's output. Without `rel`, the doc must equal the output to the
precision written; `scale` multiplies the output first (e.g. 100 for percent).
Entries with `shown=False` are producers of claimed numbers whose command is
not itself shown in the doc (a Python snippet, a JSON summary).
"""
import math
import re
from dataclasses import dataclass, field


@dataclass
class Claim:
    doc: str
    pattern: str
    get: object
    rel: float = None
    scale: float = 1.0


@dataclass
class Entry:
    doc: str
    match: str
    kind: str
    command: str = None
    json: str = None
    reason: str = ""
    before: tuple = ()
    claims: list = field(default_factory=list)
    shown: bool = True


def claims(doc, *items):
    """Claims of one doc: items are (pattern, getter[, rel[, scale]])."""
    return [Claim(doc, *it) for it in items]


def repo_file(path):
    """A committed file of the repository (path from its root), for reading."""
    import os
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
    return open(os.path.join(root, path))


def committed(path):
    """A committed JSON file of the repository (path from its root)."""
    import json
    with repo_file(path) as f:
        return json.load(f)


def first_resolved(tau, path="docs/data/fig2i_soft_sweep_results.csv"):
    """The smallest Bo of a sweep table's cases at tau with a resolved
    defect."""
    import csv
    with repo_file(path) as f:
        return min(float(r["bo"]) for r in csv.DictReader(f)
                   if abs(float(r["tau"]) - tau) < 1e-9
                   and int(r["n_defects"]) > 0)


def rel_change(d, path):
    """|E_d - E_path| / |E_path| of two relax JSONs' total energies."""
    e0 = committed(path)["energy"]["total"]
    return abs(d["energy"]["total"] - e0) / abs(e0)


def rings(d, key=1):
    """The values of m_of_r ([r, m] pairs) of a relax JSON."""
    return [p[key] for p in d["m_of_r"]]


def rx(pattern, cast=float):
    """A getter for text output: group 1 of the first match of pattern."""
    import re
    return lambda text: cast(re.search(pattern, text).group(1))


def listed(prefix, k, n, suffix=""):
    """The pattern of item k of an n-item list "a, b, c" after prefix."""
    return prefix + ", ".join(r"(\S+)" if i == k else r"\S+"
                              for i in range(n)) + suffix


def response(k, key):
    """Mode k of the first sheet of a gl --response JSON list."""
    return lambda d: d[0]["response"][k][key]


def point(d, tau):
    return next(p for p in d["points"] if abs(p["tau"] - tau) < 1e-9)


R = "README.md"
SMALL = ("bin/wrinkle relax --tau 4 --bond 1 --eps 1e-4 --rout 8 --stretch 1e3 "
         "--json --out run")
PLOT_RELAX = ("bin/wrinkle relax --tau 6 --bond 30 --sqrt-bo-eps 0.03 --rout 12 "
              "--stretch 1e3 --nr 120 --ntheta 512 --out out/plot-case")
PAPER_SKIP = "the paper's case takes 5 minutes to 1.4 hours; see docs/paper_case.md"

ENTRIES = [
    # ---- README -------------------------------------------------------------
    Entry(R, "make demo", "skip",
          reason="the demo itself (2-3 minutes); its printed numbers are "
                 "checked by the docs/python.md and README demo entries"),
    Entry(R, "make check", "skip", reason="this test is part of it"),
    Entry(R, "bin/wrinkle gl --tau 6 --bond 27 --eps 3.7037037037e-6", "run",
          command="bin/wrinkle gl --tau 6 --bond 27 --eps 3.7037037037e-6 "
                  "--rmin 2.2 --rmax 2.6 --nr 64 --ntheta 512 --noise 0.1 "
                  "--seed 1 --prefactors published --json"),
    Entry(R, SMALL, "run", command=SMALL, claims=claims(
        R,
        (r"# (106) x 96, 1217 steps", lambda d: d["nr"]),
        (r"# 106 x (96), 1217 steps", lambda d: d["ntheta"]),
        (r"# 106 x 96, (1217) steps", lambda d: d["steps"]),
        (r"class `(defect-free)`, `m = 14`", lambda d: d["class"]),
        (r"`m = (14)` on every wrinkled ring", lambda d: (
            rings(d)[0] if len(set(rings(d))) == 1 else math.nan)),
        (r"`L_measured = (2\.5197)`", lambda d: d["L_measured"]),
        (r"threshold-free `L_fit = (2\.3097)`", lambda d: d["L_fit"]),
        (r"against the TFT (2\.1436) \(JSON", lambda d: d["L_tft"]),
        (r"status `(converged)`, stop `force_and_energy`",
         lambda d: d["status"]),
        (r"status `converged`, stop `(force_and_energy)`",
         lambda d: d["stop"]))),
    Entry(R, "bin/wrinkle analyze run --json", "run",
          command="bin/wrinkle analyze run --json"),
    Entry(R, "bin/wrinkle analyze-image sheet.pgm", "skip",
          reason="synopsis: sheet.pgm stands for the user's photograph "
                 "(docs/experiments.md runs it on a synthetic one)"),
    Entry(R, "bin/wrinkle sweep --taus 5,6,7,8 --bonds 0.5,1,2", "skip",
          reason="a 12-case sweep of about 15 minutes; its figures are "
                 "checked through docs/data/fig2i_phase.json below"),
    Entry(R, "PYTHONPATH=python /usr/bin/python3 -c", "skip",
          reason="its number is checked by the Python snippet entry below"),
    # The paper's case (docs/paper_case.md runs), through the committed JSON.
    Entry(R, "paper case, automatic grid", "json", shown=False,
          json="docs/data/paper_case_auto.json", claims=claims(
              R,
              (r"automatic grid (251) x 729", lambda d: d["nr"]),
              (r"automatic grid 251 x (729)", lambda d: d["ntheta"]),
              (r"in (3901) steps and 299\.5 s", lambda d: d["steps"]),
              (r"in 3901 steps and (299\.5) s", lambda d: d["seconds"]),
              (r"`L_fit = (2\.879)` and `2\.878`", lambda d: d["L_fit"]),
              (r"residual-compression extent (2\.8907)",
               lambda d: d["L_residual"]),
              (r"\(`wr_tft_extent_residual`\) and the TFT (3\.2154)",
               lambda d: d["L_tft"]))),
    Entry(R, "paper case, 2x grid", "json", shown=False,
          json="docs/data/paper_case_fine.json", claims=claims(
              R,
              (r"(501) x 1458 \(2\.2 million", lambda d: d["nr"]),
              (r"501 x (1458) \(2\.2 million", lambda d: d["ntheta"]),
              (r"in (4903) steps and 525 s", lambda d: d["steps"]),
              (r"in 4903 steps and (525) s", lambda d: d["seconds"]))),
    Entry(R, "paper case, 4x grid", "json", shown=False,
          json="docs/data/paper_case_x4.json", claims=claims(
              R,
              (r"(1004) x 2916 \(8\.8 million", lambda d: d["nr"]),
              (r"1004 x (2916) \(8\.8 million", lambda d: d["ntheta"]),
              (r"in (4905) steps and 730 s", lambda d: d["steps"]),
              (r"`L_fit = 2\.879` and `(2\.878)`", lambda d: d["L_fit"]),
              (r"in 4905 steps and (730) s", lambda d: d["seconds"]),
              (r"and 730 s \((12\.2)\s+minutes\)",
               lambda d: d["seconds"] / 60),
              (r"energies within (5\.7e-6) relative",
               lambda d: rel_change(d, "docs/data/paper_case_auto.json")))),
    # The figures (docs/figures.md), through their committed JSON.
    Entry(R, "Fig. 2I", "json", shown=False, json="docs/data/fig2i_phase.json",
          claims=claims(
              R,
              (r"`Bo_c` is (1305), 286", lambda d: point(d, 3)["bo_c"]),
              (r"`Bo_c` is 1305, (286),", lambda d: point(d, 3.5)["bo_c"]),
              (r"1305, 286, (61\.3), 15\.3", lambda d: point(d, 4)["bo_c"]),
              (r"61\.3, (15\.3), 6\.45", lambda d: point(d, 5)["bo_c"]),
              (r"15\.3, (6\.45), 5\.55", lambda d: point(d, 6)["bo_c"]),
              (r"6\.45, (5\.55) and 3\.21", lambda d: point(d, 7)["bo_c"]),
              (r"5\.55 and (3\.21) at `tau`", lambda d: point(d, 8)["bo_c"]),
              (r"`Bo_c = (948) \(tau", lambda d: math.exp(
                  d["fit"]["log_prefactor"])),
              (r"\(tau - 2\)\^\((-3\.37) \+- 0\.24\)",
               lambda d: d["fit"]["exponent"]),
              (r"\(tau - 2\)\^\(-3\.37 \+- (0\.24)\)",
               lambda d: d["fit"]["exponent_stderr"]),
              (r"bracket ratio of 1\.15 to (1\.29)", lambda d: max(
                   p["bracket_ratio"] for p in d["points"])),
              (r"bracket ratio of (1\.15) to 1\.29", lambda d: min(
                  p["bracket_ratio"] for p in d["points"])))),
    Entry(R, "Fig. 4E", "json", shown=False, json="docs/data/fig4e_ell_par.json",
          claims=claims(
              R,
              (r"over (8) defect-rich cases", lambda d: len(d["cases"])),
              (r"\((40)\s+points\)", lambda d: sum(
                  len(c["r"]) for c in d["cases"])),
              (r"\*\*median of (0\.655), quartiles",
               lambda d: d["median_ratio"]),
              (r"zone width, edge to edge of the smectic part: (0\.471)",
               lambda d: d["median_ratio_zone_width"]))),
    # The quadratic-response test (studies/gl_response.py's committed JSON).
    Entry(R, "gl response", "json", shown=False, json="docs/data/gl_response.json",
          claims=claims(
              R,
              (r"\*\*(0\.977)-1\.065 with the non-local", lambda d: min(
                  x["ratio"] for sh in d for x in sh["response"])),
              (r"\*\*0\.977-(1\.065) with the non-local", lambda d: max(
                  x["ratio"] for sh in d for x in sh["response"])),
              (r"On (seven) relaxed sheets at `sqrt\(Bo eps\) = 0\.01`",
               lambda d: ["zero", "one", "two", "three", "four", "five", "six",
                          "seven", "eight"][len({sh["response_of"] for sh in d
                                                 if sh["rband"] is None})]),
              ) + [Claim(R, listed(r"`c_fvk` = ", k, 5, " for"), response(k, "c_fvk"))
                   for k in range(5)]
            + [Claim(R, listed(r"ratios ", k, 5, r"\. The non-local"),
                     response(k, "ratio")) for k in range(5)]),
    # Defaults written in the docs against the tool's own help text.
    Entry(R, "gl --help", "run", shown=False, command="bin/wrinkle gl --help",
          claims=claims(
              R, (r"no separate term \(`--shear (none)`\)",
                  rx(r"shear term (\w+) \(default", str))) + claims(
              "docs/theory.md", (r"already contains it, so the default is\s+`(none)`",
                                 rx(r"shear term (\w+) \(default", str))) + claims(
              "docs/gl.md", (r"\| shear prefactor \| (none) \(",
                             rx(r"shear term (\w+) \(default", str)))),
    # `wrinkle plot` of the demo case (README, "Looking at a run"): the
    # relaxation (minutes) through its run.json, the figure's numbers through
    # the committed `wrinkle plot --json`; check-docs-slow re-runs both.
    Entry(R, PLOT_RELAX, "json", json="docs/data/plot_run_relax.json",
          claims=claims(
              R,
              (r"converged \(stop: force_and_energy\) after (4542) steps "
               r"\(4542 this run\)", lambda d: d["steps"]),
              (r"this run\) in (256\.81) s, grid 120 x 512",
               lambda d: d["seconds"]),
              (r"4542 steps in (256\.8) s beside", lambda d: d["seconds"]),
              (r"the same energy, (-0\.0114127678), and step",
               lambda d: d["energy"]["total"]))),
    Entry(R, "bin/wrinkle plot out/plot-case --out docs/figures/plot_run.png",
          "json", json="docs/data/plot_run.json",
          command="bin/wrinkle plot plot-case --out plot.png --json",
          before=(PLOT_RELAX.replace("out/plot-case", "plot-case"),),
          claims=claims(
              R,
              (r"status    converged \(force and energy\) after (4542) steps",
               lambda d: d["status"]["steps"]),
              (r"status    (converged) \(force and energy\)",
               lambda d: d["status"]["status"]),
              (r"extent    L_measured (2\.4978), L_fit",
               lambda d: d["L_measured"]),
              (r"L_fit (2\.4100); TFT L 3\.2154", lambda d: d["L_fit"]),
              (r"L_fit 2\.4100; TFT L (3\.2154)", lambda d: d["L_tft"]),
              (r"residual-state L (2\.4345)\n", lambda d: d["L_residual"]),
              (r"pattern   (defect-rich): 17 defects", lambda d: d["class"]),
              (r"defect-rich: (17) defects \(net charge", lambda d: d["defects"]),
              (r"on the (48) rings r <= L_measured; m 40", lambda d: d["rings"]),
              (r"L_measured; m (40) -> 58\.73", lambda d: d["m_inner"]),
              (r"L_measured; m 40 -> (58\.73)", lambda d: d["m_outer"]),
              (r"m/m_bar   mean (0\.924), range",
               lambda d: d["m_over_mbar"]["mean"]),
              (r"buffer spacing / lambda mean (5\.24) \(31 rings",
               lambda d: d["ell_par_over_lambda"]["mean"]),
              (r"\((31) rings with >= 6 buffers\) vs Eq\. 17 mean 5\.89",
               lambda d: d["ell_par_over_lambda"]["n"]),
              (r"buffers\) vs Eq\. 17 mean (5\.89) \(TFT L\), 3\.25",
               lambda d: d["eq17"]["mean"]),
              (r"\(TFT L\), (3\.25) \(L_residual\)",
               lambda d: d["eq17_residual"]["mean"]),
              (r"0\.8 L_measured: median (-0\.0637); Eq\. 9 -2 sqrt\(B K\) = "
               r"-0\.0600, TFT 0\n", lambda d: d["hoop_stress_median"]),
              (r"\(`L_measured` (2\.4978081027850667) in both",
               lambda d: d["L_measured"]))),
    # The Python snippet of the README.
    Entry(R, "python snippet", "run", shown=False,
          command="/usr/bin/python3 -c \"import json, numpy as np, wrinkle; "
                  "from wrinkle import scales; "
                  "p = wrinkle.Params(tau=6, bo=27, sqrt_bo_eps=0.01, r_out=12); "
                  "e = scales.ell_par_over_lambda(p, np.array([1.5, 2.4])); "
                  "print(json.dumps(dict(L=p.extent, lam=p.lambda_bar, "
                  "e0=float(e[0]), e1=float(e[1]), v=wrinkle.__version__)))\"",
          claims=claims(
              R,
              (r"p\.extent, p\.lambda_bar +# (3\.2154), 0\.12092",
               lambda d: d["L"]),
              (r"p\.extent, p\.lambda_bar +# 3\.2154, (0\.12092)",
               lambda d: d["lam"]),
              (r"# \[(4\.428), 6\.019\]", lambda d: d["e0"]),
              (r"# \[4\.428, (6\.019)\]", lambda d: d["e1"]),
              (r"print\(wrinkle\.__version__\)\"\s+# ([0-9.]+)",
               lambda d: d["v"]))),
]


def _docs_entries():
    """The commands of docs/*.md: each is checked through committed JSON or
    skipped with its reason."""
    G = "docs/gl.md"
    P = "docs/python.md"
    long_gl = ("a GL minimisation of minutes; its numbers are in the committed "
               "docs/data/gl_experiment_*.json")
    out = [
        Entry("docs/analysis.md", "mpirun -n 2 --oversubscribe bin/wrinkle-sweep-mpi",
              "skip", reason="an MPI sweep (needs Open MPI); "
              "tests/c/test_sweep.c compares MPI and serial tables"),
        Entry("docs/figures.md", "mpirun -n 2 bin/wrinkle-sweep-mpi --taus 3.5,4,5,6,7,8 "
              "--bonds 0.5,1,2 --bonds-follow 450,-3 --sqrt-bo-eps 0.03 --rout 12 "
              "--stretch 1e3 --co", "skip",
              reason="the Fig. 2I sweep (hours); checked through "
                     "docs/data/fig2i_phase.json"),
        Entry("docs/figures.md", "mpirun -n 2 bin/wrinkle-sweep-mpi --taus 3 ", "skip",
              reason="the tau = 3 bracket of Fig. 2I (an hour); checked "
                     "through docs/data/fig2i_phase.json"),
        Entry("docs/figures.md", "mpirun -n 2 bin/wrinkle-sweep-mpi --taus 3.5,4,5,6,7,8 "
              "--bonds 0.5,1,2 --bonds-follow 450,-3 --sqrt-bo-eps 0.03 --rout 12 "
              "--stretch 1e3 --ma", "skip",
              reason="the Fig. 4E sweep (an hour); checked through "
                     "docs/data/fig4e_ell_par.json"),
        Entry("docs/figures.md", "PYTHONPATH=python /usr/bin/python3 examples/paper_figures.py",
              "skip", reason="needs the sweeps above; writes the committed "
              "docs/data/fig*.json checked by the README entries"),
        Entry("docs/figures.md", "mpirun -n 2 bin/wrinkle-sweep-mpi --taus 3.5,4,5,6,8 ",
              "skip", reason="the Fig. 2I sweep at sqrt(Bo eps) = 0.01 (21 "
              "minutes); checked through docs/data/fig2i_soft_phase.json"),
        Entry("docs/figures.md", "PYTHONPATH=python /usr/bin/python3 studies/fig2i_lowest.py",
              "skip", reason="needs the 10 lowest runs (23 CPU minutes); "
              "writes docs/data/fig2i_soft_lowest.json, checked below"),
        Entry("docs/figures.md", "lowest at the bracket ends", "json", shown=False,
              json="docs/data/fig2i_soft_lowest.json", claims=claims(
                  "docs/figures.md",
                  (r"in all (10) runs a kick", lambda d: sum(
                      r["kept_stage"].startswith("kick") for r in d["rows"])),
                  (r"lowest state, (1\.4e-9) to 7\.0e-7 below", lambda d: min(
                      r["seeded_energy"] - r["lowest_energy"] for r in d["rows"])),
                  (r"lowest state, 1\.4e-9 to (7\.0e-7) below", lambda d: max(
                      r["seeded_energy"] - r["lowest_energy"] for r in d["rows"])),
                  (r"changed class\*\* \((0) of 10\)", lambda d: d["n_moved"]),
                  (r"The 10 runs took (1364) CPU seconds", lambda d: sum(
                      r["cpu_seconds"] for r in d["rows"])))),
        Entry(R, "Fig. 2I at 0.01", "json", shown=False,
              json="docs/data/fig2i_soft_phase.json", claims=claims(
                  R,
                  (r"`Bo_c = (368) \(tau - 2\)\^\(-3\.674", lambda d: math.exp(
                      d["fit"]["log_prefactor"])),
                  (r"\(tau - 2\)\^\((-3\.674) \+- 0\.121\)` over",
                   lambda d: d["fit"]["exponent"]),
                  (r"\(tau - 2\)\^\(-3\.674 \+- (0\.121)\)` over",
                   lambda d: d["fit"]["exponent_stderr"]),
                  (r"brackets\s+(1\.32) to 1\.41", lambda d: min(
                      p["bracket_ratio"] for p in d["points"])),
                  (r"brackets\s+1\.32 to (1\.41)", lambda d: max(
                      p["bracket_ratio"] for p in d["points"])),
                  (r"no bracket end changes class \((0) of 10\)", lambda d: len(
                      [r for r in committed("docs/data/fig2i_soft_lowest.json")["rows"]
                       if (r["end"] == "bo_hi") == (r["lowest_class"] == "defect-free")])),
                  (r"over tau = 3\.5 to 8, (0\.8) sigma",
                   lambda d: abs(d["fit"]["exponent"] + 3.4)
                   / math.hypot(d["fit"]["exponent_stderr"], 0.3)))),
        Entry("docs/figures.md", "Fig. 2I at 0.01", "json", shown=False,
              json="docs/data/fig2i_soft_phase.json", claims=claims(
                  "docs/figures.md",
                  (r"\| 3\.5 \| (79\.28) \|", lambda d: point(d, 3.5)["bo_c"]),
                  (r"\| 4 \| (33\.45) \|", lambda d: point(d, 4)["bo_c"]),
                  (r"\| 5 \| (5\.519) \|", lambda d: point(d, 5)["bo_c"]),
                  (r"\| 6 \| (2\.329) \| \[2\.030", lambda d: point(d, 6)["bo_c"]),
                  (r"\| 8 \| (0\.5242) \|", lambda d: point(d, 8)["bo_c"]),
                  (r"\[(4\.811), 6\.332\]", lambda d: point(d, 5)["bo_lo"]),
                  (r"\[4\.811, (6\.332)\]", lambda d: point(d, 5)["bo_hi"]),
                  (r"\[(0\.4570), 0\.6014\]", lambda d: point(d, 8)["bo_lo"]),
                  (r"\[0\.4570, (0\.6014)\]", lambda d: point(d, 8)["bo_hi"]),
                  (r"\| (1\.414) \| 4 \|\n\| 4 ", lambda d: point(d, 3.5)["bracket_ratio"]),
                  (r"`Bo_c = (367\.9) \(tau - 2\)\^\(-3\.674", lambda d: math.exp(
                      d["fit"]["log_prefactor"])),
                  (r"\(tau - 2\)\^\((-3\.674) \+- 0\.121\)",
                   lambda d: d["fit"]["exponent"]),
                  (r"\(tau - 2\)\^\(-3\.674 \+- (0\.121)\)",
                   lambda d: d["fit"]["exponent_stderr"]),
                  (r"(0\.8)\s+standard deviations from the paper's",
                   lambda d: abs(d["fit"]["exponent"] + 3.4)
                   / math.hypot(d["fit"]["exponent_stderr"], 0.3)),
                  (r"(2\.7) from the theory's", lambda d: abs(
                      d["fit"]["exponent"] + 4) / d["fit"]["exponent_stderr"]),
                  (r"at (1\.2) to\s+4\.0 times `Bo_c`",
                   lambda d: min(first_resolved(t) / point(d, t)["bo_c"]
                                 for t in (3.5, 4, 5, 6, 8))),
                  (r"at 1\.2 to\s+(4\.0) times `Bo_c`",
                   lambda d: max(first_resolved(t) / point(d, t)["bo_c"]
                                 for t in (3.5, 4, 5, 6, 8))))),
        Entry(G, "PYTHONPATH=python /usr/bin/python3 studies/gl_vs_fvk.py", "skip",
              reason="needs relaxed run directories (studies/relax_states.py); "
                     "writes docs/data/gl_vs_fvk_C.txt"),
        Entry(G, "bin/wrinkle gl --tau T", "skip", reason="synopsis"),
        Entry(G, "bin/wrinkle gl --from RELAX_DIR", "skip", reason="synopsis"),
        Entry(G, "bin/wrinkle gl --response RELAX_DIR", "skip", reason="synopsis"),
        Entry(G, "/usr/bin/python3 studies/gl_energy_residual.py", "skip",
              reason="relaxes seven sheets (20 minutes); writes the committed "
                     "docs/data/gl_energy_residual.*"),
        Entry(G, "/usr/bin/python3 studies/gl_energy_test.py", "skip",
              reason="needs relaxed run directories (studies/relax_states.py); "
                     "writes docs/data/energy_test_*"),
        Entry(G, "bin/wrinkle relax --tau 5 --bond 12", "skip",
              reason="one of the energy test's relaxations (minutes)"),
        Entry(G, "/usr/bin/python3 studies/relax_states.py", "skip",
              reason="relaxes several states (tens of minutes)"),
        Entry(G, "/usr/bin/python3 studies/gl_response.py", "skip",
              reason="relaxes seven sheets (20 minutes); writes the committed "
                     "docs/data/gl_response.*"),
        Entry(G, "wrinkle gl ", "skip", reason=long_gl),
        Entry("docs/paper_case.md", "/usr/bin/python3 examples/paper_case.py", "skip",
              reason="needs the three relaxed grids (hours); their JSON is "
                     "committed as docs/data/paper_case_*.json"),
        Entry("docs/python.md", "make", "skip",
              reason="the build; make check runs it"),
        Entry(P, "PYTHONPATH=python /usr/bin/python3 examples/tft_fields.py", "run",
              command="/usr/bin/python3 examples/tft_fields.py --out ex",
              claims=claims(
                  P,
                  (r"\| L = (3\.215390), lambda_bar", rx(r"L = ([0-9.]+)")),
                  (r"lambda_bar = (0\.12092), ell_par/lambda from",
                   rx(r"lambda_bar = ([0-9.]+)")),
                  (r"ell_par/lambda from (2\.695) \(r = 1\)",
                   rx(r"\n +1\.0000 +\S+ +\S+ +(\S+)")),
                  (r"to (6\.03) \(r = 2\.38\)",
                   rx(r"\n +2\.3846 +\S+ +\S+ +(\S+)")))),
        Entry(P, "PYTHONPATH=python /usr/bin/python3 examples/pure_state.py", "run",
              command="/usr/bin/python3 examples/pure_state.py --out ex",
              claims=claims(
                  P, (r"`pi/d / Eq\. 17 = (1\.414213562373) \(sqrt",
                      rx(r"Eq\. 17 = ([0-9.]+)")))),
        Entry(P, "PYTHONPATH=python /usr/bin/python3 examples/gl_annulus.py", "json",
              json="docs/data/gl_annulus.txt",
              command="/usr/bin/python3 examples/gl_annulus.py --out ex",
              claims=claims(
                  P,
                  (r"from noise \(today's defaults\): E (1\.5526e-4)",
                   rx(r"initial energy (\S+)")),
                  (r"E 1\.5526e-4 -> (1\.1016e-8)", rx(r"-> (\S+) \(")),
                  (r"\(`(WR_OK)`,\s+2392", rx(r"\((WR_\w+),", str)),
                  (r"(2392) iterations, 2458", rx(r"(\d+) iterations")),
                  (r"2392 iterations, (2458) evaluations", rx(r"(\d+) evals")),
                  (r"unmodulated amplitude \(U_m (6\.60e-9)",
                   rx(r"U_m ([^\s,]+)")),
                  (r"U_psi (4\.02e-9), U_nonlin", rx(r"U_psi ([^\s,]+)")),
                  (r"U_nonlin (3\.89e-10)\)", rx(r"U_nonlin (\S+)")))),
        Entry(P, "PYTHONPATH=python /usr/bin/python3 examples/relax_pattern.py", "skip",
              reason="a relaxation of minutes; its case is the demo's; its "
                     "numbers through docs/data/relax_pattern.json below"),
        Entry(P, "relax_pattern.py output", "json", shown=False,
              json="docs/data/relax_pattern.json", claims=claims(
                  P,
                  (r"converged after (4542) steps \(276 s",
                   lambda d: d["status"]["steps"]),
                  (r"L_measured (2\.4978), 17 defects",
                   lambda d: d["L_measured"]),
                  (r"L_measured 2\.4978, (17) defects", lambda d: d["defects"]),
                  (r"buffer spacing mean (5\.24) vs Eq\. 17 mean 5\.89: the",
                   lambda d: d["ell_par_over_lambda"]["mean"]),
                  (r"vs Eq\. 17 mean (5\.89): the numbers",
                   lambda d: d["eq17"]["mean"]))),
        Entry(P, "PYTHONPATH=python /usr/bin/python3 examples/phase_diagram.py", "run",
              command="/usr/bin/python3 examples/phase_diagram.py "
                      "--synthetic 20,-3.4 --out ex",
              claims=claims(
                  P,
                  (r"fit `(17\.41) \(tau - 2\)", rx(r"Bo_c = ([0-9.]+) \(tau")),
                  (r"\(tau - 2\)\^\((-3\.267) \+- 0\.108\)`",
                   rx(r"\^\((\S+) \+-")),
                  (r"\+- (0\.108)\)` over 4", rx(r"\+- ([0-9.]+)\) over")),
                  (r"over (4) bracketed taus", rx(r"over (\d+) points")))),
        Entry(P, "PYTHONPATH=python /usr/bin/python3 -c", "skip",
              reason="prints the version, checked by the README entry"),
        Entry("docs/scaling.md", "bin/wrinkle relax $P", "skip",
              reason="synopsis of the scaling runs (docs/scaling.md tables)"),
        Entry("docs/analysis.md", "bin/wrinkle relax --tau 6 --bond 27 "
              "--eps 3.7037037037037037e-06 --rout 12 --out /tmp/paperrun",
              "skip", reason=PAPER_SKIP),
        Entry("docs/analysis.md", "bin/wrinkle analyze /tmp/paperrun --json",
              "json", json="docs/data/analyze_paper_case.json",
              claims=claims(
                  "docs/analysis.md",
                  (r"x 729 angles, (128) wrinkled", lambda d: d["wrinkled_rings"]),
                  (r"wrinkled, (59) defects,", lambda d: d["defects"]))),
    ]
    return out


def _paper_case_entries():
    """docs/paper_case.md: the printed block of examples/paper_case.py against
    the committed JSON of each grid's run."""
    doc = "docs/paper_case.md"
    out = []
    for tag, name in (("auto", "auto"), ("fine", "fine"), ("x4", "x4")):
        head = tag + r": grid \d+ x \d+, \d+ steps, [0-9.]+ s, status \w+, "
        out.append(Entry(doc, "paper case " + tag, "json", shown=False,
                         json=f"docs/data/paper_case_{name}.json", claims=claims(
            doc,
            (tag + r": grid (\d+) x", lambda d: d["nr"]),
            (tag + r": grid \d+ x (\d+),", lambda d: d["ntheta"]),
            (tag + r": grid \d+ x \d+, (\d+) steps", lambda d: d["steps"]),
            (tag + r": grid \d+ x \d+, \d+ steps, ([0-9.]+) s",
             lambda d: d["seconds"]),
            (head.replace(r"status \w+", r"status (\w+)"), lambda d: d["status"]),
            (head + r"energy (-?[0-9.]+)", lambda d: d["energy"]["total"]),
            (head + r"energy \S+ force_inf ([0-9.e-]+)", lambda d: d["force_inf"]),
            (tag + r": grid [^\n]*\n  L_measured ([0-9.]+)",
             lambda d: d["L_measured"]),
            (tag + r": grid [^\n]*\n  L_measured \S+ L_fit ([0-9.]+)",
             lambda d: d["L_fit"]),
            (tag + r": grid [^\n]*\n  [^\n]*residual extent ([0-9.]+)",
             lambda d: d["L_residual"]),
            (tag + r": grid [^\n]*\n  [^\n]*TFT ([0-9.]+)\n",
             lambda d: d["L_tft"]),
            (tag + r": grid [^\n]*\n[^\n]*\n[^\n]*class ([\w-]+),",
             lambda d: d["class"]))))
    return out


PAPER_SMALL = ("bin/wrinkle relax --tau 6 --bond 27 --sqrt-bo-eps 0.01 "
               "--stretch 1e3 --rout 12 --seed 5 --nr 40 --ntheta 128 --json "
               "--out pc")


def _paper_lowest_entries():
    """The paper's case by `lowest` (seeded=1): docs/relax.md shows the
    command, docs/low_lying.md cites it; both through its committed JSON."""
    D, L = "docs/relax.md", "docs/low_lying.md"
    J = "docs/data/paper_case_lowest.json"
    E = lambda k: (lambda d: d["stages"][k]["energy"])
    below = lambda d: (committed("docs/data/paper_case_auto.json")["energy"]
                       ["total"] - d["energy"]["total"])
    rel = lambda d: below(d) / abs(d["energy"]["total"])
    return [
        Entry(D, "bin/wrinkle relax --tau 6 --bond 27 --eps "
              "3.7037037037037037e-06 --stretch 1e3 --poisson 0.3 --rout 12 "
              "--seed 5 --protocol lowest --out lowest", "json", json=J,
              claims=claims(
                  D,
                  (r"converged in (14309) steps and 839\.1 s",
                   lambda d: d["steps"]),
                  (r"converged in 14309 steps and (839\.1) s",
                   lambda d: d["seconds"]),
                  (r"seeded start (-0\.011597950825) \(3901",
                   lambda d: d["stages"][0]["energy"]),
                  (r"ramp end (-0\.011597415993)", E(4)),
                  (r"kick 1 (-0\.011597961011) \(kept\)", E(5)),
                  (r"kick 2 (-0\.011597945330)", E(6)),
                  (r"The kept state is\s+(1\.02e-8)", below),
                  (r"1\.02e-8 \((8\.8e-7) relative\) below", rel))),
        Entry(R, "paper case by lowest:seeded=1", "json", shown=False, json=J,
              claims=claims(
                  R,
                  (r"kick ends (1\.02e-8) below it", below),
                  (r"below it \((14309) steps, 839 s", lambda d: d["steps"]),
                  (r"14309 steps, (839) s; docs/relax", lambda d: d["seconds"]))),
        Entry(L, "paper case by lowest:seeded=1", "json", shown=False, json=J,
              claims=claims(
                  L,
                  (r"converged in\s+(14309) steps and 839\.1 s",
                   lambda d: d["steps"]),
                  (r"steps and (839\.1) s of wall time on one thread",
                   lambda d: d["seconds"]),
                  (r"Its first kick ends (1\.02e-08) below", below),
                  (r"\((8\.8e-7) relative, the", rel)))]


def _case_entries():
    """examples/paper_case.c (wr_case_run) on 40 x 128 prints what `wrinkle
    relax` gives with the same case (tests/c/test_case.c pins the equality)."""
    D = "docs/relax.md"
    return [
        Entry(R, "make check-examples", "run", command=PAPER_SMALL,
              claims=claims(
                  R,
                  (r"40 x 128: converged after (\d+) steps",
                   lambda d: d["steps"]),
                  (r"steps, energy (-0\.01157499335), L_measured",
                   lambda d: d["energy"]["total"]),
                  (r"L_measured (2\.7957) \(L_residual", lambda d: d["L_measured"]),
                  (r"\(L_residual (2\.8907)\), defect-free",
                   lambda d: d["L_residual"]),
                  (r"2\.8907\), (defect-free), 0 defects", lambda d: d["class"]))),
        Entry(D, "paper case through the case layer", "run", shown=False,
              command=PAPER_SMALL.replace("--out pc", "--out pc2"),
              claims=claims(
                  D,
                  (r"reports \((\d+) steps, energy", lambda d: d["steps"]),
                  (r"steps, energy\s+(-0\.011574993353054557),",
                   lambda d: d["energy"]["total"]),
                  (r"`L_measured` (2\.7957), class", lambda d: d["L_measured"]),
                  (r"2\.7957, class (defect-free); both", lambda d: d["class"]))),
    ]


def _experiments_entries():
    """docs/experiments.md: the photograph of tests/data/photo_run rendered,
    read back by the tool and by Python, compared with the run's analysis;
    the sweep of choices through its committed output."""
    import os
    doc = "docs/experiments.md"
    root = os.path.dirname(os.path.dirname(os.path.dirname(
        os.path.abspath(__file__))))
    run = os.path.join(root, "tests", "data", "photo_run")
    render = f"bin/wrinkle render {run} --out photo.pgm --px 800 --view 3"
    image = ("bin/wrinkle analyze-image photo.pgm --center 399.5,399.5 "
             "--rin 143 --rout %d --ravg 4 --integrate --kmin 8")
    relax = ("bin/wrinkle relax --tau 5 --bond 20 --eps 5e-5 --rout 6 --nr 40 "
             "--ntheta %d --out out/run%d")
    row = r"\nLABEL +(\d+) +([0-9.]+)% +([0-9.]+) +(\d+)/15 +(\S+)% +(\S+)% +(\S+)%"

    def cell(label, k, cast=float):
        """Column k (1-based) of the summary row `label` of the printed
        table."""
        import re
        pat = row.replace("LABEL", re.escape(label))
        return lambda text: cast(re.search(pat, text).group(k))

    return [
        Entry(doc, "bin/wrinkle relax --tau 5 --bond 20 --eps 5e-5 --rout 6 "
              "--nr 40 --ntheta 512", "skip",
              reason="the relaxation of the committed tests/data/photo_run "
                     "(a minute beside other jobs); its analysis is run below"),
        Entry(doc, "bin/wrinkle analyze tests/data/photo_run", "run",
              command=f"bin/wrinkle analyze {run} --json", claims=claims(
                  doc,
                  (r"resolved defects: (15) \(net charge 15\), 1 open",
                   lambda d: d["defects"]),
                  (r"m inner (34\.00) -> outer 44\.44 \(dm",
                   lambda d: d["m_inner"]),
                  (r"m inner 34\.00 -> outer (44\.44) \(dm",
                   lambda d: d["m_outer"]),
                  (r"L_measured  (2\.40176), L_fit", lambda d: d["L_measured"]),
                  (r"L_measured  2\.40176, L_fit (2\.33554)",
                   lambda d: d["L_fit"]),
                  (r"\n       1\.78066    (35\.6062) ",
                   lambda d: d["m_of_r"][8][1]),
                  (r"\n       1\.78066 +\S+ +\S+ +\S+ +\S+ +\S+ +(4\.6618) ",
                   lambda d: d["ell_par_over_lambda"][8][1]),
                  (r"class: (defect-rich)\n```\n\nTwo families",
                   lambda d: d["class"]))),
        Entry(doc, relax % (128, 128), "skip",
              reason="a relaxation (10 s); checked through "
                     "docs/data/experiments_sampling.txt"),
        Entry(doc, relax % (256, 256), "skip",
              reason="a relaxation (15 s); checked through "
                     "docs/data/experiments_sampling.txt"),
        Entry(doc, "PYTHONPATH=python /usr/bin/python3 examples/photo_round_trip.py "
              "--out out/photo --sampling", "json",
              json="docs/data/experiments_sampling.txt",
              before=(relax % (128, 128), relax % (256, 256)),
              command="/usr/bin/python3 examples/photo_round_trip.py --out "
                      f"out/photo --sampling out/run128 out/run256 {run}",
              claims=claims(
                  doc,
                  (r"128 angles, m 33\.00 -> 43\.04, 13 defects; m_acf on 4096 "
                   r"angles differs by at most (5\.7)%",
                   rx(r"128 angles, .* at most ([0-9.]+)%")),
                  (r"256 angles, m 33\.00 -> 45\.50, 16 defects; m_acf on 4096 "
                   r"angles differs by at most (2\.2)%",
                   rx(r"256 angles, .* at most ([0-9.]+)%")),
                  (r"512 angles, m 34\.00 -> 44\.44, 15 defects; m_acf on 4096 "
                   r"angles differs by at most (0\.5)%",
                   rx(r"512 angles, .* at most ([0-9.]+)%")))),
        Entry(doc, "bin/wrinkle render tests/data/photo_run", "run",
              command=render, claims=claims(
                  doc,
                  (r"centre \(399\.5, 399\.5\), (133\.167) pixels per unit",
                   rx(r"\), ([0-9.]+) pixels per unit")),
                  (r"--rout 394 --ravg 4 --integrate --kmin (8)\n```",
                   rx(r"--kmin (\d+)")),
                  (r"--rin (143) --rout 394 --ravg 4 --integrate --kmin 8\n```",
                   rx(r"--rin (\d+)")),
                  (r"--rin 143 --rout (394) --ravg 4 --integrate --kmin 8\n```",
                   rx(r"--rout (\d+)")))),
        Entry(doc, image % 394, "run", command=image % 394, before=(render,),
              claims=claims(
                  doc,
                  (r"resolved defects: (83) \(net charge 5\)",
                   rx(r"resolved defects: (\d+)")),
                  (r"L_measured  366\.00432, L_fit (311\.76026)",
                   rx(r"L_fit ([0-9.]+)")))),
        Entry(doc, image % 311, "run", command=image % 311, before=(render,),
              claims=claims(
                  doc,
                  (r"resolved defects: (14) \(net charge 14\), 8 open",
                   rx(r"resolved defects: (\d+)")),
                  (r"m inner 34\.00 -> outer (44\.76) \(dm = 11\)",
                   rx(r"-> outer ([0-9.]+)")),
                  (r"L_measured  311\.00000, L_fit (307\.64371)",
                   rx(r"L_fit ([0-9.]+)")),
                  (r"the one\s+missed is the run's at theta = (4\.264467)",
                   lambda t: "4.264467" if "theta = 4.264467" not in t
                   else "found"))),
        Entry(doc, "PYTHONPATH=python /usr/bin/python3 examples/photo_round_trip.py "
              "--out out/photo", "run",
              command="/usr/bin/python3 examples/photo_round_trip.py --out ex",
              claims=claims(
                  doc,
                  (r"dark disk: centre \((399\.40), 399\.44\)",
                   rx(r"centre \(([0-9.]+),")),
                  (r"dark disk: centre \(399\.40, (399\.44)\)",
                   rx(r"centre \([0-9.]+, ([0-9.]+)\)")),
                  (r"radius (133\.26) px \(true", rx(r"radius ([0-9.]+) px")),
                  (r"recipe \(dark-disk centre\) +13 +(0\.76)%",
                   cell("recipe (dark-disk centre)", 2)),
                  (r"recipe \(dark-disk centre\) +13 +\S+ +\S+ +(14)/15",
                   cell("recipe (dark-disk centre)", 4)),
                  (r"read straight \(no --integrate\) +13 +(13\.55)%",
                   cell("read straight (no --integrate)", 2)),
                  (r"is within (0\.76)% \(target 2%\)",
                   cell("recipe (dark-disk centre)", 2)),
                  (r"`ell_par` \(the buffer spacing\) has the median\s+\+(0\.2)%",
                   cell("recipe (dark-disk centre)", 6)),
                  (r"every ring within (0\.4)% but one",
                   cell("recipe (dark-disk centre)", 7)),
                  (r"\n  1\.7807   35\.606   35\.599  -0\.02%    4\.662    "
                   r"(3\.074)", rx(r"\n  1\.7807 +\S+ +\S+ +\S+ +\S+ +(\S+)")),
                  (r"second pass to L_fit = (311) px", rx(r"L_fit = (\d+) px")))
              + claims(
                  R,
                  (r"`m\(r\)`\swithin (0\.76)% on every ring",
                   cell("recipe (dark-disk centre)", 2)),
                  (r"wrinkled in both, (14) of the 15 defects",
                   cell("recipe (dark-disk centre)", 4)),
                  (r"the median\s`ell_par` within (0\.2)%, by the tool",
                   cell("recipe (dark-disk centre)", 6)),
                  (r"without the integration, `m` is (13\.55)% off",
                   cell("read straight (no --integrate)", 2)))),
        Entry(doc, "PYTHONPATH=python /usr/bin/python3 examples/photo_round_trip.py "
              "--out out/photo --sweep", "json",
              json="docs/data/experiments_sweep.txt",
              command="/usr/bin/python3 examples/photo_round_trip.py --out ex "
                      "--sweep",
              claims=claims(
                  doc,
                  (r"centre off by 5 px +13 +(0\.81)%",
                   cell("centre off by 5 px", 2)),
                  (r"sigma 6 px +12 +(20\.13)%", cell("sigma 6 px", 2)),
                  (r"sigma 60 px +13 +\S+ +\S+ +(11)/15", cell("sigma 60 px", 4)),
                  (r"ravg 0 +14 +\S+ +\S+ +(363)/15", cell("ravg 0", 4)),
                  (r"ravg 8 +12 +\S+ +\S+ +(12)/15", cell("ravg 8", 4)),
                  (r"kmin 3 +14 +\S+ +\S+ +(213)/15", cell("kmin 3", 4)),
                  (r"one pass to the image edge +14 +\S+ +\S+ +(74)/15",
                   cell("one pass to the image edge", 4)),
                  (r"noise 0\.05 +14 +\S+ +\S+ +(187)/15", cell("noise 0.05", 4)),
                  (r"blur 3 px +12 +(2\.52)%", cell("blur 3 px", 2)),
                  (r"gradient 1 +13 +\S+ +\S+ +\S+ +\S+ +\+(84\.8)%",
                   cell("gradient 1", 6)),
                  (r"lamp light from \+x +13 +(1\.62)%",
                   cell("lamp light from +x", 2)),
                  (r"lamp light from \+x +13 +\S+ +\S+ +(10)/15",
                   cell("lamp light from +x", 4)),
                  (r"tilt light +14 +\S+ +(68\.06)", cell("tilt light", 3)),
                  (r"height \(grayscale map\) +13 +\S+ +\S+ +(15)/15",
                   cell("height (grayscale map)", 4)))),
    ]


def _units_entries():
    """docs/units.md and the README's "SI in and out": the polystyrene film's
    `wrinkle tft` (run here) and `wrinkle relax` (through its committed
    JSON), and the rho-for-rho-g warning.  Each table row is (doc, pattern,
    getter or key path into the JSON[, rel[, scale]])."""
    import re
    U = "docs/units.md"
    film = ("--thickness 100e-9 --young 3.4e9 --poisson 0.33 --gamma-out 0.072 "
            "--rho-g 9800 --rin 2e-3 --rout-m 20e-3 --tau 6")
    L_mm = rx(r"L = [0-9.]+ \(([0-9.]+) mm")
    lam = rx(r"lambda_bar = ([0-9.]+)")
    lam_mm = rx(r"lambda_bar = \S+ \(([0-9.]+) mm")
    u_lame = rx(r"\(exact \S+\) \((\S+) J\)")
    tft_text = [
        (U, r"1 < r < L = (3\.333333) \(6\.667 mm\)\n", rx(r"L = ([0-9.]+) \(")),
        (U, r"L = 3\.333333 \((6\.667) mm\)\n", L_mm),
        (U, r"L_res = (3\.327961) \(6\.656", rx(r"L_res = ([0-9.]+)")),
        (U, r"L_res = 3\.327961 \((6\.656) mm", rx(r"L_res = \S+ \(([0-9.]+) mm")),
        (U, r"lambda_bar = (0\.237103) \(0\.4742 mm\), sqrt", lam),
        (U, r"lambda_bar = 0\.237103 \((0\.4742) mm\), sqrt", lam_mm),
        (U, r"energies x gamma_in R_in\^2 = (1\.728e-06) J\n",
         rx(r"gamma_in R_in\^2 = (\S+) J")),
        (U, r"\(exact -0\.01035451\) \((-1\.78926e-08) J\)", u_lame),
        (U, r"is (-1\.78926e-8) J by its closed form", u_lame),
        (U, r"\(exact -0\.011334462\) \((-1\.9586e-08) J\)",
         rx(r"\(exact -0\.011\S+\) \((\S+) J\)")),
        (R, r"L =\s+3\.333333 \((6\.667) mm\)`", L_mm),
        (R, r"prints `1 < r < L =\s+(3\.333333) \(", rx(r"L = ([0-9.]+) \(")),
        (R, r"`lambda_bar = (0\.237103) \(0\.4742 mm\)`", lam),
        (R, r"`lambda_bar = 0\.237103 \((0\.4742) mm\)`", lam_mm)]
    one_m = (lambda d: rings(d)[0] if len(set(rings(d))) == 1 else math.nan)
    unit_check = (lambda d: d["si"]["energy"]["total"] /
                  (d["energy"]["total"] * 6 * 0.072 * 4e-6) - 1)
    relax_json = [
        (U, r"load of about 9\): (converged) \(force", ("status",)),
        (U, r"--json --out run`, (200) x 384 nodes", ("nr",)),
        (U, r"--json --out run`, 200 x (384) nodes", ("ntheta",)),
        (U, r"\(force and energy\) after (3896) steps", ("steps",)),
        (U, r"after 3896 steps in (272) s", ("seconds",), 0.5),
        (U, r"pattern of m = (54) wrinkles", one_m),
        (U, r"54 on all\n(128) wrinkled rings", lambda d: len(d["m_of_r"])),
        (U, r"to r = (3\.53) \(`m_of_r`", ("L_measured",)),
        (U, r"\| `L_measured` \| (3\.530160970632108) \|", ("L_measured",)),
        (U, r"\| (0\.007060321941264216) \(7\.06 mm\)", ("si", "L_measured")),
        (U, r"\| 0\.007060321941264216 \((7\.06) mm\)", ("si", "L_measured"),
         None, 1e3),
        (U, r"\| `L_fit` \| (3\.4079538817041617) \| (?:\S+) \|", ("L_fit",)),
        (U, r"\| 3\.4079538817041617 \| (0\.006815907763408324) \|",
         ("si", "L_fit")),
        (U, r"\| `L_tft` \| 3\.3333333333333335 \| (0\.006666666666666667) \|",
         ("si", "L_tft")),
        (U, r"\| `L_residual` \| 3\.327960500028547 \| (0\.0066559210000570945) \|",
         ("si", "L_residual")),
        (U, r"\| (0\.00047420502993479103) \|", ("si", "lambda")),
        (U, r"\| `zeta_max` \| (0\.0015003419031995205) \|", ("zeta_max",)),
        (U, r"\| 0\.0015003419031995205 \| (3\.000683806399041e-06) \|",
         ("si", "zeta_max")),
        (U, r"\| `energy\.total` \| (-0\.011329359550962745) \|",
         ("energy", "total")),
        (U, r"\| -0\.011329359550962745 \| (-1\.9577133304063622e-08) \|",
         ("si", "energy", "total")),
        (U, r"`0\.0\n(2\.220446049250313e-16)`", unit_check, 1e-9),
        (R, r"\((200) x 384 nodes, 3896 steps", ("nr",)),
        (R, r"\(200 x (384) nodes, 3896 steps", ("ntheta",)),
        (R, r"\(200 x 384 nodes, (3896) steps", ("steps",)),
        (R, r"384 nodes, 3896 steps, (272) s\)", ("seconds",), 0.5),
        (R, r"relaxes to m = (54) defect-free", one_m),
        (R, r"relaxes to m = 54 (defect-free) wrinkles", ("class",)),
        (R, r'`"si": \{"L_measured": (0\.007060321941264216), \.\.\.\}`',
         ("si", "L_measured")),
        (R, r"i\.e\. (3\.530) `R_in` = 7\.06 mm", ("L_measured",)),
        (R, r"i\.e\. 3\.530 `R_in` = (7\.06) mm", ("si", "L_measured"), None,
         1e3)]

    def table(rows):
        out = []
        for doc, pattern, get, *rest in rows:
            if isinstance(get, tuple):
                get = (lambda path: lambda d: _dig(d, path))(get)
            out.append(Claim(doc, pattern, get, *rest))
        return out
    warning = lambda d: float(re.search(r"Bo = (\S+) is", d["warnings"][0]).group(1))
    return [
        Entry(U, "bin/wrinkle tft --thickness 100e-9 --young 3.4e9 --gamma-out 0.072 "
              "--rho-g 1000", "run",
              command="bin/wrinkle tft --thickness 100e-9 --young 3.4e9 --gamma-out "
                      "0.072 --rho-g 1000 --rin 2e-3 --rout-m 20e-3 --tau 6 --json",
              claims=claims(U, (r"if so, Bo = (0\.00925926) is 9\.81", warning))),
        Entry(U, "bin/wrinkle tft $PS --r 1,2,3", "run",
              command="bin/wrinkle tft " + film + " --r 1,2,3",
              claims=table(tft_text)),
        Entry(U, "polystyrene relax", "json", shown=False,
              json="docs/data/si_polystyrene_relax.json",
              command="bin/wrinkle relax " + film + " --max-seconds 600 --json "
                      "--out run",
              claims=table(relax_json))]


def _dig(d, path):
    """d[path[0]][path[1]]..."""
    for k in path:
        d = d[k]
    return d


# docs/low_lying.md: the state and protocol tables (studies/low_lying.py
# --markdown) cell by cell against the committed docs/data/low_lying.json.
LL_CASES = (("4, 112", "tau4_bo112"), ("5, 20", "tau5_bo20"),
            ("6, 14", "tau6_bo14"), ("7, 7.2", "tau7_bo7.2"))
LL_STATES = (("seed", 1), ("seed", 2), ("seed", 3), ("seed", 4), ("seed", 5),
             ("ramp", 1), ("anneal:2", 1), ("lowest", 1))
LL_PAPER = ("6, 27 (0.01)", "paper",
            (("seed", 1), ("seed", 2), ("seed", 3), ("seed", 4), ("seed", 5),
             ("ramp", 5), ("lowest", 5), ("lowest:seeded=1", 5)))


def ll_case(d, name):
    return next(c for c in d["cases"] if c["name"] == name)


def ll_state(d, name, protocol, seed):
    return next(s for s in ll_case(d, name)["states"]
                if s["protocol"] == protocol and s["seed"] == seed)


def ll_protocol(d, name, protocol, seed=1):
    return next(r for r in ll_case(d, name)["protocols"]
                if r["protocol"] == protocol and r["seed"] == seed)


def _dash(v):
    """A table cell's value: "-" for a missing one."""
    return "-" if v is None else v


def ll_cell(key, j):
    """The pattern of cell j after the key cells of a table row."""
    import re
    return (r"\| " + r" \| ".join(re.escape(k) for k in key) + r" \| "
            + r"[^|\n]*\| " * j + r"([^|\n]*?) \|")


# the state table's columns after "case | state": getters of a state's record
LL_COLUMNS = (
    lambda s: s["kept_stage"] or "-", lambda s: s["dE"],
    lambda s: _dash(s["cpu"]), lambda s: s["defects"], lambda s: s["zones"],
    lambda s: s["zone_defects"], lambda s: s["zone_span_over_lambda"],
    lambda s: _dash(s["ell_over_eq17"]["median"]),
    lambda s: s["ell_over_eq17"]["n"],
    lambda s: _dash(s["ell_over_eq17_residual"]["median"]),
    lambda s: _dash(s["zone_width_over_eq17"]["median"]),
    lambda s: s["m_over_mbar"]["median"], lambda s: s["m_over_mbar"]["min"],
    lambda s: s["L_measured"])


def _low_lying_entries():
    doc = "docs/low_lying.md"
    rows = [(label, name, st) for label, name in LL_CASES for st in LL_STATES]
    rows += [(LL_PAPER[0], LL_PAPER[1], st) for st in LL_PAPER[2]]
    table = []
    for label, name, (protocol, seed) in rows:
        key = (label, "%s s%d" % (protocol, seed))
        for j, col in enumerate(LL_COLUMNS):
            table.append(Claim(doc, ll_cell(key, j), (
                lambda name, protocol, seed, col: lambda d: col(
                    ll_state(d, name, protocol, seed)))(name, protocol, seed,
                                                        col)))
    for protocol in ("seed", "multistart:4", "ramp", "anneal:2", "lowest"):
        for k, (label, name) in enumerate(LL_CASES):
            for j, key in ((2 * k, "dE"), (2 * k + 1, "cpu")):
                table.append(Claim(doc, ll_cell(("`%s`" % protocol,), j), (
                    lambda name, protocol, key: lambda d: _dash(ll_protocol(
                        d, name, protocol)[key]))(name, protocol, key)))
    for label, name in LL_CASES + (LL_PAPER[:2],):
        key = ("tau %s, Bo %s" % tuple(label.split(", ")),)
        for j, get in enumerate((
                lambda c: "%d x %d" % (c["states"][0]["nr"],
                                       c["states"][0]["ntheta"]),
                lambda c: c["lambda_bar"], lambda c: c["L_residual"],
                lambda c: c["e_lowest"])):
            table.append(Claim(doc, ll_cell(key, j), (
                lambda name, get: lambda d: get(ll_case(d, name)))(name, get)))
    for j, (label, name) in enumerate(LL_CASES + (LL_PAPER[:2],)):
        for row, get in (("distinct states", lambda c: c["distinct_states"]),
                         ("rho(E, zones)", lambda c: c["spearman_dE"]["zones"]),
                         ("rho(E, defects)",
                          lambda c: c["spearman_dE"]["defects"]),
                         ("rho(E, span/lambda)",
                          lambda c: c["spearman_dE"]["span"]),
                         ("rho(E, ell/Eq17)",
                          lambda c: c["spearman_dE"]["ell_over_eq17"])):
            table.append(Claim(doc, ll_cell((row,), j), (
                lambda name, get: lambda d: _dash(get(ll_case(d, name))))(
                    name, get)))
    spans = lambda d: [c["spearman_dE"]["span"] for c in d["cases"]
                       if c["spearman_dE"]["span"] is not None]
    paper = lambda d: ll_case(d, "paper")["states"]
    readme = Entry(R, "low-lying states", "json", shown=False,
                   json="docs/data/low_lying.json", claims=claims(
        R,
        (r"Over (8) states each of 5", lambda d: min(
            len(c["states"]) for c in d["cases"])),
        (r"Over 8 states each of (5)" + r"\s+" + "defect-rich",
         lambda d: len(d["cases"])),
        (r"the lower states of the (4)\s+cases with resolved defects",
         lambda d: len(spans(d))),
        (r"with span (0\.55) to 0\.89,", lambda d: min(spans(d))),
        (r"with span 0\.55 to (0\.89),", lambda d: max(spans(d))),
        (r"it is (0\.590) to 0\.700 of Eq\. 17", lambda d: min(
            s["ell_over_eq17"]["median"] for s in paper(d))),
        (r"it is 0\.590 to (0\.700) of Eq\. 17", lambda d: max(
            s["ell_over_eq17"]["median"] for s in paper(d))),
        (r"over the states, (0\.613) in\s+the lowest", lambda d: min(
            paper(d), key=lambda s: s["energy"])["ell_over_eq17"]["median"])))
    return [readme, Entry(doc, "/usr/bin/python3 studies/low_lying.py", "json",
                  json="docs/data/low_lying.json",
                  claims=_low_lying_prose(doc) + table),
            Entry(doc, "bin/wrinkle relax --tau 6 --bond 27 --eps "
                  "3.7037037037037037e-06 --stretch 1e3 --poisson 0.3 --rout 12 "
                  "--seed 5 --out", "skip",
                  reason="the paper's seeded run (docs/paper_case.md); its "
                         "numbers through docs/data/low_lying.json"),
            Entry(doc, "bin/wrinkle relax --tau 6 --bond 27 --eps "
                  "3.7037037037037037e-06 --stretch 1e3 --poisson 0.3 --rout 12 "
                  "--seed 5 --protocol lowest:seeded=0", "skip",
                  reason="the paper's case by `lowest:seeded=0` (12 CPU "
                         "minutes); its numbers through docs/data/low_lying.json"),
            Entry(doc, "bin/wrinkle relax --tau 6 --bond 27 --eps "
                  "3.7037037037037037e-06 --stretch 1e3 --poisson 0.3 --rout 12 "
                  "--seed 5 --protocol lowest --out", "skip",
                  reason="the paper's case by `lowest` (13 CPU minutes; "
                         "docs/relax.md); its numbers through "
                         "docs/data/low_lying.json"),
            Entry(doc, "Bo_c of tau 5", "json", shown=False,
                  json="docs/data/fig2i_phase.json", claims=claims(
                      doc, (r"Bo 20, (1\.3) times the boundary",
                            lambda d: 20 / point(d, 5)["bo_c"])))]


def _ll_states(d, small=True):
    """The states of the sqrt(Bo eps) = 0.03 cases (small) or all."""
    return [s for c in d["cases"] if c["sqrt_bo_eps"] == 0.03 or not small
            for s in c["states"]]


def _ll_ratios(d, key="ell_over_eq17"):
    return [s[key]["median"] for s in _ll_states(d)
            if s[key]["median"] is not None]


def _low_lying_prose(doc):
    """The numbers of docs/low_lying.md's text."""
    st = ll_state
    t4, t5, t6, t7 = (n for _, n in LL_CASES)
    seeds4 = lambda d: [st(d, t4, "seed", k) for k in range(1, 6)]
    pap = lambda d, p: st(d, "paper", p, 5)
    e_seed = lambda d: pap(d, "seed")["energy"]
    stage = lambda d, k: pap(d, "lowest")["stages"][k]["energy"] - e_seed(d)
    zone = lambda p, k, key: lambda d: pap(d, p)["zone_list"][k][key]
    W = r"\s+"

    def pr(name, protocol, key):
        return lambda d: ll_protocol(d, name, protocol)[key]
    return claims(
        doc,
        (r"The (32) relaxations of the `0\.03` cases were",
         lambda d: len(_ll_states(d))),
        (r"They took (1966) CPU seconds",
         lambda d: sum(s["cpu"] for s in _ll_states(d))),
        (r"radial extent of at most (0\.15) `lambda_bar`", lambda d: max(
            s["zone_span_over_lambda"] for c in d["cases"]
            if c["name"] in (t6, t7) for s in c["states"])),
        (r"have (5) and 4 defects", lambda d: st(d, t4, "lowest", 1)["defects"]),
        (r"have 5 and (4) defects", lambda d: st(d, t4, "ramp", 1)["defects"]),
        (r"spans of (0\.25)" + W + "and",
         lambda d: st(d, t4, "lowest", 1)["zone_span_over_lambda"]),
        (r"spans of 0\.25" + W + r"and (0\.00),",
         lambda d: st(d, t4, "ramp", 1)["zone_span_over_lambda"]),
        (r"seeds have (8) to 20 defects",
         lambda d: min(s["defects"] for s in seeds4(d))),
        (r"seeds have 8 to (20) defects",
         lambda d: max(s["defects"] for s in seeds4(d))),
        (r"spans up to (1\.49)",
         lambda d: max(s["zone_span_over_lambda"] for s in seeds4(d))),
        (r"\(rho\(E, defects\) = (0\.87) above\)",
         lambda d: ll_case(d, t4)["spearman_dE"]["defects"]),
        (r"three lowest states have `m = (34)` at the inner edge",
         lambda d: st(d, t5, "lowest", 1)["m_inner"]),
        (r"`ramp s1` is classed `(defect-free)`",
         lambda d: st(d, t5, "ramp", 1)["cls"]),
        (r"with" + W + r"`m = (34)` on every ring",
         lambda d: st(d, t5, "ramp", 1)["m_outer"]),
        (r"`ell/Eq17` between (0\.512) and", lambda d: min(_ll_ratios(d))),
        (r"between 0\.512 and (0\.744)\s+\(", lambda d: max(_ll_ratios(d))),
        (r"0\.744\s+\((29) states\)", lambda d: len(_ll_ratios(d))),
        (r"and the paper's case (0\.590) to 0\.700\. That", lambda d: min(
            s["ell_over_eq17"]["median"] for s in ll_case(d, "paper")["states"])),
        (r"and the paper's case 0\.590 to (0\.700)\. That", lambda d: max(
            s["ell_over_eq17"]["median"] for s in ll_case(d, "paper")["states"])),
        (r"p-values (0\.006) and 0\.033", lambda d: ll_case(d, t4)["spearman_dE_p"]["span"]),
        (r"p-values 0\.006 and (0\.033)", lambda d: ll_case(d, t6)["spearman_dE_p"]["span"]),
        (r"against (0\.176) at tau 7", lambda d: ll_case(d, t7)["spearman_dE_p"]["span"]),
        (r"and (0\.151) on the paper's\s+case", lambda d: ll_case(
            d, "paper")["spearman_dE_p"]["span"]),
        (r"\((8\.8e-07) of `\|E\|`,", lambda d: (e_seed(d) - pap(
            d, "lowest:seeded=1")["energy"]) / abs(e_seed(d))),
        (r"wall time on one thread \((789\.7) CPU seconds", lambda d: pap(
            d, "lowest:seeded=1")["cpu"]),
        (r"\(permutation p (0\.216),", lambda d: ll_case(
            d, "paper")["spearman_dE_p"]["ell_over_eq17"]),
        (r"the range is (0\.838) to",
         lambda d: min(_ll_ratios(d, "ell_over_eq17_residual"))),
        (r"the range is 0\.838 to (1\.32)\.",
         lambda d: max(_ll_ratios(d, "ell_over_eq17_residual"))),
        (r"lowest two states" + W + r"have (0\.574) and",
         lambda d: st(d, t4, "lowest", 1)["ell_over_eq17"]["median"]),
        (r"have 0\.574 and (0\.564), while",
         lambda d: st(d, t4, "ramp", 1)["ell_over_eq17"]["median"]),
        (r"the seeds have (0\.620) to 0\.717", lambda d: min(
            s["ell_over_eq17"]["median"] for s in seeds4(d))),
        (r"the seeds have 0\.620 to (0\.717)", lambda d: max(
            s["ell_over_eq17"]["median"] for s in seeds4(d))),
        (r"follow the energy \((0\.19), 0\.05\)",
         lambda d: ll_case(d, t6)["spearman_dE"]["ell_over_eq17"]),
        (r"follow the energy \(0\.19, (0\.05)\)",
         lambda d: ll_case(d, t7)["spearman_dE"]["ell_over_eq17"]),
        (r"for example (0\.553) to 0\.718 at tau 6", lambda d: min(
            s["ell_over_eq17"]["median"] for s in ll_case(d, t6)["states"])),
        (r"for example 0\.553 to (0\.718) at tau 6", lambda d: max(
            s["ell_over_eq17"]["median"] for s in ll_case(d, t6)["states"])),
        (r"at most" + W + r"about `(1e-4)` of `\|E\|`",
         lambda d: max(s["dE_rel"] for s in _ll_states(d))),
        (r"\(`0\.9 L_residual = (1\.571)`\)",
         lambda d: 0.9 * ll_case(d, t4)["L_residual"]),
        (r"state per CPU second: (3\.74e-10) and", pr(t4, "ramp", "gain_per_cpu")),
        (r"3\.74e-10 and (1\.36e-08) per CPU second", pr(t5, "ramp", "gain_per_cpu")),
        (r"against" + W + r"(2\.74e-10) and 9\.21e-09",
         pr(t4, "lowest", "gain_per_cpu")),
        (r"2\.74e-10 and (9\.21e-09) for `lowest`", pr(t5, "lowest", "gain_per_cpu")),
        (r"\(tau 7:" + W + r"(3\.22e-07) against", pr(t7, "ramp", "dE")),
        (r"against (2\.84e-07)\)", pr(t7, "seed", "dE")),
        (r"`multistart:4`, at (114\.0) and", pr(t6, "multistart:4", "cpu")),
        (r"at 114\.0 and (147\.0) CPU seconds", pr(t7, "multistart:4", "cpu")),
        (r"beats `lowest`, at (143\.1)", pr(t6, "lowest", "cpu")),
        (r"at 143\.1" + W + r"and (184\.6)\.", pr(t7, "lowest", "cpu")),
        (r"seed 5 alone \((13\.3) CPU s\)",
         lambda d: st(d, t5, "seed", 5)["cpu"]),
        (r"CPU s\) ends (1\.53e-09) above",
         lambda d: st(d, t5, "seed", 5)["dE"]),
        (r"seed 5 converged (2\.07e-07) above",
         lambda d: pap(d, "lowest")["energy"] - e_seed(d)),
        (r"used (740\.6) CPU seconds", lambda d: pap(d, "lowest")["cpu"]),
        (r"CPU seconds against (234\.5)", lambda d: pap(d, "seed")["cpu"]),
        (r"\((2849) s of wall", lambda d: pap(d, "lowest")["seconds_wall"]),
        (r"reached tau 6 (5\.35e-07)", lambda d: stage(d, 3)),
        (r"down to (5\.23e-07) and", lambda d: stage(d, 4)),
        (r"and" + W + r"then (2\.07e-07) above it", lambda d: stage(d, 5)),
        (r"(58) and 59 defects in two zones",
         lambda d: pap(d, "seed")["defects"]),
        (r"58 and (59) defects in two zones",
         lambda d: pap(d, "lowest")["defects"]),
        (r"`ell/Eq17` of" + W + r"(0\.614) and",
         lambda d: pap(d, "seed")["ell_over_eq17"]["median"]),
        (r"(0\.608), and `m/m_bar`",
         lambda d: pap(d, "lowest")["ell_over_eq17"]["median"]),
        (r"`m/m_bar` of (0\.935) and",
         lambda d: pap(d, "seed")["m_over_mbar"]["median"]),
        (r"`m/m_bar` of 0\.935 and (0\.937)",
         lambda d: pap(d, "lowest")["m_over_mbar"]["median"]),
        (r"zones hold (14) and 44", zone("seed", 0, "defects")),
        (r"zones hold 14 and (44)", zone("seed", 1, "defects")),
        (r"spans totalling (4\.99)",
         lambda d: pap(d, "seed")["zone_span_over_lambda"]),
        (r"hold (26) and 32 over", zone("lowest", 0, "defects")),
        (r"hold 26 and (32) over", zone("lowest", 1, "defects")),
        (r"and 32 over (4\.24)",
         lambda d: pap(d, "lowest")["zone_span_over_lambda"]),
        # the paper's case with 8 states
        (r"0\.89, 0\.75 and 0\.55 at tau 4, 6 and 7 and (0\.57) on the",
         lambda d: ll_case(d, "paper")["spearman_dE"]["span"]),
        (r"is" + W + r"(0\.89), 0\.75 and 0\.55 at tau 4",
         lambda d: ll_case(d, t4)["spearman_dE"]["span"]),
        (r"0\.89, (0\.75) and 0\.55 at tau 4",
         lambda d: ll_case(d, t6)["spearman_dE"]["span"]),
        (r"0\.89, 0\.75 and (0\.55) at tau 4",
         lambda d: ll_case(d, t7)["spearman_dE"]["span"]),
        (r"Its (8) runs reached 8 distinct", lambda d: len(
            ll_case(d, "paper")["states"])),
        (r"runs reached (8) distinct states",
         lambda d: ll_case(d, "paper")["distinct_states"]),
        (r"within (4\.7e-05) of `\|E\|`", lambda d: max(
            s["dE_rel"] for s in ll_case(d, "paper")["states"])),
        (r"the lowest, (1\.02e-08) below the seeded run of seed 5",
         lambda d: e_seed(d) - pap(d, "lowest:seeded=1")["energy"]),
        (r"`ramp` highest, (5\.45e-07) above", lambda d: pap(d, "ramp")["dE"]),
        (r"state has (55) to 59 defects", lambda d: min(
            s["defects"] for s in ll_case(d, "paper")["states"])),
        (r"state has 55 to (59) defects", lambda d: max(
            s["defects"] for s in ll_case(d, "paper")["states"])),
        (r"defects in (two) zones, except", lambda d: "two" if all(
            s["zones"] == 2 for s in ll_case(d, "paper")["states"]
            if s["protocol"] != "ramp") else "not two"),
        (r"the highest, with" + W + r"(three)\.", lambda d: "three" if
         pap(d, "ramp")["zones"] == 3 else "not three"),
        (r"the shortest span \((3\.37)",
         lambda d: pap(d, "lowest:seeded=1")["zone_span_over_lambda"]),
        (r"against (4\.06) to 5\.87 for the others", lambda d: min(
            s["zone_span_over_lambda"] for s in ll_case(d, "paper")["states"]
            if s["protocol"] != "lowest:seeded=1")),
        (r"against 4\.06 to (5\.87) for the others", lambda d: max(
            s["zone_span_over_lambda"] for s in ll_case(d, "paper")["states"]
            if s["protocol"] != "lowest:seeded=1")),
        (r"`ell/Eq17` is (0\.590)\s+to 0\.700 over", lambda d: min(
            s["ell_over_eq17"]["median"] for s in ll_case(d, "paper")["states"])),
        (r"`ell/Eq17` is 0\.590\s+to (0\.700) over", lambda d: max(
            s["ell_over_eq17"]["median"] for s in ll_case(d, "paper")["states"])),
        (r"the states, rho\(E, ell/Eq17\) = (0\.50) \(permutation",
         lambda d: ll_case(d, "paper")["spearman_dE"]["ell_over_eq17"]),
        (r"in the lowest state it is (0\.613)\.",
         lambda d: pap(d, "lowest:seeded=1")["ell_over_eq17"]["median"]),
        (r"`m/m_bar` is (0\.933) to" + W + "0\.941 in every", lambda d: min(
            s["m_over_mbar"]["median"] for s in ll_case(d, "paper")["states"])),
        (r"`m/m_bar` is 0\.933 to" + W + "(0\.941) in every", lambda d: max(
            s["m_over_mbar"]["median"] for s in ll_case(d, "paper")["states"])),
        (r"The (5) runs the script made", lambda d: sum(
            s["cpu_source"] == "relaxed by this script"
            for s in ll_case(d, "paper")["states"])),
        (r"script made took (1099) CPU seconds", lambda d: sum(
            s["cpu"] for s in ll_case(d, "paper")["states"]
            if s["cpu_source"] == "relaxed by this script")),
        (r"the 8 states took (2863)\.", lambda d: sum(
            s["cpu"] for s in ll_case(d, "paper")["states"])),
        (r"It has only (5) rings",
         lambda d: st(d, t4, "lowest", 1)["ell_over_eq17"]["n"]))


def _demo_entries():
    """The demo's printed block (README and docs/python.md) against the
    summary.json of the run (docs/data/demo_summary.json)."""
    def rel(k):
        return lambda d: d["relax"][k]
    rows = [
        (r"      (4542) steps in [0-9.]+ s, converged", rel("steps")),
        (r"      4542 steps in ([0-9.]+) s, converged", rel("seconds")),
        (r"      4542 steps in [0-9.]+ s, (converged), stop", rel("status")),
        (r"converged, stop: (force_and_energy) \(force_inf", rel("stop")),
        (r"\(force_inf = ([0-9.e-]+), ftol 1e-4; relative", rel("force_inf")),
        (r"      energy (-0\.011412768) = stretch",
         lambda d: d["relax"]["energy"]["total"]),
        (r"L_measured = ([0-9.]+), L_fit = [0-9.]+ \(wr_analysis_extent\)",
         rel("L_measured")),
        (r"L_measured = [0-9.]+, L_fit = ([0-9.]+) \(wr_analysis_extent\)",
         rel("L_fit")),
        (r"\(wr_analysis_extent\)  vs TFT L = ([0-9.]+) ", rel("L_tft")),
        (r"residual-corrected L = ([0-9.]+) \(", rel("L_residual")),
        (r"outermost wrinkled ring ([0-9.]+) \(analysis", rel("L_analysis")),
        (r"      defects                 (\d+) \(net charge", rel("defects")),
        (r"\(net charge \+(\d+)\), [0-9.]+ per wrinkle", rel("net_charge")),
        (r"\(net charge \+\d+\), ([0-9.]+) per wrinkle",
         rel("defects_per_wrinkle")),
        (r"per wrinkle: ([\w-]+)\n", rel("pattern")),
        (r"median (-0\.0637); Eq\. 9 residual", rel("hoop_stress_median")),
        (r"Eq\. 9 residual -2 sqrt\(B K\) = (-0\.0600), TFT 0",
         rel("hoop_stress_eq9")),
        (r"read by VTK: (\d+) points", rel("vts_points")),
    ]
    return [Entry(doc, "demo " + doc, "json", shown=False,
                  json="docs/data/demo_summary.json",
                  claims=[Claim(doc, p, g) for p, g in rows])
            for doc in (R, "docs/python.md")]


def _by_tau_bo(items, tau, bo, rel):
    """The record of a Fig. 4E JSON list with this tau and Bo (to rel)."""
    return next(c for c in items if abs(c["tau"] - tau) < 1e-9
                and abs(c["bo"] - bo) < rel * bo)


def _fig4e_lowest_entries():
    """docs/figures.md (c'): Fig. 4E from the lowest states, through the
    JSON examples/paper_figures.py --tag lowest --baseline wrote."""
    D = "docs/figures.md"
    W = r"\s+"
    cmp_ = lambda d: d["comparison"]
    case = lambda d, tau, bo: _by_tau_bo(d["comparison"], tau, bo, 1e-3)
    deep = lambda d: [c["ratio"] for c in d["comparison"]
                      if abs(c["bo"] - 4 * 450 * (c["tau"] - 2) ** -3)
                      < 1e-6 * c["bo"]]
    lower = lambda d: [c for c in cmp_(d) if c["de"] < 0]
    return [
        Entry(D, "mpirun -n 2 bin/wrinkle-sweep-mpi --taus 4,5,6,7,8 --bonds 4 ",
              "skip", reason="the five deeper Fig. 4E cases, lowest and "
              "seeded (20 minutes on two ranks); checked through "
              "docs/data/fig4e_lowest_ell_par.json"),
        Entry(D, "Fig. 4E lowest", "json", shown=False,
              json="docs/data/fig4e_lowest_ell_par.json", claims=claims(
                  D,
                  (r"All (23) runs converged", lambda d: len(cmp_(d))),
                  (r"\((21) of 23 lower, 2", lambda d: len(lower(d))),
                  (r"lower, (2)" + W + r"the same state",
                   lambda d: sum(c["de"] == 0 for c in cmp_(d))),
                  (r"none higher\), by (1\.2e-9) to",
                   lambda d: min(-c["de_rel"] for c in lower(d))),
                  (r"1\.2e-9 to (3\.7e-4) of",
                   lambda d: max(-c["de_rel"] for c in lower(d))),
                  (r"found\), and (12) of the 21 gains", lambda d: sum(
                      -c["de_rel"] < 1e-6 for c in lower(d))),
                  (r"seeded ones\. (1) of the 23 cases changes class",
                   lambda d: sum(c["cls"] != c["cls_baseline"]
                                 for c in cmp_(d))),
                  (r"over the (11) cases with a" + W + r"spacing there in both",
                   lambda d: d["paired"]["window"]["cases"]),
                  (r"per-case medians is (0\.576)" + W + "in the lowest",
                   lambda d: d["paired"]["window"]["median"]),
                  (r"against (0\.615) in the seeded ones",
                   lambda d: d["paired"]["window"]["median_baseline"]),
                  (r"\((3) lower, 2 higher," + W + r"6 within",
                   lambda d: d["paired"]["window"]["lower"]),
                  (r"\(3 lower, (2) higher,", lambda d: d["paired"]["window"]["higher"]),
                  (r"higher," + W + r"(6) within 0\.005\)", lambda d: (
                      d["paired"]["window"]["cases"] - d["paired"]["window"]["lower"]
                      - d["paired"]["window"]["higher"])),
                  (r"gives" + W + r"(0\.611) against 0\.634",
                   lambda d: d["paired"]["median"]),
                  (r"0\.611 against (0\.634) \(3 lower",
                   lambda d: d["paired"]["median_baseline"]),
                  (r"0\.634 \((3) lower, 1 higher, 7", lambda d: d["paired"]["lower"]),
                  (r"0\.634 \(3 lower, (1) higher, 7", lambda d: d["paired"]["higher"]),
                  (r"1 higher, (7) within 0\.005\)", lambda d: d["paired"]["cases"]
                   - d["paired"]["lower"] - d["paired"]["higher"]),
                  (r"tau 4 Bo 112: (0\.778) to 0\.683",
                   lambda d: case(d, 4, 112.5)["ratio_baseline"]),
                  (r"tau 4 Bo 112: 0\.778 to (0\.683)",
                   lambda d: case(d, 4, 112.5)["ratio"]),
                  (r"tau 5 Bo 66\.7:" + W + r"(1\.220) to 0\.498",
                   lambda d: case(d, 5, 66.667)["ratio_baseline"]),
                  (r"tau 5 Bo 66\.7:" + W + r"1\.220 to (0\.498)",
                   lambda d: case(d, 5, 66.667)["ratio"]),
                  (r"tau 7 Bo 7\.2, (0\.634) to 0\.675",
                   lambda d: case(d, 7, 7.2)["ratio_baseline"]),
                  (r"tau 7 Bo 7\.2, 0\.634 to (0\.675)",
                   lambda d: case(d, 7, 7.2)["ratio"]),
                  (r"with per-case medians of (0\.498) to 0\.571", lambda d: min(deep(d))),
                  (r"with per-case medians of 0\.498 to (0\.571)", lambda d: max(deep(d))),
                  (r"The (5) deeper cases", lambda d: len(deep(d))),
                  (r"same or, in (3) of 11 cases, shorter",
                   lambda d: d["paired"]["lower"]),
                  (r"in 3 of (11) cases, shorter", lambda d: d["paired"]["cases"]))),
        Entry(D, "Fig. 4E seeded", "json", shown=False,
              json="docs/data/fig4e_ell_par.json", claims=claims(
                  D,
                  (r"\(ratios (1\.06) to 2\.02,", lambda d: min(
                      c["ell_par"][0] / c["ell_par_eq17"][0] for c in d["cases"]
                      if c["ell_par"][0] / c["ell_par_eq17"][0] > 1)),
                  (r"\(ratios 1\.06 to (2\.02),", lambda d: max(
                      c["ell_par"][0] / c["ell_par_eq17"][0] for c in d["cases"])),
                  (r"the outer rings are at (0\.59) to 0\.79", lambda d: min(
                      c["ell_par"][-1] / c["ell_par_eq17"][-1] for c in d["cases"])),
                  (r"the outer rings are at 0\.59 to (0\.79)", lambda d: sorted(
                      c["ell_par"][-1] / c["ell_par_eq17"][-1] for c in d["cases"])[-2]),
                  (r"except case 7" + W + r"\((1\.000)\)", lambda d: next(
                      c["ell_par"][-1] / c["ell_par_eq17"][-1] for c in d["cases"]
                      if c["id"] == 7)))),
        Entry(R, "Fig. 4E lowest", "json", shown=False,
              json="docs/data/fig4e_lowest_ell_par.json", claims=claims(
                  R,
                  (r"protocol in every case, (23) cases", lambda d: len(cmp_(d))),
                  (r"cases" + W + r"with (5) deeper", lambda d: len(deep(d))),
                  (r"over the (11) cases with buffers in both",
                   lambda d: d["paired"]["window"]["cases"]),
                  (r"in both is (0\.576) against",
                   lambda d: d["paired"]["window"]["median"]),
                  (r"against the seeded (0\.615):",
                   lambda d: d["paired"]["window"]["median_baseline"]),
                  (r"by construction, and (12) of the gains are within",
                   lambda d: sum(-c["de_rel"] < 1e-6 for c in lower(d))),
                  (r"every lowest state is" + W + r"at or below its seeded "
                   r"state \((0) higher;",
                   lambda d: sum(c["de"] > 0 for c in cmp_(d))))),
    ]


def _fig4e_soft_entries():
    """docs/figures.md (c''): Fig. 4E at sqrt(Bo eps) = 0.01 from the
    seeded starts of the Fig. 2I sweep and the lowest states of its four
    deepest cases, through their JSON."""
    D = "docs/figures.md"
    W = r"\s+"

    def win(tau, bo, path=None):
        return lambda d: _by_tau_bo((committed(path) if path else d)[
            "window"]["cases"], tau, bo, 2e-3)["median"]
    seeded03 = "docs/data/fig4e_ell_par.json"
    tau6 = lambda d: [c["median"] for c in d["window"]["cases"]
                      if c["tau"] == 6.0]
    monly = lambda d: [c for c in d["window"]["cases"] if c["n_defects"] == 0]
    rows = []
    for tau, items in ((4, ((1.146, 39.775), (0.891, 56.25), (0.682, 112.5))),
                       (5, ((1.003, 8.3333), (0.847, 16.667), (0.695, 33.333))),
                       (8, ((0.892, 1.0417), (0.821, 2.0833), (0.731, 4.1667))),
                       (3.5, ((1.578, 94.281), (0.949, 133.33), (1.274, 266.67)))):
        a, b, c = (re.escape("%.3f" % v) for v, _ in items)
        at = W + r"(at tau %g|at `Bo`)" % tau
        for pat, (_, bo) in zip(("(%s), %s and %s" % (a, b, c),
                                 "%s, (%s) and %s" % (a, b, c),
                                 "%s, %s and" % (a, b) + W + "(%s)" % c), items):
            rows.append((pat.replace(" ", W) + at, win(tau, bo)))
    pairs = []
    for tau, bo, label in ((4, 112.5, "tau 4 Bo 112"), (5, 33.333, "tau 5 Bo 33\\.3"),
                           (6, 7.03125, "tau 6 Bo 7\\.03"),
                           (6, 14.0625, "tau 6 Bo 14\\.1"),
                           (8, 4.1667, "tau 8 Bo 4\\.17")):
        num = r"[0-9]+\.[0-9]+"
        pat = label.replace(" ", W) + W + "(%s)" % num + W + "against" + W + num
        pat2 = label.replace(" ", W) + W + num + W + "against" + W + "(%s)" % num
        pairs += [(pat, win(tau, bo)), (pat2, win(tau, bo, seeded03))]
    low = "docs/data/fig4e_soft_lowest_ell_par.json"
    return [
        Entry(D, "mpirun -n 2 bin/wrinkle-sweep-mpi --taus 4,5,6,8 --bonds 2 ",
              "skip", reason="the four deepest 0.01 cases by `lowest` (20 "
              "minutes on two ranks); checked through "
              "docs/data/fig4e_soft_lowest_ell_par.json"),
        Entry(D, "PYTHONPATH=python /usr/bin/python3 examples/paper_figures.py sweep fields",
              "skip", reason="needs the sweep of (b') (21 minutes); writes "
              "docs/data/fig4e_soft_ell_par.json, checked below"),
        Entry(D, "Fig. 4E soft", "json", shown=False,
              json="docs/data/fig4e_soft_ell_par.json", claims=claims(
                  D,
                  (r"Over all points the median is (1\.119)",
                   lambda d: d["median_ratio"]),
                  (r"median over the (17) cases with a spacing there",
                   lambda d: len(d["window"]["cases"])),
                  (r"there is \*\*(0\.899)\*\*", lambda d: d["window"]["median"]),
                  (r"Those include (6) cases that are defect-rich",
                   lambda d: len(monly(d))),
                  (r"all at (0\.892) or" + W + "above",
                   lambda d: min(c["median"] for c in monly(d))),
                  (r"the (11) cases with resolved defects have",
                   lambda d: len(d["window"]["cases"]) - len(monly(d))),
                  (r"have a median of \*\*(0\.854)\*\*",
                   lambda d: d["window"]["median_with_defects"]),
                  (r"The same window gives (0\.643) over the 7", lambda d: committed(
                      seeded03)["window"]["median"]),
                  (r"gives 0\.643 over the (7) cases", lambda d: len(committed(
                      seeded03)["window"]["cases"])),
                  (r"The (5) cases defect-rich at both", lambda d: len(
                      {(c["tau"], round(c["bo"], 3)) for c in d["window"]["cases"]}
                      & {(c["tau"], round(c["bo"], 3))
                         for c in committed(seeded03)["window"]["cases"]})),
                  (r"between (0\.854) and 1\.012", lambda d: min(tau6(d))),
                  (r"between 0\.854 and (1\.012)", lambda d: max(tau6(d))),
                  (r"on (4) to 6 window rings", lambda d: min(
                      c["rings"] for c in d["window"]["cases"] if c["tau"] == 3.5)),
                  (r"on 4 to (6) window rings", lambda d: max(
                      c["rings"] for c in d["window"]["cases"] if c["tau"] == 3.5)),
                  (r"is at (0\.638) in its seed 1 state", lambda d: next(
                      s for s in ll_case(committed("docs/data/low_lying.json"),
                                         "paper")["states"]
                      if s["protocol"] == "seed" and s["seed"] == 1)
                   ["ell_over_eq17"]["median"]),
                  (r"state and (0\.613) in its lowest", lambda d: min(
                      ll_case(committed("docs/data/low_lying.json"), "paper")
                      ["states"], key=lambda s: s["energy"])
                      ["ell_over_eq17"]["median"]),
                  *rows, *pairs)),
        Entry(D, "Fig. 4E soft lowest", "json", shown=False, json=low,
              claims=claims(
                  D,
                  (r"All (4) converged below", lambda d: sum(
                      c["de"] < 0 for c in d["comparison"])),
                  (r"in the window all (4) have a shorter spacing", lambda d: d[
                      "paired"]["window"]["lower"]),
                  (r"median (0\.654) against 0\.713",
                   lambda d: d["paired"]["window"]["median"]),
                  (r"median 0\.654 against (0\.713)",
                   lambda d: d["paired"]["window"]["median_baseline"]))),
        Entry(R, "Fig. 4E soft", "json", shown=False,
              json="docs/data/fig4e_soft_ell_par.json", claims=claims(
                  R,
                  (r"gives a median of (0\.899) over 17 cases",
                   lambda d: d["window"]["median"]),
                  (r"gives a median of 0\.899 over (17) cases",
                   lambda d: len(d["window"]["cases"])),
                  (r"\((0\.854) over the 11 with", lambda d: d["window"][
                      "median_with_defects"]),
                  (r"\(0\.854 over the (11) with", lambda d: sum(
                      c["n_defects"] > 0 for c in d["window"]["cases"])),
                  (r"the" + W + r"lowest states of the (4) deepest cases",
                   lambda d: committed("docs/data/fig4e_soft_lowest_ell_par.json")
                   ["paired"]["window"]["cases"]),
                  (r"shorter still \((0\.654) against", lambda d: committed(
                      "docs/data/fig4e_soft_lowest_ell_par.json")["paired"]
                   ["window"]["median"]),
                  (r"against (0\.713)\)\.", lambda d: committed(
                      "docs/data/fig4e_soft_lowest_ell_par.json")["paired"]
                   ["window"]["median_baseline"]))),
    ]


def _fig4e_pct(d, q):
    import numpy as np
    return float(np.percentile(_fig4e_q(d), q))


def _fig4e_q(d):
    """measured / Eq. 17 (TFT L) at every point of a Fig. 4E JSON."""
    import numpy as np
    return np.array([m / e for c in d["cases"]
                     for m, e in zip(c["ell_par"], c["ell_par_eq17"])
                     if m is not None and e is not None])


ENTRIES += (_demo_entries() + _docs_entries() + _paper_case_entries()
            + _paper_lowest_entries() + _units_entries()
            + _case_entries() + _experiments_entries() + _low_lying_entries()
            + _fig4e_lowest_entries() + _fig4e_soft_entries())
