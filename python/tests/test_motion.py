"""Robot.trajectory and Robot.simulate against the command line's JSON (CDPR_BIN)."""

import json
import pathlib
import re

import numpy as np
import pytest

import _cli

import cdpr

REPO = pathlib.Path(__file__).resolve().parents[2]
PICK_PLACE = str(REPO / "assets" / "tasks" / "pick_place.toml")


@pytest.fixture(scope="module")
def seed8():
    return cdpr.Robot.builtin("seed8")


def cli(*args):
    """The command line's run: (exit status, parsed stdout or None, the error line)."""
    out = _cli.run(*args)
    doc = json.loads(out.stdout) if out.returncode == 0 and "--json" in args else None
    err = out.stderr.strip()
    return out.returncode, doc, err[len("error: "):] if err.startswith("error: ") else err


def assert_same_document(py, doc):
    """The Python dict is the CLI document with the samples as columns and number lists as arrays."""
    assert set(py) == set(doc)
    for key, value in doc.items():
        if key == "samples":
            continue
        if isinstance(value, list) and all(isinstance(v, (int, float)) for v in value):
            assert isinstance(py[key], np.ndarray), key
            np.testing.assert_array_equal(py[key], np.array(value, dtype=float), err_msg=key)
        else:
            assert py[key] == value, key
    samples = doc["samples"]
    if not samples:
        assert py["samples"] == {}
        return
    assert set(py["samples"]) == set(samples[0])
    for key in samples[0]:
        want = np.array([s[key] for s in samples])
        got = py["samples"][key]
        assert isinstance(got, np.ndarray) and got.shape == want.shape, key
        if want.dtype.kind in "fi":
            np.testing.assert_array_equal(got, want.astype(float), err_msg=key)
        else:
            np.testing.assert_array_equal(got, want, err_msg=key)


def test_trajectory_of_the_task_file_is_the_command_lines(seed8):
    rc, doc, _ = cli("trajectory", "--task", PICK_PLACE, "--json")
    assert rc == 0
    py = seed8.trajectory(task=PICK_PLACE, profile=None)
    assert_same_document(py, doc)
    n = len(doc["samples"])
    assert py["samples"]["position"].shape == (n, 3)
    assert py["samples"]["tensions"].shape == (n, 8)
    assert py["samples"]["status"].shape == (n,) and py["samples"]["status"][0] == "feasible"
    assert py["profile"] == "time-optimal" and py["feasible"]


def test_trajectory_verified_by_simulation_is_the_command_lines(seed8):
    rc, doc, _ = cli("trajectory", "--task", PICK_PLACE, "--verify-simulation", "--dt", "0.01", "--json")
    assert rc == 0
    py = seed8.trajectory(task=PICK_PLACE, verify_simulation=True, dt=0.01)
    assert_same_document(py, doc)
    check = py["simulation_check"]
    assert check["passed"] and check["slack_events"] == 0
    assert check["max_position_error"] <= 1e-3
    assert py["duration"] <= 1.15 * check["rigid_duration"]
    with pytest.raises(ValueError, match="criterion of --verify-simulation"):
        seed8.trajectory(task=PICK_PLACE, max_tracking_error=0.001)


def test_pass_through_is_the_command_lines(seed8):
    rc, doc, _ = cli("trajectory", "--task", PICK_PLACE, "--pass-through", "--dt", "0.01", "--json")
    assert rc == 0
    py = seed8.trajectory(task=PICK_PLACE, profile=None, pass_through=True, dt=0.01)
    assert_same_document(py, doc)
    assert len(py["segments"]) == 1 and py["segments"][0]["through_vias"] == [2, 3]
    rest = seed8.trajectory(task=PICK_PLACE, profile=None, dt=0.01)
    assert py["duration"] < 0.97 * rest["duration"] and py["feasible"]
    # The platform keeps moving through the corners: no sample in the middle is at rest.
    t, v = py["samples"]["t"], py["samples"]["velocity"]
    middle = (t > 0.2 * t[-1]) & (t < 0.8 * t[-1])
    assert np.linalg.norm(v[middle], axis=1).min() > 0.2


def test_trajectory_through_vias_is_the_command_lines(seed8):
    rc, doc, _ = cli("trajectory", "--via", "0,0,1", "--via", "0.5,0,1.2,0,0,10", "--profile",
                     "quintic", "--duration", "1.5", "--payload", "100", "--dt", "0.01", "--json")
    assert rc == 0
    py = seed8.trajectory([[0, 0, 1, 0, 0, 0], [0.5, 0, 1.2, 0, 0, 10]], profile="quintic",
                          duration=1.5, payload=100, dt=0.01)
    assert_same_document(py, doc)
    assert py["duration"] == 1.5 and py["samples"]["t"].shape == (151,)
    # An infeasible time-optimal path is a document, not an exception; its samples are empty.
    rc, doc, _ = cli("trajectory", "--via", "0,0,1", "--via=-2.5,-2.5,1.5", "--profile",
                     "time-optimal", "--tension-max", "600", "--json")
    py = seed8.trajectory([[0, 0, 1], [-2.5, -2.5, 1.5]], tension_max=600)
    assert_same_document(py, doc)
    assert py["duration"] is None and py["samples"] == {}


