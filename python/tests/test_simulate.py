"""simulate(): the command's summary and its CSV time history, handed over as numpy arrays."""
import csv
import os

import numpy as np

from conftest import HAWKMOTH, cli, cli_json


def test_simulate_equals_the_command_summary_and_csv(hawkmoth, tmp_path):
    sim = hawkmoth.simulate(cycles=1, samples_per_cycle=40)
    assert sim.to_dict() == cli_json("simulate", HAWKMOTH, "--cycles", "1",
                                     "--samples-per-cycle", "40")
    out = os.path.join(tmp_path, "traj.csv")
    cli("simulate", HAWKMOTH, "--cycles", "1", "--samples-per-cycle", "40", "--out", out)
    with open(out) as f:
        rows = list(csv.reader(f))
    header, data = rows[0], np.array(rows[1:], dtype=float)
    n, states, wings = len(sim.t), len(sim.state_names), len(sim.wing_names)
    assert data.shape[0] == n and sim.x.shape == (n, states)
    assert sim.force.shape == (n, wings, 3) and sim.lift.shape == (n, wings)
    col = {name: k for k, name in enumerate(header)}
    # The CSV prints 6 significant digits: equal to that.
    close = dict(rtol=2e-6, atol=1e-12)
    np.testing.assert_allclose(sim.t, data[:, col["time"]], **close)
    for k, name in enumerate(sim.state_names):
        np.testing.assert_allclose(sim.x[:, k], data[:, col[name]], **close)
    for w, wing in enumerate(sim.wing_names):
        np.testing.assert_allclose(sim.force[:, w, 2], data[:, col["Fz_" + wing]], **close)
        np.testing.assert_allclose(sim.lift[:, w], data[:, col["lift_" + wing]], **close)
    np.testing.assert_allclose(sim.tau, data[:, col["tau"]], **close)


def test_q_and_u_are_the_position_and_velocity_columns(hawkmoth):
    sim = hawkmoth.simulate(cycles=0.5, samples_per_cycle=20)
    nq = sim.q.shape[1]
    assert [n + "_dot" for n in sim.state_names[:nq]] == sim.state_names[nq:]
    assert np.shares_memory(sim.q, sim.x) and np.array_equal(sim.u, sim.x[:, nq:])
    # lift is the ground-z component of the wing force (plugin/quasi_steady_aero.h)
    np.testing.assert_array_equal(sim.lift, sim.force[:, :, 2])


def test_tethered_at_the_eq19_torque_equals_the_command(hawkmoth):
    sim = hawkmoth.simulate(cycles=0.5, U="eq19", fix=["heave", "body_pitch"],
                            samples_per_cycle=20, init="rest")
    assert sim.to_dict() == cli_json("simulate", HAWKMOTH, "--cycles", "0.5", "--U", "eq19",
                                     "--fix", "heave", "--fix", "body_pitch",
                                     "--samples-per-cycle", "20", "--init", "rest")
    assert sim.to_dict()["fixed"] == ["heave", "body_pitch"]
    # held at q = 0: the fixed joints leave the state
    assert "heave" not in sim.state_names and sim.x.shape[1] == len(sim.state_names)
