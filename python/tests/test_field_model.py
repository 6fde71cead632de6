"""Models defined in Python by their vector fields reproduce the built-in ones.

With analytic Jacobians (contracted_jacobian, or field_jacobian, and frame Jacobians) a
Python model gives the same deformation as the built-in model it imitates to 1e-9 (in
practice to round-off). With finite-difference Jacobians (only the fields given) the
deformation agrees to the finite-difference error: 5e-13 on the trailer scene below, checked
to 1e-9 as well.
"""

import copy
import math

import numpy as np
import pytest

import pathdeform as pd
from conftest import DATA_DIR


# --- a unicycle ----------------------------------------------------------------------------

def unicycle_fields(q):
    c, s = math.cos(q[2]), math.sin(q[2])
    return np.array([[c, 0.0, -s], [s, 0.0, c], [0.0, 1.0, 0.0]])


def unicycle_field_jacobian(i, q):
    c, s = math.cos(q[2]), math.sin(q[2])
    dX = np.zeros((3, 3))
    if i == 0:
        dX[:, 2] = [-s, c, 0.0]
    elif i == 2:
        dX[:, 2] = [-c, -s, 0.0]
    return dX


def unicycle_contracted(q, u):
    c, s = math.cos(q[2]), math.sin(q[2])
    A = np.zeros((3, 3))
    A[0, 2] = -u[0] * s - u[2] * c
    A[1, 2] = u[0] * c - u[2] * s
    return A


# --- Hilare 2 with its trailer (spec §9) -----------------------------------------------------

L_R, L_T = 0.65, 0.90


def trailer_fields(q):
    ct, st = math.cos(q[2]), math.sin(q[2])
    cp, sp = math.cos(q[3]), math.sin(q[3])
    ctp, stp = math.cos(q[2] + q[3]), math.sin(q[2] + q[3])
    return np.array([[ct, 0.0, -st, -stp],
                     [st, 0.0, ct, ctp],
                     [0.0, 1.0, 0.0, -(L_T + L_R * cp)],
                     [-sp / L_T, -1.0 - (L_R / L_T) * cp, 0.0, -L_T]])


def trailer_contracted(q, u):
    ct, st = math.cos(q[2]), math.sin(q[2])
    cp, sp = math.cos(q[3]), math.sin(q[3])
    ctp, stp = math.cos(q[2] + q[3]), math.sin(q[2] + q[3])
    A = np.zeros((4, 4))
    A[0, 2] = -u[0] * st - u[2] * ct - u[3] * ctp
    A[1, 2] = u[0] * ct - u[2] * st - u[3] * stp
    A[0, 3] = -u[3] * ctp
    A[1, 3] = -u[3] * stp
    A[2, 3] = u[3] * L_R * sp
    A[3, 3] = -u[0] * cp / L_T + u[1] * L_R * sp / L_T
    return A


def robot_pose(q):
    return (q[0], q[1], q[2])


def robot_jacobian(q):
    return np.eye(3, len(q))


def hitch_pose(q):
    return (q[0] - L_R * math.cos(q[2]), q[1] - L_R * math.sin(q[2]), q[2] + q[3])


def hitch_jacobian(q):
    J = np.zeros((3, 4))
    J[0, 0] = J[1, 1] = 1.0
    J[0, 2] = L_R * math.sin(q[2])
    J[1, 2] = -L_R * math.cos(q[2])
    J[2, 2] = J[2, 3] = 1.0
    return J


def python_trailer(analytic):
    if analytic:
        frames = [("robot", robot_pose, robot_jacobian), ("trailer", hitch_pose, hitch_jacobian)]
        return pd.FieldModel("py_trailer", 4, 2, trailer_fields, frames, [2, 3],
                             [(3, 1.2217304763960306)], contracted_jacobian=trailer_contracted)
    frames = [pd.FieldModel.Frame("robot", robot_pose), pd.FieldModel.Frame("trailer", hitch_pose)]
    return pd.FieldModel("py_trailer", 4, 2, trailer_fields, frames, [2, 3],
                         [pd.CoordinateBound(3, 1.2217304763960306)])


