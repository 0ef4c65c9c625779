"""Obstacles and planning from Python, against the command line and against FCL.

python-fcl (the Flexible Collision Library) is the independent reference for the distances: a
cable is a capsule of its radius from its exit point to its platform point, a body part and an
obstacle are boxes, and FCL's distance between them must equal ours where they are apart.
"""

import json
import pathlib

import fcl
import numpy as np
import pytest

import _cli

import cdpr

REPO = pathlib.Path(__file__).resolve().parents[2]
WAREHOUSE = str(REPO / "assets" / "rooms" / "warehouse.toml")
TANK = str(REPO / "assets" / "rooms" / "tank.toml")
TASK = str(REPO / "assets" / "tasks" / "warehouse.toml")


@pytest.fixture(scope="module")
def seed8():
    return cdpr.Robot.builtin("seed8")


@pytest.fixture(scope="module")
def room():
    return cdpr.Room.load(WAREHOUSE)


def cli(*args):
    out = _cli.run(*args)
    return out.returncode, out.stdout, out.stderr.strip()


def test_the_room_reads_and_checks_like_the_command_line(seed8, room):
    assert len(room) == 3 and room.clearance == 0.05
    names = [o["name"] for o in room.obstacles()]
    assert names == ["pick shelf", "place shelf", "machine"]
    r = seed8.collisions([[0, 0, 2.0], [0, 0, 1.6]], room=room)
    assert list(r["free"]) == [True, False]
    np.testing.assert_allclose(r["min_clearance"][0], 0.3, atol=1e-12)
    hit = r["collisions"][1]
    assert {"body": "finger 1", "obstacle": "machine"}.items() <= hit[0].items()
    rc, out, _ = cli("solve", "--position", "0,0,1.6", "--obstacles", WAREHOUSE, "--json")
    assert rc == 2
    assert json.loads(out)["collisions"] == hit
    assert seed8.is_valid([0, 0, 2.0], room=room)
    assert not seed8.is_valid([0, 0, 1.6], room=room)
    assert not seed8.is_valid([0, 0, 2.0], room=room.with_clearance(0.5))
    with pytest.raises(ValueError, match="size x must be a positive length"):
        cdpr.Room.from_toml("[[obstacle]]\ncenter = [0, 0, 0]\nsize = [0, 1, 1]\n")


def test_plan_is_the_command_lines_document(seed8):
    py = seed8.plan(task=TASK, seed=3, dt=0.01)
    rc, out, err = cli("plan", "--task", TASK, "--seed", "3", "--dt", "0.01", "--json")
    assert rc == 0, err
    doc = json.loads(out)
    assert py["found"] and doc["found"]
    assert py["path"] == doc["path"]
    assert py["min_clearance"] >= 0.05 - 1e-9
    assert isinstance(py["trajectory"]["samples"]["position"], np.ndarray)
    np.testing.assert_allclose(py["trajectory"]["duration"], doc["trajectory"]["duration"], rtol=1e-12)
    with pytest.raises(ValueError, match="start pose: .*'machine'"):
        seed8.plan([0, 0, 1.5], [1.5, 1, 0.7], obstacles=[WAREHOUSE])


def test_plan_verified_by_simulation(seed8):
    """``verify_simulation=True`` verifies the planned motion on the elastic cables, as
    ``cdpr plan --verify-simulation`` does: the same passed check, the same duration."""
    py = seed8.plan(task=TASK, dt=0.01, verify_simulation=True)
    rc, out, err = cli("plan", "--task", TASK, "--dt", "0.01", "--verify-simulation", "--json")
    assert rc == 0, err
    doc = json.loads(out)
    check = py["trajectory"]["simulation_check"]
    assert check["passed"] and doc["trajectory"]["simulation_check"]["passed"]
    assert check["max_winch_accel"] <= 5.0 and check["slack_events"] == 0
    np.testing.assert_allclose(py["trajectory"]["duration"], doc["trajectory"]["duration"], rtol=1e-12)


def test_plan_prefers_the_faster_or_the_shorter_candidate(seed8):
    fastest = seed8.plan(task=TASK, dt=0.01)
    shortest = seed8.plan(task=TASK, dt=0.01, prefer="shortest")
    lengths = [c["path_length"] for c in fastest["candidates"]]
    durations = [c["duration"] for c in fastest["candidates"]]
    assert shortest["chosen"] == 0 and shortest["path_length"] == min(lengths)
    assert fastest["trajectory"]["duration"] == min(durations)
    with pytest.raises(ValueError, match="neither fastest nor shortest"):
        seed8.plan(task=TASK, prefer="cheapest")


