#!/usr/bin/env python3
"""A robot towing two trailers, defined in Python by its vector fields, deforms its path.

Hilare 2 pulls a first trailer hitched l_r behind its centre (as the built-in `trailer`
model, spec §9) and a second trailer hitched on the first one's axle. The configuration
q = (x, y, theta, phi1, phi2) has relative angles, phi1 = theta_1 - theta and
phi2 = theta_2 - theta_1, so that both hitch angles are bounded like the built-in model's.
Only the vector fields are given: the Jacobians are finite differences (FieldModel).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/two_trailers.py --out out/py_two_trailers
"""

import argparse
import math
import os

import numpy as np

import pathdeform as pd

L_R = 0.65   # robot centre to the first hitch [m]
L_1 = 0.90   # first hitch to the first trailer's axle (= the second hitch) [m]
L_2 = 0.90   # second hitch to the second trailer's axle [m]
MAX_HITCH = math.radians(70.0)  # bound on |phi1| and |phi2| [rad]


def fields(q):
    """B(q) = [X_1 X_2 | X_3 X_4 X_5]: the two control fields (u_1 speed [m/s], u_2 turning
    rate [rad/s]), then the three rolling constraints' covectors, transposed, as extra
    fields: u_perp = 0 exactly when no wheel slips (spec §9.1 for one trailer)."""
    _, _, th, p1, p2 = q
    c, s = math.cos(th), math.sin(th)
    c1, s1 = math.cos(th + p1), math.sin(th + p1)            # first trailer heading
    c2, s2 = math.cos(th + p1 + p2), math.sin(th + p1 + p2)  # second trailer heading
    x1 = [c, s, 0.0, -math.sin(p1) / L_1,
          math.sin(p1) / L_1 - math.cos(p1) * math.sin(p2) / L_2]
    x2 = [0.0, 0.0, 1.0, -1.0 - (L_R / L_1) * math.cos(p1),
          (L_R / L_1) * math.cos(p1) + L_R * math.sin(p1) * math.sin(p2) / L_2]
    robot = [-s, c, 0.0, 0.0, 0.0]
    axle1 = [-s1, c1, -(L_1 + L_R * math.cos(p1)), -L_1, 0.0]
    axle2 = [-s2, c2, -(L_2 + L_1 * math.cos(p2) + L_R * math.cos(p1 + p2)),
             -(L_2 + L_1 * math.cos(p2)), -L_2]
    return np.array([x1, x2, robot, axle1, axle2]).T


def robot_frame(q):
    return (q[0], q[1], q[2])


def trailer1_frame(q):
    """Origin at the first hitch, x axis along the first trailer."""
    return (q[0] - L_R * math.cos(q[2]), q[1] - L_R * math.sin(q[2]), q[2] + q[3])


def trailer2_frame(q):
    """Origin at the second hitch (the first trailer's axle), x axis along the second trailer."""
    hx, hy, h1 = trailer1_frame(q)
    return (hx - L_1 * math.cos(h1), hy - L_1 * math.sin(h1), h1 + q[4])


def box(x0, y0, x1, y1):
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out/py_two_trailers", help="output directory")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)

    model = pd.FieldModel(
        "two_trailers", 5, 2, fields,
        frames=[("robot", robot_frame), ("trailer1", trailer1_frame), ("trailer2", trailer2_frame)],
        angle_coordinates=[2, 3, 4], bounds=[(3, MAX_HITCH), (4, MAX_HITCH)],
        coordinate_names=["x", "y", "theta", "phi1", "phi2"])
    bodies = [pd.Body(0, box(-0.4, -0.3, 0.4, 0.3)),
              pd.Body(1, box(-1.1, -0.35, -0.2, 0.35)),
              pd.Body(2, box(-1.1, -0.35, -0.45, 0.35))]

    # The first trailer moves as the built-in model's: a check of the fields.
    segments = [([1.0, 0.25], 3.0), ([1.0, -0.25], 3.0)]
    check = pd.integrateInputs(model, np.zeros(5), segments, 0.05)
    builtin = pd.integrateInputs(pd.Trailer(L_R, L_1, MAX_HITCH), np.zeros(4), segments, 0.05)
    agreement = np.abs(check.samples()[:4] - builtin.samples()).max()

    # A straight path of 16 m in a corridor, a box on the left of it, then one on the right.
    path = pd.integrateInputs(model, np.zeros(5), [([1.0, 0.0], 16.0)], 0.08)
    initial = path.samples().copy()
    polygons = [box(5.0, 0.1, 5.6, 0.7), box(11.0, -0.7, 11.5, -0.15),
                box(-3.0, 1.3, 17.0, 1.5), box(-3.0, -1.5, 17.0, -1.3)]
    points = np.vstack([pd.sampleBoundary(p, 0.05) for p in polygons])
    obstacles = pd.ObstaclePoints(points)

    deformer = pd.Deformer(model, bodies, pd.DeformationSettings(fourier_order=4))
    result = deformer.deform(path, obstacles)
    metrics = pd.measure(deformer, pd.Path(path.length(), initial), path, obstacles)
    max_hitch = np.abs(path.samples()[3:]).max()

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(12, 6), gridspec_kw={"height_ratios": [1.6, 1]})
    for polygon in polygons:
        ax.fill(polygon[:, 0], polygon[:, 1], color="0.8", zorder=0)
    ax.plot(initial[0], initial[1], "--", color="0.4", label="initial path (robot centre)")
    q = path.samples()
    ax.plot(q[0], q[1], color="tab:blue", lw=2, label="deformed path")
    colours = ["tab:blue", "tab:orange", "tab:green"]
    for j in range(0, path.sampleCount(), 16):
        for body, footprint in zip(bodies, pd.sim.footprints(model, bodies, path.sample(j))):
            ax.fill(footprint[:, 0], footprint[:, 1], fill=False, ec=colours[body.frame], lw=0.7)
    ax.set_aspect("equal")
    ax.set_xlim(-3.0, 17.0)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    fig.suptitle(f"Robot with two trailers (vector fields in Python): {result.status} after "
                 f"{result.iterations} iterations")
    ax.legend(loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=2, fontsize=8, frameon=False)
    s = np.linspace(0.0, path.length(), path.sampleCount())
    ax2.plot(s, np.degrees(q[3]), label="phi1")
    ax2.plot(s, np.degrees(q[4]), label="phi2")
    ax2.axhline(math.degrees(MAX_HITCH), color="0.5", ls=":")
    ax2.axhline(-math.degrees(MAX_HITCH), color="0.5", ls=":")
    ax2.set_xlabel("s [m]")
    ax2.set_ylabel("hitch angle [deg]")
    ax2.legend(fontsize=8)
    fig.tight_layout()
    figure = os.path.join(args.out, "two_trailers.png")
    fig.savefig(figure, dpi=110)

    print(f"two_trailers: {result.status} after {result.iterations} iterations; min clearance "
          f"{metrics.min_clearance:.3g} m; max |u_perp| {metrics.max_nonholonomic_deviation:.3g}; "
          f"max hitch angle {math.degrees(max_hitch):.1f} deg; first trailer vs built-in "
          f"{agreement:.2g} -> {figure}")
    return 0 if result.status == pd.Status.CollisionFree else 1


if __name__ == "__main__":
    raise SystemExit(main())
