"""The calibrated push model (mechanics/models/disc.py, calibrate/) and its identification."""

import math
import subprocess
import sys

import numpy as np
import pytest

from calibrate.fit import PushData, fit, pose_errors
from calibrate.identify import TaskModels, collect, error_summary, identify, uncalibrated_model
from calibrate.storage import load_params
from push_env.mechanics.geometry import make_shape
from push_env.mechanics.models.disc import (
    CalibrationParams,
    DiscPushModel,
    NoMotion,
    TabulatedModel,
)
from push_env.world import WorldParams

BOX = make_shape("box")
R = WorldParams().pusher_radius
PARAMS = CalibrationParams(
    friction_radius=0.19, contact_friction=0.35, slide=0.006, slide_rotation=0.006
)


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
    """Issue 6: fitted on world pushes, tested on other world pushes."""
    params = WorldParams()
    base, fitted, train, test = identify(BOX, params, n_fit=120, n_test=60, seed=3)
    before, after = error_summary(base, test), error_summary(fitted, test)
    assert after["pos_mean_mm"] < 0.5 * before["pos_mean_mm"]
    assert after["ang_mean_deg"] < 0.5 * before["ang_mean_deg"]
    assert after["pos_mean_mm"] < 3.0 and after["ang_mean_deg"] < 0.5  # the target


def test_stored_calibrated_model_meets_the_one_push_target_on_fresh_pushes():
    """The shipped model (fitted parameters + residual table): 3 mm / 0.5 deg on the box."""
    params = WorldParams()
    models = TaskModels(BOX, params, 0.18, "box")
    assert (
        load_params(
            "box;contact_friction=0.35;floor_friction=0.35;mass=5;push_speed=0.2;"
            "pusher_radius=0.177"
        )
        is not None
    )
    test = collect(BOX, params, 60, seed=123)
    e = error_summary(models.calibrated, test)
    assert e["pos_mean_mm"] < 1.0 and e["ang_mean_deg"] < 0.1
    raw = error_summary(uncalibrated_model(BOX, params), test)
    assert e["pos_mean_mm"] < 0.2 * raw["pos_mean_mm"]


def test_push_data_validates_and_splits():
    with pytest.raises(ValueError, match="outcome"):
        PushData(np.zeros((2, 2)), np.ones((2, 2)), np.ones(2), np.zeros((3, 3)))
    data = PushData(np.zeros((10, 2)), np.ones((10, 2)), np.ones(10), np.zeros((10, 3)))
    a, b = data.split(0.7)
    assert (len(a), len(b)) == (7, 3)
    with pytest.raises(ValueError, match="fraction"):
        data.split(1.5)
