"""The reactive simulation from Python equals the CLI's; traces are numpy views."""

import json

import numpy as np
import pytest

import pathdeform as pd
from conftest import DATA_DIR, run_cli
from test_io import without_times


def test_simulation_equals_the_cli(cli, tmp_path):
    file = DATA_DIR / "simulate_tiny.yaml"
    code, out, err = run_cli(cli, "simulate", file, "--out", tmp_path, "--no-figures", "--quiet")
    assert code == 0, err
    expected = json.loads((tmp_path / "trace.json").read_text())
    scenario = pd.io.loadScenario(str(file))
    progress = []
    outcome = pd.app.simulateScenario(scenario, lambda fraction, t: progress.append((fraction, t)))
    trace = outcome.trace
    assert trace.status == pd.sim.SimStatus.GoalReached and str(trace.status) == expected["status"]
    assert without_times(pd.io.traceJson(scenario, trace)) == without_times(expected)
    assert progress and progress[-1][0] == pytest.approx(1.0, abs=0.05)


def test_demo_simulation_and_figures(tmp_path):
    scenario = pd.io.parseScenario(pd.io.demoScenarioText(), "demo")
    trace = pd.app.simulateScenario(scenario).trace
    assert trace.status == pd.sim.SimStatus.GoalReached, trace.message
    n, steps = 4, len(trace.t)
    assert trace.q.shape == (n, steps) and trace.q_estimated.shape == (n, steps)
    assert trace.speed_scale.shape == (steps,)
    for view in (trace.t, trace.q, trace.scan_points):
        assert not view.flags.writeable
    assert np.shares_memory(trace.q, trace.q)  # a view of the Trace, not a copy per access
    assert trace.scan_points.shape[1] == 2 and len(trace.scan_points) > 0
    assert trace.min_clearance > 0 and trace.deformations
    assert trace.final_path.n() == 4 and trace.snapshots[0][0] == 0.0
    files = pd.render.writeSimulationFigures(scenario, trace, str(tmp_path))
    assert any(f.endswith("simulation.png") for f in files)
    pd.render.writeAnimation(scenario, trace, str(tmp_path / "animation.html"))
    assert (tmp_path / "animation.html").stat().st_size > 1000


def test_simulate_from_an_input():
    scenario = pd.io.loadScenario(str(DATA_DIR / "simulate_tiny.yaml"))
    reference = pd.app.simulateScenario(scenario).trace
    sim_input = pd.app.simulationInput(scenario)
    assert isinstance(sim_input.model, pd.Unicycle) and len(sim_input.world.obstacles()) == 1
    trace = pd.sim.simulate(sim_input)
    np.testing.assert_array_equal(trace.q, reference.q)
    # Replacing the true world: no obstacle, no deformation.
    sim_input.world = pd.sim.World([])
    empty = pd.sim.simulate(sim_input)
    assert empty.status == pd.sim.SimStatus.GoalReached and not empty.deformations

    def interrupt(fraction, t):
        raise RuntimeError("stopped from Python")

    with pytest.raises(RuntimeError, match="stopped from Python"):
        pd.sim.simulate(sim_input, interrupt)


def test_world_laser_and_navigator():
    square = np.array([[2.0, -0.5], [3.0, -0.5], [3.0, 0.5], [2.0, 0.5]])
    world = pd.sim.World([square])
    assert world.castRay([0.0, 0.0], 0.0, 10.0) == pytest.approx(2.0)
    model = pd.Unicycle()
    laser = pd.sim.Laser(model, pd.sim.LaserSettings(beams=11, noise=0.0))
    ranges = laser.scan(world, np.zeros(3), pd.sim.Random(1))
    assert len(ranges) == 11 and min(ranges) == pytest.approx(2.0)
    points = laser.points(ranges, np.zeros(3))
    assert points.shape[1] == 2 and len(points) >= 1
    body = pd.Body(0, [[-0.3, -0.2], [0.3, -0.2], [0.3, 0.2], [-0.3, 0.2]])
    path = pd.integrateInputs(model, np.zeros(3), [([1.0, 0.0], 6.0)], 0.05)
    nav = pd.sim.ReactiveNavigator(model, [body], pd.DeformationSettings(),
                                   pd.sim.ReactiveSettings(), path, np.empty((0, 2)))
    report = nav.cycle(0.0, 0.0, points)
    assert isinstance(report, pd.sim.CycleReport) and report.deformed
    assert nav.path().n() == 3
    footprint = pd.sim.footprints(model, [body], np.array([1.0, 0.0, 0.0]))
    np.testing.assert_allclose(footprint[0][0], [0.7, -0.2])
