"""Hover analysis of the shipped hawkmoth: Floquet multipliers of the periodic orbit against
the first-order averaged eigenvalues, in multiplier space (mu = exp(lambda T)).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/hover_floquet.py \
        --out hover_floquet.png [--steps 200] [--method exact]

Averaging (Hassan & Taha, Part II) replaces the time-periodic flight dynamics by an
autonomous system whose eigenvalues lambda approximate the Floquet exponents; a multiplier of
the orbit's monodromy matrix corresponds to exp(lambda T). The figure puts both on the complex
plane with the unit circle (inside: stable).
"""
import argparse

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import flapbody  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--model", default="urdf/hawkmoth.urdf")
    p.add_argument("--steps", type=int, default=200, help="RK4 steps per period")
    p.add_argument("--method", default="series", choices=["series", "exact"])
    p.add_argument("--out", default="hover_floquet.png")
    a = p.parse_args()

    model = flapbody.Model(a.model)
    floquet = model.floquet(steps=a.steps, compare="none")
    averaged = model.stability(order=1, method=a.method)
    T = floquet.period
    mu = floquet.multipliers
    mu_avg = np.exp(averaged.eigenvalues * T)

    print(f"{a.model}: T = {T:.6g} s, Floquet verdict {floquet.verdict}, "
          f"averaged verdict {averaged.verdict}")
    print(f"{'|mu| Floquet':>14} {'+-':>10} {'|exp(lambda T)|':>16}")
    for m, e, ma in zip(sorted(mu, key=abs, reverse=True), floquet.multiplier_errors,
                        sorted(mu_avg, key=abs, reverse=True)):
        print(f"{abs(m):14.6g} {e:10.2g} {abs(ma):16.6g}")

    fig, ax = plt.subplots(figsize=(5, 5))
    circle = np.exp(1j * np.linspace(0, 2 * np.pi, 361))
    ax.plot(circle.real, circle.imag, color="0.6", lw=0.8, label="|mu| = 1")
    ax.plot(mu.real, mu.imag, "o", mfc="none", ms=9, label="Floquet multipliers")
    ax.plot(mu_avg.real, mu_avg.imag, "x", ms=8,
            label=f"exp(lambda T), averaged ({a.method})")
    ax.set_aspect("equal")
    ax.set_xlabel("Re mu")
    ax.set_ylabel("Im mu")
    ax.set_title(f"{model.info()['name']}: hover stability")
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
