"""The examples run (short settings) and print what they plot."""
import json
import os
import subprocess
import sys

import pytest

from conftest import ROOT

EXAMPLES = os.path.join(ROOT, "examples", "python")


def run(script, *args):
    r = subprocess.run([sys.executable, os.path.join(EXAMPLES, script), *args], cwd=ROOT,
                       capture_output=True, text=True, env=os.environ.copy())
    assert r.returncode == 0, r.stderr
    return r.stdout


def number(line):
    try:
        float(line.split()[0])
        return True
    except ValueError:
        return False


def is_png(path):
    with open(path, "rb") as f:
        return f.read(8) == b"\x89PNG\r\n\x1a\n"


def test_hover_floquet_example(tmp_path, hawkmoth):
    out = str(tmp_path / "hover.png")
    text = run("hover_floquet.py", "--steps", "100", "--out", out)
    assert is_png(out)
    rows = [line for line in text.splitlines() if len(line.split()) == 3 and number(line)]
    assert len(rows) == len(hawkmoth.state_names)  # one multiplier per state


def test_cluster_sweep_example(tmp_path):
    pytest.importorskip("dask.distributed")
    out, journal = str(tmp_path / "sweep.png"), str(tmp_path / "sweep.jsonl")
    text = run("cluster_sweep.py", "--points", "4", "--journal", journal, "--out", out)
    assert is_png(out)
    with open(journal) as f:
        assert sorted(json.loads(line)["index"] for line in f) == [0, 1, 2, 3]
    assert "4 of 4 points trimmed" in text
