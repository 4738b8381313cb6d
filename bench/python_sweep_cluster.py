"""A 91-point alpha_m series sweep on a two-worker LocalCluster against `flapbody sweep --jobs 2`
(docs/PERFORMANCE.md, "Python"): wall time of each, the cluster started beforehand (its start
is printed apart), journals compared line for line.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_sweep_cluster.py [--steps 91]
"""
import argparse
import json
import os
import subprocess
import tempfile
import time

import numpy as np
from dask.distributed import Client, LocalCluster

import flapbody


def sorted_lines(path):
    with open(path) as f:
        return sorted(f.read().splitlines(), key=lambda line: json.loads(line)["index"])


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--steps", type=int, default=91)
    p.add_argument("--model", default="urdf/hawkmoth.urdf")
    p.add_argument("--exe", default="build/apps/flapbody")
    a = p.parse_args()
    tmp = tempfile.mkdtemp()
    cli_journal, dask_journal = os.path.join(tmp, "cli.jsonl"), os.path.join(tmp, "dask.jsonl")

    t0 = time.perf_counter()
    subprocess.run([a.exe, "sweep", a.model, "--param", "alpha_m", "--from", "0", "--to", "90",
                    "--steps", str(a.steps), "--method", "series", "--jobs", "2", "--out",
                    cli_journal], check=True, capture_output=True)
    cli_wall = time.perf_counter() - t0

    t0 = time.perf_counter()
    with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        client.run(lambda: __import__("flapbody"))
        start = time.perf_counter() - t0
        t0 = time.perf_counter()
        flapbody.sweep(a.model, "alpha_m", np.linspace(0, 90, a.steps), client=client,
                       journal=dask_journal, method="series")
        dask_wall = time.perf_counter() - t0
    same = sorted_lines(cli_journal) == sorted_lines(dask_journal)
    print(f"{a.steps} points: CLI --jobs 2 {cli_wall:.2f} s, LocalCluster 2x1 {dask_wall:.2f} s "
          f"(ratio {dask_wall / cli_wall:.2f}; cluster start {start:.2f} s); "
          f"journals equal: {same}")


if __name__ == "__main__":
    main()
