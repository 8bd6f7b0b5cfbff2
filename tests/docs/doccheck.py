#!/usr/bin/python3
"""The documentation test (`make check-docs`): the commands shown in README.md
and docs/*.md against what they print, and the numbers written beside them
against the output they come from.

Three steps:
1. Inventory. Every command line shown in the docs (an indented line that
   starts, after an optional "$ ", with `bin/wrinkle`, `wrinkle`, `mpirun`,
   `make`, `/usr/bin/python3` or a script path) must be registered in
   tests/docs/claims.py: run here (`run`), checked through the JSON of its
   last run committed beside the doc (`json`), or skipped with a reason
   (`skip`). An unregistered command fails the test.
2. Commands of kind `run` are executed (bin/wrinkle is the tool under test,
   $WRINKLE_TOOL) in a scratch directory, and their JSON or text read.
3. Claims. Each claim finds one number in a doc by a regular expression
   (group 1 is the number) and compares it with the value its getter takes
   from the command's output: equal to the precision written (a doc's
   "2.5197" claims |value - 2.5197| <= 0.00005), or within a stated
   relative tolerance. Strings (a class, a status) must be equal.

`doccheck.py --slow` also runs the commands of kind `json` and compares their
fresh output with the committed JSON (`make check-docs-slow`).
`doccheck.py --self-test` changes one claimed number of a copy of each doc
and checks that the test then fails.
"""
import argparse
import json
import os
import re
import shlex
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(Path(__file__).resolve().parent))
import claims as manifest  # noqa: E402

DOCS = ["README.md"] + sorted(
    str(p.relative_to(ROOT)) for p in (ROOT / "docs").glob("*.md"))
CMD_RE = re.compile(
    r"^ {4,}(?:\$ )?((?:(?:bin/)?wrinkle(?:-sweep-mpi)? (?:tft|relax|gl|analyze|"
    r"analyze-image|sweep|plot|render|help)\b|mpirun |make(?: |$)|"
    r"(?:PYTHONPATH=\S+ )?/usr/bin/python3 |"
    r"(?:examples|studies|scripts|tests)/\S+\.(?:py|sh)\b).*)$")


def doc_text(name, texts):
    return texts[name] if name in texts else (ROOT / name).read_text()


def shown_commands(name, text):
    """The command lines of a doc, continuation lines joined, as
    (line number, command)."""
    out, lines, i = [], text.splitlines(), 0
    while i < len(lines):
        m = CMD_RE.match(lines[i])
        if m:
            cmd, start = m.group(1), i + 1
            while cmd.rstrip().endswith("\\") and i + 1 < len(lines):
                i += 1
                cmd = cmd.rstrip()[:-1].rstrip() + " " + lines[i].strip()
            out.append((start, cmd))
        i += 1
    return out


def number_of(text):
    """The float written in text, and the half-unit of its last digit."""
    t = text.replace("\u2212", "-")
    v = float(t)
    mant = t.lower().split("e")[0]
    dec = len(mant.split(".")[1]) if "." in mant else 0
    exp = int(t.lower().split("e")[1]) if "e" in t.lower() else 0
    return v, 0.5 * 10.0 ** (exp - dec)


def check_claim(claim, data, texts):
    """None if the claim holds, else a message."""
    doc = doc_text(claim.doc, texts)
    found = [m for m in re.finditer(claim.pattern, doc)]
    if len(found) != 1:
        return (f"{claim.doc}: pattern {claim.pattern!r} found {len(found)} "
                f"times (must be once)")
    written = found[0].group(1)
    line = doc.count("\n", 0, found[0].start(1)) + 1
    try:
        value = claim.get(data)
    except Exception as e:  # the output lacks what the claim reads
        return f"{claim.doc}:{line}: {written!r}: no value in the output ({e!r})"
    if isinstance(value, str):
        ok = written == value
        return None if ok else (
            f"{claim.doc}:{line}: the doc says {written!r}, the output {value!r}")
    w, half = number_of(written)
    value = float(value) * claim.scale
    tol = claim.rel * abs(value) if claim.rel is not None else half * (1 + 1e-9)
    if value != value or abs(w - value) > tol:
        return (f"{claim.doc}:{line}: the doc says {written}, the output gives "
                f"{value!r} (tolerance {tol:.3g})")
    return None


def run_command(entry, tool, work):
    """Run a `run` entry in work; its parsed JSON, or its text."""
    args = shlex.split(entry.command)
    if args[0] in ("bin/wrinkle", "wrinkle"):
        args[0] = tool
    # the repository's scripts by their paths from the root
    args = [str(ROOT / a) if re.match(r"(examples|studies|scripts)/", a)
            and (ROOT / a).is_file() else a for a in args]
    env = dict(os.environ, PYTHONPATH=str(ROOT / "python"), MPLBACKEND="Agg")
    for pre in entry.before:
        pre_args = shlex.split(pre)
        if pre_args[0] in ("bin/wrinkle", "wrinkle"):
            pre_args[0] = tool
        subprocess.run(pre_args, cwd=work, env=env, check=True,
                       capture_output=True, timeout=600)
    r = subprocess.run(args, cwd=work, env=env, capture_output=True,
                       text=True, timeout=600)
    if r.returncode != 0:
        raise RuntimeError(f"{entry.command!r} exited {r.returncode}: "
                           f"{r.stderr.strip()[-400:]}")
    out = r.stdout
    try:
        return json.loads(out)
    except ValueError:
        return out


