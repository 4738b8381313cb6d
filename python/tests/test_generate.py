"""generate(): the command's URDF, from a dict or a file."""
import json
import os

import pytest

import flapbody
from conftest import cli

MORPHOLOGY = "urdf/morphology/hawkmoth.json"


def test_generate_from_dict_and_file_equals_the_command(tmp_path):
    out = os.path.join(tmp_path, "cli.urdf")
    cli("generate", MORPHOLOGY, "-o", out)
    with open(out) as f:
        expected = f.read()
    with open(MORPHOLOGY) as f:
        morphology = json.load(f)
    assert flapbody.generate(morphology) == expected
    written = flapbody.generate(MORPHOLOGY, out=os.path.join(tmp_path, "py.urdf"))
    with open(written) as f:
        assert f.read() == expected
    m = flapbody.Model(written)
    assert m.info()["name"] == flapbody.Model(out).info()["name"]


def test_generate_refuses_a_bad_morphology(tmp_path):
    with open(MORPHOLOGY) as f:
        morphology = json.load(f)
    morphology["wing"]["r2_hat"]["value"] = 0.6
    bad = os.path.join(tmp_path, "bad.json")
    with open(bad, "w") as f:
        json.dump(morphology, f)
    r = cli("generate", bad, "-o", os.path.join(tmp_path, "x.urdf"), check=False)
    assert r.returncode == 1
    with pytest.raises(Exception) as e:
        flapbody.generate(bad)
    assert r.stderr.strip() == "flapbody: error: " + str(e.value)
    with pytest.raises(FileNotFoundError, match="morphology="):
        flapbody.generate("no/such.json")
