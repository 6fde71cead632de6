"""The core from Python: models, paths, obstacles, the deformer, numpy views, errors."""

import copy

import numpy as np
import pytest

import pathdeform as pd
from conftest import box_polygon


def test_module_imports_and_names_mirror_cpp():
    for name in ("Unicycle", "Trailer", "Car", "FieldModel", "Path", "integrateInputs",
                 "recoverInputs", "Body", "ObstaclePoints", "Deformer", "DeformationSettings",
                 "IterationReport", "Status", "recordDeformation", "ScenarioError"):
        assert hasattr(pd, name), name
    assert pd.io.loadScenario and pd.app.deformScenario and pd.render.writeFigures
    assert pd.sim.simulate and pd.planning.plan and pd.maps.loadMap
    import pathdeform.io  # noqa: F401  (submodules import as a package's)
    from pathdeform.sim import simulate  # noqa: F401
    assert isinstance(pd.__version__, str)


def test_the_model_registry():
    models = pd.models()
    assert [m["name"] for m in models] == ["unicycle", "trailer", "car"]
    trailer = next(m for m in models if m["name"] == "trailer")
    keys = [p["key"] for p in trailer["parameters"]]
    assert keys == ["l_r", "l_t", "max_hitch_angle"]
    # The classes' defaults are the registry's.
    assert (pd.Trailer().l_r(), pd.Trailer().l_t()) == tuple(p["default"] for p in trailer["parameters"][:2])
    made = pd.makeModel("trailer", {"l_t": 1.3})
    assert pd.modelName(made) == "trailer" and made.l_t() == 1.3 and made.l_r() == 0.65
    assert pd.modelName(pd.makeModel("car")) == "car"
    for bad in [("truck", {}), ("car", {"wheelbase": -1.0}), ("car", {"max_steering": 2.0}),
                ("unicycle", {"l_r": 1.0})]:
        with pytest.raises(ValueError):
            pd.makeModel(*bad)


def test_builtin_models():
    uni, trailer, car = pd.Unicycle(), pd.Trailer(), pd.Car()
    assert (uni.name(), uni.n(), uni.k()) == ("unicycle", 3, 2)
    assert (trailer.l_r(), trailer.l_t()) == (0.65, 0.90)
    assert trailer.coordinateNames() == ["x", "y", "theta", "phi"]
    assert trailer.frameCount() == 2 and trailer.frameName(1) == "trailer"
    assert pd.findFrame(trailer, "trailer") == 1
    assert car.bounds()[0].index == 3 and car.bounds()[0].max_abs == pytest.approx(0.4189)
    q = np.array([1.0, 2.0, 0.3, 0.2])
    B = trailer.fields(q)
    assert B.shape == (4, 4)
    np.testing.assert_allclose(B[:, 0], [np.cos(0.3), np.sin(0.3), 0, -np.sin(0.2) / 0.9])
    pose, J = trailer.framePose(1, q)
    assert J.shape == (3, 4)
    np.testing.assert_allclose(pose.origin, [1 - 0.65 * np.cos(0.3), 2 - 0.65 * np.sin(0.3)])
    assert pose.heading == pytest.approx(0.5)
    # Analytic Jacobians agree with central differences.
    u = np.array([0.7, -0.2, 0.1, 0.05])
    A = trailer.contractedJacobian(q, u)
    h = 1e-6
    fd = np.column_stack([(trailer.fields(q + h * e) @ u - trailer.fields(q - h * e) @ u) / (2 * h)
                          for e in np.eye(4)])
    np.testing.assert_allclose(A, fd, atol=1e-8)
    with pytest.raises(ValueError, match="q: expected 4 values"):
        trailer.fields(np.zeros(3))
    with pytest.raises(ValueError, match="l_r and l_t must be positive"):
        pd.Trailer(-1.0, 0.9)


def test_path_samples_are_a_view(unicycle_scene):
    _, _, path, _ = unicycle_scene
    assert (path.n(), path.cells(), path.sampleCount()) == (3, 150, 151)
    assert path.length() == pytest.approx(6.0) and path.step() == pytest.approx(0.04)
    view = path.samples()
    assert view.shape == (3, 151) and view.flags.f_contiguous and view.flags.writeable
    assert np.shares_memory(view, path.samples())
    assert np.shares_memory(path.sample(10), view)
    view[1, 75] = 0.5  # writes into the Path
    assert path.at(path.s(75))[1] == 0.5
    # Constructing a Path copies; copy.copy copies.
    samples = np.zeros((3, 5))
    p2 = pd.Path(1.0, samples)
    samples[0, 0] = 9.0
    assert p2.samples()[0, 0] == 0.0
    p3 = copy.copy(path)
    assert not np.shares_memory(p3.samples(), path.samples())
    with pytest.raises(ValueError, match="at least 2 samples"):
        pd.Path(1.0, np.zeros((3, 1)))
    with pytest.raises(IndexError):
        path.sample(151)


