#!/usr/bin/python3
"""Writes docs/BAD_INPUT.md from tests/data/bad_input_catalogue.json by running every row
through the flapbody command and quoting the message it gets (the first line of stderr that
says what is wrong, with the scratch paths replaced by their placeholders).

    /usr/bin/python3 scripts/bad_input_doc.py [build/apps/flapbody]
    /usr/bin/python3 scripts/bad_input_doc.py --corpus

--corpus instead writes every row's model file into the fuzz seed corpora
(fuzz/corpus/model_loader/catalogue_<id>.urdf, fuzz/corpus/morphology/catalogue_<id>.json), so
that the fuzzers start from each refused input (docs/FUZZING.md).

The catalogue test (tests/apps/test_bad_input_catalogue.cpp) checks that the document lists
every row; run this script again after adding a row or changing a message."""
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ARGS = [a for a in sys.argv[1:] if a != "--corpus"]
EXE = ARGS[0] if ARGS else os.path.join(ROOT, "build", "apps", "flapbody")


def model_text(row):
    if "text" in row:
        return row["text"]
    path = "urdf/morphology/hawkmoth.json" if row["base"] == "morphology" else "urdf/hawkmoth.urdf"
    with open(os.path.join(ROOT, path)) as f:
        text = f.read()
    for old, new in row.get("edit", []):
        assert text.count(old) == 1, (row["id"], old)
        text = text.replace(old, new)
    return text


def run_row(row, work):
    out = os.path.join(work, "out")
    os.makedirs(out)
    model = ""
    if row["base"] != "none" or "text" in row:
        model = os.path.join(work, "model" + row.get("ext", ".urdf"))
        with open(model, "w") as f:
            f.write(model_text(row))
    subst = {"{model}": model, "{out}": out, "{source}": ROOT,
             "{hawkmoth}": os.path.join(ROOT, "urdf", "hawkmoth.urdf")}
    command = row["command"]
    for key, value in subst.items():
        command = command.replace(key, value)
    p = subprocess.run(EXE + " " + command, shell=True, capture_output=True, text=True,
                       timeout=60, stdin=subprocess.DEVNULL)
    lines = [l for l in p.stderr.splitlines() if l.strip() and not l.startswith("warning")]
    message = lines[-1] if lines else "(no message)"
    for key, value in sorted(subst.items(), key=lambda kv: -len(kv[1])):
        if value:
            message = message.replace(value, key)
    return p.returncode, message


def cell(text):
    return text.replace("|", "\\|").replace("\n", " ")


def write_corpus(catalogue):
    count = 0
    for row in catalogue["rows"]:
        if row["base"] == "none" and "text" not in row:
            continue
        json_row = row.get("ext", ".urdf") == ".json"
        folder = os.path.join(ROOT, "fuzz", "corpus", "morphology" if json_row else "model_loader")
        name = "catalogue_%s%s" % (row["id"], ".json" if json_row else ".urdf")
        with open(os.path.join(folder, name), "w") as f:
            f.write(model_text(row))
        count += 1
    print("wrote %d corpus files" % count)


def main():
    with open(os.path.join(ROOT, "tests", "data", "bad_input_catalogue.json")) as f:
        catalogue = json.load(f)
    if "--corpus" in sys.argv[1:]:
        write_corpus(catalogue)
        return
    lines = [
        "# Bad input: what flapbody refuses, and what it says",
        "",
        "Every row below is run through the real `flapbody` command by",
        "`tests/apps/test_bad_input_catalogue.cpp` (the rows live in",
        "`tests/data/bad_input_catalogue.json`). The test checks, for each row: a non-zero exit",
        "status that is not a signal (no abort, no segfault) within 60 s, a message that contains",
        "the strings of the row's `expect` list (the file, the element or flag, the value), and an",
        "output folder left empty (no output file, no temporary file). The messages here were",
        "written by `scripts/bad_input_doc.py` from a run of the command; `{model}` stands for the",
        "bad model file of the row, `{out}` for the scratch output folder, `{hawkmoth}` for",
        "`urdf/hawkmoth.urdf`.",
        "",
        "Beyond the catalogue: docs/FUZZING.md (the fuzzed loader, whose findings become corpus",
        "files and rows here) and `tests/apps/test_bad_input.cpp`, `test_output_targets.cpp`",
        "(special output files: devices, FIFOs, symlinks).",
        "",
        "| id | area | bad input | command | exit | message |",
        "|---|---|---|---|---|---|",
    ]
    with tempfile.TemporaryDirectory() as tmp:
        for row in catalogue["rows"]:
            work = os.path.join(tmp, row["id"])
            os.makedirs(work)
            status, message = run_row(row, work)
            lines.append("| %s | %s | %s | `%s` | %d | %s |" % (
                row["id"], row["area"], cell(row["bad"]), cell(row["command"]), status,
                cell(message)))
    with open(os.path.join(ROOT, "docs", "BAD_INPUT.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("wrote docs/BAD_INPUT.md (%d rows)" % len(catalogue["rows"]))


if __name__ == "__main__":
    main()
