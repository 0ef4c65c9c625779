"""Anchor for benches/motion.rs: the same time-optimal problem solved by the `toppra` Python
package (Pham & Pham's own implementation). python/tests/test_anchors.py imports this file and
asserts our duration against its `segment` (CI installs toppra with the test extras); to time it:

    python3 -m venv /tmp/venv && /tmp/venv/bin/pip install toppra
    /tmp/venv/bin/python benches/anchors/toppra_seed6.py

Problem: seed6 (6 cables, so the tensions are unique: tau = A^-1 w, which toppra's
second-order constraint F tau <= g can express; with 8 cables the tensions live in a polytope
that toppra cannot state without extra variables), 150 kg at the tool origin 0.4 m below the
platform, 10 ... 3000 N, three translation segments (lift 0.9 m, traverse, lower 0.9 m), 1000 grid
intervals per segment, rest to rest. Prints the duration and the median time of the three
segments' TOPP-RA runs (seidel LP solver, toppra's fastest).
"""
import time

import numpy as np
import toppra as ta
import toppra.constraint as constraint

U = np.array([[-3.5, -3.5, 3.5], [-3.5, -3.5, 3.5], [3.5, -3.5, 3.5],
              [3.5, -3.5, 3.5], [0.0, 3.5, 3.5], [0.0, 3.5, 3.5]])
S = np.array([[-0.3, -0.3, -0.3], [0.3, 0.3, -0.3], [0.3, -0.3, -0.3],
              [-0.3, 0.3, -0.3], [0.3, -0.3, -0.3], [-0.3, 0.3, -0.3]])
M, G, RC = 150.0, np.array([0.0, 0.0, -9.8]), np.array([0.0, 0.0, -0.4])
T_MIN, T_MAX = 10.0, 3000.0
VIAS = [[-0.6, -0.8, 0.7], [-0.6, -0.8, 1.6], [0.6, 0.4, 1.6], [0.6, 0.4, 0.7]]
GRID = 1000


def structure(o):
    """A = J_inv^T (6x6) at position o, no rotation."""
    l = S + o - U
    u = l / np.linalg.norm(l, axis=1)[:, None]
    return np.vstack([u.T, np.cross(S, u).T])


def inv_dyn(q, qd, qdd):
    """Tensions for the platform at q accelerating with qdd (no rotation: no velocity terms)."""
    f = M * (G - qdd)
    w = np.concatenate([f, np.cross(RC, f)])
    return np.linalg.solve(structure(q), w)


F = np.vstack([np.eye(6), -np.eye(6)])
g = np.concatenate([np.full(6, T_MAX), np.full(6, -T_MIN)])


def segment(a, b):
    path = ta.SplineInterpolator([0.0, 1.0], np.array([a, b]))
    pc = constraint.SecondOrderConstraint(
        inv_dyn, lambda q: F, lambda q: g, dof=3,
        discretization_scheme=constraint.DiscretizationType.Collocation)
    grid = np.linspace(0.0, 1.0, GRID + 1)
    algo = ta.algorithm.TOPPRA([pc], path, gridpoints=grid, solver_wrapper="seidel")
    sdd, sd, _ = algo.compute_parameterization(0, 0)
    return float(np.sum(2.0 * np.diff(grid) / (sd[:-1] + sd[1:])))


def main():
    runs = []
    for _ in range(7):
        t0 = time.perf_counter()
        duration = sum(segment(VIAS[k], VIAS[k + 1]) for k in range(3))
        runs.append(time.perf_counter() - t0)
    print(f"toppra: duration {duration:.4f} s, "
          f"median {1e3 * np.median(runs):.1f} ms for 3 x {GRID} intervals")


if __name__ == "__main__":
    main()
