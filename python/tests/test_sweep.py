"""flapbody.sweep: the command's journal, line for line, serially, on a LocalCluster, and
after a killed driver or a killed worker."""
import json
import os
import signal
import subprocess
import sys

import numpy as np
import pytest

import flapbody
from conftest import HAWKMOTH, ROOT, cli

# alpha_m from 20 to 60 deg in 5 points, series method: about a tenth of a second a point.
PARAM, VALUES = "alpha_m", np.linspace(20, 60, 5)
CLI_RANGE = ["--param", PARAM, "--from", "20", "--to", "60", "--steps", "5", "--method",
             "series"]


def sorted_lines(path):
    with open(path) as f:
        lines = f.read().splitlines()
    return sorted(lines, key=lambda line: json.loads(line)["index"])


@pytest.fixture(scope="module")
def cli_journal(tmp_path_factory):
    path = str(tmp_path_factory.mktemp("cli") / "cli.jsonl")
    cli("sweep", HAWKMOTH, *CLI_RANGE, "--out", path)
    return path


@pytest.fixture(scope="module")
def cluster_client():
    distributed = pytest.importorskip("dask.distributed")
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=None)
    client = distributed.Client(cluster)
    yield client
    client.close()
    cluster.close()


def test_serial_sweep_writes_the_commands_journal(tmp_path, cli_journal):
    path = str(tmp_path / "py.jsonl")
    table = flapbody.sweep(HAWKMOTH, PARAM, VALUES, journal=path, method="series")
    assert sorted_lines(path) == sorted_lines(cli_journal)
    assert list(table["index"]) == list(range(5))
    np.testing.assert_array_equal(table["value"], VALUES)
    lines = flapbody.read_journal(path)
    assert list(table["U_trim"]) == [d.get("U_trim", np.nan) for d in lines] or \
        np.array_equal(table["U_trim"], [d.get("U_trim", np.nan) for d in lines], equal_nan=True)
    # The command resumes the Python journal and finds nothing to do.
    r = cli("sweep", HAWKMOTH, *CLI_RANGE, "--out", path, "--resume", "--json")
    assert json.loads(r.stdout)["computed"] == 0


def test_cluster_sweep_equals_the_serial_one_line_for_line(tmp_path, cli_journal,
                                                          cluster_client):
    path = str(tmp_path / "cluster.jsonl")
    flapbody.sweep(HAWKMOTH, PARAM, VALUES, journal=path, method="series",
                   client=cluster_client)
    assert sorted_lines(path) == sorted_lines(cli_journal)


def test_python_resumes_a_command_shard(tmp_path, cli_journal):
    path = str(tmp_path / "shard.jsonl")
    cli("sweep", HAWKMOTH, *CLI_RANGE, "--out", path, "--shard", "1/2")
    assert len(sorted_lines(path)) == 3
    with pytest.raises(FileExistsError, match="resume=True"):
        flapbody.sweep(HAWKMOTH, PARAM, VALUES, journal=path, method="series")
    flapbody.sweep(HAWKMOTH, PARAM, VALUES, journal=path, method="series", resume=True)
    assert sorted_lines(path) == sorted_lines(cli_journal)


DRIVER = """
import sys, numpy, flapbody
flapbody.sweep(sys.argv[1], "alpha_m", numpy.linspace(20, 60, 5), journal=sys.argv[2],
               method="series", progress=lambda line: print(line, flush=True))
"""


def test_a_killed_driver_resumes_losing_and_repeating_nothing(tmp_path, cli_journal):
    path = str(tmp_path / "killed.jsonl")
    p = subprocess.Popen([sys.executable, "-c", DRIVER, HAWKMOTH, path], cwd=ROOT,
                         stdout=subprocess.PIPE, text=True, env=os.environ.copy())
    for line in p.stdout:  # kill after the second point is in the journal
        if line.startswith("sweep: 2/"):
            break
    p.send_signal(signal.SIGKILL)
    p.wait()
    p.stdout.close()
    done = sorted_lines(path)
    assert 2 <= len(done) < 5
    flapbody.sweep(HAWKMOTH, PARAM, VALUES, journal=path, method="series", resume=True)
    with open(path) as f:
        indices = [json.loads(line)["index"] for line in f]
    assert sorted(indices) == list(range(5))  # every point, once
    assert sorted_lines(path) == sorted_lines(cli_journal)


def test_a_killed_worker_still_completes_every_point_once(tmp_path, cluster_client):
    values = np.linspace(20, 60, 9)
    serial = str(tmp_path / "serial.jsonl")
    flapbody.sweep(HAWKMOTH, PARAM, values, journal=serial, method="series")
    path = str(tmp_path / "worker.jsonl")
    pids = list(cluster_client.run(os.getpid).values())
    killed = []

    def kill_one(line):
        if not killed and line.startswith("sweep: 2/"):
            os.kill(pids[0], signal.SIGKILL)
            killed.append(pids[0])

    flapbody.sweep(HAWKMOTH, PARAM, values, journal=path, method="series",
                   client=cluster_client, progress=kill_one)
    assert killed
    with open(path) as f:
        indices = [json.loads(line)["index"] for line in f]
    assert sorted(indices) == list(range(9))
    assert sorted_lines(path) == sorted_lines(serial)


def test_bad_sweep_arguments(tmp_path):
    with pytest.raises(ValueError, match="param='wingspan'"):
        flapbody.sweep(HAWKMOTH, "wingspan", VALUES, journal=None)
    with pytest.raises(ValueError, match="equally spaced"):
        flapbody.sweep(HAWKMOTH, PARAM, [20, 30, 60], journal=None)
    with pytest.raises(ValueError, match="analyses: unknown analysis 'bode'"):
        flapbody.sweep(HAWKMOTH, PARAM, VALUES, analyses=["bode"], journal=None)
    with pytest.raises(FileNotFoundError, match="model="):
        flapbody.sweep("no/such.urdf", PARAM, VALUES, journal=None)


def test_floquet_analysis_lines_equal_the_commands(tmp_path):
    cli_path, py_path = str(tmp_path / "cli.jsonl"), str(tmp_path / "py.jsonl")
    cli("sweep", HAWKMOTH, "--param", PARAM, "--from", "25", "--to", "35", "--steps", "2",
        "--method", "series", "--floquet", "--out", cli_path)
    t = flapbody.sweep(HAWKMOTH, PARAM, [25, 35], analyses=["stability", "floquet"],
                       journal=py_path, method="series")
    assert sorted_lines(py_path) == sorted_lines(cli_path)
    lines = flapbody.read_journal(py_path)
    np.testing.assert_array_equal(t["leading_modulus"],
                                  [d["floquet"]["leading_modulus"] for d in lines])
