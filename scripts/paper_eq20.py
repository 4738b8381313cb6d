#!/usr/bin/env python3
"""The paper's eq. 20 and eq. 24 set against closed forms and flapbody (docs/AVERAGING_HAWKMOTH.md,
"The paper's closed forms evaluated").

    /usr/bin/python3 scripts/paper_eq20.py [--flapbody EXE] [--model URDF] [--check] [--derive]
                                           [--wing-mass-factors 1,0.5,0.25]

Prints, per entry of the first-order Jacobian in the paper's coordinates (z, phi, theta, w,
phi-dot, theta-dot):
  - the paper's number (eq. 24) and its printed closed form (eq. 20) evaluated with the model's
    parameters (sources below; the paper's n from its printed factor 23/2 = 2n/pi);
  - the closed form of this model's smoothed series with the body coupling dropped, (P2)-(P7)
    of the docs, at the paper's trim torque;
  - flapbody: exact pullback, one-sided series, smoothed series at the default n (all three at
    the model's own trim torque, the smoothed one at the exact trim's U: it does not trim), and
    the smoothed series of the same model with the wing's centre of mass moved onto the pitch
    axis and its product of inertia removed (no body coupling at hover: b = M^-1 B has no body
    components there).

Every parameter comes from `flapbody info --json` (C_La, I_kl, I_F, m_v, omega, the links' mass
properties) or from the model file (gravity, air density, pitch axis, velocity and force points,
their defaults of docs/theory/MODEL.md §5 when absent); nothing is typed in except the paper's
printed numbers and coefficients.

An independent re-computation of the smoothed series on jets (scripts/smoothed_series_jets.py)
is compared with flapbody's entry by entry, and repeated with one ingredient of the body coupling
changed at a time (the paper's pitch equation, Y not smoothed, ...).

--check: exit 1 when the re-computation, or a closed form that holds exactly for the decoupled
variant (the exact pullback's and the one-sided series' (A14), (A15); the smoothed series' (A13),
(P3), (P4), (P7)), disagrees with flapbody's value by more than flapbody's own error estimate
(plus 1e-9 of the entry, or of its row where the closed form is zero, for rounding).
--derive: re-derive (P2)-(P7) symbolically (sympy, a few minutes) and compare with the coded forms.
--wing-mass-factors: the smoothed series with the wings' mass and inertia scaled (the paper's
wing-mass limit at a fixed flap-rate amplitude). Progress goes to stderr, the tables to stdout.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import smoothed_series_jets as jets  # noqa: E402

FLAPBODY_NS = "https://flapbody.github.io/urdf-extension/1"
ET.register_namespace("flapbody", FLAPBODY_NS)  # flapbody reads its elements under this prefix
# Paper eq. 24, A_1st (1-based (row, column) in the paper's coordinates).
PAPER_A1 = {(4, 4): -6419.27, (5, 3): -616.406, (5, 5): -9.57, (6, 2): 6046.32,
            (6, 3): -133.992, (6, 5): -26053.9, (6, 6): -607.518}
PAPER_EIGENVALUES = [-6419.27, -554.009, -204.819, 141.508, 0.232108]
PAPER_TWO_N_OVER_PI = 23.0 / 2.0  # the printed -23/2 of A_44 is 2n/pi (AVERAGING.md §5.5)
ENTRIES = [(4, 4), (5, 3), (5, 5), (5, 2), (5, 6), (6, 2), (6, 3), (6, 5), (6, 6)]


def log(msg):
    print("paper_eq20: " + msg, file=sys.stderr, flush=True)


def run_json(exe, args):
    log(" ".join(["flapbody"] + args))
    out = subprocess.run([exe] + args + ["--json"], capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit("paper_eq20: flapbody %s failed (exit %d): %s" %
                 (" ".join(args), out.returncode, out.stderr.strip()))
    return json.loads(out.stdout)


def model_parameters(exe, model):
    """Every parameter the closed forms need, with where it comes from."""
    info = run_json(exe, ["info", model])
    root = ET.parse(model).getroot()
    ns = {"fb": FLAPBODY_NS}
    env = root.find("fb:environment", ns)
    wing = root.find("fb:wing", ns)
    links = {l["name"]: l for l in info["links"]}
    wing_link = links[wing.get("link")]
    body = [l for l in info["links"] if l["name"] == "body"][0]
    wings = [links[w.get("link")] for w in root.findall("fb:wing", ns)]
    P = {k: info[k] for k in ["C_La", "I_11", "I_12", "I_13", "I_21", "I_22", "I_31", "I_F",
                                "m_v", "omega", "k_L", "U_trim_eq19", "flap_rate_amplitude"]}
    P["g"] = float(env.get("gravity")) if env is not None else 9.81
    P["rho"] = float(env.get("air_density")) if env is not None else 1.225
    P["alpha_m"] = math.radians(info["alpha_m_deg"])
    P["x0"] = float(wing.get("pitch_axis", 0.25))
    P["a"] = float(wing.get("velocity_point", 0.75))
    P["p"] = float(wing.get("force_point", 0.25))
    P["m_w"] = wing_link["mass"]
    P["r_cg"] = wing_link["com"][1]
    P["I_yb"] = body["inertia_xx_yy_zz_xy_xz_yz"][1]
    # Pitch inertia at hover: the body's plus each wing's about the body y axis through the
    # hinge (= the span axis y_W at phi = 0, invariant under the wing pitch rotation).
    P["I_theta"] = P["I_yb"] + sum(
        l["inertia_xx_yy_zz_xy_xz_yz"][1] + l["mass"] * (l["com"][0] ** 2 + l["com"][2] ** 2)
        for l in wings)
    P["c_bar"] = info["wings"][0]["area"] / info["wings"][0]["length"]
    P["d_hat"] = 0.5 - P["x0"]  # hinge line to the plate's centre-of-mass line, in chords
    # The paper's k: its hinge line's distance behind the leading edge (a length). The
    # equivalent of flapbody's hinge at x0 c(r) in the strip integrals: k I_11 = x0 I_12.
    P["k"] = P["x0"] * P["I_12"] / P["I_11"]
    # For the independent re-computation (scripts/smoothed_series_jets.py): one wing's plate.
    xx, yy, zz, xy, xz, yz = wing_link["inertia_xx_yy_zz_xy_xz_yz"]
    P["wing_com"] = list(wing_link["com"])
    P["wing_inertia"] = [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]
    P["m_b"] = body["mass"]
    P["lambda"], P["gamma"] = info["wings"][0]["lambda"], info["wings"][0]["gamma"]
    P["R"] = info["wings"][0]["length"]
    P["sources"] = {
        "C_La, I_kl, I_F, m_v, omega, k_L, U_trim_eq19": "flapbody info --json",
        "m_w, r_cg, I_yb, I_theta": "flapbody info --json (links' mass properties)",
        "g, rho": "model file <flapbody:environment>",
        "x0, a, p": "model file <flapbody:wing> (defaults 0.25, 0.75, 0.25: MODEL.md §4.3, §5)",
        "c_bar = S/R, d_hat = 1/2 - x0, k = x0 I_12/I_11": "derived (MODEL.md §4.4; paper App. A)",
    }
    return P


def paper_printed(P):
    """The paper's eq. 20 entries as printed, with 2n/pi = 23/2 as printed."""
    g, mv, mw, rcg, Iyb = P["g"], P["m_v"], P["m_w"], P["r_cg"], P["I_yb"]
    s, c = math.sin(P["alpha_m"]), math.cos(P["alpha_m"])
    I11, I12, I13, I21, I22, I31 = (P[k] for k in ["I_11", "I_12", "I_13", "I_21", "I_22", "I_31"])
    k, t = P["k"], PAPER_TWO_N_OVER_PI
    return {
        (4, 4): g * c / (I21 * s) * (-t * I11 + 4 * t * mw * P["c_bar"] * P["d_hat"] / Iyb *
                                     (0.75 * I12 - k * I11)),
        # Printed "-2 g m_v m_w r_cg": units kg^2 m^2 s^-2, not 1/s^2; evaluated as printed.
        (5, 3): -2 * g * mv * mw * rcg,
        # Printed "-rho C_La sin^2 I_21 / I_F": units 1/m, not 1/s; evaluated as printed.
        (5, 5): -P["rho"] * P["C_La"] * s * s * I21 / P["I_F"],
        (5, 2): 0.0, (5, 6): 0.0,
        (6, 2): 2 * g * mv * I31 / (Iyb * I21),
        (6, 3): -2 * g * mw * rcg / (Iyb * I21 * s) * (0.75 * I12 - k * I11),
        (6, 5): -6 * t * g * mv / (Iyb * I21 * c) * (0.75 * I22 - k * I21),
        (6, 6): -2 * t * g * mv * math.pi / (8 * Iyb * I21 * P["C_La"] * c) *
                (4 * k * I12 - 4 * k * k * I11 - 0.75 * I13),
    }


