#!/usr/bin/python3
"""Energy test of the coarse-grained (GL) energy against relaxed FvK sheets
(docs/theory.md Sec. 8.2; issue 13).

Given several relaxed run directories at equal parameters (each written by
`wrinkle relax --out DIR`, holding checkpoint.wrc), runs
`wrinkle gl --from DIR --json` on each and prints

  1. FvK energy differences against the lowest FvK state, next to the GL
     energy differences U_m + U_psi + U_nonlin for each of the eight
     prefactor variants (U_m: Eq. 10 B/2 | SI B; U_psi: Eq. 16 | SI;
     shear: Eq. 15 1/8 | SI 1/16), with the rms mismatch of each variant
     relative to the rms FvK difference;
  2. the absolute comparison E_FvK - U_dom against C_bar + U_m + U_psi +
     U_nonlin, term by term: bend + substrate against C_bar + U_m, and
     stretch + boundary - U_dom against U_psi + U_nonlin (U_dom: the exact
     finite-annulus TFT energy, wr_tft_energies_eval).

    studies/gl_energy_test.py [--wrinkle bin/wrinkle] [--background tft|relax|both]
        [--rmin R0] [--rmax R1] [--carrier MA] [--band NB] [--json] DIR DIR [DIR ...]

Exit status 0 on success, 1 if a run fails, 2 on bad usage (fewer than two
directories, or parameters that differ between them).
"""
import argparse
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
PARAMS = ("tau", "Bo", "eps", "stretch", "nu", "r_out")


def variant_name(v):
    return "%s/%s/%s" % (v["um"], v["psi"], v["shear"])


def run_gl(tool, d, background, extra):
    cmd = [tool, "gl", "--from", d, "--background", background, "--json"]
    cmd += extra
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError("%s failed (%d): %s" % (" ".join(cmd), p.returncode,
                                                    p.stderr.strip()))
    return json.loads(p.stdout)


def fmt(x):
    return "%11.4e" % x if x is not None and math.isfinite(x) else "%11s" % "nan"


def rms(v):
    return math.sqrt(sum(x * x for x in v) / len(v)) if v else float("nan")


def analyse(runs, names):
    """Differences and absolute comparisons as plain data."""
    ref = min(range(len(runs)), key=lambda k: runs[k]["fvk"]["total"])
    vnames = [variant_name(v) for v in runs[0]["variants"]]
    dfvk = [r["fvk"]["total"] - runs[ref]["fvk"]["total"] for r in runs]
    dgl = {}
    for k, vn in enumerate(vnames):
        tot = [r["variants"][k]["total"] for r in runs]
        dgl[vn] = [t - tot[ref] for t in tot]
    others = [k for k in range(len(runs)) if k != ref]
    score = {}
    for vn in vnames:
        mis = [dgl[vn][k] - dfvk[k] for k in others]
        score[vn] = rms(mis) / rms([dfvk[k] for k in others]) \
            if rms([dfvk[k] for k in others]) > 0 else float("nan")
    absolute = []
    for r, n in zip(runs, names):
        f = r["fvk"]
        udom = r["u_dom_exact"]
        row = {"state": n, "carrier": r["carrier"],
               "E_fvk_minus_udom": f["total"] - udom if udom is not None else None,
               "bend_plus_substrate": f["bend"] + f["substrate"],
               "stretch_plus_boundary_minus_udom":
                   f["stretch"] + f["boundary"] - udom if udom is not None else None,
               "C_bar": r["C_bar"], "variants": {}}
        for v in r["variants"]:
            row["variants"][variant_name(v)] = {
                "C_bar_plus_U": r["C_bar"] + v["total"],
                "C_bar_plus_U_m": r["C_bar"] + v["U_m"],
                "U_psi_plus_U_nonlin": v["U_psi"] + v["U_nonlin"]}
        absolute.append(row)
    return {"reference": names[ref], "states": names, "dE_fvk": dfvk,
            "dU_gl": dgl, "rms_mismatch_over_rms_dE": score,
            "absolute": absolute}


