"""The calibrated push model (mechanics/models/disc.py, table.py; calibrate/) and its
identification."""

import hashlib
import json
import math
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import push_env
from calibrate.fit import PushData, error_summary, fit, pose_errors, residuals
from calibrate.identify import identify, uncalibrated_model
from calibrate.pushes import push_lines, random_lines
from calibrate.report import PointModel
from calibrate.storage import (
    CACHE_ENV,
    load_params,
    residual_file,
    save_calibration,
    world_digest,
    world_key,
)
from calibrate.task_models import TaskModels
from push_env.mechanics.frames import rotate_vectors
from push_env.mechanics.geometry import make_shape
from push_env.mechanics.models import make_model
from push_env.mechanics.models.disc import CalibrationParams, DiscPushModel, NoMotion
from push_env.mechanics.models.table import TabulatedModel
from push_env.world_params import WorldParams
from sensorless_push.cli import main

BOX = make_shape("box")
R = WorldParams().pusher_radius
PARAMS = CalibrationParams(
    friction_radius=0.19, contact_friction=0.35, slide=0.006, slide_rotation=0.006
)
BOX_KEY = "box;contact_friction=0.35;floor_friction=0.35;mass=5;push_speed=0.2;pusher_radius=0.177"
DATA = Path(push_env.__file__).parent / "data"


@pytest.fixture
def cache(tmp_path, monkeypatch):
    """An empty user cache: what is loaded comes from it or from the shipped data."""
    folder = tmp_path / "cache"
    monkeypatch.setenv(CACHE_ENV, str(folder))
    return folder


def _digests(folder):
    return {p.name: hashlib.sha1(p.read_bytes()).hexdigest() for p in sorted(folder.iterdir())}


def _face_push(model, offset, length=0.18):
    """Push the box's -y face (inward normal +y) at x = offset along the normal."""
    return model.displacement(
        np.array([offset]), np.array([-0.35]), np.array([0.0]), np.array([1.0]), length
    )[0]


def test_calibration_module_does_not_import_pymunk():
    code = "import sys, push_env.mechanics.models.disc; assert 'pymunk' not in sys.modules"
    subprocess.run([sys.executable, "-c", code], check=True)


def test_push_through_the_centre_translates_by_stroke_plus_slide():
    model = DiscPushModel(BOX, PARAMS)
    dx, dy, dth = _face_push(model, 0.0)
    assert dx == pytest.approx(0.0, abs=1e-12)
    assert dth == pytest.approx(0.0, abs=1e-12)
    assert dy == pytest.approx(0.18 + PARAMS.slide, abs=1e-9)


def test_off_centre_pushes_rotate_symmetrically_and_more_with_offset():
    model = DiscPushModel(BOX, PARAMS)
    rot = [_face_push(model, u)[2] for u in (0.05, 0.1, 0.2)]
    assert 0 < rot[0] < rot[1] < rot[2]
    mirrored = _face_push(model, -0.2)
    assert mirrored[2] == pytest.approx(-rot[2], abs=1e-12)


def test_disc_touches_a_corner_the_point_misses_and_misses_far_lines():
    model = DiscPushModel(BOX, PARAMS)
    # the line passes 0.1 m outside the corner: a point would miss, the 0.177 m disc does not
    grazing = _face_push(model, 0.45)
    assert np.hypot(*grazing[:2]) > 0.01
    assert np.all(_face_push(model, 0.6) == 0.0)  # 0.25 m outside: the disc misses too
    assert np.all(_face_push(model, 0.1, length=0.0) == 0.0)


def test_predict_batches_and_composes_with_the_pose():
    model = DiscPushModel(BOX, PARAMS)
    pose = np.array([1.0, 2.0, math.pi / 2])
    one = model.predict(pose, [0.1, -0.35], [0.0, 1.0], 0.18)
    assert one.shape == (3,)
    rel = _face_push(model, 0.1)
    # the body frame is turned by 90 deg: body +y is world -x
    np.testing.assert_allclose(one[:2], [1.0 - rel[1], 2.0 + rel[0]], atol=1e-12)
    batch = model.predict(np.tile(pose, (4, 1)), [0.1, -0.35], [0.0, 1.0], 0.18)
    assert batch.shape == (4, 3)
    np.testing.assert_allclose(batch, np.tile(one, (4, 1)))


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"friction_radius": 0.0}, "friction_radius"),
        ({"friction_radius": 0.2, "contact_friction": -1.0}, "contact_friction"),
        ({"friction_radius": 0.2, "slide": float("nan")}, "slide"),
    ],
)
def test_bad_parameters_raise_naming_the_value(kwargs, match):
    with pytest.raises(ValueError, match=match):
        CalibrationParams(**kwargs)


