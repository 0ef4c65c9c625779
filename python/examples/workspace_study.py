"""Workspace study: IPAnema 2 (from its CASPR model) carrying three payloads.

Loads IPAnema 2 from the CASPR cables/bodies XML shipped beside this script (BSD-3, see
data/CASPR_LICENSE), computes its wrench-feasible workspace for 0, 15 and 30 kg of payload on a
32³ grid of the frame's box, prints the feasible volume, and saves a figure: the volume against the
payload, and the horizontal slice with the most feasible points, coloured by capacity margin.

    pip install ./python[examples]
    python python/examples/workspace_study.py [--resolution 32] [--out workspace_study.png]
"""

import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import cdpr  # noqa: E402

HERE = pathlib.Path(__file__).resolve().parent


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--resolution", type=int, default=32)
    ap.add_argument("--payloads", type=float, nargs="+", default=[0.0, 15.0, 30.0])
    ap.add_argument("--out", default=str(HERE / "workspace_study.png"))
    args = ap.parse_args()

    base = cdpr.Robot.load(str(HERE / "data" / "IPAnema_2_cables.xml"))
    results = []
    for kg in args.payloads:
        w = base.with_payload(kg).workspace(resolution=args.resolution)
        results.append(w)
        print(f"payload {kg:5.1f} kg: {w['feasible'].sum():6d} of {len(w['feasible'])} points feasible, "
              f"volume {w['volume_m3']:.2f} m³")

    fig, (ax0, ax1) = plt.subplots(1, 2, figsize=(11, 4.5), constrained_layout=True)
    ax0.plot(args.payloads, [w["volume_m3"] for w in results], "o-", color="#31688e")
    ax0.set_xlabel("payload (kg)")
    ax0.set_ylabel("wrench-feasible volume (m³)")
    ax0.set_title(f"{base.name}: feasible volume, {args.resolution}³ grid")
    ax0.grid(alpha=0.3)

    w = results[len(results) // 2]
    z = w["positions"][:, 2]
    layers = np.unique(z)
    # The horizontal layer with the most feasible points.
    layer = layers[np.argmax([w["feasible"][np.isclose(z, h)].sum() for h in layers])]
    sel = np.isclose(z, layer)
    p, feasible, margin = w["positions"][sel], w["feasible"][sel], w["margin"][sel]
    ax1.scatter(p[~feasible, 0], p[~feasible, 1], s=8, c="#dddddd", label="infeasible")
    sc = ax1.scatter(p[feasible, 0], p[feasible, 1], s=14, c=margin[feasible], cmap="viridis")
    fig.colorbar(sc, ax=ax1, label="capacity margin (N)")
    ax1.set_aspect("equal")
    ax1.set_xlabel("x (m)")
    ax1.set_ylabel("y (m)")
    ax1.set_title(f"slice z = {layer:.2f} m, payload {args.payloads[len(results) // 2]:.0f} kg")
    ax1.legend(loc="upper right", fontsize=8)
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
