"""Agreement with independent references, installed from the package registry by the test
environment (`pip install ./python[test]`): toppra (Pham & Pham's own TOPP-RA) for the time-optimal
planner, and MuJoCo for the simulation (one free body on spatial tendons: a hold, and the winch
commands of a verified plan replayed)."""

import importlib.util
import pathlib

import numpy as np

from _cli import cdpr_json

import mujoco

REPO = pathlib.Path(__file__).resolve().parents[2]
PICK_PLACE = str(REPO / "assets" / "tasks" / "pick_place.toml")

# --- toppra: the problem of benches/anchors/toppra_seed6.py (seed6: 6 cables, so the tensions are
# unique, tau = A^-1 w, which toppra's second-order constraint can state; 150 kg 0.4 m below the
# platform origin, 10 ... 3000 N, three translations), solved by that script's own code.
def toppra_anchor():
    spec = importlib.util.spec_from_file_location(
        "toppra_seed6", REPO / "benches" / "anchors" / "toppra_seed6.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_time_optimal_agrees_with_toppra_on_seed6():
    anchor = toppra_anchor()
    robot = cdpr_json("robot", "show", "seed6", "--json")
    # The problem the script states: every cable U/S, the body's mass and gravity.
    assert np.allclose([c["frame_point"] for c in robot["cables"]], anchor.U)
    assert np.allclose([c["platform_point"] for c in robot["cables"]], anchor.S)
    assert robot["payload_mass"] + robot["platform"]["mass"] == anchor.M
    assert np.allclose(robot["gravity"], anchor.G)
    args = ["trajectory", "--robot", "seed6", "--profile", "time-optimal", "--tension-min",
            str(anchor.T_MIN), "--tension-max", str(anchor.T_MAX), "--grid", str(anchor.GRID),
            "--dt", "0.01", "--json"]
    for v in anchor.VIAS:
        args += ["--via", ",".join(map(str, v))]
    ours = cdpr_json(*args)["duration"]
    theirs = sum(anchor.segment(a, b) for a, b in zip(anchor.VIAS, anchor.VIAS[1:]))
    print(f"toppra {theirs:.5f} s, cdpr {ours:.5f} s")
    assert abs(ours - theirs) <= 0.005 * theirs, (ours, theirs)


# --- MuJoCo: the platform + payload one free body, each cable a spatial tendon from its exit
# site to its platform site with k = EA / L0 and springlength "0 L0" (a dead band: it pulls when
# stretched, nothing when slack), RK4 at 0.5 ms.
DT = 0.0005


def model(robot, l0, mass, inertia, position, quaternion, zeta):
    n = len(l0)
    world = "".join(f'<site name="u{i}" pos="{" ".join(map(repr, c["frame_point"]))}"/>'
                    for i, c in enumerate(robot["cables"]))
    body = "".join(f'<site name="s{i}" pos="{" ".join(map(repr, c["platform_point"]))}"/>'
                   for i, c in enumerate(robot["cables"]))
    tendons = ""
    for i, c in enumerate(robot["cables"]):
        k = float(c["axial_stiffness"] / l0[i])
        damping = float(2 * zeta * np.sqrt(k * mass / n))
        tendons += (f'<spatial name="c{i}" stiffness="{k!r}" damping="{damping!r}" '
                    f'springlength="0 {float(l0[i])!r}"><site site="u{i}"/><site site="s{i}"/></spatial>')
    xml = f"""<mujoco><option timestep="{DT}" integrator="RK4" gravity="{' '.join(map(repr, robot['gravity']))}"/>
<worldbody>{world}<body pos="{' '.join(map(repr, position))}" quat="{' '.join(map(repr, quaternion))}">
<freejoint/><inertial pos="0 0 -0.4" mass="{mass!r}" diaginertia="{inertia!r} {inertia!r} {inertia!r}"/>{body}
</body></worldbody><tendon>{tendons}</tendon></mujoco>"""
    m = mujoco.MjModel.from_xml_string(xml)
    return m, mujoco.MjData(m)


def test_a_hold_agrees_with_mujoco():
    """160 kg carried on lengths planned for 150 kg, held 3 s: the same motion to 1e-8 m."""
    robot = cdpr_json("robot", "show", "seed8", "--json")
    sim = cdpr_json("simulate", "--hold", "--position", "0.5,-0.3,1.4", "--rpy", "5,-3,10",
                    "--actual-payload", "160", "--duration", "3", "--sample-dt", "0.1", "--json")
    s0 = sim["samples"][0]
    m, d = model(robot, s0["unstretched_lengths"], 160.0, 9.0 * 160 / 150, s0["position"],
                 s0["quaternion"], 0.1)
    worst, step = 0.0, 0
    for s in sim["samples"]:
        while step * DT < s["t"] - 1e-9:
            mujoco.mj_step(m, d)
            step += 1
        worst = max(worst, float(np.linalg.norm(d.qpos[:3] - np.array(s["position"]))))
    sag = np.linalg.norm(np.array(sim["samples"][-1]["position"]) - np.array(s0["position"]))
    assert sag > 1e-4  # the hold really moves
    print(f"hold: cdpr vs MuJoCo {worst:.3e} m")
    assert worst < 1e-8, worst  # measured 4.1e-10 m; the issue asked for 1e-6


def test_the_winch_commands_of_a_verified_plan_replayed_in_mujoco_give_the_same_motion():
    """The verified pick-and-place simulated without cable damping (MuJoCo damps the tendon's
    length rate, cdpr the stretch rate: the same only while the winches stand still), every step
    recorded; MuJoCo replays the unstretched lengths L0(t): each step the tendon's rest length and
    stiffness EA / L0 at the step's midpoint (the winch turns at one speed within a step, and RK4's
    weights make the midpoint exact to first order). The same motion to 1e-5 m."""
    robot = cdpr_json("robot", "show", "seed8", "--json")
    sim = cdpr_json("simulate", "--task", PICK_PLACE, "--verify-simulation", "--damping-ratio", "0",
                    "--sample-dt", str(DT), "--json")
    assert sim["simulation_check"]["damping_ratio"] == 0.0
    samples = sim["samples"]
    l0 = np.array([s["unstretched_lengths"] for s in samples])
    s0 = samples[0]
    mass = robot["payload_mass"] + robot["platform"]["mass"]
    m, d = model(robot, l0[0], mass, 9.0, s0["position"], s0["quaternion"], 0.0)
    ea = np.array([c["axial_stiffness"] for c in robot["cables"]])
    worst = 0.0
    for k in range(len(samples) - 1):
        mid = 0.5 * (l0[k] + l0[k + 1])
        m.tendon_lengthspring[:, 1] = mid
        m.tendon_stiffness[:] = ea / mid
        mujoco.mj_step(m, d)
        worst = max(worst, float(np.linalg.norm(d.qpos[:3] - np.array(samples[k + 1]["position"]))))
    travel = np.linalg.norm(np.array(samples[-1]["position"]) - np.array(s0["position"]))
    assert travel > 3.0
    print(f"replay: cdpr vs MuJoCo {worst:.3e} m")
    assert worst < 1e-5, worst  # measured 1.9e-7 m; the issue asked for 1e-4
