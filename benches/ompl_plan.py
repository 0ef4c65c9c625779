"""`cdpr plan` beside OMPL 2.x on the warehouse bay, one run, one machine (the bench of #22).

Both plan the platform's position from the pick to the place pose (orientation fixed, yaw 0)
among assets/rooms/warehouse.toml with the same validity checker: our Python package's
`robot.is_valid` (inside the frame, free of the room with its clearance, the weight held within
the tension limits). OMPL checks each motion at states 5 cm apart (its discrete motion checker);
ours certifies each move whole (the sweep) and checks tensions every 5 cm. Ours: RRT-Connect +
shortcuts (`robot.plan`, five seeds; and the shortest of four searches, `restarts=4`). OMPL: RRTConnect + simplifySolution, RRT* and BIT* at 1 s
and 5 s (five seeds each). Reported: time to the answer, path length (m, positions) and validity
checks (OMPL: calls of the checker; ours: the planner's count). Run:

    python3 -m venv /tmp/bench && /tmp/bench/bin/pip install ./python ompl
    /tmp/bench/bin/python benches/ompl_plan.py

Not in CI (OMPL is a bench dependency only); the figures are in docs/BENCHMARKS.md.
"""

import pathlib
import statistics
import time

import cdpr
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

REPO = pathlib.Path(__file__).resolve().parents[1]
ROOM = str(REPO / "assets" / "rooms" / "warehouse.toml")
START, GOAL = [-1.5, -1.0, 0.7], [1.5, 1.0, 0.7]
SEEDS = [1, 2, 3, 4, 5]


def ours(robot, restarts=1):
    rows = []
    for seed in SEEDS:
        # The shortest candidate: the planner's geometry, as OMPL's paths are judged.
        doc = robot.plan(START, GOAL, obstacles=[ROOM], seed=seed, dt=0.01, prefer="shortest",
                         restarts=restarts)
        assert doc["found"], doc["reason"]
        rows.append((doc["planning_time_s"], doc["path_length"], doc["validity_checks"]))
    return rows


def ompl_runs(robot, room, make, limit, simplify):
    rows = []
    for seed in SEEDS:
        ou.RNG.setSeed(seed)
        space = ob.RealVectorStateSpace(3)
        bounds = ob.RealVectorBounds(3)
        for k, (lo, hi) in enumerate([(-3.2, 3.2), (-3.2, 3.2), (0.3, 3.3)]):
            bounds.setLow(k, lo)
            bounds.setHigh(k, hi)
        space.setBounds(bounds)
        ss = og.SimpleSetup(space)
        calls = [0]

        def valid(s):
            calls[0] += 1
            return robot.is_valid([s[0], s[1], s[2]], room=room)

        ss.setStateValidityChecker(valid)
        ss.getSpaceInformation().setStateValidityCheckingResolution(0.05 / space.getMaximumExtent())
        start, goal = space.allocState(), space.allocState()
        for k in range(3):
            start[k], goal[k] = START[k], GOAL[k]
        ss.setStartAndGoalStates(start, goal)
        ss.setPlanner(make(ss.getSpaceInformation()))
        t0 = time.perf_counter()
        solved = ss.solve(limit)
        if solved and simplify:
            ss.simplifySolution()
        took = time.perf_counter() - t0
        length = ss.getSolutionPath().length() if solved else float("nan")
        rows.append((took, length, calls[0]))
    return rows


def show(name, rows):
    t = statistics.median(r[0] for r in rows)
    length = statistics.median(r[1] for r in rows)
    checks = statistics.median(r[2] for r in rows)
    print(f"| {name} | {t * 1e3:.1f} ms | {length:.3f} m | {checks:.0f} |")
    return t, length


def main():
    ou.setLogLevel(ou.LogLevel.LOG_NONE) if hasattr(ou, "LogLevel") else ou.setLogLevel(ou.LOG_NONE)
    robot = cdpr.Robot.builtin("seed8")
    room = cdpr.Room.load(ROOM)
    print("| planner | time (median of 5 seeds) | path length | validity checks |")
    print("|---|---|---|---|")
    t_ours, l_ours = show("cdpr plan --restarts 1 (RRT-Connect + shortcuts)", ours(robot))
    t_four, l_four = show("cdpr plan (default: the shortest of four searches)", ours(robot, 4))
    results = {}
    results["RRTConnect + simplify"] = show(
        "OMPL RRTConnect + simplifySolution", ompl_runs(robot, room, og.RRTConnect, 1.0, True))
    for limit in (1.0, 5.0):
        results[f"RRT* {limit:g} s"] = show(
            f"OMPL RRT* ({limit:g} s)", ompl_runs(robot, room, og.RRTstar, limit, False))
        results[f"BIT* {limit:g} s"] = show(
            f"OMPL BIT* ({limit:g} s)", ompl_runs(robot, room, og.BITstar, limit, False))
    for name, (t, length) in results.items():
        print(f"ours / {name}: time {t_ours / t:.3f}x, length {l_ours / length:.3f}x; "
              f"with --restarts 4: time {t_four / t:.3f}x, length {l_four / length:.3f}x")


if __name__ == "__main__":
    main()