def test_integrate_and_recover_inputs():
    model = pd.Trailer()
    segments = [pd.InputSegment([1.0, 0.2], 2.0), ([1.0, -0.1], 1.0)]
    path = pd.integrateInputs(model, np.zeros(4), segments, 0.05)
    assert path.length() == pytest.approx(3.0) and path.cells() == 60
    u = pd.recoverInputs(model, path)
    assert u.shape == (4, 60)
    np.testing.assert_allclose(u[0], 1.0, atol=1e-9)
    np.testing.assert_allclose(u[1, :40], 0.2, atol=1e-9)
    np.testing.assert_allclose(u[2:], 0.0, atol=1e-9)  # u_perp = 0: admissible
    with pytest.raises(ValueError, match="start has the wrong size"):
        pd.integrateInputs(model, np.zeros(3), segments, 0.05)


def test_obstacle_points_and_point_arrays():
    pts = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 2.0]])
    obstacles = pd.ObstaclePoints(pts)
    assert len(obstacles) == 3 and obstacles.nearest([0.9, 0.1]) == 1
    view = obstacles.points()
    assert view.shape == (3, 2) and not view.flags.writeable
    assert np.shares_memory(view, obstacles.points())  # no copy on access
    np.testing.assert_array_equal(view, pts)
    found = []
    obstacles.forEachWithin([0.0, 0.0], 1.5, found.append)
    assert sorted(found) == [0, 1]
    assert len(pd.ObstaclePoints([])) == 0
    assert len(pd.ObstaclePoints([[1.0, 2.0]])) == 1  # lists of pairs convert too
    with pytest.raises(ValueError, match=r"expected an \(M, 2\) array of points"):
        pd.ObstaclePoints(np.zeros((4, 3)))
    boundary = pd.sampleBoundary(box_polygon(0, 0, 1, 1), 0.1)
    assert boundary.shape == (40, 2)


def test_enums_and_settings():
    assert str(pd.Status.CollisionFree) == "collision_free"
    assert pd.to_string(pd.Status.RankDeficient) == "rank_deficient"
    assert str(pd.Direction.Simple) == "simple" and str(pd.InsideMode.Zero) == "zero"
    assert str(pd.sim.SimStatus.GoalReached) == "goal_reached"
    assert str(pd.planning.PlanStatus.NoPath) == "no_path"
    assert pd.Status.__members__["MaxIterations"] == pd.Status.MaxIterations
    s = pd.DeformationSettings()
    assert (s.fourier_order, s.d0, s.d1, s.eta_max, s.max_iterations) == (3, 0.1, 0.6, 0.03, 500)
    assert s.time_budget == float("inf") and s.direction == pd.Direction.Optimal
    s = pd.DeformationSettings(fourier_order=5, d1=0.8, direction=pd.Direction.Simple)
    assert (s.fourier_order, s.d1, s.direction) == (5, 0.8, pd.Direction.Simple)
    assert "fourier_order=5" in repr(s) and s.validate() == ""
    with pytest.raises(TypeError, match="unexpected keyword argument 'fourier'"):
        pd.DeformationSettings(fourier=2)
    bad = pd.DeformationSettings(d0=-1.0)
    assert bad.validate().startswith("d0:")
    with pytest.raises(ValueError, match="deformation settings: d0"):
        pd.Deformer(pd.Unicycle(), [], bad)


def test_deform_with_callback(unicycle_scene):
    model, bodies, path, obstacles = unicycle_scene
    initial = path.samples().copy()
    deformer = pd.Deformer(model, bodies, pd.DeformationSettings())
    reports, seen = [], []

    def callback(report, p):
        reports.append(report)
        seen.append(p)

    result = deformer.deform(path, obstacles, callback)
    assert result.status == pd.Status.CollisionFree, result.message
    assert result.iterations == len(reports) > 0
    assert [r.iteration for r in reports] == list(range(1, result.iterations + 1))
    assert all(p is path for p in seen)  # the callback gets the very Path being deformed
    assert reports[-1].colliding_samples == 0 and reports[0].potential > 0
    q = path.samples()
    np.testing.assert_array_equal(q[:, 0], initial[:, 0])    # endpoints never move
    np.testing.assert_array_equal(q[:, -1], initial[:, -1])
    count, lowest = deformer.collidingSamples(path, obstacles)
    assert count == 0 and lowest >= deformer.settings().clearance
    assert deformer.model() is model