def test_simulate_of_a_planned_move_is_the_command_lines(seed8):
    rc, doc, _ = cli("simulate", "--via", "0,0,1", "--via", "0.5,0.2,1.3", "--profile", "quintic",
                     "--segment-duration", "1", "--controller", "tensions", "--sample-dt", "0.05",
                     "--json")
    assert rc == 0
    py = seed8.simulate([[0, 0, 1], [0.5, 0.2, 1.3]], profile="quintic", segment_duration=1,
                        controller="tensions", sample_dt=0.05)
    assert_same_document(py, doc)
    s = py["samples"]
    assert s["position"].shape == (21, 3) and s["tensions"].shape == (21, 8)
    assert s["planned_quaternion"].shape == (21, 4)
    assert py["max_position_error"] < 1e-3
    np.testing.assert_allclose(s["position"], s["planned_position"], atol=1e-3)


def test_simulate_hold_is_the_command_lines(seed8):
    rc, doc, _ = cli("simulate", "--hold", "--position", "0.5,-0.3,1.4", "--rpy", "5,-3,10",
                     "--actual-payload", "160", "--duration", "0.3", "--json")
    assert rc == 0
    py = seed8.simulate(hold=[0.5, -0.3, 1.4], rpy_deg=[5, -3, 10], actual_payload=160,
                        duration=0.3)
    assert_same_document(py, doc)
    assert py["profile"] == "hold" and py["actual_payload"] == 160


@pytest.mark.parametrize(
    "flags, kwargs",
    [
        (["--via", "0,0,1", "--via", "5,0,1"], dict(vias=[[0, 0, 1], [5, 0, 1]])),
        (["--via", "0,0,1"], dict(vias=[[0, 0, 1]])),
        (["--via", "0,0,1", "--via", "1,0,1", "--profile", "quintic", "--dt", "nan"],
         dict(vias=[[0, 0, 1], [1, 0, 1]], profile="quintic", dt=float("nan"))),
        (["--via", "0,0,1", "--via", "1,0,1", "--profile", "quintic", "--controller", "pid"],
         dict(vias=[[0, 0, 1], [1, 0, 1]], profile="quintic", controller="pid")),
        (["--task", PICK_PLACE, "--profile", "quintic", "--segment-duration", "0.5"],
         dict(task=PICK_PLACE, profile="quintic", segment_duration=0.5)),
        (["--via", "0,0,1", "--via=-2.5,-2.5,1.5", "--profile", "time-optimal",
          "--tension-max", "600"],
         dict(vias=[[0, 0, 1], [-2.5, -2.5, 1.5]], tension_max=600)),
        (["--hold", "--position", "9,0,1"], dict(hold=[9, 0, 1])),
        (["--hold", "--stiffness", "1e10", "--dt", "0.005"],
         dict(hold=[0, 0, 1], stiffness=1e10, dt=0.005)),
    ],
)
def test_bad_simulations_raise_value_error_with_the_command_lines_message(seed8, flags, kwargs):
    rc, _, message = cli("simulate", *flags)
    assert rc == 2 and message
    with pytest.raises(ValueError) as e:
        seed8.simulate(**kwargs)
    assert str(e.value) == message


def test_bad_trajectories_raise_value_error_with_the_command_lines_message(seed8):
    rc, _, message = cli("trajectory", "--via", "0,0,1", "--via", "1,0,1", "--profile",
                         "trapezoid")
    assert rc == 2
    with pytest.raises(ValueError, match=re.escape(message)):
        seed8.trajectory([[0, 0, 1], [1, 0, 1]], profile="trapezoid")
    rc, _, message = cli("trajectory", "--via", "0,0,1", "--via", "1,0,1", "--profile", "quintic",
                         "--max-jerk", "5")
    with pytest.raises(ValueError, match=re.escape(message)):
        seed8.trajectory([[0, 0, 1], [1, 0, 1]], profile="quintic", max_jerk=5)
    with pytest.raises(ValueError, match=r"shape \(n, 3\) or \(n, 6\)"):
        seed8.trajectory([[0, 0, 1, 2], [1, 0, 1, 2]])
    with pytest.raises(ValueError, match="give vias"):
        seed8.trajectory()
