"""Tests of the push motion models (push_env/mechanics/models/) against analytic values."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from numpy.typing import ArrayLike

from push_env.constants import CONTACT_FRICTION, STEP_SIZE
from push_env.mechanics.frames import wrap_angle
from push_env.mechanics.models import (
    MODEL_NAMES,
    LimitSurfaceModel,
    PaperModel,
    PushModel,
    make_model,
    predict_loop,
    square_friction_radius,
)

SIDE = 0.7  # [m] the paper's box
H = SIDE / 2
C_BOX = square_friction_radius(SIDE)  # 0.2678 m (docs/mechanics.md section 2)
MODELS = [PaperModel(), LimitSurfaceModel(friction_radius=C_BOX)]
IDS = [m.name for m in MODELS]


def predict(
    model: PushModel,
    pose: ArrayLike,
    contact: ArrayLike,
    direction: ArrayLike,
    length: ArrayLike,
    normal: ArrayLike | None = None,
) -> np.ndarray:
    """``model.predict`` of one push, checked against the same push as a batch of one.

    Unbatched calls take the scalar path, batched ones the vectorized numpy path: the
    analytic tests below therefore cover both.
    """
    one = model.predict(pose, contact, direction, length, normal=normal)
    batch = model.predict(
        np.asarray(pose, float)[None],
        np.asarray(contact, float)[None],
        np.asarray(direction, float)[None],
        np.atleast_1d(np.asarray(length, float)),
        normal=None if normal is None else np.asarray(normal, float)[None],
    )
    assert one.shape == (3,) and batch.shape == (1, 3)
    np.testing.assert_allclose(batch[0], one, rtol=0, atol=1e-13)
    return one


def rot2(theta: float) -> np.ndarray:
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s], [s, c]])


def unit(deg: float, base: tuple[float, float] = (1.0, 0.0)) -> np.ndarray:
    """``base`` rotated by ``deg`` degrees."""
    return rot2(math.radians(deg)) @ np.asarray(base, dtype=float)


def body_contact_after(
    pose0: ArrayLike, contact: ArrayLike, direction: ArrayLike, length: float, pose1: ArrayLike
) -> np.ndarray:
    """Where the pusher ends, in the object frame after the push (its contact, if kept)."""
    pose0, pose1 = np.asarray(pose0, float), np.asarray(pose1, float)
    r0 = rot2(pose0[2])
    end = pose0[:2] + r0 @ np.asarray(contact, float) + length * (r0 @ np.asarray(direction))
    return rot2(pose1[2]).T @ (end - pose1[:2])


def box_candidates(n: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """``n`` random contacts on the box perimeter and their inward normals."""
    face = rng.integers(0, 4, n)
    f = rng.uniform(-H, H, n)
    inward = np.array([[0.0, 1.0], [-1.0, 0.0], [0.0, -1.0], [1.0, 0.0]])[face]
    points = -H * inward + f[:, None] * np.c_[-inward[:, 1], inward[:, 0]]
    return points, inward


def sticking_rotation_exact(x: float, y: float, length: float, c: float) -> float:
    """Exact rotation of a sticking push along +x at contact (x, y), ellipsoidal limit surface.

    With the contact fixed on the body, dphi/dl = -|r| sin(phi - beta) / D (phi: push
    direction in the body frame, beta = angle of r, D = c^2 + |r|^2), so
    tan(psi/2) = tan(psi0/2) exp(-|r| l / D) with psi = phi - beta; rotation = phi0 - phi.
    """
    d = c * c + x * x + y * y
    r = math.hypot(x, y)
    psi0 = -math.atan2(y, x)
    psi = 2.0 * math.atan(math.tan(psi0 / 2.0) * math.exp(-r * length / d))
    return -(psi - psi0)


# ------------------------------------------------------------------------------ both models
@pytest.mark.parametrize("model", MODELS, ids=IDS)
def test_push_through_com_translates(model: PushModel) -> None:
    pose = np.array([1.0, 2.0, 0.3])
    out = predict(model, pose, [-H, 0.0], [1.0, 0.0], 0.18)
    expected = [1.0 + 0.18 * math.cos(0.3), 2.0 + 0.18 * math.sin(0.3), 0.3]
    assert out.shape == (3,)
    np.testing.assert_allclose(out, expected, rtol=0, atol=1e-12)


@pytest.mark.parametrize("model", MODELS, ids=IDS)
def test_offset_push_rotates_clockwise(model: PushModel) -> None:
    out = predict(model, [0.0, 0.0, 0.0], [-H, 0.2], [1.0, 0.0], STEP_SIZE)
    assert out[2] < -math.radians(5)  # contact above the CoM, pushed +x: clockwise
    mirrored = predict(model, [0.0, 0.0, 0.0], [-H, -0.2], [1.0, 0.0], STEP_SIZE)
    np.testing.assert_allclose(mirrored, out * [1, -1, -1], atol=1e-12)  # mirror symmetry
    assert 0.0 < out[0] < STEP_SIZE  # part of the push goes into the rotation


@pytest.mark.parametrize("model", MODELS, ids=IDS)
def test_zero_length_returns_pose_unchanged(model: PushModel) -> None:
    pose = np.array([0.4, -1.2, 2.5])
    np.testing.assert_array_equal(predict(model, pose, [-H, 0.1], [1.0, 0.0], 0.0), pose)
    points = np.array([[-H, 0.1], [0.0, H]])
    out = model.predict(pose, points, [[1.0, 0.0], [0.0, -1.0]], np.array([0.0, 0.1]))
    np.testing.assert_array_equal(out[0], pose)
    assert not np.array_equal(out[1], pose)


@pytest.mark.parametrize("model", MODELS, ids=IDS)
def test_theta_is_wrapped(model: PushModel) -> None:
    out = predict(model, [0.0, 0.0, 3.1], [-H, -0.3], [1.0, 0.0], STEP_SIZE)  # turns CCW past pi
    assert -math.pi <= out[2] < math.pi
    ref = predict(model, [0.0, 0.0, 0.0], [-H, -0.3], [1.0, 0.0], STEP_SIZE)
    assert math.isclose(wrap_angle(3.1 + ref[2]), out[2], abs_tol=1e-12)
    far = predict(model, [0.0, 0.0, 3.1 + 20 * math.pi], [-H, -0.3], [1.0, 0.0], STEP_SIZE)
    np.testing.assert_allclose(far, out, atol=1e-9)


@pytest.mark.parametrize("model", MODELS, ids=IDS)
def test_vectorized_equals_loop(model: PushModel) -> None:
    rng = np.random.default_rng(7)
    n = 1000
    points, normals = box_candidates(n, rng)
    angles = rng.uniform(-75, 75, n)  # within and beyond the motion cone
    directions = np.stack([unit(a, nv) for a, nv in zip(angles, normals, strict=True)])
    lengths = rng.uniform(0.0, 0.3, n)
    lengths[:5] = 0.0
    poses = np.c_[rng.uniform(-3, 3, (n, 2)), rng.uniform(-math.pi, math.pi, n)]
    pose = np.array([0.5, -0.2, 1.0])
    cases = [
        (pose, points, normals, STEP_SIZE, None),  # the planner's call: pushes along normals
        (poses, points, directions, lengths, None),
        (pose, points, directions, lengths, normals),  # pushes at an angle to the face
    ]
    for args in cases:
        vec = model.predict(*args[:4], normal=args[4])
        ref = predict_loop(model, *args[:4], normal=args[4])
        assert vec.shape == ref.shape == (n, 3)
        np.testing.assert_allclose(vec, ref, rtol=0, atol=1e-12)


@pytest.mark.parametrize("model", MODELS, ids=IDS)
def test_deterministic_and_inputs_untouched(model: PushModel) -> None:
    rng = np.random.default_rng(3)
    points, normals = box_candidates(50, rng)
    pose = np.array([1.0, 2.0, 0.3])
    args = [pose, points, normals * 2.0, np.full(50, 0.18)]  # non-unit directions are scaled
    copies = [a.copy() for a in args]
    for a in args:
        a.setflags(write=False)  # read-only inputs must be accepted
    first = model.predict(*args)
    second = model.predict(*args)
    np.testing.assert_array_equal(first, second)
    for a, c in zip(args, copies, strict=True):
        np.testing.assert_array_equal(a, c)
    np.testing.assert_allclose(first, model.predict(pose, points, normals, 0.18), atol=1e-14)
    first[:] = 0.0  # the result is a fresh array
    np.testing.assert_array_equal(model.predict(*args), second)


@pytest.mark.parametrize("model", MODELS, ids=IDS)
def test_shapes_and_broadcasting(model: PushModel) -> None:
    pose = np.array([0.0, 0.0, 0.2])
    single = model.predict(pose, [-H, 0.1], [1.0, 0.0], 0.1)
    assert single.shape == (3,)
    assert model.predict(pose[None], [-H, 0.1], [1.0, 0.0], 0.1).shape == (1, 3)
    rows = model.predict(np.tile(pose, (4, 1)), [-H, 0.1], [1.0, 0.0], 0.1)
    assert rows.shape == (4, 3)
    np.testing.assert_allclose(rows, np.tile(single, (4, 1)), atol=1e-15)
    lengths = model.predict(pose, [-H, 0.1], [1.0, 0.0], np.array([0.1, 0.2]))
    np.testing.assert_allclose(lengths[0], single, atol=1e-15)
    assert model.predict(pose, [[-H, 0.1]], [1, 0], 1).shape == (1, 3)  # ints are accepted


@pytest.mark.parametrize("model", MODELS, ids=IDS)
@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"pose": [np.nan, 0.0, 0.0]}, "pose"),
        ({"contact": [[-H, 0.0], [np.inf, 0.0]]}, "contact"),
        ({"direction": [1.0, np.nan]}, "direction"),
        ({"length": np.nan}, "length"),
        ({"length": np.inf}, "length"),
        ({"length": -0.1}, "length"),
        ({"length": [0.1, -0.1]}, "length"),
        ({"direction": [0.0, 0.0]}, "direction"),
        ({"pose": [0.0, 0.0]}, "pose"),
        ({"contact": np.zeros((2, 3))}, "contact"),
        ({"length": np.zeros((2, 2))}, "length"),
        ({"contact": np.zeros((3, 2)), "direction": np.ones((2, 2))}, "mismatched"),
        ({"length": np.ones(5), "contact": np.zeros((4, 2))}, "mismatched"),
    ],
)
def test_bad_inputs_raise(model: PushModel, kwargs: dict, match: str) -> None:
    args = {"pose": [0.0, 0.0, 0.0], "contact": [-H, 0.0], "direction": [1.0, 0.0], "length": 0.1}
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        model.predict(**args)
    with pytest.raises(ValueError, match=match):
        predict_loop(model, **args)


def test_bad_normal_raises() -> None:
    model = LimitSurfaceModel(C_BOX)
    for bad, match in [
        ([0.0, 0.0], "normal"),
        ([np.nan, 1.0], "normal"),
        (np.ones((3, 2)), "mismatched"),
    ]:
        with pytest.raises(ValueError, match=match):
            model.predict([0, 0, 0], np.zeros((2, 2)) - [H, 0], [1.0, 0.0], 0.1, normal=bad)


def test_bad_parameters_raise() -> None:
    for kwargs in (
        {"friction_radius": 0.0},
        {"friction_radius": math.nan},
        {"friction_radius": C_BOX, "contact_friction": -0.1},
        {"friction_radius": C_BOX, "substeps": 0},
    ):
        with pytest.raises(ValueError):
            LimitSurfaceModel(**kwargs)
    with pytest.raises(ValueError):
        PaperModel(substeps=0)


# ------------------------------------------------------------------------------ paper model
def test_paper_hand_computed() -> None:
    # Contact C = (-1, 0) on a rod, G = (0, 0): L = 1, u = (1, 0). Push d = (0.6, 0.8):
    # |d| cos(phi) = d.u = 0.6, |d| sin(phi) = 0.8, t = 0.6 + sqrt(1 - 0.8^2) = 1.2,
    # G' = C + t u = (0.2, 0). C' = C + d = (-0.4, 0.8); C - G' = (-1.2, 0),
    # C' - G' = (-0.6, 0.8) (length 1 = L); cross = -1.2 * 0.8 = -0.96, dot = 0.72,
    # rotation = atan2(-0.96, 0.72) = -atan(4/3) = -53.13 deg.
    model = PaperModel()
    alpha = -math.atan2(4.0, 3.0)
    out = predict(model, [0.0, 0.0, 0.0], [-1.0, 0.0], [0.6, 0.8], 1.0)
    np.testing.assert_allclose(out, [0.2, 0.0, alpha], atol=1e-12)
    # the same push on the object at (1, 2) turned by 90 deg: G' = (1, 2) + R(90)(0.2, 0)
    out = predict(model, [1.0, 2.0, math.pi / 2], [-1.0, 0.0], [0.6, 0.8], 1.0)
    np.testing.assert_allclose(out, [1.0, 2.2, math.pi / 2 + alpha], atol=1e-12)


def test_paper_perpendicular_push() -> None:
    # d perpendicular to CG: phi = 90 deg, t = sqrt(L^2 - |d|^2), rotation = -asin(|d| / L).
    model = PaperModel()
    for ell in (0.18, 1e-3, 1e-6):
        out = predict(model, [0.0, 0.0, 0.0], [-H, 0.0], [0.0, 1.0], ell)
        t = math.sqrt(H * H - ell * ell)
        np.testing.assert_allclose(out, [t - H, 0.0, -math.asin(ell / H)], rtol=0, atol=1e-14)
    # small-length limit: rotation -> -|d| / L
    out = predict(model, [0.0, 0.0, 0.0], [-H, 0.0], [0.0, 1.0], 1e-6)
    assert out[2] / (-1e-6 / H) == pytest.approx(1.0, abs=1e-11)


def test_paper_contact_at_com_translates() -> None:
    model = PaperModel()
    out = model.predict([1.0, 1.0, 0.5], [[0.0, 0.0], [1e-12, 0.0]], [0.0, 1.0], 0.2)
    d = rot2(0.5) @ [0.0, 0.2]
    np.testing.assert_allclose(out, np.tile([1.0 + d[0], 1.0 + d[1], 0.5], (2, 1)), atol=1e-15)


def test_paper_keeps_contact_distance_and_sticks() -> None:
    model = PaperModel()
    contact, direction = np.array([-H, 0.25]), unit(20.0)
    out = predict(model, [0.3, 0.1, -0.4], contact, direction, STEP_SIZE)
    np.testing.assert_allclose(
        body_contact_after([0.3, 0.1, -0.4], contact, direction, STEP_SIZE, out),
        contact,
        atol=1e-12,
    )  # the contact point moved exactly with the pusher (sticking)


def test_paper_substeps_are_sequential_pushes() -> None:
    pose, contact, direction = np.array([0.2, 0.3, 0.4]), np.array([-H, 0.2]), unit(10.0)
    half = predict(PaperModel(), pose, contact, direction, 0.09)
    turned = rot2(-(half[2] - pose[2])) @ direction  # world-fixed push seen from the new frame
    two = predict(PaperModel(), half, contact, turned, 0.09)
    np.testing.assert_allclose(
        predict(PaperModel(substeps=2), pose, contact, direction, 0.18), two, atol=1e-12
    )
    rots = [
        predict(PaperModel(substeps=k), pose, contact, direction, 0.18)[2] for k in (50, 100, 200)
    ]
    assert 0 < abs(rots[2] - rots[1]) < 0.6 * abs(rots[1] - rots[0])  # converges, O(1/k)


# ------------------------------------------------------------------------------ limit surface
def closed_form_twist(x: float, y: float, vp: np.ndarray, c: float) -> np.ndarray:
    """docs/mechanics.md section 2: sticking twist (vx, vy, w) of a push vp at contact (x, y)."""
    d = c * c + x * x + y * y
    vx = ((c * c + x * x) * vp[0] + x * y * vp[1]) / d
    vy = (x * y * vp[0] + (c * c + y * y) * vp[1]) / d
    return np.array([vx, vy, (x * vy - y * vx) / (c * c)])


@pytest.mark.parametrize(
    ("contact", "normal", "angle"),
    [
        ((-H, 0.1), (1.0, 0.0), 0.0),
        ((-H, 0.1), (1.0, 0.0), 10.0),
        ((0.1, -H), (0.0, 1.0), -15.0),
        ((H, -0.05), (-1.0, 0.0), 5.0),
    ],
)
def test_limit_surface_small_push_matches_closed_form(
    contact: tuple[float, float], normal: tuple[float, float], angle: float
) -> None:
    model = LimitSurfaceModel(C_BOX)
    theta0, ell = 0.7, 1e-4
    direction = unit(angle, normal)
    out = predict(model, [1.0, 2.0, theta0], contact, direction, ell, normal=normal)
    body = rot2(theta0).T @ (out[:2] - [1.0, 2.0])
    twist = np.r_[body, out[2] - theta0] / ell
    # first-order in ell: the twist changes by O(ell / |r|) over the push
    np.testing.assert_allclose(twist, closed_form_twist(*contact, direction, C_BOX), atol=2e-4)


def test_limit_surface_sticking_rotation_on_box() -> None:
    # 0.18 m push 0.1 m off centre on the 0.7 m box. Sticking throughout (|f_t/f_n| <= 0.18
    # < 0.35), so the exact ellipsoidal answer is the closed form: -5.906 deg. The 20-piece
    # Euler integration is within 0.06 deg (-5.855 deg); 2000 pieces within 0.001 deg.
    contact = (-H, 0.1)
    exact = sticking_rotation_exact(*contact, STEP_SIZE, C_BOX)
    assert math.degrees(exact) == pytest.approx(-5.906, abs=1e-3)
    out = predict(LimitSurfaceModel(C_BOX), [0.0, 0.0, 0.0], contact, [1.0, 0.0], STEP_SIZE)
    assert -6.5 < math.degrees(out[2]) < -5.5
    assert abs(math.degrees(out[2] - exact)) < 0.06
    fine = predict(LimitSurfaceModel(C_BOX, substeps=2000), [0, 0, 0], contact, [1, 0], STEP_SIZE)
    assert abs(math.degrees(fine[2] - exact)) < 1e-3
    np.testing.assert_allclose(  # sticking: the contact stayed where it was on the body
        body_contact_after([0, 0, 0], contact, [1, 0], STEP_SIZE, out), contact, atol=1e-12
    )
    # less rotation than the paper's model, which ignores the floor's resistance to turning
    paper = predict(PaperModel(), [0.0, 0.0, 0.0], contact, [1.0, 0.0], STEP_SIZE)
    assert paper[2] < out[2] < 0.0


def test_limit_surface_motion_cone_is_wider_than_friction_cone() -> None:
    # Contact on the CoM line, push at an angle to the face normal. The sticking force is
    # f_t/f_n = c^2 tan(phi) / (c^2 + a^2): it stays in the friction cone (|f_t/f_n| <= 0.35)
    # up to phi = atan(0.35 (c^2 + a^2) / c^2) = 43.5 deg, beyond the cone half-angle 19.3 deg.
    model = LimitSurfaceModel(C_BOX)
    contact, normal = np.array([-H, 0.0]), np.array([1.0, 0.0])
    ell = 1e-3  # short: the push direction relative to the body barely turns
    for angle, sticks in ((19.0, True), (42.0, True), (45.0, False), (60.0, False)):
        d = unit(angle)
        out = predict(model, [0.0, 0.0, 0.0], contact, d, ell, normal=normal)
        slid = body_contact_after([0, 0, 0], contact, d, ell, out)
        assert slid[0] == pytest.approx(-H, abs=1e-12)  # pusher still on the face line
        if sticks:
            assert abs(slid[1]) < 1e-15
        else:  # slides up the face, by less than the pusher's tangential travel
            assert 1e-3 * ell < slid[1] < ell * math.sin(math.radians(angle))
    # A long push at 40 deg starts sticking, but the body turns clockwise (the push gets
    # steeper in its frame) until the force leaves the cone and the contact slides.
    out = predict(model, [0.0, 0.0, 0.0], contact, unit(40.0), STEP_SIZE, normal=normal)
    assert body_contact_after([0, 0, 0], contact, unit(40.0), STEP_SIZE, out)[1] > 1e-3


def test_limit_surface_sliding_force_on_cone_edge() -> None:
    # Beyond the motion cone the force lies on the cone edge (1, mu) (face frame), so for a
    # small push the CoM moves along (1, mu) and turns at w / v_n = (a mu - s) / c^2.
    mu = CONTACT_FRICTION
    model = LimitSurfaceModel(C_BOX)
    ell = 1e-5
    out = predict(model, [0.0, 0.0, 0.0], [-H, 0.0], unit(60.0), ell, normal=[1.0, 0.0])
    assert out[1] / out[0] == pytest.approx(mu, rel=1e-3)
    assert out[2] / out[0] == pytest.approx(-H * mu / C_BOX**2, rel=1e-3)


def test_limit_surface_frictionless_contact() -> None:
    model = LimitSurfaceModel(C_BOX, contact_friction=0.0)
    # (a) push at 30 deg through the CoM line: the force is along the normal, so the CoM
    # moves along the normal by the push's normal component and, at first, does not turn.
    ell = 1e-5
    out = predict(model, [0.0, 0.0, 0.0], [-H, 0.0], unit(30.0), ell, normal=[1.0, 0.0])
    assert out[0] == pytest.approx(ell * math.cos(math.radians(30)), rel=1e-6)
    assert abs(out[1]) < 1e-6 * ell and abs(out[2]) < 1e-3 * ell
    # (b) the torque of a normal force at s > 0 is -s f_n < 0: clockwise whatever the push
    # angle. With friction, a push at -60 deg slides with the force on the edge (1, -mu),
    # torque a(-mu) - s = 0.1225 - 0.05 > 0: the rotation flips to counter-clockwise.
    # (Short push: over 0.18 m the contact slides past the CoM line and the torque flips.)
    contact, d, ell = [-H, 0.05], unit(-60.0), 1e-3
    frictionless = predict(model, [0, 0, 0], contact, d, ell, normal=[1.0, 0.0])
    frictional = predict(LimitSurfaceModel(C_BOX), [0, 0, 0], contact, d, ell, normal=[1.0, 0.0])
    # twist (1, 0, -s/c^2) scaled to normal contact velocity v_n: w = -s v_n / (c^2 + s^2)
    w0 = -0.05 * ell * math.cos(math.radians(60)) / (C_BOX**2 + 0.05**2)
    assert frictionless[2] == pytest.approx(w0, rel=0.02)
    assert frictional[2] > -0.5 * w0
    # (c) a normal push, frictionless: the contact slides toward the face centre
    out = predict(model, [0, 0, 0], [-H, 0.2], [1.0, 0.0], STEP_SIZE)
    assert body_contact_after([0, 0, 0], [-H, 0.2], [1, 0], STEP_SIZE, out)[1] < 0.2 - 1e-3


def test_limit_surface_pusher_leaving_the_face_does_not_move() -> None:
    model = LimitSurfaceModel(C_BOX)
    pose = np.array([0.3, 0.4, 0.5])
    dirs = np.array([[-1.0, 0.0], [0.0, 1.0], unit(120.0)])  # away, tangential, away at 120
    out = model.predict(pose, [-H, 0.1], dirs, STEP_SIZE, normal=[1.0, 0.0])
    np.testing.assert_array_equal(out, np.tile(pose, (3, 1)))


def test_limit_surface_substeps_are_sequential_pushes() -> None:
    # Integrating 20 pieces equals 10 pieces, then 10 more from the reached pose and contact.
    for angle in (0.0, 55.0):  # sticking, sliding
        pose, contact, normal = np.array([0.1, -0.2, 0.3]), np.array([-H, 0.15]), [1.0, 0.0]
        d = unit(angle)
        whole = predict(LimitSurfaceModel(C_BOX), pose, contact, d, STEP_SIZE, normal=normal)
        half_model = LimitSurfaceModel(C_BOX, substeps=10)
        mid = predict(half_model, pose, contact, d, STEP_SIZE / 2, normal=normal)
        mid_contact = body_contact_after(pose, contact, d, STEP_SIZE / 2, mid)
        turned = rot2(-(mid[2] - pose[2])) @ d
        two = predict(half_model, mid, mid_contact, turned, STEP_SIZE / 2, normal=normal)
        np.testing.assert_allclose(two, whole, atol=1e-9)


def test_limit_surface_contact_lost_mid_push() -> None:
    # Coarse pieces on a long sticking push: the body turns past 90 deg after 4 of 5 pieces,
    # the pusher leaves the face and the object keeps the pose of that moment.
    model = LimitSurfaceModel(C_BOX, contact_friction=1.0, substeps=5)
    pose, contact, ell = [0.0, 0.0, 0.0], [-H, 0.2], 2.0
    out = predict(model, pose, contact, [1.0, 0.0], ell)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        batch = model.predict([pose] * 3, [contact] * 3, [[1.0, 0.0]] * 3, [ell, 0.5, 1.0])
    np.testing.assert_allclose(batch[0], out, atol=1e-15)
    np.testing.assert_allclose(
        batch,
        predict_loop(model, [pose] * 3, [contact] * 3, [[1.0, 0.0]] * 3, [ell, 0.5, 1.0]),
        atol=1e-12,
    )
    stopped = [
        predict(LimitSurfaceModel(C_BOX, 1.0, substeps=j), pose, contact, [1, 0], ell * j / 5)
        for j in range(1, 5)
    ]
    gaps = [float(np.abs(out - s).max()) for s in stopped]
    assert min(gaps) < 1e-12, gaps  # equals the push that stopped after j pieces


# ------------------------------------------------------------------------------ factory
def test_make_model() -> None:
    assert set(MODEL_NAMES) == {"paper", "limit_surface"}
    paper = make_model("paper", friction_radius=0.3, contact_friction=0.5)  # extras ignored
    assert isinstance(paper, PaperModel) and paper.name == "paper"
    assert make_model("paper", substeps=3) == PaperModel(substeps=3)
    ls = make_model("limit_surface", polygon_friction_radius=C_BOX)
    assert ls == LimitSurfaceModel(C_BOX) and ls.name == "limit_surface"
    assert make_model(
        "limit_surface", friction_radius=0.2, contact_friction=0.0, substeps=7
    ) == LimitSurfaceModel(0.2, 0.0, 7)
    assert isinstance(ls, PushModel) and isinstance(paper, PushModel)
    with pytest.raises(ValueError, match="friction_radius"):
        make_model("limit_surface")
    with pytest.raises(ValueError, match="'oracle'.*paper.*limit_surface"):
        make_model("oracle")


def test_square_friction_radius() -> None:
    assert square_friction_radius(SIDE) == pytest.approx(0.2678, abs=5e-5)
    assert square_friction_radius(1.0) == pytest.approx(0.38260, abs=5e-6)


def test_paper_model_reuses_the_last_candidates_bit_for_bit():
    """A planner's repeated call (same pushes, new pose) takes the memo; a change anywhere in
    the pushes (even in place) recomputes; the memo is not part of equality or pickling."""
    import pickle

    rng = np.random.default_rng(11)
    c, d = rng.normal(size=(300, 2)) * 0.3, rng.normal(size=(300, 2))
    warm = PaperModel()
    warm.predict([0.0, 0.0, 0.0], c, d, STEP_SIZE)
    for pose in rng.normal(size=(20, 3)) * [1.0, 1.0, 4.0]:
        np.testing.assert_array_equal(
            warm.predict(pose, c, d, STEP_SIZE), PaperModel().predict(pose, c, d, STEP_SIZE)
        )
    c[7] += 0.01  # in place: same object, other bytes
    np.testing.assert_array_equal(
        warm.predict([1.0, 2.0, 0.3], c, d, STEP_SIZE),
        PaperModel().predict([1.0, 2.0, 0.3], c, d, STEP_SIZE),
    )
    np.testing.assert_array_equal(  # another length
        warm.predict([1.0, 2.0, 0.3], c, d, 0.1), PaperModel().predict([1.0, 2.0, 0.3], c, d, 0.1)
    )
    assert warm == PaperModel() and "_memo" not in pickle.loads(pickle.dumps(warm)).__dict__
    with pytest.raises(ValueError, match="pose"):
        warm.predict([np.nan, 0.0, 0.0], c, d, 0.1)


@pytest.mark.parametrize("bad", [0, -1, 1.5, True, "2"])
def test_every_model_names_a_bad_substeps(bad) -> None:
    """One check for all models: paper, limit surface and the disc model."""
    from push_env.mechanics.models import LimitSurfaceModel, PaperModel

    for make in (
        lambda: PaperModel(substeps=bad),
        lambda: LimitSurfaceModel(friction_radius=0.2, substeps=bad),
    ):
        with pytest.raises(ValueError, match="substeps must be a positive integer"):
            make()