def test_iterate_matches_deform(unicycle_scene):
    model, bodies, path, obstacles = unicycle_scene
    other = copy.copy(path)
    deformer = pd.Deformer(model, bodies)
    deformer.prepare(path)
    reports = [deformer.iterate(path, obstacles) for _ in range(5)]
    assert all(isinstance(r, pd.IterationReport) and r.updated for r in reports)
    history = []
    settings = pd.DeformationSettings(max_iterations=5)
    pd.Deformer(model, bodies, settings).deform(other, obstacles, lambda r, p: history.append(r))
    assert [r.potential for r in reports] == [r.potential for r in history]
    np.testing.assert_array_equal(path.samples(), other.samples())


def test_callback_exception_stops_the_run(unicycle_scene):
    model, bodies, path, obstacles = unicycle_scene

    def stop(report, p):
        if report.iteration == 3:
            raise KeyError("stop here")

    with pytest.raises(KeyError, match="stop here"):
        pd.Deformer(model, bodies).deform(path, obstacles, stop)


def test_invalid_inputs_are_statuses_or_value_errors(unicycle_scene):
    model, bodies, _, obstacles = unicycle_scene
    deformer = pd.Deformer(model, bodies)
    wrong = pd.Path(1.0, np.zeros((4, 3)))
    result = deformer.deform(wrong, obstacles)
    assert result.status == pd.Status.InvalidInput
    assert result.message == "path: configurations have 4 coordinates, the model needs 3"
    with pytest.raises(ValueError, match="the model needs 3"):
        deformer.iterate(wrong, obstacles)
    with pytest.raises(ValueError, match="convex counter-clockwise"):
        pd.Deformer(model, [pd.Body(0, box_polygon(0, 0, 1, 1)[::-1])])


def test_record_deformation(unicycle_scene):
    model, bodies, path, obstacles = unicycle_scene
    deformer = pd.Deformer(model, bodies)
    record = pd.recordDeformation(deformer, path, obstacles, 4)
    assert record.result.status == pd.Status.CollisionFree
    assert len(record.history) == record.result.iterations
    assert record.snapshots[0][0] == 0 and record.snapshots[-1][0] == record.result.iterations
    assert record.metrics.endpoint_error == 0.0
    assert record.metrics.min_clearance >= 0.05
    final = record.final.samples()
    assert np.shares_memory(final, record.final.samples())  # a view into the record
    m = pd.measure(deformer, path, record.final, obstacles)
    assert m.min_clearance == record.metrics.min_clearance


def test_deform_releases_the_gil(unicycle_scene):
    """Two deformations in two Python threads give what they give one after the other."""
    import threading

    model, bodies, path, obstacles = unicycle_scene
    paths = [copy.copy(path) for _ in range(2)]
    results = [None, None]

    def run(i):
        results[i] = pd.Deformer(model, bodies).deform(paths[i], obstacles)

    threads = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    alone = copy.copy(path)
    expected = pd.Deformer(model, bodies).deform(alone, obstacles)
    for r, p in zip(results, paths):
        assert r.status == expected.status and r.iterations == expected.iterations
        np.testing.assert_array_equal(p.samples(), alone.samples())


def test_articulated_trailers_behind_a_unicycle_and_a_car():
    # One trailer behind a unicycle is the trailer model, field for field.
    one = pd.Articulated("unicycle", [pd.TrailerLink(0.65, 0.9)])
    assert one.n() == 4 and one.frameName(1) == "trailer1" and one.trailerCount() == 1
    q = np.array([0.3, -0.2, 0.7, 0.4])
    np.testing.assert_allclose(one.fields(q), pd.Trailer(0.65, 0.9).fields(q), atol=1e-14)
    truck = pd.Articulated("car", [pd.TrailerLink(0.0, 8.1, 1.2)], wheelbase=3.6,
                           max_steering=0.55)
    assert truck.n() == 5 and truck.coordinateNames() == ["x", "y", "theta", "steering", "phi1"]
    assert [b.index for b in truck.bounds()] == [3, 4]
    with pytest.raises(ValueError):
        pd.Articulated("boat", [])