def print_tables(res, background):
    names = res["states"]
    print("== background %s; reference state (lowest E_FvK): %s" %
          (background, res["reference"]))
    print("-- 1. energy differences against the reference")
    vnames = list(res["dU_gl"])
    w = max(len(n) for n in names + ["state"])
    print("%-*s %11s " % (w, "state", "dE_FvK") +
          " ".join("%19s" % vn for vn in vnames))
    for k, n in enumerate(names):
        print("%-*s %s " % (w, n, fmt(res["dE_fvk"][k])) +
              " ".join("%19s" % fmt(res["dU_gl"][vn][k]).strip()
                       for vn in vnames))
    print("%-*s %11s " % (w, "rms mis/rms dE", "") +
          " ".join("%19.4g" % res["rms_mismatch_over_rms_dE"][vn]
                   for vn in vnames))
    best = min(vnames, key=lambda vn: res["rms_mismatch_over_rms_dE"][vn]
               if math.isfinite(res["rms_mismatch_over_rms_dE"][vn]) else 1e300)
    sb = res["rms_mismatch_over_rms_dE"][best]
    ties = [vn for vn in vnames if vn != best and math.isfinite(sb) and
            abs(res["rms_mismatch_over_rms_dE"][vn] - sb) <= 1e-3 * max(sb, 1e-300)]
    print("best variant on differences: %s%s" % (
        best, " (equal within 0.1%%: %s)" % ", ".join(ties) if ties else ""))
    print("-- 2. absolute: E_FvK - U_dom vs C_bar + U (published eq10/eq16/eq15"
          " and SI si/si/si); term by term")
    print("%-*s %7s %11s %11s %11s | %11s %11s %11s | %11s %11s %11s" % (
        w, "state", "m_a", "E-U_dom", "C+U pub", "C+U si", "bend+sub",
        "C+U_m pub", "C+U_m si", "str+bd-Ud", "Upsi+Unl p", "Upsi+Unl si"))
    for row in res["absolute"]:
        p = row["variants"]["eq10/eq16/eq15"]
        s = row["variants"]["si/si/si"]
        print("%-*s %7d %s %s %s | %s %s %s | %s %s %s" % (
            w, row["state"], row["carrier"], fmt(row["E_fvk_minus_udom"]),
            fmt(p["C_bar_plus_U"]), fmt(s["C_bar_plus_U"]),
            fmt(row["bend_plus_substrate"]), fmt(p["C_bar_plus_U_m"]),
            fmt(s["C_bar_plus_U_m"]),
            fmt(row["stretch_plus_boundary_minus_udom"]),
            fmt(p["U_psi_plus_U_nonlin"]), fmt(s["U_psi_plus_U_nonlin"])))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dirs", nargs="+")
    ap.add_argument("--wrinkle", default=os.path.join(HERE, "..", "bin",
                                                      "wrinkle"))
    ap.add_argument("--background", choices=("tft", "relax", "both"),
                    default="both")
    ap.add_argument("--rmin")
    ap.add_argument("--rmax")
    ap.add_argument("--carrier")
    ap.add_argument("--band")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    if len(a.dirs) < 2:
        print("gl_energy_test: need at least two run directories",
              file=sys.stderr)
        return 2
    extra = []
    for k in ("rmin", "rmax", "carrier", "band"):
        if getattr(a, k) is not None:
            extra += ["--" + k, getattr(a, k)]
    bgs = ("tft", "relax") if a.background == "both" else (a.background,)
    names = [os.path.basename(os.path.normpath(d)) or d for d in a.dirs]
    out = {}
    for bg in bgs:
        try:
            runs = [run_gl(a.wrinkle, d, bg, extra) for d in a.dirs]
        except RuntimeError as e:
            print("gl_energy_test: %s" % e, file=sys.stderr)
            return 1
        for k in PARAMS + ("relax_grid",):
            vals = [r[k] for r in runs]
            if any(v != vals[0] for v in vals):
                print("gl_energy_test: parameter %s differs between the runs: "
                      "%s" % (k, vals), file=sys.stderr)
                return 2
        res = analyse(runs, names)
        res["runs"] = runs
        out[bg] = res
        if not a.json:
            print_tables(res, bg)
    if a.json:
        json.dump(out, sys.stdout, indent=1)
        print()
    return 0


if __name__ == "__main__":
    sys.exit(main())
