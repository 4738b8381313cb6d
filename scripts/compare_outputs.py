#!/usr/bin/python3
"""Runs every flapbody command on the shipped models with two builds and compares the outputs.

A refactor must not change a single number. This script runs each command with --json (info,
simulate, trim, stability at orders 1-3 with both methods and at the symmetric operating point,
orbit, floquet, convergence, a short sweep, report --quick, generate) on every urdf/*.urdf (and
generate on every urdf/morphology/*.json) with an OLD and a NEW flapbody, and compares stdout,
the exit status and every file a command writes (CSV, JSON Lines, URDF, report files) byte for
byte. Only wall times are removed first, because they differ from run to run: the JSON keys
"seconds" and "timings_seconds", and the "Timings" section of report.md and report.html; of
stderr (progress, with times) only the lines that report an error are compared.

Usage:
  scripts/compare_outputs.py OLD NEW [--out DIR] [--jobs J] [--models M ...] [--only CASE ...]

OLD and NEW are flapbody binaries, or folders this script wrote earlier (DIR/old, DIR/new), so
the outputs of a fixed build need computing once. Exit status 0 when all outputs agree, 1 when
any differs (each difference is listed). A full run takes about 15 minutes of CPU per build
(convergence and floquet take most of it); --only selects cases by the start of their name
(e.g. --only info stability). docs/REFACTORING.md says more.
"""

import argparse
import concurrent.futures
import difflib
import glob
import json
import os
import re
import shutil
import subprocess
import sys

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TIMING_KEYS = {"seconds", "timings_seconds"}


def model_cases(model):
    """The commands run on one URDF model: (case name, arguments)."""
    name = os.path.splitext(os.path.basename(model))[0]
    cases = [("info", ["info", model, "--json"]),
             ("simulate", ["simulate", model, "--cycles", "2", "--json", "--out", "sim.csv"]),
             ("simulate_rest_fixed", ["simulate", model, "--cycles", "1", "--init", "rest",
                                      "--U", "eq19", "--json", "--out", "sim.csv"]),
             ("trim_exact", ["trim", model, "--json"]),
             ("trim_series", ["trim", model, "--method", "series", "--json"]),
             ("trim_series_smoothed", ["trim", model, "--method", "series", "--smoothing",
                                       "smoothed", "--json"])]
    for method in ("exact", "series"):
        for order in (1, 2, 3):
            cases.append(("stability_%s_%d" % (method, order),
                          ["stability", model, "--method", method, "--order", str(order),
                           "--json"]))
    cases += [("stability_symmetric", ["stability", model, "--operating-point", "symmetric",
                                       "--json"]),
              ("orbit", ["orbit", model, "--json", "--out", "orbit.csv"]),
              ("floquet", ["floquet", model, "--json"]),
              ("convergence", ["convergence", model, "--json"]),
              # The default factors reach 100 omega, above the frequency limit of the smaller
              # insects (an error, the same in both builds); up to 30 omega runs on all four.
              ("convergence_to30", ["convergence", model, "--omega-factors", "1,3,10,30",
                                    "--json"]),
              ("sweep", ["sweep", model, "--param", "alpha_m", "--from", "30", "--to", "60",
                         "--steps", "2", "--method", "series", "--json", "--out",
                         "sweep.jsonl"]),
              ("report", ["report", model, "--quick", "--no-figures", "-o", "report",
                          "--json"])]
    return [("%s/%s" % (case, name), args) for case, args in cases]


def all_cases(models, morphologies):
    cases = []
    for model in models:
        cases += model_cases(model)
    for morph in morphologies:
        name = os.path.splitext(os.path.basename(morph))[0]
        cases.append(("generate/%s" % name, ["generate", morph, "-o", "generated.urdf",
                                             "--json"]))
    return cases


def run_case(binary, root, case, args):
    """Runs one command in its own folder; returns the case name and the exit status."""
    folder = os.path.join(root, case)
    shutil.rmtree(folder, ignore_errors=True)  # a journal (--out) would be appended to
    os.makedirs(folder)
    with open(os.path.join(folder, "stdout"), "wb") as out, \
            open(os.path.join(folder, "stderr"), "wb") as err:
        rc = subprocess.call(["nice", "-n", "10", binary] + args, cwd=folder, stdout=out,
                             stderr=err)
    with open(os.path.join(folder, "exit_status"), "w") as f:
        f.write("%d\n" % rc)
    return case, rc


def run_all(binary, root, cases, jobs):
    os.makedirs(root, exist_ok=True)
    with concurrent.futures.ThreadPoolExecutor(jobs) as pool:
        futures = [pool.submit(run_case, binary, root, c, a) for c, a in cases]
        for done, future in enumerate(concurrent.futures.as_completed(futures), 1):
            case, rc = future.result()
            print("compare_outputs: %s [%d/%d] %s (exit %d)" %
                  (os.path.basename(root), done, len(cases), case, rc), file=sys.stderr)


def drop_timings(node):
    if isinstance(node, dict):
        return {k: drop_timings(v) for k, v in node.items() if k not in TIMING_KEYS}
    if isinstance(node, list):
        return [drop_timings(v) for v in node]
    return node


