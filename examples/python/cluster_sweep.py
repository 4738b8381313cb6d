"""A small alpha_m sweep of the hawkmoth on a two-worker Dask LocalCluster: the trim torque and
the largest real part of the averaged eigenvalues against the mean angle of attack.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/cluster_sweep.py \
        --points 16 --journal alpha_m.jsonl --out alpha_m.png

Each point is a Dask task; the journal is `flapbody sweep`'s (docs/SWEEP.md), so running the
script again with --resume computes only the missing points, and
`flapbody sweep urdf/hawkmoth.urdf --param alpha_m --from 10 --to 80 --steps 16
--method series --out alpha_m.jsonl --resume` accepts the same file.
"""
import argparse

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from dask.distributed import Client, LocalCluster  # noqa: E402

import flapbody  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--model", default="urdf/hawkmoth.urdf")
    p.add_argument("--points", type=int, default=16)
    p.add_argument("--journal", default="alpha_m.jsonl")
    p.add_argument("--resume", action="store_true")
    p.add_argument("--out", default="alpha_m.png")
    a = p.parse_args()

    values = np.linspace(10, 80, a.points)
    with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        t = flapbody.sweep(a.model, "alpha_m", values, client=client, journal=a.journal,
                           resume=a.resume, method="series")
    ok = t["status"] == "ok"
    print(f"{ok.sum()} of {len(t)} points trimmed; journal {a.journal}")
    for row in t:
        print(f"alpha_m {row['value']:6.2f} deg  U_trim {row['U_trim']:.5g} N m  "
              f"max Re(lambda) {row['max_real_eigenvalue']:.5g}  {row['verdict']}")

    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(5, 5))
    top.plot(t["value"][ok], t["U_trim"][ok] * 1e3, "o-")
    top.set_ylabel("U_trim [mN m]")
    bottom.plot(t["value"][ok], t["max_real_eigenvalue"][ok], "o-")
    bottom.axhline(0, color="0.6", lw=0.8)
    bottom.set_ylabel("max Re(lambda) [1/s]")
    bottom.set_xlabel("alpha_m [deg]")
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