def test_bad_inputs_raise():
    model = DiscPushModel(BOX, PARAMS)
    with pytest.raises(ValueError, match="direction"):
        model.predict(np.zeros(3), [0.0, -0.35], [0.0, 0.0], 0.1)
    with pytest.raises(ValueError, match="length"):
        model.predict(np.zeros(3), [0.0, -0.35], [0.0, 1.0], -0.1)
    with pytest.raises(ValueError, match="pose"):
        model.predict([0.0, np.nan, 0.0], [0.0, -0.35], [0.0, 1.0], 0.1)
    with pytest.raises(ValueError, match="substeps"):
        DiscPushModel(BOX, PARAMS, substeps=0)


def test_table_reproduces_its_model_and_round_trips(tmp_path):
    model = DiscPushModel(BOX, PARAMS, substeps=8)
    table = TabulatedModel.build(BOX, model._after_touch, spacing=0.02, n_angles=21, fallback=model)
    rng = np.random.default_rng(0)
    s = rng.uniform(size=300)
    point, normal, _ = BOX.point_at(s)
    turn = rng.uniform(-0.2, 0.2, size=300)
    c, sn = np.cos(turn), np.sin(turn)
    d = np.stack([c * normal[:, 0] - sn * normal[:, 1], sn * normal[:, 0] + c * normal[:, 1]], 1)
    point = point + rng.normal(0, 0.01, size=point.shape)
    length = rng.uniform(0.02, 0.2, size=300)
    exact = model.displacement(point[:, 0], point[:, 1], d[:, 0], d[:, 1], length)
    approx = table.displacement(point[:, 0], point[:, 1], d[:, 0], d[:, 1], length)
    assert np.abs(exact - approx)[:, :2].max() < 2e-3
    assert np.abs(exact - approx)[:, :2].mean() < 3e-4
    assert np.degrees(np.abs(exact - approx)[:, 2]).mean() < 0.05
    path = tmp_path / "table.npz"
    table.save(str(path), note="test")
    again = TabulatedModel.load(str(path), BOX, model)
    np.testing.assert_allclose(
        again.displacement(point[:, 0], point[:, 1], d[:, 0], d[:, 1], length), approx, atol=1e-6
    )
    with pytest.raises(ValueError, match="another polygon"):
        TabulatedModel.load(str(path), make_shape("triangle"))


def test_residual_table_off_its_grid_adds_nothing():
    table = TabulatedModel.build(
        BOX, lambda *a: np.ones((len(a[0]), 3)), spacing=0.05, n_angles=5, fallback=NoMotion()
    )
    steep = table.displacement([0.0], [-0.6], [math.sin(1.0)], [math.cos(1.0)], [0.1])
    assert np.all(steep == 0.0)


def test_fit_recovers_known_parameters():
    truth = DiscPushModel(BOX, PARAMS, substeps=8)
    rng = np.random.default_rng(1)
    s = rng.uniform(size=150)
    point, normal, _ = BOX.point_at(s)
    length = rng.uniform(0.05, 0.18, size=150)
    out = truth.displacement(point[:, 0], point[:, 1], normal[:, 0], normal[:, 1], length)
    data = PushData(point, normal, length, out)
    start = DiscPushModel(BOX, CalibrationParams(friction_radius=0.27), substeps=8)
    fitted = fit(start, data)
    np.testing.assert_allclose(fitted.params.physical, PARAMS.physical, rtol=1e-3, atol=1e-5)
    pos, ang = pose_errors(fitted, data)
    assert pos.max() < 1e-6 and ang.max() < 1e-6


def test_calibrated_held_out_error_is_below_the_uncalibrated_one():
    """Fitted on world pushes, tested on other world pushes."""
    params = WorldParams()
    base, fitted, train, test = identify(BOX, params, n_fit=120, n_test=60, seed=3)
    before, after = error_summary(base, test), error_summary(fitted, test)
    assert after["pos_mean_mm"] < 0.5 * before["pos_mean_mm"]
    assert after["ang_mean_deg"] < 0.5 * before["ang_mean_deg"]
    assert after["pos_mean_mm"] < 3.0 and after["ang_mean_deg"] < 0.5  # the calibration's target