def load_json(entry):
    """The committed output of an entry: JSON, or text (a .txt file)."""
    text = (ROOT / entry.json).read_text()
    return text if entry.json.endswith(".txt") else json.loads(text)


def check(texts, tool, slow=False, verbose=True):
    """All failures of the documentation test, as messages."""
    fails = []
    # 1. inventory
    registered = manifest.ENTRIES
    for name in DOCS:
        for line, cmd in shown_commands(name, doc_text(name, texts)):
            hits = [e for e in registered
                    if e.doc == name and cmd.startswith(e.match)]
            if not hits:
                fails.append(f"{name}:{line}: command not registered in "
                             f"tests/docs/claims.py: {cmd[:100]}")
    for e in registered:
        if not e.shown:
            continue
        if e.kind == "skip" and not e.reason:
            fails.append(f"{e.doc}: skipped command {e.match!r} without a reason")
        shown = [c for _, c in shown_commands(e.doc, doc_text(e.doc, texts))]
        if not any(c.startswith(e.match) for c in shown):
            fails.append(f"{e.doc}: registered command no longer shown: "
                         f"{e.match[:80]!r}")
    # 2-3. outputs and claims
    counts = {"run": 0, "json": 0, "skip": 0, "claims": 0}
    with tempfile.TemporaryDirectory(prefix="wrinkle-docs-") as work:
        for e in registered:
            counts[e.kind] += 1
            if e.kind == "skip":
                continue
            try:
                data = (run_command(e, tool, work) if e.kind == "run"
                        else load_json(e))
                if e.kind == "json" and slow and e.command:
                    fresh = run_command(e, tool, work)
                    for c in e.claims:
                        if check_claim(c, fresh, texts) is not None:
                            fails.append(f"{e.json}: a fresh run of "
                                         f"{e.command!r} disagrees: "
                                         f"{check_claim(c, fresh, texts)}")
            except Exception as ex:  # noqa: BLE001 (reported as a failure)
                fails.append(f"{e.doc}: {e.match[:60]!r}: {ex}")
                continue
            for c in e.claims:
                counts["claims"] += 1
                msg = check_claim(c, data, texts)
                if msg:
                    fails.append(msg)
    if verbose:
        print(f"check-docs: {len(DOCS)} documents; commands: {counts['run']} "
              f"run, {counts['json']} checked through committed JSON, "
              f"{counts['skip']} skipped with a reason; {counts['claims']} "
              f"numbers compared")
    return fails


def self_test(tool):
    """A changed number must fail its claim: for each doc, the first numeric
    claim is checked against a copy of the doc with the claimed number's last
    digit changed (and the claim's pattern changed alike)."""
    import dataclasses
    done, bad = set(), 0
    with tempfile.TemporaryDirectory(prefix="wrinkle-docs-") as work:
        for e in manifest.ENTRIES:
            for c in e.claims:
                if c.doc in done:
                    continue
                text = (ROOT / c.doc).read_text()
                m = re.search(c.pattern, text)
                s = m.group(1) if m else ""
                lit = s.replace(".", "\\.")
                if not re.fullmatch(r"-?[0-9]+(\.[0-9]+)?", s) or \
                        lit not in c.pattern:
                    continue
                d = max(i for i, ch in enumerate(s) if ch.isdigit())
                changed = s[:d] + str((int(s[d]) + 3) % 10) + s[d + 1:]
                texts = {c.doc: text[:m.start(1)] + changed + text[m.end(1):]}
                claim = dataclasses.replace(c, pattern=c.pattern.replace(
                    "(" + lit + ")", "(" + changed.replace(".", "\\.") + ")", 1))
                data = (run_command(e, tool, work) if e.kind == "run"
                        else load_json(e))
                ok_before = check_claim(c, data, {}) is None
                msg = check_claim(claim, data, texts)
                ok = (ok_before and msg is not None and changed in msg
                      and "the doc says" in msg)
                print(f"self-test {c.doc}: {s} -> {changed}: "
                      f"{'fails as it must: ' + msg if ok else 'NOT DETECTED'}")
                bad += not ok
                done.add(c.doc)
    return bad


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--tool", default=os.environ.get(
        "WRINKLE_TOOL", str(ROOT / "bin" / "wrinkle")))
    ap.add_argument("--slow", action="store_true",
                    help="also re-run the commands checked through JSON")
    ap.add_argument("--self-test", action="store_true",
                    help="a changed number in each doc must fail the test")
    a = ap.parse_args()
    os.chdir(ROOT)
    if a.self_test:
        sys.exit(1 if self_test(a.tool) else 0)
    fails = check({}, a.tool, slow=a.slow)
    for f in fails:
        print("DRIFT " + f)
    if fails:
        print(f"check-docs: {len(fails)} failures")
        sys.exit(1)
    print("check-docs: every registered number agrees with its output")


if __name__ == "__main__":
    main()
