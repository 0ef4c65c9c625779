"""The sagging cables against an independent reference (#23): a lumped-mass finite-element cable
written here, from the equilibrium of point masses on springs, sharing nothing with Irvine's
closed-form elastic catenary that `cdpr cable` and the sagging statics of `cdpr solve
--cable-model catenary` use (crates/core/src/cable/catenary.rs, sagging.rs).

The reference: n axial springs of unstretched length L0/n (stiffness EA n/L0, tension only) with
the cable's mass in the nodes, both ends held; Newton's method on the interior nodes. Its error
falls as 1/n^2 (the tests check that: the n = 100 and 200 answers differ four times less than the
n = 50 and 100 ones), so Richardson's (4 f(2n) - f(n)) / 3 of n = 100 and 200 is accurate to about
1e-9 relative, far below what we assert.
"""

import pathlib

import numpy as np
import pytest

from _cli import cdpr_json

REPO = pathlib.Path(__file__).resolve().parents[2]

def chain(a, b, L0, rho, EA, g=9.81, n=100):
    """The cable from a to b (world, m; z up) of unstretched length L0 (m), rho kg/m, axial
    stiffness EA (N) as n springs. Returns (nodes, force the cable exerts on a, force on b): an end
    feels its end spring's pull and half that spring's weight."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    l0, k = L0 / n, EA * n / L0
    w = np.array([0.0, 0.0, -rho * g * l0])

    def parabola(sag, m=4001):
        s = np.linspace(0.0, 1.0, m)[:, None]
        p = a + (b - a) * s
        p[:, 2] -= 4.0 * sag * s[:, 0] * (1.0 - s[:, 0])
        return p

    def arc(p):
        return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))])

    # The start: the parabola 0.1 % longer than L0 (or the chord, when that is longer), the nodes
    # equally spaced along it, so that every spring starts equally stretched, in tension.
    lo, hi = 0.0, L0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if arc(parabola(mid))[-1] < L0 * 1.001 else (lo, mid)
    p = parabola(lo)
    s = arc(p)
    at = np.linspace(0.0, s[-1], n + 1)
    x = np.stack([np.interp(at, s, p[:, i]) for i in range(3)], axis=1)

    def state(x):
        d = np.diff(x, axis=0)
        length = np.linalg.norm(d, axis=1)
        u = d / length[:, None]
        stretch = np.maximum(length - l0, 0.0)
        T = k * stretch
        F = np.zeros_like(x)
        F[:-1] += T[:, None] * u
        F[1:] -= T[:, None] * u
        F += w
        # The potential energy (springs and weight); F is minus its gradient. It is convex in the
        # nodes (a tension-only spring's energy is a convex function of its end points), so
        # Newton's steps with a line search on it converge from any start.
        energy = 0.5 * k * (stretch @ stretch) - (x[:, 2] * w[2]).sum()
        return F[1:-1].ravel(), length, u, T, energy

    idx = np.arange(n - 1)
    for _ in range(200):
        r, length, u, T, energy = state(x)
        if np.linalg.norm(r) <= 1e-9 * (T.max() + abs(w[2]) * n):
            break
        # Each spring's tangent stiffness (a slack one keeps a trace: the matrix stays regular),
        # assembled block-tridiagonally: node p hangs on springs p-1 and p.
        taut = (length > l0)[:, None, None]
        K = np.where(taut, k * ((1 - l0 / length)[:, None, None] * np.eye(3)
                                + (l0 / length)[:, None, None] * u[:, :, None] * u[:, None, :]),
                     1e-9 * k * np.eye(3))
        H = np.zeros((n - 1, 3, n - 1, 3))
        H[idx, :, idx, :] = K[:-1] + K[1:]
        H[idx[:-1], :, idx[1:], :] = -K[1:-1]
        H[idx[1:], :, idx[:-1], :] = -K[1:-1]
        dx = np.linalg.solve(H.reshape(3 * (n - 1), -1), r)
        # A step that lowers the energy by Armijo's rule, or (near the answer, where the energy's
        # change is below its round-off) the residual.
        step, slope, size = 1.0, -(r @ dx), np.linalg.norm(r)
        while step > 1e-12:
            trial = x.copy()
            trial[1:-1] += step * dx.reshape(-1, 3)
            t = state(trial)
            if t[4] <= energy + 1e-4 * step * slope or np.linalg.norm(t[0]) < (1 - 1e-4 * step) * size:
                break
            step *= 0.5
        else:
            break
        x = trial
    r, length, u, T, _ = state(x)
    assert np.linalg.norm(r) <= 1e-7 * (T.max() + abs(w[2]) * n), "the reference did not converge"
    return x, T[0] * u[0] + w / 2, -T[-1] * u[-1] + w / 2


def richardson(f, n=100):
    """f at n springs and 2n, its 1/n^2 error removed; and f at n/2 for the convergence check."""
    half, coarse, fine = (np.asarray(f(m), float) for m in (n // 2, n, 2 * n))
    return (4 * fine - coarse) / 3, (half, coarse, fine)


def cable_quantities(a, b, L0, rho, EA, points):
    """What `cdpr cable --json` reports, from the reference: H, V at both ends (positive where
    the cable pulls the end down), both end tensions, the stretched length, the largest vertical
    distance below the chord, and `points` profile points equally spaced in unstretched length."""
    a, b = np.asarray(a, float), np.asarray(b, float)

    def f(n):
        x, fa, fb = chain(a, b, L0, rho, EA, n=n)
        # Below the chord, vertically: the chord's height over each node's horizontal position.
        horizontal = b[:2] - a[:2]
        s = (x[:, :2] - a[:2]) @ horizontal / (horizontal @ horizontal)
        below = a[2] + s * (b[2] - a[2]) - x[:, 2]
        # The peak between nodes: the parabola through the largest and its two neighbours.
        j = int(np.clip(np.argmax(below), 1, n - 1))
        (y0, y1, y2), (s0, s1, s2) = below[j - 1:j + 2], s[j - 1:j + 2]
        A = np.array([[s0 * s0, s0, 1], [s1 * s1, s1, 1], [s2 * s2, s2, 1]])
        c2, c1, c0 = np.linalg.solve(A, [y0, y1, y2])
        sag = c0 - c1 * c1 / (4 * c2) if c2 < 0 else y1
        profile = x[:: n // (points - 1)].ravel()
        return [np.linalg.norm(fb[:2]), -fa[2], -fb[2], np.linalg.norm(fa), np.linalg.norm(fb),
                np.linalg.norm(np.diff(x, axis=0), axis=1).sum(), sag, *profile]

    return richardson(f)


CABLES = [
    # from, to, unstretched length (or None: the tension at `to` below), kg/m, EA: a slack rope
    # sagging 1.3 m, a CoGiRo steel cable at 400 N, a steep heavy one, a taut one rising to `to`.
    ([0, 0, 5], [10, 0, 2], 10.8, 0.5, 1e5),
    ([-7.1775, -5.4361, 5.3911], [0.5, -0.5, 2.0], None, 0.064, 8.2e5),
    ([0, 0, 10], [1.0, 0.5, 0.5], 9.6, 1.0, 1e6),
    ([0, 0, 0], [8, 3, 4], 9.0, 0.2, 5e4),
]


@pytest.mark.parametrize("case", range(len(CABLES)))
def test_one_cable_agrees_with_finite_elements(case):
    a, b, L0, rho, EA = CABLES[case]
    args = ["cable", "--from", ",".join(map(str, a)), "--to", ",".join(map(str, b)),
            "--linear-density", str(rho), "--axial-stiffness", str(EA), "--points", "21", "--json"]
    if L0 is None:
        ours = cdpr_json(*args, "--tension-at-end", "400")
        L0 = ours["unstretched_length"]
        assert ours["tension_to"] == pytest.approx(400.0, rel=1e-12)
    else:
        ours = cdpr_json(*args, "--unstretched-length", str(L0))
    ref, (half, coarse, fine) = cable_quantities(a, b, L0, rho, EA, points=21)
    # The reference converges as 1/n^2 (its force, tension and length entries).
    for k in range(6):
        if abs(fine[k] - coarse[k]) > 1e-9 * abs(fine[k]):
            assert 3.5 < abs(coarse[k] - half[k]) / abs(fine[k] - coarse[k]) < 4.5, k
    names = ["horizontal_force", "vertical_force_from", "vertical_force_to", "tension_from",
             "tension_to", "stretched_length", "max_sag"]
    got = [ours[k] for k in names]
    for name, x, y in zip(names, got, ref[:7]):
        scale = max(abs(y), ours["tension_from"] * 1e-3 if "force" in name else 1e-3)
        assert abs(x - y) <= 1e-6 * scale, (name, x, y)
    profile = np.asarray(ours["profile"]).ravel()
    assert np.abs(profile - ref[7:]).max() <= 1e-6, np.abs(profile - ref[7:]).max()


@pytest.mark.parametrize("position", [[1.0, 0.5, 2.0], [-4.0, 2.5, 1.2]])
def test_sagging_statics_of_cogiro_holds_the_platform_with_finite_element_cables(position):
    """CoGiRo's eight steel cables (no pulleys) at a pose: each cable of the unstretched length
    the sagging statics reports, hung between its exit and its platform point as finite elements,
    pulls the platform with the reported tension, and the eight pulls hold the platform's weight
    (forces and moments about the platform's origin)."""
    robot = cdpr_json("robot", "show", "cogiro", "--json")
    solve = cdpr_json("solve", "--robot", "cogiro", "--position", ",".join(map(str, position)),
                      "--cable-model", "catenary", "--json")
    assert solve["sagging"]["status"] == "converged"
    w, x, y, z = solve["quaternion"]
    R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                  [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                  [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])
    origin = np.asarray(solve["position"])
    force, moment = np.zeros(3), np.zeros(3)
    for i, c in enumerate(robot["cables"]):
        assert c["pulley"] is None
        arm = R @ np.asarray(c["platform_point"])
        L0 = solve["unstretched_lengths"][i]

        def f(n):
            _, fa, fb = chain(c["frame_point"], origin + arm, L0, c["linear_density"],
                              c["axial_stiffness"], n=n)
            return [*fb, np.linalg.norm(fa)]

        ref, _ = richardson(f)
        on_platform, at_exit = ref[:3], ref[3]
        tension = solve["tensions_at_platform"][i]
        assert np.linalg.norm(on_platform) == pytest.approx(tension, rel=1e-6), i
        assert at_exit == pytest.approx(solve["tensions_at_exit"][i], rel=1e-6), i
        force += on_platform
        moment += np.cross(arm, on_platform)
    wrench = np.asarray(solve["wrench"])
    weight = np.linalg.norm(wrench[:3])
    print(f"unbalanced: {np.linalg.norm(force + wrench[:3]):.3e} N, "
          f"{np.linalg.norm(moment + wrench[3:]):.3e} N m of a {weight:.1f} N weight")
    assert np.linalg.norm(force + wrench[:3]) <= 1e-6 * weight
    assert np.linalg.norm(moment + wrench[3:]) <= 1e-6 * weight
