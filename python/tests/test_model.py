"""The analyses from Python equal the command's --json, and their arrays are what they say."""
import numpy as np

from conftest import HAWKMOTH, cli_json


def test_info_is_the_commands_and_names_the_state(hawkmoth):
    info = hawkmoth.info()
    assert info == cli_json("info", HAWKMOTH)
    assert hawkmoth.state_names == info["state"]
    assert "structure" in info


def test_trim_equals_the_command(hawkmoth):
    t = hawkmoth.trim(method="series")
    assert t.to_dict() == cli_json("trim", HAWKMOTH, "--method", "series")


def test_trim_with_chosen_unknowns_equals_the_command(hawkmoth):
    unknowns = ["U", "tau_0", "flap_left", "flap_right"]
    t = hawkmoth.trim(method="series", unknowns=unknowns)
    assert t.to_dict() == cli_json("trim", HAWKMOTH, "--method", "series", "--unknowns",
                                   ",".join(unknowns))
    assert t.to_dict()["unknowns"] == ["mean velocities"] + unknowns


def test_first_order_stability_equals_the_command_and_numpy(hawkmoth):
    st = hawkmoth.stability(order=1, method="series")
    assert st.to_dict() == cli_json("stability", HAWKMOTH, "--order", "1", "--method", "series")
    A = st.A
    assert A.shape == (len(hawkmoth.state_names),) * 2
    assert st.eigenvalues.dtype == complex
    # The eigenvalues are those of A (numpy's own eigen-solver), within the reported errors
    # plus rounding.
    ours = np.sort_complex(st.eigenvalues)
    numpy_eig = np.sort_complex(np.linalg.eigvals(A))
    tol = np.max(st.eigenvalue_errors) + 1e-9 * np.max(np.abs(numpy_eig))
    assert np.max(np.abs(ours - numpy_eig)) <= tol
    assert st.modes[0]["eigenvalue"] == st.eigenvalues[0]


def test_second_order_stability_equals_the_command(hawkmoth):
    st = hawkmoth.stability(order=2, method="series")
    assert st.to_dict() == cli_json("stability", HAWKMOTH, "--order", "2", "--method", "series")
    assert st.A.shape == st.A_error.shape


def test_floquet_equals_the_command_and_the_monodromy_eigenvalues(hawkmoth):
    f = hawkmoth.floquet(compare="series", steps=100)
    assert f.to_dict() == cli_json("floquet", HAWKMOTH, "--compare", "series", "--steps", "100")
    mu = np.sort_complex(f.multipliers)
    numpy_mu = np.sort_complex(np.linalg.eigvals(f.monodromy))
    assert np.max(np.abs(mu - numpy_mu)) <= 1e-8 * max(1.0, np.max(np.abs(mu)))
    # exponents are ln(mu)/T on the principal branch
    np.testing.assert_allclose(f.exponents, np.log(f.multipliers) / f.period, rtol=1e-9,
                               atol=1e-9)


def test_orbit_equals_the_command(hawkmoth):
    o = hawkmoth.orbit(steps=100)
    assert o.to_dict() == cli_json("orbit", HAWKMOTH, "--steps", "100")
    assert o.x0.shape == (len(hawkmoth.state_names),)


def test_convergence_equals_the_command(hawkmoth):
    c = hawkmoth.convergence(omega_factors=[3], compare="series", steps=100)
    assert c.to_dict() == cli_json("convergence", HAWKMOTH, "--omega-factors", "3", "--compare",
                                   "series", "--steps", "100")
    row = c.rows[0]
    assert row["omega_factor"] == 3 and {m["order"] for m in row["averaging"]} == {1, 2, 3}


def test_threads_run_analyses_side_by_side_with_the_serial_results(hawkmoth):
    from concurrent.futures import ThreadPoolExecutor
    serial = hawkmoth.stability(method="series").to_dict()
    with ThreadPoolExecutor(2) as pool:
        results = list(pool.map(lambda _: hawkmoth.stability(method="series").to_dict(),
                                range(2)))
    assert results == [serial, serial]
