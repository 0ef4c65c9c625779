"""The Python package against the seed's numbers, finite differences and the command line."""

import json
import pathlib
import subprocess

import numpy as np
import pytest

import _cli

import cdpr

SEED_LENGTHS = [5.70263, 5.43323, 5.43323, 5.70263, 5.70263, 5.43323, 5.43323, 5.70263]
SEED_TENSIONS = [419.143, 399.342, 399.342, 419.143, 419.143, 399.342, 399.342, 419.143]
REPO = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def seed8():
    return cdpr.Robot.builtin("seed8")


def random_positions(n, seed=1):
    rng = np.random.default_rng(seed)
    return rng.uniform([-2.5, -2.5, 0.6], [2.5, 2.5, 2.8], (n, 3))


def test_seed_numbers_at_home(seed8):
    assert seed8.name == "seed8" and seed8.num_cables == 8
    r = seed8.solve([0, 0, 1])
    assert r["status"] == "feasible"
    np.testing.assert_allclose(r["tensions"], SEED_TENSIONS, atol=1e-3)
    np.testing.assert_allclose(r["lengths"], SEED_LENGTHS, atol=1e-5)
    np.testing.assert_allclose(r["wrench"], [0, 0, -1470, 0, 0, 0], atol=1e-9)
    # wrench alone is exactly that wrench: no weight added.
    r0 = seed8.solve([0, 0, 1], wrench=[0, 0, 0, 0, 0, 0], gravity=False)
    np.testing.assert_allclose(r0["tensions"], 0.0, atol=1e-9)
    np.testing.assert_allclose(seed8.lengths([0, 0, 1])[0], SEED_LENGTHS, atol=1e-5)


def test_solve_matches_the_command_line_document(seed8):
    binary = _cli.binary()
    out = subprocess.run(
        [binary, "solve", "--position=0.5,-0.3,1.4", "--rpy=5,-3,10", "--gravity",
         "--wrench=10,0,0,0,0,2", "--twist=0.1,0,0,0,0,0.2", "--json"],
        capture_output=True, text=True, check=True,
    )
    cli = json.loads(out.stdout)
    py = seed8.solve([0.5, -0.3, 1.4], rpy_deg=[5, -3, 10], wrench=[10, 0, 0, 0, 0, 2],
                     gravity=True, twist=[0.1, 0, 0, 0, 0, 0.2])
    assert set(py) == set(cli)
    for key in ("tensions", "lengths", "jacobian", "cable_speeds", "wrench", "quaternion"):
        np.testing.assert_allclose(py[key], cli[key], rtol=1e-12, atol=1e-12)
    assert py["status"] == cli["status"] and py["rank"] == cli["rank"]


def _same_document(a, b, path="document"):
    """Equal JSON documents: the same keys, types and lengths; numbers to 1e-12."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and set(a) == set(b), path
        for k in a:
            _same_document(a[k], b[k], f"{path}[{k!r}]")
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            _same_document(x, y, f"{path}[{i}]")
    elif isinstance(a, float) or isinstance(b, float):
        assert type(a) is type(b), path
        assert a == pytest.approx(b, rel=1e-12, abs=1e-12), path
    else:
        assert type(a) is type(b) and a == b, path


def test_solve_is_the_whole_command_line_document(seed8):
    """Every key, nested list, type (int, float, str, None) and number of ``solve --json``."""
    binary = _cli.binary()
    for flags, kwargs in [
        (["--position=0.5,-0.3,1.4", "--rpy=5,-3,10", "--gravity", "--wrench=10,0,0,0,0,2",
          "--twist=0.1,0,0,0,0,0.2"],
         dict(rpy_deg=[5, -3, 10], wrench=[10, 0, 0, 0, 0, 2], gravity=True,
              twist=[0.1, 0, 0, 0, 0, 0.2])),
        (["--position=0.5,-0.3,1.4", "--tension-min=500", "--tension-max=600"],
         dict(tension_min=500, tension_max=600)),
    ]:
        # An infeasible distribution (the second case) still prints its document, then exits 2.
        out = subprocess.run([binary, "solve", *flags, "--json"], capture_output=True, text=True)
        assert out.stdout, out.stderr
        _same_document(seed8.solve([0.5, -0.3, 1.4], **kwargs), json.loads(out.stdout))


def test_solve_reads_lists_tuples_and_arrays_alike(seed8):
    """The direct path (lists, tuples) and the checked one (numpy arrays, ints) give one document,
    and input Rust cannot read still gets the checked path's messages."""
    a = seed8.solve([0.5, -0.3, 1.4], rpy_deg=(5, -3, 10), wrench=[10, 0, 0, 0, 0, 2], gravity=True)
    b = seed8.solve(np.array([0.5, -0.3, 1.4]), rpy_deg=np.array([5.0, -3.0, 10.0]),
                    wrench=np.array([10, 0, 0, 0, 0, 2]), gravity=1, method="exact-qp")
    _same_document(a, b)
    with pytest.raises(ValueError, match="could not convert"):
        seed8.solve(["a", 0, 1])
    with pytest.raises(ValueError, match="position must have 3 values"):
        seed8.solve([0, 0, 1, 2])
    with pytest.raises(ValueError, match="tension_min must be a number"):
        seed8.solve([0, 0, 1], tension_min="low")