def paper_readings(P):
    """Other readings of the printed entries that locate the paper's numbers (docs table)."""
    pr = paper_printed(P)
    n = PAPER_TWO_N_OVER_PI * math.pi / 2
    s, c = math.sin(P["alpha_m"]), math.cos(P["alpha_m"])
    g, mv, Iyb, I11, I12, I13, I21, I22 = (P[k] for k in ["g", "m_v", "I_yb", "I_11", "I_12",
                                                           "I_13", "I_21", "I_22"])
    t = PAPER_TWO_N_OVER_PI
    # k for which the printed form gives the paper's number (linear in k; A_66 quadratic).
    k44 = (0.75 * I12 - (PAPER_A1[(4, 4)] * I21 * s / (g * c) + t * I11) * Iyb /
           (4 * t * P["m_w"] * P["c_bar"] * P["d_hat"])) / I11
    k63 = (0.75 * I12 - PAPER_A1[(6, 3)] * Iyb * I21 * s / (-2 * g * P["m_w"] * P["r_cg"])) / I11
    k65 = (0.75 * I22 - PAPER_A1[(6, 5)] * Iyb * I21 * c / (-6 * t * g * mv)) / I21
    f66 = -2 * t * g * mv * math.pi / (8 * Iyb * I21 * P["C_La"] * c)
    k66 = np.roots([-4 * I11 * f66, 4 * I12 * f66, -0.75 * I13 * f66 - PAPER_A1[(6, 6)]])
    a66_min = f66 * (I12 ** 2 / I11 - 0.75 * I13)  # the printed form's extreme over k
    return [
        ("A_44", "printed, m_w -> 0 (= (A13) at the paper's n)", -t * g * c / s * I11 / I21),
        ("A_44", "k that reproduces the paper's number [m]", k44),
        ("A_55", "(P3) at the paper's n (smoothed series, this model)",
         -(6 * n / math.pi) * g * mv * s / c * P["I_31"] / (I21 * P["I_F"])),
        ("A_62", "printed / 2 (= (P5) with I_yb for I_theta)", pr[(6, 2)] / 2),
        ("A_63", "k that reproduces the paper's number [m]", k63),
        ("A_65", "printed / 2 (= (P6) with p - x0 -> 3/4 - k, I_yb for I_theta)", pr[(6, 5)] / 2),
        ("A_65", "k that reproduces the paper's number with the printed 69 [m]", k65),
        ("A_66", "k that reproduces the paper's number [m] (complex: unreachable)",
         complex(k66[0])),
        ("A_66", "extreme of the printed form over all k", a66_min),
    ]


