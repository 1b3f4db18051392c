"""Tests of push_env.mechanics.transit: visibility-graph path round the safety polygon, unicycle."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from push_env.constants import CONTROLLER_GAINS, ROBOT_MAX_SPEED, ROBOT_MAX_TURN_RATE
from push_env.mechanics.frames import wrap_angle
from push_env.mechanics.transit import (
    UnicycleParams,
    approach_point,
    outer_loop_control,
    reference_trajectory,
    shortest_path_around,
    simulate_unicycle,
)

SQUARE = np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]])
# A U opening upwards: outer 3 x 3, pocket 1 wide and 2 deep.
U_SHAPE = np.array([[0, 0], [3, 0], [3, 3], [2, 3], [2, 1], [1, 1], [1, 3], [0, 3]], dtype=float)
L_SHAPE = np.array([[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]], dtype=float)


def path_length(path: np.ndarray) -> float:
    return float(np.linalg.norm(np.diff(path, axis=0), axis=1).sum())


def assert_never_enters(obstacle: np.ndarray, path: np.ndarray, tol: float = 1e-6) -> None:
    """Sample the polyline densely; no sample may lie deeper than tol inside the obstacle."""
    core = shapely.Polygon(obstacle).buffer(-tol)
    samples = [
        a + t * (b - a)
        for a, b in zip(path[:-1], path[1:], strict=True)
        for t in np.linspace(0.0, 1.0, 200)
    ]
    inside = shapely.contains_xy(core, *np.array(samples).T)
    assert not inside.any()


# ---------------------------------------------------------------- shortest_path_around


def test_square_opposite_sides_goes_round_two_corners() -> None:
    start, goal = np.array([-2.0, 0.5]), np.array([2.0, 0.5])
    path = shortest_path_around(SQUARE, start, goal)
    # Hand-computed: over the top, via (-1, 1) and (1, 1):
    # |(-2,0.5)-(-1,1)| + 2 + |(1,1)-(2,0.5)| = 2 sqrt(1.25) + 2.
    assert path_length(path) == pytest.approx(2.0 * math.sqrt(1.25) + 2.0, abs=1e-9)
    np.testing.assert_allclose(path, [start, [-1, 1], [1, 1], goal], atol=1e-12)
    assert_never_enters(SQUARE, path)


def test_free_straight_line_returns_two_points() -> None:
    start, goal = [-2.0, 2.0], [2.0, 2.0]
    path = shortest_path_around(SQUARE, start, goal)
    assert path.shape == (2, 2)
    np.testing.assert_array_equal(path, [start, goal])


def test_points_on_the_boundary_are_allowed() -> None:
    # From the middle of the left edge to the middle of the right edge: along the boundary.
    path = shortest_path_around(SQUARE, [-1.0, 0.0], [1.0, 0.0])
    assert path_length(path) == pytest.approx(4.0, abs=1e-9)
    assert_never_enters(SQUARE, path)
    # Along one edge, the straight line grazes the boundary and is free.
    path = shortest_path_around(SQUARE, [-1.0, -1.0], [1.0, -1.0])
    assert len(path) == 2


def test_start_on_a_vertex_uses_the_zero_length_edge() -> None:
    """The start coincides with an obstacle vertex: a zero-length graph edge must still count."""
    path = shortest_path_around(SQUARE, SQUARE[0], [1.5, 1.5])
    assert np.array_equal(path[0], SQUARE[0]) and np.array_equal(path[-1], [1.5, 1.5])
    assert path_length(path) == pytest.approx(2.0 + np.hypot(0.5, 2.5))
    assert_never_enters(SQUARE, path)


def test_matches_a_brute_force_over_vertex_orders() -> None:
    """Shortest among all free routes through up to two square corners (the graph's optimum)."""
    rng = np.random.default_rng(5)
    core = shapely.Polygon(SQUARE).buffer(-1e-7)
    for _ in range(40):
        a, b = rng.uniform(-3, 3, (2, 2))
        if core.contains(shapely.Point(a)) or core.contains(shapely.Point(b)):
            continue
        routes = [[a, b]] + [[a, SQUARE[k], b] for k in range(4)]
        routes += [[a, SQUARE[k], SQUARE[m], b] for k in range(4) for m in range(4) if k != m]
        free = [np.array(r) for r in routes if not core.intersects(shapely.LineString(r))]
        best = min(path_length(r) for r in free)
        assert path_length(shortest_path_around(SQUARE, a, b)) == pytest.approx(best, abs=1e-12)


def test_closed_ring_and_clockwise_are_accepted() -> None:
    closed_cw = np.vstack([SQUARE[::-1], SQUARE[-1:]])
    path = shortest_path_around(closed_cw, [-2.0, 0.5], [2.0, 0.5])
    assert path_length(path) == pytest.approx(2.0 * math.sqrt(1.25) + 2.0, abs=1e-9)


@pytest.mark.parametrize(
    ("obstacle", "start", "goal"),
    [
        (U_SHAPE, [1.5, 2.5], [1.5, -1.0]),  # out of the pocket, round the base
        (U_SHAPE, [-0.5, 1.0], [3.5, 1.0]),  # side to side
        (U_SHAPE, [1.5, 1.0], [2.5, 3.0]),  # pocket floor to the top of the right arm
        (L_SHAPE, [1.5, 1.5], [-0.5, -0.5]),  # from the notch to the opposite corner
        (L_SHAPE, [2.5, 0.5], [0.5, 2.5]),  # across the notch: the straight line is free
    ],
)
def test_concave_paths_never_enter(obstacle: np.ndarray, start: list, goal: list) -> None:
    path = shortest_path_around(obstacle, start, goal)
    np.testing.assert_array_equal(path[0], start)
    np.testing.assert_array_equal(path[-1], goal)
    assert_never_enters(obstacle, path)


def test_concave_straight_line_case() -> None:
    # Paper III.C second case: the line between the two points crosses the notch only.
    path = shortest_path_around(L_SHAPE, [2.5, 0.5], [0.5, 2.5])
    assert len(path) == 2


def test_u_pocket_exit_length() -> None:
    # From inside the pocket to below the base: up and out over an arm top corner, then down.
    start, goal = np.array([1.5, 2.5]), np.array([1.5, -1.0])
    path = shortest_path_around(U_SHAPE, start, goal)
    via_corner = math.hypot(0.5, 0.5)  # (1.5,2.5) -> (1,3) or (2,3)
    expected = via_corner + math.hypot(1.0, 0.0) + 3.0 + math.hypot(1.5, 1.0)
    # (1,3) -> (0,3) -> (0,0) -> (1.5,-1)
    assert path_length(path) == pytest.approx(expected, abs=1e-9)


def test_inside_point_raises_naming_it() -> None:
    with pytest.raises(ValueError, match="start"):
        shortest_path_around(SQUARE, [0.0, 0.0], [2.0, 2.0])
    with pytest.raises(ValueError, match="goal"):
        shortest_path_around(SQUARE, [2.0, 2.0], [0.5, -0.5])
    with pytest.raises(ValueError, match="start"):
        shortest_path_around(U_SHAPE, [0.5, 2.0], [1.5, 2.5])  # inside the left arm


def test_approach_point() -> None:
    p = approach_point([1.0, 0.0], [-2.0, 0.0], radius=0.177, gap=0.1)
    np.testing.assert_allclose(p, [1.277, 0.0])


# ---------------------------------------------------------------- unicycle tracking

DT = 0.02  # [s] controller period for these tests


def test_params_default_to_paper_gains() -> None:
    p = UnicycleParams()
    assert (p.k1, p.k2, p.k3) == CONTROLLER_GAINS
    assert (p.v_max, p.w_max) == (ROBOT_MAX_SPEED, ROBOT_MAX_TURN_RATE)
    with pytest.raises(ValueError):
        UnicycleParams(cruise_speed=2 * ROBOT_MAX_SPEED)


def test_reference_is_feasible_and_reaches_the_end() -> None:
    wps = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]])
    ref = reference_trajectory(wps, speed=0.4, dt=DT, final_heading=math.pi)
    assert ref.shape[1] == 5
    np.testing.assert_allclose(ref[0, :3], [0.0, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(ref[-1], [1.0, 1.0, math.pi, 0.0, 0.0], atol=1e-12)
    # Either driving straight or turning on the spot, never both.
    assert np.all((ref[:, 3] == 0.0) | (ref[:, 4] == 0.0))
    # Each row's (v, w) integrated for dt lands exactly on the next row (unicycle-consistent).
    x, y, th, v, w = ref[:-1].T
    pred = np.stack([x + v * DT * np.cos(th), y + v * DT * np.sin(th), th + w * DT], axis=1)
    np.testing.assert_allclose(pred, ref[1:, :3], atol=1e-12)
    assert ref[:, 3].max() <= 0.4 and np.abs(ref[:, 4]).max() <= UnicycleParams().turn_rate
    # Duration: 2 m at 0.4 m/s + two 90 degree turns at turn_rate.
    expected = 2.0 / 0.4 + math.pi / UnicycleParams().turn_rate
    assert (len(ref) - 1) * DT == pytest.approx(expected, abs=4 * DT)  # 4 phases, rounded up


def test_controller_is_exact_on_the_reference() -> None:
    p = UnicycleParams()
    row = np.array([1.0, 2.0, 0.3, 0.4, 0.1])
    assert outer_loop_control(row[:3], row, p) == pytest.approx((0.4, 0.1))


def test_controller_sign_corrects_lateral_error() -> None:
    # Reference to the robot's left (+e_y) while driving forward: it must turn left (w > 0).
    p = UnicycleParams()
    v, w = outer_loop_control([0.0, 0.0, 0.0], [0.0, 0.1, 0.0, 0.4, 0.0], p)
    assert v == pytest.approx(0.4)
    assert w > 0


def _track(wps: list, state0: list, final_heading: float | None = None):
    p = UnicycleParams()
    ref = reference_trajectory(wps, p.cruise_speed, DT, final_heading=final_heading)
    states = simulate_unicycle(state0, ref, p, DT)
    return p, ref, states


OFFSETS = [
    [0.0, 0.1, math.radians(10.0)],
    [0.0, -0.1, math.radians(10.0)],
    [-0.1 / math.sqrt(2), 0.1 / math.sqrt(2), -math.radians(10.0)],
]


@pytest.mark.parametrize("offset", OFFSETS)
def test_tracks_straight_line_from_offset(offset: list) -> None:
    # With the paper's gains the cross-track error obeys s^2 + k3 s + k2 v_r^2 = 0: slow poles
    # at -0.17 1/s at 0.4 m/s, so a 0.1 m offset needs about 8 m of travel to fall below 1 cm.
    _, ref, states = _track([[0.0, 0.0], [8.0, 0.0]], offset)
    assert np.linalg.norm(states[-1, :2] - ref[-1, :2]) < 0.01
    assert abs(wrap_angle(states[-1, 2] - ref[-1, 2])) < math.radians(1.0)


@pytest.mark.parametrize("offset", OFFSETS)
def test_tracks_l_shaped_reference_from_offset(offset: list) -> None:
    _, ref, states = _track([[0.0, 0.0], [4.0, 0.0], [4.0, 4.0]], offset, final_heading=0.0)
    assert np.linalg.norm(states[-1, :2] - ref[-1, :2]) < 0.01
    assert abs(wrap_angle(states[-1, 2] - ref[-1, 2])) < math.radians(1.0)


def test_transit_from_rest_reaches_the_approach_pose() -> None:
    # Typical transit: start at rest facing the old push direction, end facing the new one.
    p = UnicycleParams()
    path = shortest_path_around(SQUARE * 0.45, [-0.6, 0.0], [0.0, -0.6])
    ref = reference_trajectory(
        path, p.cruise_speed, DT, final_heading=math.pi / 2, initial_heading=0.0
    )
    states = simulate_unicycle([-0.6, 0.0, 0.0], ref, p, DT)
    assert np.linalg.norm(states[-1, :2] - [0.0, -0.6]) < 1e-3
    assert abs(wrap_angle(states[-1, 2] - math.pi / 2)) < math.radians(0.5)


@pytest.mark.parametrize("offset", [*OFFSETS, [0.5, -0.8, 2.5]])
def test_speeds_respect_limits(offset: list) -> None:
    p, ref, states = _track([[0.0, 0.0], [4.0, 0.0], [4.0, 4.0]], offset, final_heading=0.0)
    pairs = zip(states[:-1], ref, strict=True)
    controls = np.array([outer_loop_control(s, r, p) for s, r in pairs])
    assert np.abs(controls[:, 0]).max() <= p.v_max + 1e-12
    assert np.abs(controls[:, 1]).max() <= p.w_max + 1e-12
    # The rollout moves no faster than the limits either.
    step = np.linalg.norm(np.diff(states[:, :2], axis=0), axis=1)
    assert step.max() <= p.v_max * DT + 1e-12
    assert np.abs(np.diff(states[:, 2])).max() <= p.w_max * DT + 1e-12