def normalize_json_text(text):
    """Removes the timing keys and rewrites each JSON document (or JSON Lines line) with the
    same number text as the program printed (floats are kept as written, not re-rounded)."""
    def dump(doc):
        return json.dumps(drop_timings(doc), indent=1, sort_keys=False)
    keep_float = {"parse_float": lambda s: RawNumber(s), "parse_int": lambda s: RawNumber(s)}
    try:
        return dump(json.loads(text, **keep_float)) + "\n"
    except ValueError:
        pass
    lines = []
    for line in text.splitlines():
        try:
            lines.append(dump(json.loads(line, **keep_float)))
        except ValueError:
            lines.append(line)
    return "\n".join(lines) + "\n"


class RawNumber(float):
    """A JSON number that prints back exactly as it was read."""

    def __new__(cls, text):
        value = float.__new__(cls, float(text))
        value.text = text
        return value

    def __repr__(self):
        return self.text


json.encoder.float_repr = repr  # RawNumber's text for floats; ints are RawNumbers too


def drop_section(text, start_pattern, end_pattern):
    """Removes the section that opens with start_pattern up to the next match of end_pattern."""
    start = re.compile(start_pattern).search(text)
    if not start:
        return text
    m = re.compile(end_pattern).search(text, start.end())
    return text[:start.start()] + (text[m.start():] if m else "")


def normalized(path):
    with open(path, "rb") as f:
        data = f.read()
    base = os.path.basename(path)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        return data
    if base == "stderr":
        # Progress lines carry wall times; the error message of a failing command does not.
        text = "\n".join(line for line in text.splitlines() if "error" in line) + "\n"
    elif base == "stdout" or base.endswith((".json", ".jsonl")):
        text = normalize_json_text(text)
    elif base.endswith(".md"):
        text = drop_section(text, r"## Timings\n", r"\n## ")
    elif base.endswith(".html"):
        text = drop_section(text, r"<h2[^>]*>Timings</h2>", r"<h2|</body>")
    return text.encode("utf-8")


def compare(old_root, new_root, cases):
    differences = 0
    for case, _ in cases:
        old_dir, new_dir = os.path.join(old_root, case), os.path.join(new_root, case)
        files = set()
        for root in (old_dir, new_dir):
            for dirpath, _, names in os.walk(root):
                files |= {os.path.relpath(os.path.join(dirpath, n), root) for n in names}
        for rel in sorted(files):
            a, b = os.path.join(old_dir, rel), os.path.join(new_dir, rel)
            if not os.path.exists(a) or not os.path.exists(b):
                print("DIFF %s/%s: only in %s" % (case, rel, "new" if os.path.exists(b)
                                                  else "old"))
                differences += 1
                continue
            na, nb = normalized(a), normalized(b)
            if na != nb:
                differences += 1
                print("DIFF %s/%s" % (case, rel))
                if isinstance(na, bytes) and isinstance(nb, bytes):
                    try:
                        la = na.decode().splitlines()
                        lb = nb.decode().splitlines()
                        for line in list(difflib.unified_diff(la, lb, "old", "new", n=1,
                                                              lineterm=""))[:20]:
                            print("    " + line)
                    except UnicodeDecodeError:
                        print("    (binary files differ)")
    return differences


def outputs_of(spec, root, cases, jobs):
    """A binary is run into root; a folder is taken as the outputs of an earlier run."""
    if os.path.isdir(spec):
        return spec
    if not (os.path.isfile(spec) and os.access(spec, os.X_OK)):
        sys.exit("compare_outputs: %s is neither a flapbody binary nor a folder of outputs" %
                 spec)
    run_all(os.path.abspath(spec), root, cases, jobs)
    return root


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("old", help="OLD flapbody binary, or a folder of its outputs")
    parser.add_argument("new", help="NEW flapbody binary, or a folder of its outputs")
    parser.add_argument("--out", default="/tmp/flapbody_compare_outputs",
                        help="folder for the outputs (DIR/old, DIR/new)")
    parser.add_argument("--jobs", type=int, default=2, help="commands run at once (2)")
    parser.add_argument("--models", nargs="*", help="URDF models (default: urdf/*.urdf)")
    parser.add_argument("--only", nargs="*", help="cases whose name starts with one of these")
    args = parser.parse_args()
    models = [os.path.abspath(m) for m in (args.models or
                                            sorted(glob.glob(os.path.join(REPO, "urdf/*.urdf"))))]
    morphologies = [] if args.models else sorted(
        glob.glob(os.path.join(REPO, "urdf/morphology/*.json")))
    cases = all_cases(models, morphologies)
    if args.only:
        cases = [c for c in cases if any(c[0].startswith(p) for p in args.only)]
    old = outputs_of(args.old, os.path.join(args.out, "old"), cases, args.jobs)
    new = outputs_of(args.new, os.path.join(args.out, "new"), cases, args.jobs)
    differences = compare(old, new, cases)
    print("compare_outputs: %d cases, %d differing outputs" % (len(cases), differences))
    return 1 if differences else 0


if __name__ == "__main__":
    sys.exit(main())