def decoupled_smoothed(P, n, amp):
    """(P2)-(P7): smoothed series, b = e_phi / I_F per wing pair, flap-rate amplitude amp."""
    rho, C, s, c = P["rho"], P["C_La"], math.sin(P["alpha_m"]), math.cos(P["alpha_m"])
    x0, a, p, IF, Ith = P["x0"], P["a"], P["p"], P["I_F"], P["I_theta"]
    q = n * rho * C * amp ** 2 / (2 * math.pi)
    return {
        (4, 4): -q * c * c * P["I_11"] / P["m_v"],
        (5, 3): 0.0, (5, 2): 0.0, (6, 3): 0.0,
        (5, 5): -3 * q * s * s * P["I_31"] / IF,
        (5, 6): -q * (a - x0) * (1 + s * s) * s * P["I_22"] / IF,
        (6, 2): rho * C * s * c * P["I_31"] * amp ** 2 / (4 * Ith),
        (6, 5): -3 * q * (p - x0) * s * P["I_22"] / Ith,
        (6, 6): -q * (a - x0) * (p - x0) * (1 + s * s) * P["I_13"] / Ith,
    }


def exact_decoupled(P, amp):
    """(A14), (A15) at flap-rate amplitude amp (exact pullback, body coupling dropped)."""
    s, c = math.sin(P["alpha_m"]), math.cos(P["alpha_m"])
    k = P["rho"] * P["C_La"] * amp / math.pi
    return {(4, 4): -k * c * c * P["I_11"] / P["m_v"],
            (5, 5): -2 * k * s * s * P["I_31"] / P["I_F"]}