def deform_with(model, scene):
    bodies, path, obstacles, settings = scene
    path = copy.copy(path)
    history = []
    result = pd.Deformer(model, bodies, settings).deform(
        path, obstacles, lambda r, p: history.append(r.potential))
    return result, path, history


@pytest.fixture(scope="module")
def trailer_scene():
    scenario = pd.io.loadScenario(str(DATA_DIR / "trailer_corridor.yaml"))
    assert isinstance(scenario.model, pd.Trailer)
    return (scenario.bodies, scenario.initial_path, pd.ObstaclePoints(scenario.obstaclePoints()),
            scenario.settings)


def test_python_unicycle_evaluations_match():
    model = pd.FieldModel("py_unicycle", 3, 2, unicycle_fields,
                          field_jacobian=unicycle_field_jacobian)
    builtin = pd.Unicycle()
    rng = np.random.default_rng(20041201)
    print("seed 20041201")
    for _ in range(20):
        q, u = rng.normal(size=3), rng.normal(size=3)
        np.testing.assert_array_equal(model.fields(q), builtin.fields(q))
        np.testing.assert_allclose(model.contractedJacobian(q, u), builtin.contractedJacobian(q, u),
                                   atol=1e-15)
        pose, J = model.framePose(0, q)
        np.testing.assert_array_equal(J, builtin.framePose(0, q)[1])
    assert model.has_field_jacobian and not model.has_contracted_jacobian
    assert model.coordinateNames() == ["x", "y", "theta"]


@pytest.mark.parametrize("jacobian", ["contracted", "field", "finite_differences"])
def test_python_unicycle_deforms_like_the_builtin(unicycle_scene, jacobian):
    _, bodies, path, obstacles = unicycle_scene
    kwargs = {"contracted": {"contracted_jacobian": unicycle_contracted},
              "field": {"field_jacobian": unicycle_field_jacobian},
              "finite_differences": {}}[jacobian]
    model = pd.FieldModel("py_unicycle", 3, 2, unicycle_fields, **kwargs)
    scene = (bodies, path, obstacles, pd.DeformationSettings())
    r_cpp, p_cpp, h_cpp = deform_with(pd.Unicycle(), scene)
    r_py, p_py, h_py = deform_with(model, scene)
    assert r_cpp.status == r_py.status == pd.Status.CollisionFree
    assert r_cpp.iterations == r_py.iterations
    diff = np.abs(p_cpp.samples() - p_py.samples()).max()
    print(f"python unicycle ({jacobian} jacobian) vs built-in: max |dq| = {diff:.3g} "
          f"after {r_py.iterations} iterations")
    assert diff <= 1e-9
    np.testing.assert_allclose(h_py, h_cpp, rtol=1e-9)


def test_python_trailer_deforms_like_the_builtin(trailer_scene):
    r_cpp, p_cpp, _ = deform_with(pd.Trailer(L_R, L_T), trailer_scene)
    r_py, p_py, _ = deform_with(python_trailer(analytic=True), trailer_scene)
    assert r_cpp.status == r_py.status == pd.Status.CollisionFree
    assert r_cpp.iterations == r_py.iterations
    diff = np.abs(p_cpp.samples() - p_py.samples()).max()
    print(f"python trailer (analytic) vs built-in: max |dq| = {diff:.3g} "
          f"after {r_py.iterations} iterations")
    assert diff <= 1e-9


def test_finite_difference_trailer_is_close(trailer_scene):
    r_cpp, p_cpp, _ = deform_with(pd.Trailer(L_R, L_T), trailer_scene)
    model = python_trailer(analytic=False)
    assert not model.has_contracted_jacobian
    r_py, p_py, _ = deform_with(model, trailer_scene)
    assert r_py.status == pd.Status.CollisionFree
    diff = np.abs(p_cpp.samples() - p_py.samples()).max()
    print(f"python trailer (finite differences, fd_step 1e-6) vs built-in: max |dq| = {diff:.3g}; "
          f"iterations {r_py.iterations} vs {r_cpp.iterations}")
    assert r_py.iterations == r_cpp.iterations
    assert diff <= 1e-9