def test_plan_restarts_are_the_command_lines(seed8):
    """``restarts=3`` keeps the shortest of three searches, the same path as
    ``cdpr plan --restarts 3``; a count below one is refused."""
    args = dict(obstacles=[WAREHOUSE], seed=4, dt=0.01, prefer="shortest")
    one = seed8.plan([-1.5, -1, 0.7], [1.5, 1, 0.7], restarts=1, **args)
    three = seed8.plan([-1.5, -1, 0.7], [1.5, 1, 0.7], restarts=3, **args)
    rc, out, err = cli("plan", "--from", "-1.5,-1,0.7", "--to", "1.5,1,0.7", "--obstacles", WAREHOUSE,
                       "--seed", "4", "--restarts", "3", "--dt", "0.01", "--prefer", "shortest", "--json")
    assert rc == 0, err
    assert three["path"] == json.loads(out)["path"]
    assert three["path_length"] < 0.97 * one["path_length"]
    with pytest.raises(ValueError, match="restarts must be 1 to 64"):
        seed8.plan([-1.5, -1, 0.7], [1.5, 1, 0.7], restarts=0, **args)


def _box(center, size, quat_wxyz):
    w, x, y, z = quat_wxyz
    rot = np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])
    return fcl.CollisionObject(fcl.Box(*size), fcl.Transform(rot, np.asarray(center, float)))


def _capsule(a, b, r):
    a, b = np.asarray(a, float), np.asarray(b, float)
    d = b - a
    length = np.linalg.norm(d)
    z = d / length
    # A rotation taking the capsule's z axis to d.
    x = np.cross(z, [1.0, 0, 0]) if abs(z[0]) < 0.9 else np.cross(z, [0, 1.0, 0])
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    rot = np.column_stack([x, y, z])
    return fcl.CollisionObject(fcl.Capsule(r, length), fcl.Transform(rot, (a + b) / 2))