def amplitude(P, U):
    return U * (2.0 / P["I_F"]) / P["omega"]  # U per wing on half of I_F


def entry(res, ij, err=False):
    key = "A_symmetric_error" if err else "A_symmetric"
    return res[key][ij[0] - 1][ij[1] - 1]


def variant_model(model, path):
    """The model with each wing's centre of mass moved onto the pitch axis (x = z = 0 in W) and
    its product of inertia removed: the mass matrix is diagonal at hover on both branches."""
    tree = ET.parse(model)
    ns = "{%s}" % FLAPBODY_NS
    wing_links = {w.get("link") for w in tree.getroot().iter(ns + "wing")}
    for link in tree.getroot().iter("link"):
        if link.get("name") in wing_links:
            inertial = link.find("inertial")
            xyz = inertial.find("origin").get("xyz").split()
            inertial.find("origin").set("xyz", "0 %s 0" % xyz[1])
            inertia = inertial.find("inertia")
            for key in ["ixy", "ixz", "iyz"]:
                inertia.set(key, "0")
    tree.write(path)


def scaled_wing_model(model, path, factor):
    """The model with each wing's mass and inertia scaled by factor (same planform, same
    centre of mass): the paper's wing-mass limit m_w -> 0 taken at a fixed flap-rate amplitude."""
    tree = ET.parse(model)
    wing_links = {w.get("link") for w in tree.getroot().iter("{%s}wing" % FLAPBODY_NS)}
    for link in tree.getroot().iter("link"):
        if link.get("name") in wing_links:
            inertial = link.find("inertial")
            mass = inertial.find("mass")
            mass.set("value", repr(float(mass.get("value")) * factor))
            inertia = inertial.find("inertia")
            for key, value in inertia.attrib.items():
                inertia.set(key, repr(float(value) * factor))
    tree.write(path)


def wing_mass_scan(exe, model, factors):
    """Smoothed-series entries at each model's eq.-19 torque against the wing-mass factor."""
    print("\nWing mass and inertia scaled (smoothed series at each model's eq.-19 torque, "
          "default n):")
    print("| factor | " + " | ".join("A_%d%d" % ij for ij in ENTRIES) + " | largest eigenvalue |")
    print("|" + "---|" * (len(ENTRIES) + 2))
    with tempfile.TemporaryDirectory() as tmp:
        for factor in factors:
            path = os.path.join(tmp, "wing_mass_%g.urdf" % factor)
            scaled_wing_model(model, path, factor)
            U = run_json(exe, ["info", path])["U_trim_eq19"]
            res = run_json(exe, ["stability", path, "--method", "series", "--smoothing",
                                 "smoothed", "--U", repr(U)])
            top = max(e[0] for e in res["eigenvalues_symmetric"])
            print("| %g | " % factor + " | ".join(fmt(entry(res, ij)) for ij in ENTRIES) +
                  " | %s |" % fmt(top))


def paper_eigenvalues():
    A = np.zeros((6, 6))
    A[0, 3] = A[1, 4] = A[2, 5] = 1.0
    for (i, j), v in PAPER_A1.items():
        A[i - 1, j - 1] = v
    return A, np.linalg.eigvals(A)


