#!/usr/bin/env python3
"""Figures of `flapbody report` (docs/REPORT.md), drawn from the data file the C++ writes.

    python3 scripts/report_figures.py DIR/report_figures_data.json DIR

draws, as DIR/NAME.png and DIR/NAME.svg:
  figure1_A63          pitch stiffness A_63 against alpha_m (the paper's Figure 1)
  figure2_A66          pitch damping A_66 against alpha_m (the paper's Figure 2)
  figure3_eigenvalues  eigenvalues of the averaged systems on the s-plane (Figure 3)
  figure3_multipliers  the same as multipliers exp(lambda T), with the unit circle
  hover_time_history   phi, eta, theta, z and lift of a simulated hover
  perturbed_hover      averaged against full trajectories of a perturbed hover, at t = nT
and lists what it drew in DIR/report_figures_manifest.json. A figure whose data is absent
(for example no alpha_m sweep, no Floquet analysis in this build) is skipped and listed with
the reason. Each file is written under a temporary name and renamed, so an interrupted run
leaves no partial image. Every number plotted comes from the data file; nothing is computed
here beyond exp(lambda T) already given and unit conversions done by the C++.
"""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

plt.rcParams["svg.hashsalt"] = "flapbody-report"

# Series styles, one per method key of the data file.
STYLE = {
    "series_one_sided": dict(color="tab:blue", marker="", linestyle="-"),
    "series_smoothed": dict(color="tab:purple", marker="v", linestyle=""),
    "exact": dict(color="tab:red", marker="o", linestyle="--"),
    "second_order": dict(color="tab:green", marker="s", linestyle=":"),
    "third_order": dict(color="tab:olive", marker="D", linestyle=":"),
    "second_order_exact": dict(color="tab:brown", marker="^", linestyle=":"),
    "third_order_exact": dict(color="tab:pink", marker="P", linestyle=":"),
    "floquet": dict(color="black", marker="x", linestyle="-."),
}


def save(fig, out_dir, name, drawn):
    for ext in ("png", "svg"):
        final = os.path.join(out_dir, name + "." + ext)
        tmp = os.path.join(out_dir, "." + name + ".tmp." + ext)
        # No date in the SVG and a fixed id salt: the same data gives the same files.
        meta = {"Date": None} if ext == "svg" else None
        fig.savefig(tmp, format=ext, dpi=130 if ext == "png" else None, bbox_inches="tight",
                    metadata=meta)
        os.replace(tmp, final)
    plt.close(fig)
    drawn.append(name)


def sweep_figure(data, key, ylabel, title, name, out_dir, drawn, skipped):
    sweeps = data.get("alpha_sweeps") or []
    if not sweeps:
        skipped.append({"name": name, "reason": "no alpha_m sweep in the data"})
        return
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for s in sweeps:
        pts = [p for p in s["points"] if p.get("ok")]
        if not pts:
            continue
        x = [p["alpha_m_deg"] for p in pts]
        y = [p[key] for p in pts]
        st = STYLE.get(s["method"], dict(marker=".", linestyle="-"))
        ax.plot(x, y, label=s.get("label", s["method"]), **st)
        err = [p.get(key + "_error", 0.0) for p in pts]
        if any(e > 0 for e in err) and st.get("marker"):
            ax.errorbar(x, y, yerr=err, fmt="none", ecolor=st.get("color"), capsize=2)
    ax.axhline(0.0, color="0.6", linewidth=0.8)
    ax.set_xlabel("mean angle of attack alpha_m [deg]")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.set_xlim(0, 90)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, out_dir, name, drawn)


def eigen_figures(data, out_dir, drawn, skipped):
    sets = data.get("eigenvalues") or []
    if not sets:
        skipped.append({"name": "figure3_eigenvalues", "reason": "no eigenvalues in the data"})
        return
    T = data["period_s"]
    # s-plane: the smoothed series (eigenvalues of order -1e3..-1e4 1/s) would squash the
    # others; it is shown in the multiplier plane only.
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    for s in sets:
        if s["method"] == "series_smoothed":
            continue
        ev = s["eigenvalues"]
        st = STYLE.get(s["method"], dict(marker="o"))
        ax.plot([e[0] for e in ev], [e[1] for e in ev], linestyle="", marker=st["marker"] or "+",
                color=st.get("color"), markersize=8, fillstyle="none", label=s["label"])
    ax.axvline(0.0, color="0.5", linewidth=0.8)
    ax.axhline(0.0, color="0.5", linewidth=0.8)
    for sign in (1, -1):
        ax.axhline(sign * math.pi / T, color="0.7", linewidth=0.8, linestyle=":")
    ax.set_xlabel("Re lambda [1/s]")
    ax.set_ylabel("Im lambda [1/s]")
    ax.set_title("Averaged eigenvalues (s-plane; dotted: Im = +-pi/T)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, out_dir, "figure3_eigenvalues", drawn)

    fig, ax = plt.subplots(figsize=(5.6, 5.6))
    t = [2 * math.pi * k / 360 for k in range(361)]
    ax.plot([math.cos(a) for a in t], [math.sin(a) for a in t], color="0.5", linewidth=0.8)
    for s in sets:
        # exp(lambda T) beyond the double range is null in the data: it is off the plot.
        mu = [m for m in s["multipliers"] if m[0] is not None and m[1] is not None]
        st = STYLE.get(s["method"], dict(marker="o"))
        ax.plot([m[0] for m in mu], [m[1] for m in mu], linestyle="", marker=st["marker"] or "+",
                color=st.get("color"), markersize=8, fillstyle="none", label=s["label"])
    ax.set_aspect("equal")
    ax.set_xlabel("Re mu")
    ax.set_ylabel("Im mu")
    ax.set_title("Multipliers exp(lambda T) over one wingbeat")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="lower left")
    save(fig, out_dir, "figure3_multipliers", drawn)


