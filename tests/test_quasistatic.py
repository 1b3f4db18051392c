"""The exact quasi-static reference (push_env.mechanics.quasistatic): closed forms,
an independent brute-force solve, symmetry, convergence, sticking vs sliding, and the fidelity
study's numbers."""

import math

import numpy as np
import pytest
import shapely
from scipy.optimize import minimize, minimize_scalar

from push_env.mechanics.floor_cells import pressure_weights as _pressure_weights
from push_env.mechanics.geometry import make_shape
from push_env.mechanics.quasistatic import (
    FrictionGrid,
    pressure_grid,
    quasistatic_push,
    solve_contact,
)
from push_env.world_params import WorldParams

P = WorldParams()
R, GAP, MU = P.pusher_radius, P.approach_gap, P.floor_friction
BOX = make_shape("box").vertices
UP = np.array([0.0, 1.0])


def _face_push(vertices, offset, stroke=0.18, mu_c=0.35, **kw):
    """Push the bottom face at ``offset`` right of the centroid along +y, env-style start."""
    start = np.array([offset, vertices[:, 1].min() - R - GAP])
    return quasistatic_push(
        vertices, np.zeros(3), start, UP, stroke,
        floor_friction=MU, contact_friction=mu_c, pusher_radius=R, **kw,
    )  # fmt: skip


def _dissipation(cells, twist):
    vx = twist[0] - twist[2] * cells.y
    vy = twist[1] + twist[2] * cells.x
    return float(cells.weights @ np.hypot(vx, vy))


# --- closed forms ---------------------------------------------------------------------------
def test_push_through_the_centre_translates_by_the_stroke():
    res = _face_push(BOX, 0.0, grid=60)
    assert res.touched and not res.missed and not res.slid
    np.testing.assert_allclose(res.pose_after, [0.0, 0.18, 0.0], atol=1e-9)
    # the stroke is counted from first contact: the pusher also crossed the approach gap
    assert math.isclose(np.hypot(*(res.pusher_end - res.pusher_start)), GAP + 0.18, abs_tol=1e-12)


@pytest.mark.parametrize("name", ["box", "triangle", "z_shape"])
def test_small_offset_rotation_rate_is_the_limit_surface_linearization(name):
    # Pushing along +y at (x_c, y_c), sticking, x_c -> 0: to first order in the rotation
    # rate w, cell velocities (w (y_c - y_i), 1) give a friction moment -w sum p y_i^2 and a
    # lateral force -w y_c, so the balance is w = x_c / (y_c^2 + sum p_i y_i^2) for any
    # footprint with its centroid at the origin (even the Z, whose product of inertia is not 0).
    verts = make_shape(name).vertices
    cells = pressure_grid(verts, 80)
    y_c = verts[:, 1].min()
    second = float(cells.weights @ cells.y**2)
    for x_c in (5e-4, -1e-3):  # the Z's second-order term is -0.7 x_c relative
        sol = solve_contact(cells, np.array([x_c, y_c]), UP, UP, 10.0)
        expected = x_c / (y_c**2 + second)
        assert not sol.sliding
        assert math.isclose(sol.twist[2], expected, rel_tol=1e-3), (sol.twist[2], expected)


def test_box_second_moment_and_ellipsoid_curvature():
    # The grid's sum p y^2 is the square's a^2 / 12; the ellipsoidal model (docs/mechanics.md 2)
    # puts c^2 = (0.3826 a)^2 there instead, so it is not the small-offset limit of Coulomb
    # friction: it under-rotates a near-centre push of the box by about a quarter.
    cells = pressure_grid(BOX, 200)
    a = 0.7
    assert math.isclose(float(cells.weights @ cells.y**2), a**2 / 12, rel_tol=1e-4)
    c = float(cells.weights @ np.hypot(cells.x, cells.y))
    assert math.isclose(c, 0.38260 * a, rel_tol=1e-4)
    x_c, y_c = 1e-3, -0.35
    exact = solve_contact(cells, np.array([x_c, y_c]), UP, UP, 10.0).twist[2]
    ellipsoid = x_c / (c**2 + x_c**2 + y_c**2)  # docs/mechanics.md section 2, w = x vy / ... / c^2
    assert 0.75 < ellipsoid / exact < 0.90  # 0.84


# --- an independent solve at one instant ----------------------------------------------------
def test_sticking_twist_minimizes_the_dissipation():
    cells = pressure_grid(make_shape("triangle").vertices, 30)
    contact = np.array([0.12, -0.2309])
    u = np.array([0.3, 1.0]) / np.hypot(0.3, 1.0)
    sol = solve_contact(cells, contact, UP, u, 5.0)

    def constrained(w):  # contact point velocity fixed at u: v = u - w z x r_c
        return _dissipation(cells, [u[0] + w * contact[1], u[1] - w * contact[0], w])

    brute = minimize_scalar(constrained, bracket=(-5, 5), tol=1e-12)
    assert not sol.sliding
    assert math.isclose(sol.twist[2], brute.x, rel_tol=1e-5, abs_tol=1e-7)
    # and the contact force balances the friction wrench: zero moment about the contact
    vx = sol.twist[0] - sol.twist[2] * cells.y
    vy = sol.twist[1] + sol.twist[2] * cells.x
    s = np.hypot(vx, vy)
    rho = cells.points - contact
    moment = float(cells.weights @ ((rho[:, 0] * vy - rho[:, 1] * vx) / s))
    assert abs(moment) < 1e-10