def largest_real(A):
    return max(np.linalg.eigvals(A).real)


def fmt(v):
    return "%.4g" % v if v is not None else "-"


def run_all(exe, model):
    P = model_parameters(exe, model)
    res = {"exact": run_json(exe, ["stability", model]),
           "one-sided": run_json(exe, ["stability", model, "--method", "series"])}
    U = res["exact"]["U_trim"]
    res["smoothed"] = run_json(exe, ["stability", model, "--method", "series", "--smoothing",
                                     "smoothed", "--U", repr(U)])
    with tempfile.TemporaryDirectory() as tmp:
        vpath = os.path.join(tmp, "decoupled_variant.urdf")
        variant_model(model, vpath)
        PV = model_parameters(exe, vpath)
        var = {"exact": run_json(exe, ["stability", vpath]),
               "one-sided": run_json(exe, ["stability", vpath, "--method", "series"]),
               "smoothed": run_json(exe, ["stability", vpath, "--method", "series", "--smoothing",
                                          "smoothed", "--U", repr(PV["U_trim_eq19"])])}
    return P, res, PV, var


def print_table(P, res, var):
    n = res["smoothed"]["n"]
    printed = paper_printed(P)
    closed = decoupled_smoothed(P, n, P["flap_rate_amplitude"])
    print("Parameters (sources: %s)" % "; ".join("%s: %s" % kv for kv in P["sources"].items()))
    for key in ["g", "rho", "C_La", "alpha_m", "m_v", "m_w", "r_cg", "I_yb", "I_theta", "I_F",
                "I_11", "I_12", "I_13", "I_21", "I_22", "I_31", "x0", "a", "p", "k", "c_bar",
                "d_hat", "flap_rate_amplitude"]:
        print("  %-20s %.6g" % (key, P[key]))
    print("  n (flapbody default rule) %.6g s; the paper's 23/2 = 2n/pi gives n = %.6g s"
          % (n, PAPER_TWO_N_OVER_PI * math.pi / 2))
    print()
    cols = ["entry", "paper eq.24", "paper eq.20 eval.", "decoupled smoothed (P)",
            "exact", "one-sided", "smoothed n", "smoothed, no coupling"]
    print("| " + " | ".join(cols) + " |")
    print("|" + "---|" * len(cols))
    for ij in ENTRIES:
        name = "A_%d%d" % ij
        row = [name, fmt(PAPER_A1.get(ij, 0.0)), fmt(printed[ij]), fmt(closed[ij]),
               fmt(entry(res["exact"], ij)), fmt(entry(res["one-sided"], ij)),
               fmt(entry(res["smoothed"], ij)), fmt(entry(var["smoothed"], ij))]
        print("| " + " | ".join(row) + " |")
    print("(decoupled smoothed at the eq.-19 torque; flapbody's smoothed runs at U = %.6g N m per"
          " wing, %.4f x the eq.-19 torque squared)" %
          (res["exact"]["U_trim"], (res["exact"]["U_trim"] / P["U_trim_eq19"]) ** 2))
    print("\nOther readings of the printed entries (flapbody's parameters):")
    for name, what, value in paper_readings(P):
        print("  %s  %-64s %s" % (name, what, ("%.4g" % value) if not isinstance(value, complex)
                                   else "%.4g%+.4gi" % (value.real, value.imag)))
    A, ev = paper_eigenvalues()
    print("\nEigenvalues of the paper's printed A_1st: %s (printed: %s)" %
          (", ".join("%.6g" % e.real for e in sorted(ev, key=lambda e: e.real)),
           ", ".join("%.6g" % e for e in PAPER_EIGENVALUES)))
    print("Largest real part of the paper's matrix with one entry replaced by flapbody's smoothed"
          " value (paper: %.4g):" % largest_real(A))
    for ij in ENTRIES:
        B = A.copy()
        B[ij[0] - 1, ij[1] - 1] = entry(res["smoothed"], ij)
        print("  %s -> %.4g: %.4g" % ("A_%d%d" % ij, B[ij[0] - 1, ij[1] - 1], largest_real(B)))
    for method in ["exact", "one-sided", "smoothed"]:
        e = res[method]["eigenvalues_symmetric"]
        print("flapbody %-9s symmetric eigenvalues: %s" %
              (method, ", ".join("%.4g%+.4gi" % (x[0], x[1]) for x in e)))