def _off_grid_lines(table, n, seed, step):
    """Random pusher lines of the box that sit mid-cell of ``table``'s grid in all three axes
    (position along the edge, angle to the normal, stroke), at angles up to 18 deg (the fit's
    pushes stay within 8 deg) and strokes of 0.1-1 steps."""
    c, d, length = random_lines(
        BOX, R, n, seed=seed, step_size=step, max_angle=math.radians(18.0), short_fraction=1.0
    )
    edge, _, node, psi = table._locate(c[:, 0], c[:, 1], d[:, 0], d[:, 1])
    angle = (psi + table.max_angle) / (2 * table.max_angle) * (table.touch.shape[1] - 1)
    stroke = length / table.lengths[1]
    keep = edge >= 0
    for x in (node, angle, stroke):
        frac = x - np.floor(x)
        keep &= (frac > 0.25) & (frac < 0.75)  # at least a quarter cell from every node
    return c[keep], d[keep], length[keep]


def test_calibrated_model_beats_the_plain_models_on_pushes_off_its_table_grid(cache):
    """The shipped model (fitted parameters + residual table) on world pushes that
    are none of its table's nodes (another seed, other angles, mid-cell contacts and strokes):
    the one-push target of 1 mm / 0.1 deg, and far better than the uncalibrated disc model and
    the paper's point model."""
    params = WorldParams()
    models = TaskModels(BOX, params, 0.18, "box")
    assert load_params(BOX_KEY, params) is not None
    lines = _off_grid_lines(models.residual, 800, seed=2024, step=0.18)
    assert len(lines[2]) >= 60
    test = push_lines(BOX, params, *lines)
    e = error_summary(models.calibrated, test)
    assert e["pos_mean_mm"] < 1.0 and e["ang_mean_deg"] < 0.1
    raw = error_summary(uncalibrated_model(BOX, params), test)
    assert e["pos_mean_mm"] < 0.2 * raw["pos_mean_mm"]
    assert e["ang_mean_deg"] < 0.2 * raw["ang_mean_deg"]
    paper = make_model("paper", friction_radius=BOX.friction_radius, contact_friction=0.35)
    point = error_summary(PointModel(paper, BOX), test)
    assert e["pos_mean_mm"] < 0.1 * point["pos_mean_mm"]
    assert e["ang_mean_deg"] < 0.1 * point["ang_mean_deg"]
    # the residual table is what makes the difference there, not the fitted parameters alone
    assert e["pos_mean_mm"] < 0.5 * error_summary(models.parametric, test)["pos_mean_mm"]


def test_least_squares_recovers_parameters_from_noisy_model_pushes():
    """Pushes made by the model itself at known parameters, with 0.3 mm / 0.05 deg noise on
    the outcomes: the fit lands near the truth and at least as low as the truth's cost."""
    truth = DiscPushModel(BOX, PARAMS, substeps=8)
    rng = np.random.default_rng(7)
    n = 200
    point, normal, _ = BOX.point_at(rng.uniform(size=n))
    d = rotate_vectors(rng.uniform(-math.radians(8), math.radians(8), size=n), normal)
    length = rng.uniform(0.05, 0.18, size=n)
    out = truth.displacement(point[:, 0], point[:, 1], d[:, 0], d[:, 1], length)
    noise = np.column_stack([rng.normal(0, 3e-4, (n, 2)), rng.normal(0, math.radians(0.05), n)])
    data = PushData(point, d, length, out + noise)
    start = DiscPushModel(BOX, CalibrationParams(friction_radius=0.27), substeps=8)
    fitted = fit(start, data)
    got, want = fitted.params.physical, PARAMS.physical
    np.testing.assert_allclose(got[:2], want[:2], rtol=0.02)  # c [m], mu
    np.testing.assert_allclose(got[2:], want[2:], atol=3e-4)  # slides [m]
    cost = residuals(fitted, data) @ residuals(fitted, data)
    assert cost <= residuals(truth, data) @ residuals(truth, data)


def test_fit_stays_within_the_parameter_bounds():
    """A start outside the bounds is clipped into them and the fit keeps mu >= 0."""
    truth = DiscPushModel(BOX, replace(PARAMS, contact_friction=0.0), substeps=8)
    s = np.linspace(0.0, 1.0, 40, endpoint=False)
    point, normal, _ = BOX.point_at(s)
    length = np.full(40, 0.12)
    out = truth.displacement(point[:, 0], point[:, 1], normal[:, 0], normal[:, 1], length)
    start = DiscPushModel(BOX, CalibrationParams(friction_radius=0.27, slide=0.2), substeps=8)
    fitted = fit(start, PushData(point, normal, length, out))
    assert fitted.params.contact_friction >= 0.0 and abs(fitted.params.slide) <= 0.05


