"""Shared pieces of the Python tests: the repository, the shipped hawkmoth and the command.

The tests compare the module with the command line (`flapbody ... --json`, run as a separate
process): the same computation reached two ways must give the same document.
"""
import json
import os
import subprocess

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HAWKMOTH = "urdf/hawkmoth.urdf"


def flapbody_exe():
    exe = os.environ.get("FLAPBODY_EXE", os.path.join(ROOT, "build", "apps", "flapbody"))
    if not os.path.exists(exe):
        pytest.skip(f"no flapbody command at {exe} (set FLAPBODY_EXE)")
    return exe


def cli(*args, check=True):
    """Runs the command in the repository root; returns the CompletedProcess."""
    r = subprocess.run([flapbody_exe(), *args], cwd=ROOT, capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError(f"flapbody {' '.join(args)} failed: {r.stderr}")
    return r


def cli_json(*args):
    return json.loads(cli(*args, "--json").stdout)


@pytest.fixture(autouse=True)
def in_root(monkeypatch):
    """Relative model paths (as the command is given them) resolve from the repository."""
    monkeypatch.chdir(ROOT)


@pytest.fixture(scope="session")
def hawkmoth():
    import flapbody
    os.chdir(ROOT)
    return flapbody.Model(HAWKMOTH)
