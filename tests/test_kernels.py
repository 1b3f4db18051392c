"""The compiled disc-model kernels give the numpy path's strokes and displacements bit for bit."""

import numpy as np
import pytest

import calibrate  # noqa: F401  (the calibrated models of the shipped shapes)
from calibrate.task_models import TaskModels
from push_env.mechanics.models import _kernels
from push_env.mechanics.models.disc import CalibrationParams, DiscPushModel
from push_env.mechanics.models.table import NODE_LEAD, TOUCH_TOLERANCE
from push_env.tasks import Task


def _pushes(task, n, seed, scale=(0.3, 2.0), angle=0.5):
    """Lines about the outline: contacts scaled by ``scale`` from the CoM (by default starts
    inside, on and far off the object) and off by 3 cm, directions off the normal by
    ``angle`` [rad] (std), strokes up to 0.4 m (every tenth zero)."""
    rng = np.random.default_rng(seed)
    point, normal, _ = task.polygon.point_at(rng.uniform(0, 1, n))
    point = point * rng.uniform(*scale, (n, 1))
    ang = angle * rng.normal(size=n)
    c, s = np.cos(ang), np.sin(ang)
    d = np.stack([c * normal[:, 0] - s * normal[:, 1], s * normal[:, 0] + c * normal[:, 1]], 1)
    off = 0.03 * rng.normal(size=(n, 2))
    length = rng.uniform(0.0, 0.4, n)
    length[::10] = 0.0
    return point[:, 0] + off[:, 0], point[:, 1] + off[:, 1], d[:, 0], d[:, 1], length


@pytest.mark.parametrize("shape", ["box", "triangle", "z_shape"])
def test_compiled_disc_model_gives_the_numpy_bits(shape):
    task = Task.make(shape=shape)
    calibrated = TaskModels.of_task(task).calibrated.fallback
    slid = DiscPushModel.for_polygon(
        task.polygon, CalibrationParams(0.05, 0.5, slide=0.02, slide_rotation=0.01), substeps=7
    )
    for model in (calibrated, slid):
        args = _pushes(task, 3000, seed=len(shape))
        touch = (*args[:4], np.abs(args[4]))  # the stroke from a touch (a table's build)
        with _kernels.use_backend("numpy") as name:
            assert name == "numpy"
            ref = model.displacement(*args)
            ref_stroke = model._stroke_overlap(*args)
            ref_touch = model._after_touch(*touch)
        with _kernels.use_backend("numba"):
            out = model.displacement(*args)
            stroke = model._stroke_overlap(*args)
            np.testing.assert_array_equal(model._after_touch(*touch), ref_touch)
        assert (ref != 0).any(axis=1).mean() > 0.5  # most of them push
        assert 0.2 < ref_stroke[2].mean() < 0.8  # many starts overlap the object
        np.testing.assert_array_equal(out, ref)
        for a, b in zip(stroke, ref_stroke, strict=True):
            np.testing.assert_array_equal(a, b)


def test_the_backend_is_chosen_by_name():
    with pytest.raises(ValueError, match="backend must be one of"):
        with _kernels.use_backend("cuda"):
            pass
    with _kernels.use_backend("numpy") as name:
        assert name == _kernels.backend() == "numpy"
    with _kernels.use_backend("numba") as name:  # numpy where numba is missing or inexact
        assert name == _kernels.backend() in _kernels.BACKENDS


@pytest.mark.parametrize("shape", ["box", "z_shape"])
@pytest.mark.parametrize("layered", [False, True])
def test_compiled_table_lookup_gives_the_numpy_bits(shape, layered):
    from calibrate.world_models import world_model
    from push_env.randomize import randomize_preset

    task = Task.make(shape=shape)
    model, coords = world_model(task, randomize_preset("all") if layered else {})
    assert (coords is not None) == layered
    args = _pushes(task, 3000, seed=7, scale=(1.0, 1.3), angle=0.2)
    rng = np.random.default_rng(7)
    layer = rng.integers(0, model.n_layers, 3000) if layered else None
    with _kernels.use_backend("numpy"):
        ref = model.displacement(*args, layer=layer)
    with _kernels.use_backend("numba") as name:
        out = model.displacement(*args, layer=layer)
        if name == "numba":  # the table serves many of them (the rest: the fallback)
            lead, tol = NODE_LEAD, TOUCH_TOLERANCE
            served = _kernels.table_lookup(model, *args, layer, lead, tol)[1]
            assert 0.3 < served.mean() < 0.95
    np.testing.assert_array_equal(out, ref)


@pytest.mark.parametrize("path_name", ["s_curve", "straight", "arc"])
def test_compiled_projection_gives_path_project_bits(path_name):
    from push_env.mechanics.models._path_kernel import path_arrays

    path = Task.make(path=path_name).path
    rng = np.random.default_rng(3)
    lo, hi = path.waypoints.min(axis=0) - 2.0, path.waypoints.max(axis=0) + 2.0
    near = path.point_at(rng.uniform(0, path.length, 2000)) + 0.02 * rng.normal(size=(2000, 2))
    points = np.concatenate([rng.uniform(lo, hi, (2000, 2)), near, path.waypoints])
    progress, lateral, _ = path.project(points)
    with _kernels.use_backend("numba"):
        if _kernels.backend() == "numba":
            out = _kernels.project(path_arrays(path), points)
            np.testing.assert_array_equal(out[0], progress)
            np.testing.assert_array_equal(out[1], lateral)


