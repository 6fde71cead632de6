#!/usr/bin/env python3
"""Deform a unicycle's path around what its laser sees.

A simulated 360-degree laser on Hilare 2 scans a corridor with two boxes that stand on the
straight path ahead; the scan points are the only obstacles the deformation knows. The path
is bent away from them while its start and goal stay fixed and it stays admissible; scans
from further along the new path show more of the boxes and the path is deformed again.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/deform_scan.py --out out/py_scan
"""

import argparse
import os

import numpy as np

import pathdeform as pd


def box(x0, y0, x1, y1):
    """A counter-clockwise rectangle, (4, 2) [m]."""
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out/py_deform_scan", help="output directory")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)

    model = pd.Unicycle()
    robot = pd.Body(0, box(-0.4, -0.3, 0.4, 0.3))  # Hilare 2's footprint in its frame [m]
    path = pd.integrateInputs(model, np.zeros(3), [([1.0, 0.0], 8.0)], 0.04)  # 8 m ahead
    initial = path.samples().copy()

    # The true world: corridor walls and two boxes. The laser sees it from the start.
    world = pd.sim.World([box(-1.0, 1.5, 9.0, 1.7), box(-1.0, -1.7, 9.0, -1.5),
                          box(2.5, -0.05, 3.0, 0.6), box(5.5, -0.6, 6.0, -0.05)])
    # A 360-degree laser [rad], 720 beams, 8 m range, 5 mm noise [m].
    laser = pd.sim.Laser(model, pd.sim.LaserSettings(fov=2 * np.pi, beams=720, range=8.0,
                                                     noise=0.005))
    rng = pd.sim.Random(7)

    def scan_from(q):
        """The end points [m] of the beams that hit something, seen from configuration q."""
        return laser.points(laser.scan(world, q, rng), q)

    # First the scan from the start; then, as if the robot had driven on, scans from further
    # along the deformed path (they see faces hidden before), and the path is deformed again:
    # the same Deformer, the same Path deformed in place.
    settings = pd.DeformationSettings(fourier_order=5, max_iterations=400)
    deformer = pd.Deformer(model, [robot], settings)
    history = []
    scan = scan_from(path.sample(0))
    result = deformer.deform(path, pd.ObstaclePoints(scan), lambda r, p: history.append(r))
    for s in (2.0, 4.0, 6.0):
        scan = np.vstack([scan, scan_from(path.at(s))])
    obstacles = pd.ObstaclePoints(scan)
    second = deformer.deform(path, obstacles, lambda r, p: history.append(r))
    iterations = result.iterations + second.iterations
    result = second
    metrics = pd.measure(deformer, pd.Path(path.length(), initial), path, obstacles)
    # Against the true boxes, not only what the laser saw [m].
    true_clearance = min(world.clearance(footprint, 1.0) for j in range(path.sampleCount())
                         for footprint in pd.sim.footprints(model, [robot], path.sample(j)))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(9, 6.5), gridspec_kw={"height_ratios": [3, 1]})
    for polygon in world.obstacles():
        ax.fill(polygon[:, 0], polygon[:, 1], color="0.85", zorder=0)
    ax.plot(scan[:, 0], scan[:, 1], ".", ms=2, color="tab:red", label="scan points")
    ax.plot(initial[0], initial[1], "--", color="0.4", label="initial path")
    q = path.samples()
    ax.plot(q[0], q[1], color="tab:blue", lw=2, label=f"deformed path ({iterations} iterations)")
    for j in range(0, path.sampleCount(), 25):
        (footprint,) = pd.sim.footprints(model, [robot], path.sample(j))
        ax.fill(footprint[:, 0], footprint[:, 1], fill=False, ec="tab:blue", lw=0.7)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    fig.suptitle(f"Unicycle path deformed around a laser scan: {result.status}")
    ax.legend(loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=3, fontsize=8, frameon=False)
    ax2.semilogy(range(1, len(history) + 1), [max(r.potential, 1e-12) for r in history])
    ax2.set_xlabel("iteration (both deformations)")
    ax2.set_ylabel("potential V")
    fig.tight_layout()
    figure = os.path.join(args.out, "deform_scan.png")
    fig.savefig(figure, dpi=110)

    print(f"deform_scan: {result.status} after {iterations} iterations; "
          f"{len(scan)} scan points; min clearance {metrics.min_clearance:.3g} m "
          f"(true obstacles: {true_clearance:.3g} m); "
          f"endpoint error {metrics.endpoint_error:.3g}; max |u_perp| "
          f"{metrics.max_nonholonomic_deviation:.3g} -> {figure}")
    return 0 if result.status == pd.Status.CollisionFree else 1


if __name__ == "__main__":
    raise SystemExit(main())
