"""Robot transit between contacts: collision-free path (paper III.C) and unicycle tracking (III.D).

Everything here works on plain numpy arrays: world-frame polygon rings ``(V, 2)``, points ``(2,)``
and robot states ``[x, y, theta]``. No physics engine is involved.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely
from numpy.typing import ArrayLike
from scipy.sparse import csr_array
from scipy.sparse.csgraph import dijkstra

from push_env.constants import CONTROLLER_GAINS, ROBOT_MAX_SPEED, ROBOT_MAX_TURN_RATE
from push_env.mechanics.frames import wrap_angle_mod as _wrap  # the world's (pinned bits)

__all__ = [
    "UnicycleParams",
    "approach_point",
    "outer_loop_control",
    "reference_trajectory",
    "shortest_path_around",
    "simulate_unicycle",
]

# [m] a segment may graze the obstacle's boundary this deep without "entering" it: numerical slack
# for segments that run along an edge or touch a vertex (well below any physical length here).
_INSIDE_TOL = 1e-7


# --------------------------------------------------------------------------------------------
# Path planning around the safety polygon (paper III.C)
# --------------------------------------------------------------------------------------------


def _as_ring(obstacle: ArrayLike) -> np.ndarray:
    ring = np.asarray(obstacle, dtype=float)
    if ring.ndim != 2 or ring.shape[1] != 2:
        raise ValueError(f"obstacle must be a (V, 2) array, got shape {ring.shape}")
    if len(ring) > 1 and np.allclose(ring[0], ring[-1]):
        ring = ring[:-1]  # accept a closed ring
    if len(ring) < 3:
        raise ValueError(f"obstacle needs at least 3 vertices, got {len(ring)}")
    return ring


def _as_point(p: ArrayLike, name: str) -> np.ndarray:
    point = np.asarray(p, dtype=float)
    if point.shape != (2,):
        raise ValueError(f"{name} must be a (2,) point, got shape {point.shape}")
    return point


def _shortest_route(
    nodes: np.ndarray, i: np.ndarray, j: np.ndarray, length: np.ndarray
) -> list[int]:
    """Node sequence from node 0 to node 1 over the undirected edges (i, j) of ``length``.

    scipy's Dijkstra on a sparse graph (explicit zero-length edges count, e.g. a start on a
    vertex); RuntimeError if the goal is unreachable. Between routes of exactly equal length
    (mirror-symmetric start and goal) it may pick the other side than the hand-written
    Dijkstra it replaced (5 of 759 random and symmetric cases, all exact ties).
    """
    n = len(nodes)
    graph = csr_array((length, (i, j)), shape=(n, n))
    dist, prev = dijkstra(graph, directed=False, indices=0, return_predecessors=True)
    if not np.isfinite(dist[1]):
        raise RuntimeError("no collision-free path between start and goal")
    order = [1]
    while order[-1] != 0:
        order.append(int(prev[order[-1]]))
    return order[::-1]


def shortest_path_around(obstacle: ArrayLike, start: ArrayLike, goal: ArrayLike) -> np.ndarray:
    """Shortest polyline from ``start`` to ``goal`` that does not enter the obstacle's interior.

    ``obstacle`` is the safety polygon (object outline grown by pusher radius + margin), a
    ``(V, 2)`` ring that may be concave. ``start`` and ``goal`` must lie outside it or on its
    boundary. Visibility graph over start, goal and the obstacle's vertices, then Dijkstra
    (scipy.sparse.csgraph). A convex
    obstacle gives the paper's first case (round the margin the short way); a concave one whose
    straight start-goal line stays outside gives its second case (drive straight).

    Returns the ``(K, 2)`` waypoints, ``start`` first and ``goal`` last (``K = 2`` if the straight
    segment is free).
    """
    ring = _as_ring(obstacle)
    start_pt = _as_point(start, "start")
    goal_pt = _as_point(goal, "goal")
    poly = shapely.Polygon(ring)
    if not poly.is_valid:
        raise ValueError(f"obstacle is not a valid simple polygon: {shapely.is_valid_reason(poly)}")
    core = poly.buffer(-_INSIDE_TOL)  # the interior, minus a thin skin along the boundary
    shapely.prepare(core)
    for name, point in (("start", start_pt), ("goal", goal_pt)):
        if core.contains(shapely.Point(point)):
            raise ValueError(f"{name} point {point.tolist()} lies strictly inside the obstacle")

    if not core.intersects(shapely.LineString([start_pt, goal_pt])):
        return np.stack([start_pt, goal_pt])

    nodes = np.vstack([start_pt, goal_pt, ring])  # 0 = start, 1 = goal, 2.. = obstacle vertices
    n = len(nodes)
    i, j = np.triu_indices(n, k=1)
    # A segment whose midpoint is inside is blocked (cheap, vectorized: this settles every chord
    # of a convex obstacle); only the rest need the full segment-polygon test.
    mid = 0.5 * (nodes[i] + nodes[j])
    free = ~shapely.contains_xy(core, mid[:, 0], mid[:, 1])
    todo = np.flatnonzero(free)
    segments = shapely.linestrings(np.stack([nodes[i[todo]], nodes[j[todo]]], axis=1))
    free[todo] = ~shapely.intersects(segments, core)
    lengths = np.linalg.norm(nodes[j] - nodes[i], axis=1)
    order = _shortest_route(nodes, i[free], j[free], lengths[free])
    return nodes[order].copy()


ESCAPE_CLEARANCE = 1e-3  # [m] an escape ends this far outside the obstacle's boundary


def escape_point(obstacle: ArrayLike, point: ArrayLike) -> np.ndarray | None:
    """The nearest point just outside ``obstacle`` (``ESCAPE_CLEARANCE`` beyond its boundary)
    if ``point`` lies strictly inside it, else None."""
    poly = shapely.Polygon(_as_ring(obstacle))
    p = _as_point(point, "point")
    if not poly.buffer(-_INSIDE_TOL).contains(shapely.Point(p)):
        return None
    ring = poly.exterior
    b = np.asarray(ring.interpolate(ring.project(shapely.Point(p))).coords[0])
    out = b - p
    norm = float(np.hypot(*out))
    if norm < 1e-12:  # on the boundary to rounding: leave along the ring's outward normal
        q = np.asarray(ring.interpolate(ring.project(shapely.Point(p)) + 1e-6).coords[0])
        t = (q - b) / max(float(np.hypot(*(q - b))), 1e-12)
        out = np.array([t[1], -t[0]]) if ring.is_ccw else np.array([-t[1], t[0]])
        norm = 1.0
    return b + out / norm * ESCAPE_CLEARANCE


def transit_route(
    obstacle: ArrayLike, start: ArrayLike, goal: ArrayLike
) -> tuple[np.ndarray, bool]:
    """Waypoints from ``start`` to ``goal`` round ``obstacle``, and whether an end lay inside it.

    Like :func:`shortest_path_around`, but a start inside the obstacle (the object is not where
    the robot believes, or its margin is tight round a thin or concave shape) first leaves by
    the shortest way out, and a goal inside is reached from the nearest point outside it: the
    robot always gets there, and the caller records the escape.
    """
    start_pt = _as_point(start, "start")
    goal_pt = _as_point(goal, "goal")
    leave = escape_point(obstacle, start_pt)
    enter = escape_point(obstacle, goal_pt)
    a = start_pt if leave is None else leave
    b = goal_pt if enter is None else enter
    route = shortest_path_around(obstacle, a, b)
    parts = ([start_pt[None]] if leave is not None else []) + [route]
    if enter is not None:
        parts.append(goal_pt[None])
    return np.concatenate(parts), leave is not None or enter is not None


def approach_point(
    contact: ArrayLike, inward_normal: ArrayLike, radius: float, gap: float
) -> np.ndarray:
    """Disc centre ``gap`` beyond touching ``contact``: ``contact - (radius + gap) * n``.

    ``inward_normal`` points into the object at the contact; it is normalized here.
    """
    c = _as_point(contact, "contact")
    n = _as_point(inward_normal, "inward_normal")
    norm = float(np.linalg.norm(n))
    if norm == 0.0:
        raise ValueError("inward_normal must be non-zero")
    return c - (radius + gap) * n / norm


# --------------------------------------------------------------------------------------------
# Unicycle reference and outer-loop tracking control (paper III.D)
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class UnicycleParams:
    """Gains and limits of the unicycle outer loop.

    ``k1, k2, k3`` are the paper's gains (III.D, ``constants.CONTROLLER_GAINS``). ``cruise_speed``
    [m/s] is the reference speed along a transit and ``turn_rate`` [rad/s] the reference rate of
    the turns on the spot: both stay below the limits so the feedback terms have headroom (a
    reference turning at ``w_max`` would saturate the controller and leave a heading lag).
    """

    k1: float = CONTROLLER_GAINS[0]  # [1/s] along-track position gain
    k2: float = CONTROLLER_GAINS[1]  # [1/m^2] cross-track gain (multiplied by v_r)
    k3: float = CONTROLLER_GAINS[2]  # [1/s] heading gain
    v_max: float = ROBOT_MAX_SPEED  # [m/s]
    w_max: float = ROBOT_MAX_TURN_RATE  # [rad/s]
    # [m/s] transit speed: our choice, about 0.6 v_max (the paper gives none), twice PUSH_SPEED
    cruise_speed: float = 0.4
    # [rad/s] reference turn rate on the spot: our choice, half of w_max (headroom for feedback)
    turn_rate: float = 0.5 * ROBOT_MAX_TURN_RATE

    def __post_init__(self) -> None:
        for name in ("k1", "k2", "k3", "v_max", "w_max", "cruise_speed", "turn_rate"):
            value = getattr(self, name)
            if not value > 0:
                raise ValueError(f"UnicycleParams.{name} must be positive, got {value}")
        if self.cruise_speed > self.v_max or self.turn_rate > self.w_max:
            raise ValueError("cruise_speed and turn_rate must not exceed v_max and w_max")


def reference_trajectory(
    waypoints: ArrayLike,
    speed: float,
    dt: float,
    final_heading: float | None = None,
    *,
    initial_heading: float | None = None,
    turn_rate: float = UnicycleParams.turn_rate,
) -> np.ndarray:
    """Feasible unicycle reference along a polyline, sampled every ``dt``.

    Drives each segment at constant ``speed`` with the segment heading; at the start (from
    ``initial_heading``, if given), at every corner and at the end (to ``final_heading``, if given,
    e.g. the push direction) it turns on the spot (``v_r = 0``, ``w_r = +-turn_rate``) the short
    way. Each phase lasts a whole number of samples (its speed or rate rounded down to fit), so
    every row's ``(v_r, w_r)`` held for ``dt`` leads exactly to the next row. Returns ``(T, 5)``
    rows ``[x_r, y_r, theta_r, v_r, w_r]`` at ``t = 0, dt, ...``, the last row being the final
    pose at rest; ``theta_r`` is continuous (not wrapped).
    """
    pts = np.asarray(waypoints, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) < 1:
        raise ValueError(f"waypoints must be a (K, 2) array, got shape {pts.shape}")
    if not (speed > 0 and dt > 0 and turn_rate > 0):
        raise ValueError("speed, dt and turn_rate must be positive")
    steps = np.diff(pts, axis=0)
    lengths = np.linalg.norm(steps, axis=1)
    keep = lengths > 1e-12  # drop repeated waypoints
    steps, lengths = steps[keep], lengths[keep]
    headings = np.arctan2(steps[:, 1], steps[:, 0])

    # Phases (n_steps, v, w): each lasts a whole number of samples, so rate and speed are
    # rounded down slightly and every row's (v_r, w_r) held for dt lands exactly on the next row.
    phases: list[tuple[int, float, float]] = []
    if initial_heading is not None:
        theta = float(initial_heading)
    elif len(headings):
        theta = float(headings[0])
    else:
        theta = float(final_heading) if final_heading is not None else 0.0
    theta0 = theta

    def turn_to(target: float) -> None:
        nonlocal theta
        delta = float(_wrap(target - theta))
        if abs(delta) > 1e-12:
            n = max(1, math.ceil(abs(delta) / (turn_rate * dt) - 1e-9))
            phases.append((n, 0.0, delta / (n * dt)))
            theta += delta

    for heading, length in zip(headings, lengths, strict=True):
        turn_to(float(heading))
        n = max(1, math.ceil(length / (speed * dt) - 1e-9))
        phases.append((n, length / (n * dt), 0.0))
    if final_heading is not None:
        turn_to(float(final_heading))

    n_rows = sum(p[0] for p in phases) + 1
    ref = np.zeros((n_rows, 5))
    ref[0, :3] = (pts[0, 0], pts[0, 1], theta0)
    row = 0
    for n, v, w in phases:
        x, y, th = ref[row, :3]
        k = np.arange(1, n + 1)
        ref[row + 1 : row + n + 1, 0] = x + v * k * dt * math.cos(th)
        ref[row + 1 : row + n + 1, 1] = y + v * k * dt * math.sin(th)
        ref[row + 1 : row + n + 1, 2] = th + w * k * dt
        ref[row : row + n, 3:] = (v, w)
        row += n
    return ref


def outer_loop_control(
    state: ArrayLike, ref: ArrayLike, params: UnicycleParams
) -> tuple[float, float]:
    """The paper's outer loop (III.D): desired ``(v_d, w_d)`` to track one reference row.

    With the error in the robot frame, ``[e_x, e_y] = R(-theta) (p_r - p)`` and
    ``e_th = wrap(theta_r - theta)``::

        v_d = v_r cos(e_th) + k1 e_x
        w_d = w_r + k2 v_r sinc(e_th) e_y + k3 e_th,     sinc(a) = sin(a) / a

    clipped to ``v_max`` and ``w_max``.

    Sign reconciliation: the paper prints ``[v_d, w_d] = [v_r cos e_th, w_r] - u`` with
    ``u = [-k1 e_x, k2 v_r sinc(e_th) e_y - k3 e_th]``, i.e. ``-k2`` on the cross-track term.
    The robot-frame error dynamics of a unicycle are
    ``de_x = w e_y - v + v_r cos e_th``, ``de_y = -w e_x + v_r sin e_th``, ``de_th = w_r - w``.
    Take ``V = (e_x^2 + e_y^2) / 2 + e_th^2 / (2 k2)``. Then
    ``dV = e_x (v_r cos e_th - v) + e_y v_r sin e_th + e_th (w_r - w) / k2`` and with the law above
    ``dV = -k1 e_x^2 - (k3 / k2) e_th^2 <= 0``: the ``+k2`` term exactly cancels
    ``e_y v_r sin e_th``. With the printed ``-k2`` that term doubles instead and a lateral
    offset grows, so the paper's sign is a typo (or a left-handed y); its ``k1`` and ``k3`` signs
    agree with the law used here.
    """
    x, y, th = np.asarray(state, dtype=float)[:3]
    x_r, y_r, th_r, v_r, w_r = np.asarray(ref, dtype=float)[:5]
    c, s = math.cos(th), math.sin(th)
    dx, dy = x_r - x, y_r - y
    e_x = c * dx + s * dy
    e_y = -s * dx + c * dy
    e_th = float(_wrap(th_r - th))
    sinc = math.sin(e_th) / e_th if abs(e_th) > 1e-9 else 1.0
    v_d = v_r * math.cos(e_th) + params.k1 * e_x
    w_d = w_r + params.k2 * v_r * sinc * e_y + params.k3 * e_th
    v_d = min(max(v_d, -params.v_max), params.v_max)
    w_d = min(max(w_d, -params.w_max), params.w_max)
    return float(v_d), float(w_d)


def simulate_unicycle(
    state0: ArrayLike, ref: ArrayLike, params: UnicycleParams, dt: float
) -> np.ndarray:
    """Pure-kinematics closed-loop rollout (``x' = v cos th, y' = v sin th, th' = w``).

    One control step per reference row, held for ``dt`` and integrated exactly (arc motion).
    Returns the ``(T + 1, 3)`` states, ``state0`` first.
    """
    ref_arr = np.asarray(ref, dtype=float)
    if ref_arr.ndim != 2 or ref_arr.shape[1] < 5:
        raise ValueError(f"ref must be a (T, 5) array, got shape {ref_arr.shape}")
    states = np.empty((len(ref_arr) + 1, 3))
    states[0] = np.asarray(state0, dtype=float)[:3]
    for k, row in enumerate(ref_arr):
        x, y, th = states[k]
        v, w = outer_loop_control(states[k], row, params)
        if abs(w) > 1e-9:
            th_new = th + w * dt
            x += v / w * (math.sin(th_new) - math.sin(th))
            y -= v / w * (math.cos(th_new) - math.cos(th))
        else:
            th_new = th
            x += v * dt * math.cos(th)
            y += v * dt * math.sin(th)
        states[k + 1] = (x, y, th_new)
    return states
