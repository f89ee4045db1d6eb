"""The package, its version, the command line and the numpy boundary."""
import json
import subprocess
import sys

import numpy as np
import pytest

import myoctl
from myoctl import _core


def test_version_is_the_cmake_project_version():
    assert myoctl.__version__ == _core.version()
    with open(__file__.rsplit("/tests/", 1)[0] + "/CMakeLists.txt") as f:
        assert f"project(myoctl VERSION {myoctl.__version__}" in f.read()


def test_eigen_round_trip_through_the_bindings():
    # pybind11 2.10 with NumPy 2 segfaults here; keep this smoke test first.
    plant = myoctl.sim.Plant("arm2_muscle4")
    lo, hi = plant.command_min, plant.command_max
    assert lo.dtype == np.float64 and lo.shape == (4,)
    obs = plant.step(0.5 * (lo + hi))
    assert obs.marker_positions.shape == (1, 3)
    assert obs.actuator_lengths.shape == (4,)
    assert np.all(np.isfinite(obs.marker_positions))


def test_bad_command_is_a_value_error_naming_the_entry():
    plant = myoctl.sim.Plant("arm2_muscle4")
    with pytest.raises(ValueError, match="command: wrong size: expected 4, got 3"):
        plant.step(np.zeros(3))
    with pytest.raises(ValueError, match=r"entry 1 \(m_nx\)"):
        plant.step(np.array([0.0, np.nan, 0.0, 0.0]))


def test_unknown_model_lists_known_ones():
    with pytest.raises(ValueError, match="arm2_muscle4"):
        myoctl.sim.Plant("no_such_arm")


def test_unknown_regressor_is_a_value_error():
    with pytest.raises(ValueError, match="unknown regressor"):
        _core.make_regressor("no_such_model", 1, 1)


def test_cli_version_and_list():
    out = subprocess.run([sys.executable, "-m", "myoctl", "--version"], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == f"myoctl {myoctl.__version__}"
    out = subprocess.run([sys.executable, "-m", "myoctl", "list"], capture_output=True, text=True, check=True)
    for name in ("muscle_sweep", "tracking", "pam_vrc", "body_scheme", "inverse_dynamics", "ds_reaching"):
        assert name in out.stdout


def test_cli_refuses_an_experiment_that_has_not_landed(tmp_path):
    # Every experiment that is listed as available must run; the others must say why not.
    from myoctl import experiments

    pending = [e for e in experiments.EXPERIMENTS if not e.available]
    if not pending:
        pytest.skip("every experiment is available")
    out = subprocess.run([sys.executable, "-m", "myoctl", "run", pending[0].name, "--out", str(tmp_path)],
                         capture_output=True, text=True)
    assert out.returncode == 2
    assert "cannot run yet" in out.stderr and "issue" in out.stderr


def test_builtin_job_writes_result_and_figure(tmp_path):
    out = subprocess.run([sys.executable, "-m", "myoctl", "run", "muscle_sweep", "--quick", "--seed", "3",
                          "--out", str(tmp_path)], capture_output=True, text=True, check=True)
    assert str(tmp_path) in out.stdout
    result = json.loads((tmp_path / "result.json").read_text())
    assert result["seed"] == 3
    assert result["versions"]["myoctl"] == myoctl.__version__
    assert result["versions"]["mujoco"].startswith("2.2")
    # Each muscle moves the hand by a few centimetres at least, none diverges.
    for name, disp in result["metrics"]["displacement_m"].items():
        assert 0.03 < max(disp) < 0.5, name
    assert (tmp_path / "hand_positions.png").stat().st_size > 1000


def test_a_call_the_object_is_not_ready_for_is_a_state_error():
    """One exception class for call-order errors (a model used before it is
    fitted or holds data), a RuntimeError so that older handlers still catch
    it, and apart from RuntimeErrors that signal a failure."""
    assert issubclass(myoctl.StateError, RuntimeError) and "StateError" in myoctl.__all__
    from myoctl import gp, reservoir

    calls = {
        "call fit first": lambda: gp.GaussianProcess(gp.SEKernel(np.ones(2))).predict_mean(np.zeros(2)),
        "not fitted": lambda: reservoir.RidgeReadout(3, 1).predict(np.ones((2, 3))),
        "no point stored": lambda: gp.IncrementalGP(gp.SEKernel(np.ones(2)), 10, 1).drop_index(),
    }
    for message, call in calls.items():
        with pytest.raises(myoctl.StateError, match=message):
            call()