def test_jacobian_translation_columns_are_the_length_gradient(seed8):
    p = random_positions(20)
    rpy = np.random.default_rng(2).uniform(-15, 15, (20, 3))
    j = seed8.jacobians(p, rpy_deg=rpy)
    assert j.shape == (20, 8, 6)
    h = 1e-6
    for k in range(3):
        dp = np.zeros(3)
        dp[k] = h
        fd = (seed8.lengths(p + dp, rpy_deg=rpy) - seed8.lengths(p - dp, rpy_deg=rpy)) / (2 * h)
        np.testing.assert_allclose(j[:, :, k], fd, atol=1e-7)
    # Rows are [l̂, R s × l̂]: the first three columns are unit vectors.
    np.testing.assert_allclose(np.linalg.norm(j[:, :, :3], axis=2), 1.0, atol=1e-12)


def test_batched_tensions_equal_single_solves(seed8):
    p = random_positions(50, seed=3)
    p[0] = [0, 0, 1]
    p[1] = [9.0, 0, 1]  # outside the frame
    w = np.random.default_rng(4).normal(0, 50, (50, 6))
    tau, status = seed8.tensions(p, wrenches=w, method="exact-qp")
    assert tau.shape == (50, 8) and status.shape == (50,)
    assert status[1] == "outside-frame" and np.isnan(tau[1]).all()
    for i in [0, 2, 7, 20, 49]:
        one = seed8.solve(p[i], wrench=w[i])
        assert status[i] == one["status"]
        np.testing.assert_allclose(tau[i], one["tensions"], rtol=1e-12, atol=1e-9)
    # Wrenches alone are the whole load (no weight: these small ones cannot keep every cable at
    # its least tension, so none is feasible); with gravity=True the weight is added and the
    # tensions balance both where feasible: J_invᵀ τ = w + weight.
    assert not (status == "feasible").any()
    tau_g, status_g = seed8.tensions(p, wrenches=w, gravity=True, method="exact-qp")
    ok = status_g == "feasible"
    assert ok.sum() > 20
    weight = np.array([0, 0, -1470.0, 0, 0, 0])
    j = seed8.jacobians(p[ok])
    np.testing.assert_allclose(np.einsum("nij,ni->nj", j, tau_g[ok]), w[ok] + weight, atol=1e-6)


@pytest.mark.parametrize(
    "flags, kwargs",
    [
        ([], {}),
        (["--wrench=40,-20,-300,5,0,1"], dict(wrench=[40, -20, -300, 5, 0, 1])),
        (["--wrench=40,-20,-300,5,0,1", "--gravity"],
         dict(wrench=[40, -20, -300, 5, 0, 1], gravity=True)),
        (["--no-gravity"], dict(gravity=False)),
    ],
)
def test_the_load_rule_is_the_command_lines(seed8, flags, kwargs):
    """No load = the weight; a wrench alone = exactly that wrench; --gravity adds the weight: the
    same load in `cdpr solve`, `robot.solve` and the batched `robot.tensions`."""
    binary = _cli.binary()
    out = subprocess.run([binary, "solve", "--position=0.3,0.2,1.2", *flags, "--json"],
                         capture_output=True, text=True)
    cli = json.loads(out.stdout)
    one = seed8.solve([0.3, 0.2, 1.2], **kwargs)
    np.testing.assert_allclose(one["wrench"], cli["wrench"], atol=1e-12)
    np.testing.assert_allclose(one["tensions"], cli["tensions"], rtol=1e-12, atol=1e-9)
    batch = dict(kwargs)
    if "wrench" in batch:
        batch["wrenches"] = batch.pop("wrench")
    tau, _ = seed8.tensions([[0.3, 0.2, 1.2]], method="exact-qp", **batch)
    np.testing.assert_allclose(tau[0], cli["tensions"], rtol=1e-12, atol=1e-9)


