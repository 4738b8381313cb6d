"""Bad input from Python: an exception naming the argument and the value, never a crash; the
library's errors keep the command's messages."""
import os
import signal
import threading
import time

import pytest

import flapbody
from conftest import HAWKMOTH, cli


def test_missing_path_and_wrong_type():
    with pytest.raises(FileNotFoundError, match="path='no/such.urdf'"):
        flapbody.Model("no/such.urdf")
    with pytest.raises(TypeError, match="path=42"):
        flapbody.Model(42)


def test_invalid_model_is_a_model_error_with_the_commands_message(tmp_path):
    with open(HAWKMOTH) as f:
        text = f.read()
    bad = os.path.join(tmp_path, "bad.urdf")
    with open(bad, "w") as f:
        f.write(text.replace('<flapbody:stroke', '<flapbody:stroke frequency="-3"', 1))
    r = cli("info", bad, check=False)
    assert r.returncode == 1
    with pytest.raises(flapbody.ModelError) as e:
        flapbody.Model(bad)
    assert isinstance(e.value, ValueError)
    assert r.stderr.strip() == "flapbody: error: " + str(e.value)


@pytest.mark.parametrize("kwargs, error, text", [
    (dict(cycles=-1), ValueError, "cycles=-1: must be > 0"),
    (dict(cycles="3"), TypeError, "cycles='3'"),
    (dict(cycles=True), TypeError, "cycles=True"),
    (dict(cycles=1, init="warm"), ValueError, "init='warm'"),
    (dict(cycles=1, fix=["no_joint"]), ValueError, "fix: unknown joint 'no_joint'"),
    (dict(cycles=1, samples_per_cycle=2.5), TypeError, "samples_per_cycle=2.5"),
    (dict(cycles=float("nan")), ValueError, "cycles=nan"),
])
def test_simulate_arguments(hawkmoth, kwargs, error, text):
    with pytest.raises(error, match=text.replace("[", r"\[")):
        hawkmoth.simulate(**kwargs)


def test_analysis_arguments(hawkmoth):
    with pytest.raises(ValueError, match="order=4"):
        hawkmoth.stability(order=4)
    with pytest.raises(ValueError, match="method='fast'"):
        hawkmoth.trim(method="fast")
    with pytest.raises(ValueError, match="unknown coordinate 'wing'"):
        hawkmoth.stability(at={"wing": 0.1})
    with pytest.raises(TypeError, match="at=\\['x'\\]"):
        hawkmoth.trim(at=["x"])
    with pytest.raises(ValueError, match="steps=4"):
        hawkmoth.orbit(steps=4)
    with pytest.raises(TypeError, match="progress=3"):
        hawkmoth.trim(progress=3)
    with pytest.raises(ValueError, match="'wing' is neither U, tau_0 nor a coordinate"):
        hawkmoth.trim(unknowns=["U", "wing"])
    with pytest.raises(TypeError, match="unknowns='U'"):
        hawkmoth.trim(unknowns="U")


def test_the_commands_own_refusal_arrives_as_value_error(hawkmoth):
    # --n belongs to the series method: the command's message, unchanged
    with pytest.raises(ValueError, match="--n"):
        hawkmoth.stability(method="exact", n=0.01)


def test_a_progress_callback_sees_the_lines_and_can_stop_the_work(hawkmoth):
    seen = []
    hawkmoth.simulate(cycles=2, samples_per_cycle=20, progress=seen.append)
    assert seen and all(line.startswith("simulate: ") for line in seen)

    def stop(line):
        raise RuntimeError("stopped by the callback at " + line)

    with pytest.raises(RuntimeError, match="stopped by the callback"):
        hawkmoth.simulate(cycles=50, samples_per_cycle=20, progress=stop)


def test_ctrl_c_interrupts_a_long_call(hawkmoth):
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        hawkmoth.simulate(cycles=2000, samples_per_cycle=10)
    timer.cancel()
    assert time.monotonic() - start < 20  # 2000 cycles take minutes: it stopped early


def test_an_orbit_that_does_not_converge_is_a_shooting_error_with_the_commands_message(
        hawkmoth):
    # A tolerance below the residual's rounding floor: the Newton step vanishes first.
    r = cli("orbit", HAWKMOTH, "--accuracy", "1e-20", "--steps", "50", check=False)
    assert r.returncode == 1
    with pytest.raises(flapbody.ShootingError) as e:
        hawkmoth.orbit(accuracy=1e-20, steps=50)
    assert isinstance(e.value, RuntimeError)
    assert r.stderr.strip().splitlines()[-1] == "flapbody: error: " + str(e.value)
