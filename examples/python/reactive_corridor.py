#!/usr/bin/env python3
"""The reactive corridor (`pathdeform demo`) from Python, plotted with matplotlib.

Hilare 2 tows its trailer down a corridor; furniture that is not on its map stands in the
way. Its laser finds it while it drives and the path ahead is deformed on the fly (the
paper's Fig. 7). Writes trace.json, the C++ figures and reactive_corridor.png.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/reactive_corridor.py --out out/py_corridor
"""

import argparse
import json
import os

import numpy as np

import pathdeform as pd


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out/py_reactive_corridor", help="output directory")
    parser.add_argument("--scenario", help="a scenario file (default: the embedded demo)")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)

    if args.scenario:
        scenario = pd.io.loadScenario(args.scenario)
    else:
        scenario = pd.io.parseScenario(pd.io.demoScenarioText(), "demo")
    outcome = pd.app.simulateScenario(scenario)
    if not outcome.planned_ok():
        print(f"reactive_corridor: planning failed: {outcome.plan.status}: {outcome.plan.message}")
        return 1
    trace = outcome.trace
    with open(os.path.join(args.out, "trace.json"), "w") as f:
        json.dump(pd.io.traceJson(scenario, trace, outcome.plan), f)
    pd.render.writeSimulationFigures(scenario, trace, args.out)

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(10, 5.5), gridspec_kw={"height_ratios": [1.6, 1]})
    for polygon in scenario.polygons:  # the known map
        ax.fill(polygon[:, 0], polygon[:, 1], color="0.7", zorder=0)
    for i, polygon in enumerate(scenario.world_obstacles):  # not on the map
        ax.fill(polygon[:, 0], polygon[:, 1], color="tab:red", alpha=0.35, zorder=0,
                label="unmapped furniture" if i == 0 else None)
    scan = trace.scan_points
    ax.plot(scan[:, 0], scan[:, 1], ".", ms=1.5, color="tab:red", label="scan points")
    planned = trace.planned.samples()
    ax.plot(planned[0], planned[1], "--", color="0.3", label="planned path")
    q = trace.q  # (n, T) true configurations, a view into the trace
    ax.plot(q[0], q[1], color="tab:blue", lw=2, label="executed trajectory")
    model = scenario.model
    colours = ["tab:blue", "tab:green"]
    for j in range(0, q.shape[1], max(1, q.shape[1] // 16)):
        for body, footprint in zip(scenario.bodies, pd.sim.footprints(model, scenario.bodies, q[:, j])):
            ax.fill(footprint[:, 0], footprint[:, 1], fill=False, ec=colours[body.frame % 2], lw=0.7)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    fig.suptitle(f"{scenario.name}: {trace.status} in {trace.t[-1]:.1f} s")
    ax.legend(loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=4, fontsize=8, frameon=False)
    ax2.plot(trace.t, trace.speed_scale, label="speed scale")
    if q.shape[0] > 3:
        ax2.plot(trace.t, np.abs(q[3]) / model.bounds()[0].max_abs, label="|phi| / bound")
    for event in trace.deformations:
        ax2.axvline(event.t, color="tab:red", alpha=0.25, lw=0.8)
    ax2.set_xlabel("t [s]  (red: deformation cycles)")
    ax2.set_ylim(-0.05, 1.1)
    ax2.legend(fontsize=8)
    fig.tight_layout()
    figure = os.path.join(args.out, "reactive_corridor.png")
    fig.savefig(figure, dpi=110)

    print(f"reactive_corridor: {trace.status} in {trace.t[-1]:.3g} s (sim), "
          f"{trace.compute_time:.3g} s deformation compute; min clearance "
          f"{trace.min_clearance:.3g} m; {len(trace.deformations)} deformations; "
          f"{trace.stops} stops -> {figure}")
    return 0 if trace.status == pd.sim.SimStatus.GoalReached else 1


if __name__ == "__main__":
    raise SystemExit(main())
