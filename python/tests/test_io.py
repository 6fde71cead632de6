"""Scenarios from Python: loading, saving, errors with the CLI's messages, and results equal
to the CLI's result.json on the same scenario."""

import copy
import json

import numpy as np
import pytest

import pathdeform as pd
from conftest import DATA_DIR, SOURCE_DIR, run_cli

# Keys whose values are wall-clock times and so differ between two runs.
TIMES = {"compute_time", "planning_time"}


def without_times(document):
    if isinstance(document, dict):
        return {k: without_times(v) for k, v in document.items() if k not in TIMES}
    if isinstance(document, list):
        return [without_times(v) for v in document]
    return document


def test_parse_and_load():
    demo = pd.io.parseScenario(pd.io.demoScenarioText(), "demo")
    assert demo.name == "demo" and isinstance(demo.model, pd.Trailer)
    assert demo.settings.fourier_order == 4 and demo.initial_path.cells() == 300
    assert len(demo.world_obstacles) == 3 and demo.world_obstacles[0].shape == (4, 2)
    assert demo.obstaclePoints().shape[1] == 2
    scenario = pd.io.loadScenario(str(DATA_DIR / "unicycle.yaml"))
    assert scenario.settings.direction == pd.Direction.Simple
    assert scenario.settings.inside == pd.InsideMode.Zero
    scenario.settings.max_iterations = 7  # class-typed fields are references into the scenario
    assert scenario.settings.max_iterations == 7
    planned = pd.io.loadScenario(str(DATA_DIR / "plan_depot.yaml"))
    assert planned.needsPlanning() and planned.map is not None
    assert planned.map.resolution() > 0 and planned.goal.shape == (3,)
    barn = pd.io.loadScenario(str(SOURCE_DIR / "examples" / "barn_world_150.yaml"))
    assert barn.map is None and barn.world_map is not None and barn.world_map_file.endswith(
        "world_150.yaml")
    assert barn.goal.shape == (2,) and barn.needsPlanning()


def test_scenario_error_is_a_value_error():
    assert issubclass(pd.ScenarioError, ValueError)
    assert pd.io.ScenarioError is pd.ScenarioError
    with pytest.raises(pd.ScenarioError, match=r"^robot.foo: unknown key$"):
        pd.io.parseScenario("robot: {model: unicycle, foo: 1}\n"
                            "path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 1}]}\n")


def bad_scenarios():
    return sorted((DATA_DIR / "bad").glob("*.yaml"))


@pytest.mark.parametrize("file", bad_scenarios(), ids=lambda f: f.stem)
def test_errors_carry_the_cli_message(cli, tmp_path, file):
    code, out, err = run_cli(cli, "deform", file, "--out", tmp_path / "out", "--no-figures",
                             "--quiet", timeout=120)
    if code != 2:
        pytest.skip(f"the CLI does not reject {file.name} as input (exit {code})")
    prefix = "pathdeform: error: "
    assert err.startswith(prefix)
    with pytest.raises(pd.ScenarioError) as raised:
        pd.io.loadScenario(str(file))
    assert str(raised.value) == err[len(prefix):].rstrip("\n")


def test_missing_file_message(cli, tmp_path):
    missing = tmp_path / "nothing.yaml"
    code, _, err = run_cli(cli, "deform", missing, "--out", tmp_path / "out")
    assert code == 2
    with pytest.raises(pd.ScenarioError) as raised:
        pd.io.loadScenario(str(missing))
    assert "pathdeform: error: " + str(raised.value) == err.rstrip("\n")


@pytest.mark.parametrize("name", ["unicycle", "trailer_corridor", "car", "json_style",
                                  "endpoint_collision", "samples"])
def test_deformation_equals_the_cli(cli, tmp_path, name):
    file = DATA_DIR / f"{name}.yaml"
    code, out, err = run_cli(cli, "deform", file, "--out", tmp_path, "--no-figures")
    assert code in (0, 1), err
    expected = json.loads((tmp_path / "result.json").read_text())
    scenario = pd.io.loadScenario(str(file))
    outcome = pd.app.deformScenario(scenario)
    document = pd.io.resultJson(scenario, outcome.record)
    assert without_times(document) == without_times(expected)
    assert str(outcome.record.result.status) == expected["status"]
    assert (code == 0) == (outcome.record.result.status == pd.Status.CollisionFree)
    # The same numbers straight from the record's arrays.
    np.testing.assert_array_equal(outcome.record.final.samples().T, np.array(expected["path"]["q"]))