def test_python_model_in_a_scenario_runs_the_app():
    scenario = pd.io.loadScenario(str(DATA_DIR / "trailer_corridor.yaml"))
    expected = pd.app.deformScenario(copy.copy(scenario)).record
    scenario.model = python_trailer(analytic=True)
    record = pd.app.deformScenario(scenario).record
    assert record.result.status == expected.result.status
    assert np.abs(record.final.samples() - expected.final.samples()).max() <= 1e-9
    doc = pd.io.resultJson(scenario, record)
    assert doc["model"] == "py_trailer" and doc["status"] == "collision_free"
    with pytest.raises(pd.ScenarioError, match="has no name in the scenario format"):
        pd.io.scenarioYaml(scenario)


def test_field_model_errors():
    with pytest.raises(ValueError, match="n must be in"):
        pd.FieldModel("bad", 2, 1, unicycle_fields)
    with pytest.raises(ValueError, match="k must be in"):
        pd.FieldModel("bad", 3, 3, unicycle_fields)
    with pytest.raises(TypeError, match="fields must be a callable"):
        pd.FieldModel("bad", 3, 2, 42)
    with pytest.raises(ValueError, match="coordinate_names needs 3 names"):
        pd.FieldModel("bad", 3, 2, unicycle_fields, coordinate_names=["a"])
    wrong = pd.FieldModel("wrong", 3, 2, lambda q: np.zeros((3, 2)))
    with pytest.raises(ValueError, match=r"fields\(q\) must return a 3 x 3 array \(got shape \(3, 2\)\)"):
        wrong.fields(np.zeros(3))
    with pytest.raises(ValueError, match="must return a 3 x 3 array"):
        pd.integrateInputs(wrong, np.zeros(3), [([1.0, 0.0], 1.0)], 0.1)

    calls = {"n": 0}

    def failing(q):
        calls["n"] += 1
        if calls["n"] > 500:
            raise ZeroDivisionError("fields failed")
        return unicycle_fields(q)

    model = pd.FieldModel("failing", 3, 2, failing)
    path = pd.integrateInputs(model, np.zeros(3), [([1.0, 0.0], 6.0)], 0.04)
    deformer = pd.Deformer(model, [pd.Body(0, [[-0.4, -0.3], [0.4, -0.3], [0.4, 0.3], [-0.4, 0.3]])])
    with pytest.raises(ZeroDivisionError, match="fields failed"):
        deformer.deform(path, pd.ObstaclePoints([[3.0, 0.1]]))


def test_python_trailer_is_planned_through_its_fields():
    """A model defined in Python is planned (issue 16): the path ends at the goal in every
    coordinate, the hitch angle included, is admissible, and keeps the hitch bound."""
    model = python_trailer(analytic=True)
    bodies = pd.io.defaultBodies(pd.Trailer(L_R, L_T))
    world = pd.planning.PlanningWorld()
    world.bounds = np.array([-3.0, -3.0, 8.0, 5.0])
    start = np.array([0.0, 0.0, 0.0, 0.2])
    goal = np.array([4.0, 1.5, 0.6, -0.3])
    settings = pd.planning.PlannerSettings()
    settings.time_limit = 120.0
    settings.iterations = 20000
    plan = pd.planning.plan(model, bodies, world, start, goal, settings)
    assert plan.status == pd.planning.PlanStatus.Planned, plan.message
    np.testing.assert_allclose(plan.path.back(), goal, atol=1e-6)
    np.testing.assert_array_equal(plan.path.sample(0), start)
    u = pd.recoverInputs(pd.Trailer(L_R, L_T), plan.path)
    assert np.max(np.abs(u[2:])) < 1e-9  # u_perp: integrated from its inputs
    assert len(plan.segments) > 0
    assert np.max(np.abs(plan.path.samples()[3])) <= 1.2217304763960306