def test_distances_agree_with_fcl(seed8):
    """Random boxes round random poses: every cable-obstacle and body-obstacle distance that
    is positive agrees with FCL's to 1e-6 m."""
    rng = np.random.default_rng(11)
    compared = 0
    for trial in range(30):
        boxes = []
        for k in range(4):
            c = rng.uniform([-2.5, -2.5, 0.2], [2.5, 2.5, 3.0])
            s = rng.uniform(0.1, 0.8, 3)
            yaw = rng.uniform(-90, 90)
            nums = lambda v: "[" + ", ".join(repr(float(x)) for x in v) + "]"
            boxes.append(f'[[obstacle]]\nname = "b{k}"\ncenter = {nums(c)}\nsize = {nums(s)}\n'
                         f'rpy = [0.0, 0.0, {float(yaw)!r}]\n')
        room = cdpr.Room.from_toml("".join(boxes))
        p = rng.uniform([-1.5, -1.5, 0.8], [1.5, 1.5, 2.5])
        yaw = rng.uniform(-20, 20)
        r = seed8.collisions([p], rpy_deg=[0, 0, yaw], room=room)
        ours = r["min_clearance"][0]
        if ours <= 1e-3:
            continue
        # FCL: every cable as a capsule, the platform and fingers as boxes, against every box.
        solved = seed8.solve(list(p), rpy_deg=[0, 0, yaw])
        ends = solved.get("exit_points") or [c["frame_point"] for c in seed8.to_dict()["cables"]]
        lengths = np.array(solved["lengths"])
        units = np.array(solved["unit_vectors"])
        radius = 0.003
        least = np.inf
        for o in room.obstacles():
            ob = _box(o["center"], o["size"], o["quaternion"])
            for i in range(8):
                a = np.array(ends[i])
                b = a + units[i] * lengths[i]
                res = fcl.DistanceResult()
                d = fcl.distance(_capsule(a, b, radius), ob, fcl.DistanceRequest(), res)
                least = min(least, d)
            q = solved["quaternion"]
            rot_q = q
            for center_local, size in [([0, 0, 0], [0.6, 0.6, 0.6]), ([0, 0.1, -0.4], [0.6, 0.1, 0.2]), ([0, -0.1, -0.4], [0.6, 0.1, 0.2])]:
                w, x, y, z = rot_q
                rot = np.array([
                    [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                    [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                    [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
                ])
                center = p + rot @ np.array(center_local, float)
                body = fcl.CollisionObject(fcl.Box(*size), fcl.Transform(rot, center))
                res = fcl.DistanceResult()
                least = min(least, fcl.distance(body, ob, fcl.DistanceRequest(), res))
        np.testing.assert_allclose(ours, least, atol=1e-6, err_msg=f"trial {trial}")
        compared += 1
    assert compared >= 15


def _robot_parts(seed8, p, yaw, radius=0.003):
    """FCL objects of seed8 at position p, yaw (deg): eight cable capsules and three body boxes."""
    solved = seed8.solve(list(p), rpy_deg=[0, 0, yaw])
    ends = solved.get("exit_points") or [c["frame_point"] for c in seed8.to_dict()["cables"]]
    lengths = np.array(solved["lengths"])
    units = np.array(solved["unit_vectors"])
    parts = []
    for i in range(8):
        a = np.array(ends[i])
        parts.append(_capsule(a, a + units[i] * lengths[i], radius))
    w, x, y, z = solved["quaternion"]
    rot = np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])
    for center_local, size in [([0, 0, 0], [0.6, 0.6, 0.6]), ([0, 0.1, -0.4], [0.6, 0.1, 0.2]),
                               ([0, -0.1, -0.4], [0.6, 0.1, 0.2])]:
        center = np.asarray(p, float) + rot @ np.array(center_local, float)
        parts.append(fcl.CollisionObject(fcl.Box(*size), fcl.Transform(rot, center)))
    return parts


def test_mesh_distances_agree_with_fcl(seed8):
    """The tank (a 192-triangle OBJ) as FCL's BVH mesh model: at random poses round it, the
    least positive distance of every cable and body part agrees with ours to 5e-6 m (FCL's GJK
    is the looser of the two) and is never below ours."""
    room = cdpr.Room.load(TANK)
    (tank,) = room.obstacles()
    assert tank["mesh"].endswith("tank.obj") and tank["triangles"] == 192
    verts, faces = [], []
    for line in (REPO / "assets" / "rooms" / "tank.obj").read_text().splitlines():
        if line.startswith("v "):
            verts.append([float(v) for v in line.split()[1:4]])
        elif line.startswith("f "):
            faces.append([int(v) - 1 for v in line.split()[1:4]])
    verts = np.array(verts) + np.array([1.5, -1.5, 0.0])
    model = fcl.BVHModel()
    model.beginModel(len(verts), len(faces))
    model.addSubModel(verts, np.array(faces))
    model.endModel()
    mesh = fcl.CollisionObject(model, fcl.Transform())
    rng = np.random.default_rng(5)
    compared = 0
    for trial in range(40):
        p = rng.uniform([0.2, -2.6, 0.9], [2.6, -0.4, 2.6])
        yaw = rng.uniform(-30, 30)
        ours = seed8.collisions([p], rpy_deg=[0, 0, yaw], room=room)["min_clearance"][0]
        if ours <= 1e-3:
            continue
        least = min(fcl.distance(part, mesh, fcl.DistanceRequest(), fcl.DistanceResult())
                    for part in _robot_parts(seed8, p, yaw))
        # FCL's capsule-to-triangle distance is iterative (GJK): here up to 1.4e-6 m long (trial
        # 17, cable 8: FCL 0.1212729 m; ours 0.12127148263954, which a ternary search of the
        # convex point-to-triangle distance along the cable reproduces to 1e-16).
        np.testing.assert_allclose(ours, least, atol=5e-6, err_msg=f"trial {trial} at {p}")
        assert ours <= least + 1e-9, f"trial {trial}: ours {ours} above FCL's {least}"
        compared += 1
    assert compared >= 20


def test_the_workspace_marks_the_colliding_points_as_the_command_line(seed8, tmp_path):
    w = seed8.workspace(resolution=8, feasibility_only=True, obstacles=WAREHOUSE)
    rc, out, err = cli("workspace", "--resolution", "8", "--feasibility-only", "--obstacles",
                       WAREHOUSE, "--json", "--out", str(tmp_path / "w.csv"))
    assert rc == 0, err
    assert int(w["collision"].sum()) == json.loads(out)["colliding"] > 0
    csv = np.genfromtxt(tmp_path / "w.csv", delimiter=",", names=True)
    np.testing.assert_array_equal(w["collision"], csv["collision"] == 1)
    free = seed8.workspace(resolution=8, feasibility_only=True)
    assert not free["collision"].any()