def print_variant_eigenvalues(var):
    for method in ["exact", "one-sided", "smoothed"]:
        e = var[method]["eigenvalues_symmetric"]
        print("decoupled variant %-9s symmetric eigenvalues: %s" %
              (method, ", ".join("%.4g%+.4gi" % (x[0], x[1]) for x in e)))


def check_coupled(P, res):
    """The jet re-computation of the smoothed series against flapbody's, entry by entry."""
    sm = res["smoothed"]
    A = jets.smoothed_jacobian(P, sm["evaluated_at"]["U"], P["omega"], sm["n"])
    F, E = np.array(sm["A"]), np.array(sm["A_error"])
    row = np.abs(F).max(axis=1, keepdims=True)
    ratio = np.abs(A - F) / (E + 1e-9 * np.maximum(np.abs(F), row))
    i = np.unravel_index(np.argmax(ratio), ratio.shape)
    ok = ratio.max() <= 1.0
    print("\nIndependent re-computation of the smoothed series (jets, all 64 entries of A): "
          "largest |diff| / (error estimate + rounding) = %.3g at (%d, %d) (jets %.10g, flapbody "
          "%.10g): %s" % (ratio.max(), i[0] + 1, i[1] + 1, A[i], F[i], "ok" if ok else "FAILED"))
    return 0 if ok else 1


def coupled_ablations(P, res):
    """Which ingredient of the body coupling makes each entry (jets, flapbody's U and n)."""
    sm = res["smoothed"]
    U, n = sm["evaluated_at"]["U"], sm["n"]
    xx, yy, zz = (P["wing_inertia"][k][k] for k in range(3))
    on_axis = dict(P, wing_com=[0.0, P["wing_com"][1], 0.0])
    cases = [("full model (= flapbody)", P, ()),
             ("paper's pitch row (eq. 2)", P, ("paper_pitch_row",)),
             ("Y not smoothed", P, ("no_smoothed_Y",)),
             ("no mixed branches", P, ("no_mixed",)),
             ("centre of mass on the axis", on_axis, ()),
             ("and no product of inertia",
              dict(on_axis, wing_inertia=[[xx, 0, 0], [0, yy, 0], [0, 0, zz]]), ())]
    print("\nThe smoothed series with one ingredient changed (jets; U = %.6g N m, n = %.4g s):"
          % (U, n))
    print("| case | " + " | ".join("A_%d%d" % ij for ij in ENTRIES) + " | largest eigenvalue |")
    print("|" + "---|" * (len(ENTRIES) + 2))
    for name, Q, terms in cases:
        S = jets.symmetric_block(jets.smoothed_jacobian(Q, U, P["omega"], n, terms))
        print("| %s | " % name + " | ".join(fmt(S[i - 1, j - 1]) for i, j in ENTRIES) +
              " | %s |" % fmt(max(np.linalg.eigvals(S).real)))
    # Leading term of A_66: the pitch inertia changes with phi through the wing's product of
    # inertia about the hinge, I_xy^o = I_xy - m_w x_cg y_cg (W frame), with the sign of cos(eta).
    ixy_o = P["wing_inertia"][0][1] - P["m_w"] * P["wing_com"][0] * P["wing_com"][1]
    amp = amplitude(P, U)
    lead = 4 * n / math.pi * amp ** 2 * math.cos(P["alpha_m"]) * ixy_o / P["I_theta"]
    print("A_66 leading term (4n/pi) Phi^2 cos(alpha_m) I_xy^o / I_theta = %.4g (I_xy^o = %.4g "
          "kg m^2); flapbody %.4g" % (lead, ixy_o, entry(sm, (6, 6))))