@pytest.mark.parametrize("path_name", ["s_curve", "arc"])
def test_compiled_observation_gives_observe_bits(path_name):
    from push_env.config import PushTaskConfig
    from push_env.mechanics.models._obs_kernel import path_points
    from push_env.step_terms import observe

    cfg = PushTaskConfig(path=path_name)
    task = Task.from_config(cfg)
    path, space = task.path, task.observation_space
    rng = np.random.default_rng(5)
    n = 3000
    progress = rng.uniform(-0.5, path.length + 0.5, n)  # beyond both ends too
    pose = np.column_stack([path.point_at(progress), rng.uniform(-10, 10, n)])
    pose[: n // 3, :2] += rng.normal(size=(n // 3, 2)) * 20.0  # far off: clipped
    pushes = rng.integers(0, cfg.max_pushes + 1, n)
    look = np.asarray(cfg.lookahead, dtype=float)
    ref = observe(path, look, cfg.max_pushes, space.low, space.high, pose, progress, pushes)
    assert (ref == space.high).any() and (ref == space.low).any()  # the clip is exercised
    with _kernels.use_backend("numba"):
        if _kernels.backend() == "numba":
            consts = (look, *path_points(path), np.array([path.length, cfg.max_pushes], float))
            consts += (space.low.astype(float), space.high.astype(float))
            out = _kernels.observe(consts, pose, progress, pushes)
            assert out.dtype == ref.dtype
            np.testing.assert_array_equal(out, ref)


@pytest.mark.parametrize("case", ["in_range", "wrapping", "still_and_degenerate"])
def test_compiled_paper_model_gives_predict_bits(case):
    from push_env.mechanics.models.paper import PaperModel

    model = PaperModel()
    rng = np.random.default_rng(11)
    n = 2000
    theta = rng.uniform(-3.0, 3.0, n) if case == "in_range" else rng.uniform(-np.pi, np.pi, n)
    if case == "wrapping":  # some results leave [-pi, pi): the whole batch is wrapped
        theta[:100] = np.pi - rng.uniform(0, 1e-3, 100)
    pose = np.column_stack([rng.normal(size=(n, 2)), theta])
    contact = 0.1 * rng.normal(size=(n, 2))
    direction = rng.normal(size=(n, 2))
    length = rng.uniform(0.0, 0.2, n)
    if case == "still_and_degenerate":
        contact[::7] = 0.0  # at the CoM: a translation
        length[::5] = 0.0  # no push: the pose kept, its angle wrapped as a batch
        pose[:3, 2] = [np.pi - 1e-12, -np.pi, 3.1415]
    ref = model.predict(pose, contact, direction, length)
    with _kernels.use_backend("numba"):
        out = _kernels.paper_predict(model, pose, contact, direction, length)
    np.testing.assert_array_equal(out, ref)
    with pytest.raises(ValueError, match="non-finite"):  # the model's own checks, either way
        with _kernels.use_backend("numba"):
            _kernels.paper_predict(model, pose, contact, direction * np.nan, length)


@pytest.mark.parametrize("preset", ["all", "floor"])
def test_compiled_layer_choice_gives_the_numpy_layers(preset):
    import gymnasium as gym

    import push_env
    from push_env.randomize import randomize_preset

    envs = gym.make_vec(
        push_env.ENV_ID,
        num_envs=64,
        physics="model",
        vectorization_mode="vector_entry_point",
        randomize=randomize_preset(preset),
    )
    envs.reset(seed=3)
    batch = envs.unwrapped.batch
    assert (batch.patches is not None) == (preset == "all")
    rng = np.random.default_rng(3)
    batch.true[:, :2] += rng.uniform(-4.0, 4.0, (64, 2))  # over many patches, and beyond
    rows = np.concatenate([np.arange(64), rng.integers(0, 64, 40)])
    with _kernels.use_backend("numpy"):
        ref = batch._layers(rows)
    with _kernels.use_backend("numba"):
        out = batch._layers(rows)
    assert len(np.unique(ref)) > 4  # many layers are picked
    np.testing.assert_array_equal(out, ref)


@pytest.mark.parametrize("shape", ["box", "z_shape"])
def test_compiled_push_lines_give_the_numpy_bits(shape):
    import gymnasium as gym

    import push_env
    from push_env.randomize import randomize_preset

    envs = gym.make_vec(
        push_env.ENV_ID,
        num_envs=500,
        physics="model",
        vectorization_mode="vector_entry_point",
        shape=shape,
        randomize=randomize_preset("actuation"),
    )
    envs.reset(seed=4)
    batch = envs.unwrapped.batch
    rng = np.random.default_rng(4)
    batch.belief[:] = rng.normal(size=(500, 3)) * [1.0, 1.0, 3.0]
    batch.true[:] = batch.belief + 0.05 * rng.normal(size=(500, 3))
    s = rng.uniform(0, 1, 500)
    s[:4] = [0.0, 1.0, 0.25, 0.5]  # a vertex, the wrap, edge ends
    z = rng.normal(size=(500, 5))
    ref = batch._push_lines(s, z)
    with _kernels.use_backend("numba"):
        noise = (batch._contact_noise, batch._angle_noise)
        assert all(noise)
        out = _kernels.push_lines(batch._polygon_consts, s, batch.belief, batch.true, z, noise)
        assert (
            _kernels.push_lines(batch._polygon_consts, s + 1.0, batch.belief, batch.true, z, noise)
            is None
        )
    rows = [v.T if v.ndim == 2 else v[None] for v in ref]
    np.testing.assert_array_equal(out, np.concatenate(rows))