def test_calibrate_save_writes_to_the_user_cache_not_the_package(cache):
    shipped = _digests(DATA)
    argv = ["calibrate", "--shape", "triangle", "--pushes", "40", "--held-out", "20"]
    assert main([*argv, "--no-residual", "--save"]) == 0
    assert _digests(DATA) == shipped  # the installed package is untouched
    stored = json.loads((cache / "calibration.json").read_text())
    world = WorldParams()
    key = world_key("triangle", world)
    assert set(stored) == {key} and stored[key]["world"] == world_digest(world)
    # the loader prefers the user's identification to the shipped one, in the same world only
    mine = load_params(key, world)
    assert mine is not None and mine != load_params(key, path=str(DATA / "calibration.json"))
    assert mine.friction_radius == stored[key]["friction_radius"]
    other = replace(world, dt=world.dt / 2)  # same key, another world: the shipped entry
    assert load_params(key, other) == load_params(key, path=str(DATA / "calibration.json"))


def test_save_without_a_cache_refuses(monkeypatch, capsys):
    monkeypatch.setenv(CACHE_ENV, "off")
    shipped = _digests(DATA)
    argv = ["calibrate", "--shape", "triangle", "--pushes", "20", "--held-out", "10"]
    assert main([*argv, "--no-residual", "--save"]) == 2
    assert "cache" in capsys.readouterr().err
    assert _digests(DATA) == shipped


def test_cached_residual_is_used_only_for_its_own_world_and_grid(cache):
    world = WorldParams()
    models = TaskModels(BOX, world, 0.18, "box")
    models.use(uncalibrated_model(BOX, world))  # parameters no shipped table was built for
    grid = models.table_kwargs(fine=False)
    ones = TabulatedModel.build(BOX, lambda *a: np.ones((len(a[0]), 3)), **grid)
    save_calibration(cache, "box", world, models.parametric.params, ones, models.residual_digest)
    assert (cache / residual_file("box", models.residual_digest)).exists()
    again = TaskModels(BOX, world, 0.18, "box")
    again.use(models.parametric)
    np.testing.assert_array_equal(again.load_residual().table, ones.table.astype(np.float16))
    # another world (the digest names every world parameter): not found
    far = TaskModels(BOX, replace(world, floor_friction=0.5), 0.18, "box")
    far.use(models.parametric)
    assert far.residual_digest != models.residual_digest and far.load_residual() is None
    # a table of another layout under the right name: rejected
    coarse = dict(grid, n_angles=5)
    wrong = TabulatedModel.build(BOX, lambda *a: np.ones((len(a[0]), 3)), **coarse)
    wrong.save(str(cache / residual_file("box", models.residual_digest)))
    assert again.load_residual() is None


def test_push_data_validates_and_splits():
    with pytest.raises(ValueError, match="outcome"):
        PushData(np.zeros((2, 2)), np.ones((2, 2)), np.ones(2), np.zeros((3, 3)))
    data = PushData(np.zeros((10, 2)), np.ones((10, 2)), np.ones(10), np.zeros((10, 3)))
    a, b = data.split(0.7)
    assert (len(a), len(b)) == (7, 3)
    with pytest.raises(ValueError, match="fraction"):
        data.split(1.5)


def test_ship_writes_the_shipped_layout_where_it_is_told(tmp_path, cache):
    from calibrate.ship import ship

    shipped = _digests(DATA)
    written = ship(["triangle"], tmp_path / "data", residual=False)
    assert written == [tmp_path / "data" / "calibration.json"]
    assert _digests(DATA) == shipped and not cache.exists()
    key = world_key("triangle", WorldParams())
    assert load_params(key, path=str(written[0])) is not None


def test_robust_md_held_out_table_is_the_shipped_calibration():
    """docs/calibration/held_out.json (rendered into docs/robust.md) comes from the same
    calibrate.ship run as the shipped parameters: its calibrated row is their held_out entry."""
    import json
    from pathlib import Path

    from calibrate.ship import HELD_OUT_FILE
    from calibrate.storage import world_key
    from push_env.world_params import WorldParams

    root = Path(__file__).resolve().parents[1]
    doc = json.loads((root / HELD_OUT_FILE).read_text())
    shipped = json.loads((root / "push_env/data/calibration.json").read_text())
    assert set(doc["shapes"]) == {"box", "triangle", "z_shape"}
    for shape, entry in doc["shapes"].items():
        best = entry["rows"][-1]
        assert best["model"] == "calibrated (+ residual)"
        stored = shipped[world_key(shape, WorldParams())]["held_out"]
        for k, v in stored.items():
            assert round(best[k], 4) == v, (shape, k)