def test_sliding_twist_matches_a_constrained_minimization():
    cells = pressure_grid(BOX, 24)
    contact, mu_c = np.array([0.3, -0.35]), 0.15
    sol = solve_contact(cells, contact, UP, UP, mu_c)
    assert sol.sliding
    fn, ft = sol.force[1], -sol.force[0]  # tangent t = (-n_y, n_x) = (-1, 0)
    assert math.isclose(abs(ft), mu_c * fn, rel_tol=1e-9)  # on the cone edge
    assert sol.slip * ft < 0  # the contact slides against the friction the pusher exerts
    # the contact's normal velocity is the pusher's
    v_c = sol.twist[:2] + sol.twist[2] * np.array([-contact[1], contact[0]])
    assert math.isclose(v_c[1], 1.0, rel_tol=1e-12)
    # brute force: minimize D(V) subject to W_e . V = 1 with SLSQP, W_e the edge's wrench
    t = np.array([-1.0, 0.0])
    edge = (UP + math.copysign(mu_c, ft) * t) / math.hypot(1.0, mu_c)
    wrench = np.array([edge[0], edge[1], contact[0] * edge[1] - contact[1] * edge[0]])
    res = minimize(
        lambda v: _dissipation(cells, v),
        x0=sol.twist * 1.3 + 0.05,
        constraints=[{"type": "eq", "fun": lambda v: wrench @ v - 1.0}],
        method="SLSQP",
        options={"ftol": 1e-14, "maxiter": 500},
    )
    brute = res.x * (1.0 / (res.x[:2] + res.x[2] * np.array([-contact[1], contact[0]]))[1])
    np.testing.assert_allclose(sol.twist, brute, rtol=2e-4, atol=2e-4)


def test_floor_friction_and_mass_scale_the_force_not_the_motion():
    lo = _face_push(BOX, 0.1, stroke=0.05, grid=40)
    hi = quasistatic_push(
        BOX, np.zeros(3), np.array([0.1, -0.35 - R - GAP]), UP, 0.05,
        floor_friction=0.8, contact_friction=0.35, pusher_radius=R, grid=40, mass=2.0,
    )  # fmt: skip
    np.testing.assert_allclose(hi.pose_after, lo.pose_after, atol=1e-12)
    np.testing.assert_allclose(hi.forces[1:], lo.forces[1:] * (0.8 * 2.0) / (MU * 5.0), rtol=1e-9)
    # the contact force is about the floor's friction load mu m g (a push near the centre)
    assert 0.9 < np.hypot(*lo.forces[-1]) / (MU * 5.0 * 9.81) < 1.0


# --- symmetry, convergence ------------------------------------------------------------------
@pytest.mark.parametrize("name", ["box", "triangle"])
def test_mirrored_offset_mirrors_the_motion(name):
    verts = make_shape(name).vertices
    right, left = (_face_push(verts, s * 0.12, mu_c=0.2, grid=50) for s in (1, -1))
    assert right.pose_after[2] > 0.05
    np.testing.assert_allclose(left.pose_after, right.pose_after * [-1, 1, -1], atol=1e-9)
    assert left.slid == right.slid


def test_grid_and_substep_convergence():
    rot = {g: math.degrees(_face_push(BOX, 0.1, grid=g).pose_after[2]) for g in (25, 50, 100)}
    d1, d2 = abs(rot[25] - rot[50]), abs(rot[50] - rot[100])
    assert d2 < 0.5 * d1 and d2 < 2e-3  # [deg] (100 -> 400 moves it 1.6e-4 deg more)
    sub = {h: math.degrees(_face_push(BOX, 0.1, grid=40, substep=h).pose_after[2])
           for h in (8e-3, 4e-3, 2e-3)}  # fmt: skip
    e1, e2 = abs(sub[8e-3] - sub[4e-3]), abs(sub[4e-3] - sub[2e-3])
    assert e2 < 0.5 * e1 and e2 < 1e-4  # [deg] second order in the substep


@pytest.mark.slow
def test_fine_grid_and_substep_agree():
    base = _face_push(BOX, 0.3, mu_c=0.2).pose_after
    fine = _face_push(BOX, 0.3, mu_c=0.2, grid=400).pose_after  # the substep: test above
    assert abs(math.degrees(fine[2] - base[2])) < 1e-3  # measured 1.5e-4
    np.testing.assert_allclose(fine[:2], base[:2], atol=1e-5)