def test_any_float_array_numpy_can_view(seed8):
    p = random_positions(30, seed=5)
    want = seed8.lengths(p)
    np.testing.assert_array_equal(seed8.lengths(np.asfortranarray(p)), want)
    np.testing.assert_allclose(seed8.lengths(p.astype(np.float32)), seed8.lengths(p.astype(np.float32).astype(np.float64)))
    np.testing.assert_array_equal(seed8.lengths(p[::-1][::-1]), want)
    # One orientation row broadcasts to every position; quaternions give the same as rpy.
    rpy = seed8.lengths(p, rpy_deg=[0, 0, 90])
    quat = seed8.lengths(p, quaternions=[np.cos(np.pi / 4), 0, 0, np.sin(np.pi / 4)])
    np.testing.assert_allclose(rpy, quat, atol=1e-12)


def test_bad_input_is_a_value_error_with_one_line(seed8):
    with pytest.raises(ValueError, match="pose 1: position y must be a finite number"):
        seed8.lengths([[0, 0, 1], [0, np.nan, 1]])
    with pytest.raises(ValueError, match=r"shape \(n, 3\)"):
        seed8.lengths(np.zeros((4, 2)))
    with pytest.raises(ValueError, match="unknown tension method"):
        seed8.tensions([0, 0, 1], method="magic")
    with pytest.raises(ValueError, match="outside the frame"):
        seed8.solve([9, 0, 1])
    with pytest.raises(ValueError, match="no built-in robot"):
        cdpr.Robot.builtin("nope")
    with pytest.raises(ValueError, match="rpy_deg or quaternion"):
        seed8.solve([0, 0, 1], rpy_deg=[0, 0, 0], quaternion=[1, 0, 0, 0])
    with pytest.raises(ValueError, match="tension_min"):
        seed8.tensions([0, 0, 1], tension_min=-1)
    with pytest.raises(ValueError, match="resolution"):
        seed8.workspace(resolution=0)


def test_model_dict_round_trip_and_pickle(seed8, tmp_path):
    import pickle

    d = seed8.to_dict()
    assert d["payload_inertia"] == [[9.0, 0.0, 0.0], [0.0, 9.0, 0.0], [0.0, 0.0, 9.0]]
    back = cdpr.Robot.from_dict(d)
    assert back.to_dict() == d
    again = pickle.loads(pickle.dumps(seed8))
    np.testing.assert_array_equal(again.lengths(random_positions(5)), seed8.lengths(random_positions(5)))
    d["cables"][0]["tension_min"] = 10.0
    d["cables"][0]["tension_max"] = 5.0
    with pytest.raises(ValueError, match="cable 1"):
        cdpr.Robot.from_dict(d)
    f = tmp_path / "r.toml"
    f.write_text(seed8.to_toml())
    assert cdpr.Robot.load(str(f)).to_dict() == seed8.to_dict()


def test_workspace_matches_the_command_line_csv(seed8, tmp_path):
    binary = _cli.binary()
    out = tmp_path / "w.csv"
    subprocess.run([binary, "workspace", "--resolution", "10", "--out", str(out)],
                   capture_output=True, check=True)
    csv = np.genfromtxt(out, delimiter=",", names=True)
    w = seed8.workspace(resolution=10)
    assert w["positions"].shape == (1000, 3)
    np.testing.assert_allclose(w["positions"], np.c_[csv["x"], csv["y"], csv["z"]], atol=1e-6)
    np.testing.assert_array_equal(w["feasible"], csv["feasible"] == 1)
    np.testing.assert_array_equal(w["interference"], csv["interference"] == 1)
    np.testing.assert_allclose(w["margin"], csv["margin_n"], atol=1e-6, equal_nan=True)
    assert w["volume_m3"] == pytest.approx(w["feasible"].sum() * (7.0 / 10) ** 2 * (3.5 / 10))
    # A total-orientation workspace is a subset of the fixed-orientation one.
    t = seed8.workspace(resolution=10, tilt_deg=10, feasibility_only=True)
    assert t["orientations"] == 9
    assert not (t["feasible"] & ~w["feasible"]).any() and t["feasible"].sum() < w["feasible"].sum()