def check(PV, var):
    """Closed forms that hold exactly on the decoupled variant, against flapbody's values."""
    n = var["smoothed"]["n"]
    amp_exact = amplitude(PV, var["exact"]["U_trim"])
    amp_series = amplitude(PV, var["one-sided"]["U_trim"])
    amp_sm = amplitude(PV, PV["U_trim_eq19"])
    closed = decoupled_smoothed(PV, n, amp_sm)
    s, c = math.sin(PV["alpha_m"]), math.cos(PV["alpha_m"])
    a13 = -(2 * n / math.pi) * PV["g"] * c / s * PV["I_11"] / PV["I_21"]
    cases = [("exact A_44 (A14)", var["exact"], (4, 4), exact_decoupled(PV, amp_exact)[(4, 4)]),
             ("exact A_55 (A15)", var["exact"], (5, 5), exact_decoupled(PV, amp_exact)[(5, 5)]),
             ("one-sided A_44 (A14)", var["one-sided"], (4, 4),
              exact_decoupled(PV, amp_series)[(4, 4)]),
             ("one-sided A_55 (A15)", var["one-sided"], (5, 5),
              exact_decoupled(PV, amp_series)[(5, 5)]),
             ("smoothed A_44 (A13)", var["smoothed"], (4, 4), a13),
             ("smoothed A_55 (P3)", var["smoothed"], (5, 5), closed[(5, 5)]),
             ("smoothed A_56 (P4)", var["smoothed"], (5, 6), closed[(5, 6)]),
             ("smoothed A_66 (P7)", var["smoothed"], (6, 6), closed[(6, 6)])]
    failed = 0
    print("\nChecks on the decoupled variant (closed form exact there):")
    for name, res, ij, value in cases:
        got, err = entry(res, ij), entry(res, ij, err=True)
        # Rounding: relative to the entry, or to its row where the closed form is zero.
        row = max(abs(v) for v in res["A_symmetric"][ij[0] - 1])
        tol = err + 1e-9 * max(abs(value), row)
        ok = abs(got - value) <= tol
        failed += not ok
        print("  %-22s flapbody %.10g +- %.2g, closed form %.10g, |diff| %.2g: %s" %
              (name, got, err, value, abs(got - value), "ok" if ok else "FAILED"))
    return failed


def derive():
    """(P2)-(P7) from the strip model (MODEL.md §5) with a diagonal mass matrix."""
    import sympy as sp
    th, ph, z, w, phd, thd = sp.symbols("theta phi z w phidot thetadot")
    r, c, x0, a, p, rho, C, al, sig, n = sp.symbols("r c x0 a p rho C_La alpha_m sigma n",
                                                     real=True)
    mv, IF, Ith, g, amp = sp.symbols("m_v I_F I_theta g Phidot", positive=True)

    def Ry(b):
        return sp.Matrix([[sp.cos(b), 0, sp.sin(b)], [0, 1, 0], [-sp.sin(b), 0, sp.cos(b)]])

    def Rz(b):
        return sp.Matrix([[sp.cos(b), -sp.sin(b), 0], [sp.sin(b), sp.cos(b), 0], [0, 0, 1]])

    se, ce = sp.sin(al), sig * sp.cos(al)  # eta = alpha_m (sigma = +1) or pi - alpha_m (-1)
    R = Ry(-th) * Rz(-ph) * sp.Matrix([[ce, 0, -se], [0, 1, 0], [se, 0, ce]])
    om = thd * sp.Matrix([0, -1, 0]) + phd * (Ry(-th) * sp.Matrix([0, 0, -1]))

    def vel(pw):
        return sp.Matrix([0, 0, w]) + om.cross(R * pw)

    vW = R.T * vel(sp.Matrix([(x0 - a) * c, r, 0]))
    speed = sig * (vW.T * sp.Matrix([ce, 0, -se]))[0]  # branch speed model (M7)
    F = R * sp.Matrix([0, 0, -sp.Rational(1, 2) * rho * C * c * speed * vW[2]])
    vp = vel(sp.Matrix([(x0 - p) * c, r, 0]))
    syms = {}

    def span(e):  # sum of both wings: int r^k c^l dr -> I_kl / 2 per wing, times 2
        out = 0
        for (kr, kc), coef in sp.Poly(sp.expand(e), r, c).terms():
            out += coef * syms.setdefault((kr, kc), sp.Symbol("I_%d%d" % (kr, kc)))
        return out

    Q = [span((F.T * vp.diff(u))[0]) for u in (w, phd, thd)]
    f = [Q[0] / mv - g, Q[1] / IF, Q[2] / Ith]
    h = (2 / sp.pi) * sp.atan(n * phd)
    zero = {v: 0 for v in (z, ph, th, w, phd, thd)}
    out = {}
    for i, fi in enumerate(f):
        fs = (fi.subs(sig, 1) + fi.subs(sig, -1)) / 2 + h * (fi.subs(sig, 1) - fi.subs(sig, -1)) / 2
        lam = fs + amp ** 2 / 4 * sp.diff(fs, phd, 2)
        for j, xj in enumerate((z, ph, th, w, phd, thd)):
            out[(i + 4, j + 1)] = sp.simplify(sp.diff(lam, xj).subs(zero))
    return out, (x0, a, p, rho, C, al, n, mv, IF, Ith, amp, syms)