# --- sticking and sliding -------------------------------------------------------------------
def test_low_contact_friction_with_a_large_offset_slides():
    slide = _face_push(BOX, 0.3, mu_c=0.05, grid=40)
    stick = _face_push(BOX, 0.3, mu_c=5.0, grid=40)
    assert slide.slid and slide.slide_travel > 0.1
    assert not stick.slid and stick.slide_travel == 0
    assert set(slide.modes[1:]) == {2} and set(stick.modes[1:]) == {1}
    assert abs(math.degrees(slide.pose_after[2] - stick.pose_after[2])) > 1.0
    # the pusher's force on the object stays inside (or on) the friction cone
    for res, mu_c in ((slide, 0.05), (stick, 5.0)):
        th = res.poses[1:, 2]
        n = np.stack([-np.sin(th), np.cos(th)], 1)  # the face normal turns with the box
        fn = (res.forces[1:] * n).sum(1)
        ft = res.forces[1:, 0] * n[:, 1] - res.forces[1:, 1] * n[:, 0]
        assert np.all(fn > 0) and np.all(np.abs(ft) <= mu_c * fn * (1 + 1e-6))


def test_contact_stays_on_the_outline_of_a_concave_shape():
    poly = make_shape("z_shape")
    res = _face_push(poly.vertices, 0.25, stroke=0.3, grid=40)
    assert res.touched and res.pose_after[2] > 0.1
    hit = np.hypot(*(res.pusher_end - res.pusher_start)) - 0.3  # travel to first contact
    ring = shapely.LinearRing(poly.vertices)
    for pose, travel, contact in zip(res.poses, res.travel, res.contacts, strict=True):
        centre = res.pusher_start + UP * (hit + travel)
        c, s = math.cos(pose[2]), math.sin(pose[2])
        local = np.array([[c, s], [-s, c]]) @ (centre - pose[:2])
        assert abs(ring.distance(shapely.Point(local)) - R) < 1e-9  # touching, not inside
        assert abs(np.hypot(*(local - contact)) - R) < 1e-9  # the contact is the nearest point


def test_missed_push_and_overlapping_start():
    res = quasistatic_push(
        BOX, np.zeros(3), np.array([0.8, -1.0]), UP, 0.18,
        floor_friction=MU, contact_friction=0.35, pusher_radius=R,
    )  # fmt: skip
    assert res.missed and not res.touched
    np.testing.assert_array_equal(res.pose_after, np.zeros(3))
    with pytest.raises(ValueError, match="clear"):
        quasistatic_push(
            BOX, np.zeros(3), np.array([0.0, -0.4]), UP, 0.18,
            floor_friction=MU, contact_friction=0.35, pusher_radius=R,
        )  # fmt: skip


def test_com_offset_pressure_is_the_worlds_linear_pressure():
    cog = np.array([0.04, -0.03])
    uniform = pressure_grid(BOX, 20)
    moved = pressure_grid(BOX, 20, com_offset=cog)
    np.testing.assert_allclose(moved.centre_of_pressure, cog, atol=1e-12)
    world = _pressure_weights(uniform.points, uniform.weights, cog)
    np.testing.assert_allclose(moved.weights, world, rtol=1e-10)
    # a heavier right side resists a push there more: less rotation than uniform pressure
    base = _face_push(BOX, 0.1, stroke=0.1, grid=40)
    heavy = _face_push(BOX, 0.1, stroke=0.1, grid=40, com_offset=(0.05, 0.0))
    assert heavy.pose_after[2] < base.pose_after[2]


def test_cells_are_validated():
    with pytest.raises(ValueError):
        FrictionGrid(np.zeros((3, 2)), np.ones(2))


# --- the fidelity study's numbers -----------------------------------------------------------
@pytest.mark.parametrize(
    "offset, rot_deg, lateral, forward",
    [(0.05, 3.42, 0.0208, 0.1767), (0.10, 6.54, 0.0393, 0.1675)],
)
def test_quasistatic_reference_numbers(offset, rot_deg, lateral, forward):
    # 0.7 m box, mu 0.35 floor and contact, 0.18 m push on the bottom face. Grid 100 is within
    # 2e-4 deg of grid 400 (test_grid_and_substep_convergence): a 0.005 deg / 0.05 mm band.
    # The fidelity study gives rotation and lateral; forward is ours (its 0.1763 is the
    # pymunk world's at 0.02 m/s, benchmarks/fidelity.py).
    res = _face_push(BOX, offset, grid=100)
    assert not res.slid
    assert abs(math.degrees(res.pose_after[2]) - rot_deg) < 0.005
    assert abs(-res.pose_after[0] - lateral) < 5e-5  # the box drifts to -x (left)
    assert abs(res.pose_after[1] - forward) < 5e-5
