"""MuJoCo anchor for benches/sim.rs: the same seed8 model in MuJoCo, timed and cross-checked.

Usage: python benches/mujoco_sim.py PATH/TO/cdpr   (needs `pip install mujoco numpy`; not a
dependency of the build or the tests).

The platform + payload is one free body (150 kg, centre of mass 0.4 m below the platform origin,
9 kg·m² about each axis), each cable a spatial tendon from its frame exit site to its platform site
with the stiffness k = EA / L0 and `springlength = "0 L0"`: a dead band below L0, so the tendon
pulls when stretched and does nothing when slack (MuJoCo's tendon damping, unlike cdpr's, acts
slack too; the cables here stay taut). L0 and the pose come from `cdpr simulate --hold --json`.
RK4 at dt = 0.5 ms, 20,000 steps (10 s) from 2 mm off the pose, timed with `mujoco.rollout`
(the loop in C) and with a Python loop of `mj_step`. Then a cross-check: with 160 kg carried and
the lengths planned for 150 kg, both simulators settle the platform to the same pose.
"""

import json
import statistics
import subprocess
import sys
import time

import mujoco
import numpy as np
from mujoco import rollout

POSE = ["--position", "0.5,-0.3,1.4", "--rpy", "5,-3,10"]
ZETA = 0.1
DT = 0.0005
STEPS = 20_000


def cdpr_json(exe, *args):
    return json.loads(subprocess.run([exe, *args], check=True, capture_output=True).stdout)


def model_xml(robot, l0, mass, inertia, position, quaternion):
    ea = [c["axial_stiffness"] for c in robot["cables"]]
    n = len(l0)
    sites_world = "".join(
        f'<site name="u{i}" pos="{" ".join(map(str, c["frame_point"]))}" size="0.02"/>'
        for i, c in enumerate(robot["cables"])
    )
    sites_body = "".join(
        f'<site name="s{i}" pos="{" ".join(map(str, c["platform_point"]))}" size="0.02"/>'
        for i, c in enumerate(robot["cables"])
    )
    tendons = ""
    for i in range(n):
        k = ea[i] / l0[i]
        c = float(2 * ZETA * np.sqrt(k * mass / n))
        tendons += (
            f'<spatial name="c{i}" stiffness="{k!r}" damping="{c!r}" springlength="0 {l0[i]!r}">'
            f'<site site="u{i}"/><site site="s{i}"/></spatial>'
        )
    g = " ".join(map(str, robot["gravity"]))
    return f"""
<mujoco>
  <option timestep="{DT}" integrator="RK4" gravity="{g}"/>
  <worldbody>
    {sites_world}
    <body name="platform" pos="{' '.join(map(repr, position))}" quat="{' '.join(map(repr, quaternion))}">
      <freejoint/>
      <inertial pos="0 0 -0.4" mass="{mass}" diaginertia="{inertia} {inertia} {inertia}"/>
      {sites_body}
    </body>
  </worldbody>
  <tendon>{tendons}</tendon>
</mujoco>"""


def main():
    exe = sys.argv[1]
    robot = cdpr_json(exe, "robot", "show", "seed8", "--json")
    hold = cdpr_json(exe, "simulate", "--hold", *POSE, "--duration", "0.001", "--json")
    s0 = hold["samples"][0]
    l0 = s0["unstretched_lengths"]
    m = mujoco.MjModel.from_xml_string(
        model_xml(robot, l0, 150.0, 9.0, s0["position"], s0["quaternion"])
    )
    d = mujoco.MjData(m)
    d.qpos[0] += 0.002
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state0 = np.empty(mujoco.mj_stateSize(m, spec))
    mujoco.mj_getState(m, d, state0, spec)

    times = []
    for _ in range(15):
        t0 = time.perf_counter()
        rollout.rollout(m, d, state0, nstep=STEPS)
        times.append((time.perf_counter() - t0) * 1e3)
    print(f"mujoco_rollout_ms {statistics.median(times):.3f}")

    times = []
    for _ in range(5):
        mujoco.mj_setState(m, d, state0, spec)
        t0 = time.perf_counter()
        for _ in range(STEPS):
            mujoco.mj_step(m, d)
        times.append((time.perf_counter() - t0) * 1e3)
    print(f"mujoco_python_loop_ms {statistics.median(times):.3f}")

    # Cross-check: 160 kg carried, lengths planned for 150 kg: the settled pose of both.
    settle = cdpr_json(
        exe, "simulate", "--hold", *POSE, "--actual-payload", "160", "--duration", "10",
        "--sample-dt", "1", "--json",
    )
    ours = np.array(settle["samples"][-1]["position"])
    m2 = mujoco.MjModel.from_xml_string(
        model_xml(robot, l0, 160.0, 9.0 * 160 / 150, s0["position"], s0["quaternion"])
    )
    d2 = mujoco.MjData(m2)
    for _ in range(STEPS):
        mujoco.mj_step(m2, d2)
    theirs = d2.qpos[:3]
    print(
        "settled with 160 kg: cdpr", np.array2string(ours, precision=7),
        "mujoco", np.array2string(theirs, precision=7),
        f"difference {np.linalg.norm(ours - theirs):.2e} m, sag {np.linalg.norm(ours - np.array(s0['position'])):.3e} m",
    )


if __name__ == "__main__":
    main()