def check_derivation(P):
    log("deriving (P2)-(P7) with sympy (minutes)")
    out, (x0, a, p, rho, C, al, n, mv, IF, Ith, amp, syms) = derive()
    bad = 0
    # The model's points, and points off the quarter chord (where (P6), (P7) do not vanish).
    for points in [(P["x0"], P["a"], P["p"]), (0.35, 0.7, 0.2)]:
        Q = dict(P, x0=points[0], a=points[1], p=points[2])
        vals = {x0: Q["x0"], a: Q["a"], p: Q["p"], rho: Q["rho"], C: Q["C_La"], al: Q["alpha_m"],
                n: 18.5, mv: Q["m_v"], IF: Q["I_F"], Ith: Q["I_theta"], amp: 172.0}
        for (kr, kc), sym in syms.items():
            vals[sym] = Q.get("I_%d%d" % (kr, kc), 0.0)
        coded = decoupled_smoothed(Q, 18.5, 172.0)
        print("\nDerivation at x0, a, p = %g, %g, %g:" % points)
        for ij, expr in sorted(out.items()):
            v = float(expr.subs(vals))
            ref = coded.get(ij, 0.0)
            ok = abs(v - ref) <= 1e-9 * max(1.0, abs(ref))
            bad += not ok
            if expr != 0 or not ok:
                print("  A_%d%d = %s -> %.8g (coded %.8g) %s" %
                      (ij + (expr, v, ref, "ok" if ok else "MISMATCH")))
    return bad


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--flapbody", default=os.environ.get(
        "FLAPBODY_EXE", os.path.join(here, "..", "build", "apps", "flapbody")))
    ap.add_argument("--model", default=os.path.join(here, "..", "urdf", "hawkmoth.urdf"))
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--derive", action="store_true")
    ap.add_argument("--wing-mass-factors", default="",
                    help="comma-separated factors on the wing mass and inertia (slow: 20 s each)")
    args = ap.parse_args()
    if not os.access(args.flapbody, os.X_OK):
        sys.exit("paper_eq20: no flapbody executable at %s (--flapbody)" % args.flapbody)
    if not os.path.isfile(args.model):
        sys.exit("paper_eq20: no model file %s (--model)" % args.model)
    P, res, PV, var = run_all(args.flapbody, args.model)
    print_table(P, res, var)
    print_variant_eigenvalues(var)
    failed = check(PV, var)
    failed += check_coupled(P, res)
    coupled_ablations(P, res)
    if args.wing_mass_factors:
        wing_mass_scan(args.flapbody, args.model,
                       [float(f) for f in args.wing_mass_factors.split(",")])
    if args.derive:
        failed += check_derivation(P)
    if args.check and failed:
        sys.exit("paper_eq20: %d check(s) failed" % failed)


if __name__ == "__main__":
    main()