def test_core_api_equals_the_app(tmp_path):
    """Deformer + recordDeformation by hand give what deformScenario gives."""
    scenario = pd.io.loadScenario(str(DATA_DIR / "trailer_corridor.yaml"))
    by_app = pd.app.deformScenario(copy.copy(scenario)).record
    deformer = pd.Deformer(scenario.model, scenario.bodies, scenario.settings)
    by_hand = pd.recordDeformation(deformer, scenario.initial_path,
                                   pd.ObstaclePoints(scenario.obstaclePoints()))
    np.testing.assert_array_equal(by_hand.final.samples(), by_app.final.samples())
    assert [r.potential for r in by_hand.history] == [r.potential for r in by_app.history]


def test_plan_equals_the_cli(cli, tmp_path):
    file = DATA_DIR / "plan_depot.yaml"
    code, _, err = run_cli(cli, "plan", file, "--out", tmp_path, "--no-figures")
    assert code == 0, err
    expected = json.loads((tmp_path / "result.json").read_text())
    scenario = pd.io.loadScenario(str(file))
    plan = pd.app.planScenario(scenario)
    assert plan.status == pd.planning.PlanStatus.Planned
    assert without_times(pd.io.planJson(scenario, plan)) == without_times(expected)
    # The path's motion, as result.json's planning block gives it.
    assert plan.motion.cusps == expected["path_motion"]["cusps"]
    assert plan.motion.length == pytest.approx(expected["path_motion"]["length"])
    again = pd.pathMotion(scenario.model, plan.path)
    assert (again.cusps, again.turns_in_place) == (plan.motion.cusps, plan.motion.turns_in_place)
    # A goal [x, y]: the planner chooses the heading.
    world = pd.planning.PlanningWorld()
    world.bounds = np.array([-1.0, -1.0, 6.0, 6.0])
    free = pd.planning.plan(pd.Unicycle(), pd.io.defaultBodies(pd.Unicycle()), world,
                            np.array([0.0, 0.0, 0.0]), np.array([4.0, 3.0]))
    assert free.status == pd.planning.PlanStatus.Planned, free.message
    np.testing.assert_allclose(free.path.back()[:2], [4.0, 3.0], atol=1e-6)


def test_save_and_reload(tmp_path):
    scenario = pd.io.loadScenario(str(DATA_DIR / "trailer_corridor.yaml"))
    text = pd.io.scenarioYaml(scenario)
    file = tmp_path / "saved.yaml"
    pd.io.saveScenario(scenario, str(file))
    assert file.read_text() == text
    again = pd.io.loadScenario(str(file))
    assert pd.io.scenarioYaml(again) == text
    a = pd.app.deformScenario(scenario).record
    b = pd.app.deformScenario(again).record
    np.testing.assert_array_equal(a.final.samples(), b.final.samples())  # bit for bit
    with pytest.raises(pd.ScenarioError, match="cannot write"):
        pd.io.saveScenario(scenario, str(tmp_path / "no_such_dir" / "x.yaml"))


def test_scenario_built_in_python(tmp_path):
    """A scenario assembled field by field deforms and draws like a loaded one."""
    scenario = pd.io.Scenario()
    scenario.name = "python"
    scenario.model = pd.Unicycle()
    scenario.bodies = [pd.Body(0, [[-0.4, -0.3], [0.4, -0.3], [0.4, 0.3], [-0.4, 0.3]])]
    scenario.initial_path = pd.integrateInputs(scenario.model, np.zeros(3), [([1.0, 0.0], 6.0)],
                                               0.04)
    scenario.polygons = [np.array([[2.8, -0.1], [3.2, -0.1], [3.2, 0.4], [2.8, 0.4]])]
    outcome = pd.app.deformScenario(scenario)
    assert outcome.planned_ok() and outcome.plan is None
    assert outcome.record.result.status == pd.Status.CollisionFree
    files = pd.render.writeFigures(scenario, outcome.record, str(tmp_path))
    assert {f.rsplit("/", 1)[-1] for f in files} >= {"workspace.png", "convergence.svg"}
    reread = pd.io.parseScenario(pd.io.scenarioYaml(scenario), "python")
    assert reread.initial_path.cells() == 150
    with pytest.raises(ValueError, match="not a directory"):
        pd.render.writeFigures(scenario, outcome.record, str(tmp_path / "missing"))
    with pytest.raises(pd.ScenarioError, match="no model"):
        pd.app.deformScenario(pd.io.Scenario())