def hover_figure(data, out_dir, drawn, skipped):
    h = data.get("hover")
    if not h:
        skipped.append({"name": "hover_time_history", "reason": "no hover simulation in the data"})
        return
    t_ms = [1e3 * t for t in h["time_s"]]
    rows = [("phi_deg", "phi [deg]"), ("eta_deg", "eta [deg]"), ("theta_deg", "theta [deg]"),
            ("z_mm", "z [mm]"), ("lift_N", "lift [N]")]
    rows = [r for r in rows if r[0] in h and len(h[r[0]]) == len(t_ms)]
    # Without wings (no flap joint) there is no aerodynamic force to set against the weight.
    wings = bool(h.get("flap_joint"))
    if not wings:
        rows = [r for r in rows if r[0] != "lift_N"]
    fig, axes = plt.subplots(len(rows), 1, sharex=True, figsize=(6.4, 1.6 * len(rows) + 0.6))
    for ax, (key, label) in zip(axes, rows):
        ax.plot(t_ms, h[key], color="tab:blue", linewidth=1.0)
        if key == "lift_N":
            ax.axhline(h["weight_N"], color="tab:red", linestyle="--", linewidth=0.8,
                       label="weight")
            ax.legend(fontsize=7, loc="upper right")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    T_ms = 1e3 * h["period_s"]
    n = int(round(t_ms[-1] / T_ms)) if T_ms > 0 else 0
    for ax in axes:
        for k in range(1, n + 1):
            ax.axvline(k * T_ms, color="0.8", linewidth=0.6)
    axes[-1].set_xlabel("time [ms]")
    axes[0].set_title("Simulated hover (free model at the averaged trim torque)" if wings else
                      "Simulation (free model at the averaged equilibrium's input)")
    save(fig, out_dir, "hover_time_history", drawn)


def perturbed_figure(data, out_dir, drawn, skipped):
    p = data.get("perturbed")
    if not p:
        skipped.append({"name": "perturbed_hover", "reason": "no perturbed hover in the data"})
        return
    t_ms = [1e3 * t for t in p["time_s"]]
    T_ms = 1e3 * p["period_s"]
    coords = p["coordinates"]
    fig, axes = plt.subplots(len(coords), 1, sharex=True, figsize=(6.4, 2.2 * len(coords) + 0.6))
    if len(coords) == 1:
        axes = [axes]
    for ax, c in zip(axes, coords):
        n = range(len(c["full_at_nT"]))
        ax.plot(t_ms, c["full"], color="tab:blue", linewidth=0.9, label="full simulation")
        ax.plot([k * T_ms for k in n], c["full_at_nT"], "o", color="tab:blue",
                label="full at t = nT")
        ax.plot([k * T_ms for k in n], c["averaged_at_nT"], "s", color="tab:red",
                fillstyle="none", markersize=8, label="averaged at t = nT")
        ax.set_ylabel("%s [%s]" % (c["name"], c["unit"]))
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize=7)
    axes[-1].set_xlabel("time [ms]")
    axes[0].set_title("Perturbed hover: averaged against full, stroboscopically")
    save(fig, out_dir, "perturbed_hover", drawn)


def main(argv):
    if len(argv) != 3:
        sys.stderr.write("usage: report_figures.py DATA.json OUT_DIR\n")
        return 2
    with open(argv[1]) as f:
        data = json.load(f)
    out_dir = argv[2]
    drawn, skipped = [], []
    sweep_figure(data, "A63", "A_63 [1/s^2]", "Pitch stiffness A_63 against alpha_m",
                 "figure1_A63", out_dir, drawn, skipped)
    sweep_figure(data, "A66", "A_66 [1/s]", "Pitch damping A_66 against alpha_m",
                 "figure2_A66", out_dir, drawn, skipped)
    eigen_figures(data, out_dir, drawn, skipped)
    hover_figure(data, out_dir, drawn, skipped)
    perturbed_figure(data, out_dir, drawn, skipped)
    manifest = {
        "figures": [{"name": n, "files": [n + ".png", n + ".svg"]} for n in drawn],
        "skipped": skipped,
        "matplotlib": matplotlib.__version__,
    }
    tmp = os.path.join(out_dir, ".report_figures_manifest.tmp")
    with open(tmp, "w") as f:
        json.dump(manifest, f, indent=1)
    os.replace(tmp, os.path.join(out_dir, "report_figures_manifest.json"))
    for s in skipped:
        sys.stderr.write("report_figures: skipped %s: %s\n" % (s["name"], s["reason"]))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
