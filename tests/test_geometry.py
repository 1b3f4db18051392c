"""Tests for push_env.mechanics.geometry: polygon mass properties, contacts."""

import math
import pickle

import numpy as np
import pytest
import shapely

from push_env.constants import PUSHER_RADIUS
from push_env.mechanics.frames import to_world
from push_env.mechanics.geometry import SHAPES, Polygon, make_shape

A = 0.7  # box side
M0 = (math.sqrt(2) + math.log(1 + math.sqrt(2))) / 6  # mean distance over a unit square
L_SHAPE = [(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)]
# 2 x 2 block with a keyhole cavity from the top: 0.2 m mouth over a 1 x 1 chamber
KEYHOLE = [(0, 0), (2, 0), (2, 2), (1.1, 2), (1.1, 1.5), (1.5, 1.5), (1.5, 0.5), (0.5, 0.5),
           (0.5, 1.5), (0.9, 1.5), (0.9, 2), (0, 2)]  # fmt: skip


def ring_area(v: np.ndarray) -> float:
    return 0.5 * float(np.sum(v[:, 0] * np.roll(v[:, 1], -1) - np.roll(v[:, 0], -1) * v[:, 1]))


def grid_mean_distance(poly: Polygon, n: int) -> float:
    """Midpoint-rule mean distance from the centroid over the footprint (independent check)."""
    lo, hi = poly.vertices.min(axis=0), poly.vertices.max(axis=0)
    x, y = np.meshgrid(*(lo[i] + (np.arange(n) + 0.5) / n * (hi[i] - lo[i]) for i in range(2)))
    inside = poly.contains(np.stack([x, y], axis=-1))
    return float(np.hypot(x, y)[inside].mean())


# --- construction -------------------------------------------------------------------------
def test_box_properties():
    box = make_shape("box")
    assert box.area == pytest.approx(A * A, rel=1e-12)
    assert box.perimeter == pytest.approx(4 * A, rel=1e-12)
    assert box.moment_per_mass == pytest.approx(A * A / 6, rel=1e-12)
    assert box.is_convex
    np.testing.assert_allclose(box.offset, [0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(box.cumulative_lengths, [0, 0.7, 1.4, 2.1, 2.8])
    np.testing.assert_allclose(box.edge_outward_normals, [[0, -1], [1, 0], [0, 1], [-1, 0]],
                               atol=1e-15)  # fmt: skip
    with pytest.raises(ValueError, match="read-only"):
        box.vertices[0, 0] = 1.0


def test_clockwise_input_is_reversed_keeping_first_vertex():
    poly = Polygon.from_vertices([(0, 0), (0, 1), (1, 1), (1, 0)])
    np.testing.assert_allclose(poly.offset, [0.5, 0.5])
    np.testing.assert_allclose(poly.vertices + poly.offset, [(0, 0), (1, 0), (1, 1), (0, 1)])
    assert poly.area == pytest.approx(1.0)


def test_repeated_and_closing_vertices_dropped():
    poly = Polygon.from_vertices([(0, 0), (1, 0), (1, 0), (1, 1), (0, 1), (0, 0)])
    np.testing.assert_allclose(poly.vertices + poly.offset, [(0, 0), (1, 0), (1, 1), (0, 1)])
    assert len(Polygon.from_vertices([(0, 0), (1, 0), (2, 0), (2, 1)]).vertices) == 4  # collinear


def test_l_shape_centroid_and_moment():
    poly = Polygon.from_vertices(L_SHAPE)
    assert poly.area == pytest.approx(3.0)
    np.testing.assert_allclose(poly.offset, [5 / 6, 5 / 6])
    # rectangles [0,2]x[0,1] (area 2, centre (1, 0.5)) and [0,1]x[1,2] (area 1, centre (0.5, 1.5))
    c = np.array([5 / 6, 5 / 6])
    j = 2 * (4 + 1) / 12 + 2 * np.sum((np.array([1, 0.5]) - c) ** 2)
    j += 1 * (1 + 1) / 12 + 1 * np.sum((np.array([0.5, 1.5]) - c) ** 2)
    assert j == pytest.approx(11 / 6)
    assert poly.moment_per_mass == pytest.approx(j / 3, rel=1e-12)
    assert not poly.is_convex


def test_z_shape_centroid_and_moment():
    z = make_shape("z_shape")
    b = 0.25
    assert z.area == pytest.approx(5 * b * b)
    np.testing.assert_allclose(z.offset, [0.375, 0.375], atol=1e-15)  # point symmetric
    centres = b * np.array([(-1, 1), (0, 1), (0, 0), (0, -1), (1, -1)])  # its five squares
    assert z.moment_per_mass == pytest.approx(b * b / 6 + np.mean(np.sum(centres**2, 1)))
    assert not z.is_convex
    assert ring_area(np.asarray(SHAPES["z_shape"], dtype=float)) > 0  # listed CCW


def test_triangle():
    tri = make_shape("triangle")
    assert tri.area == pytest.approx(math.sqrt(3) / 4 * 0.8**2)
    np.testing.assert_allclose(tri.offset, [0, 0], atol=1e-15)
    assert tri.moment_per_mass == pytest.approx(0.8**2 / 12)  # equilateral: s^2 / 12
    assert tri.is_convex


def test_transform_invariance():
    box = make_shape("box")
    moved = Polygon.from_vertices(to_world([3.0, -1.0, 0.3], SHAPES["box"]))
    np.testing.assert_allclose(moved.offset, [3.0, -1.0])
    for name in ("area", "perimeter", "moment_per_mass", "friction_radius"):
        assert getattr(moved, name) == pytest.approx(getattr(box, name), rel=1e-12)


def test_friction_radius_closed_forms():
    assert make_shape("box").friction_radius == pytest.approx(0.38260 * A, rel=1e-4)
    assert make_shape("box").friction_radius == pytest.approx(M0 * A, rel=1e-12)
    # equilateral triangle, inradius d: c = d (2 sqrt 3 + ln(2 + sqrt 3)) / (3 sqrt 3)
    d = 0.8 / (2 * math.sqrt(3))
    c_tri = d * (2 * math.sqrt(3) + math.log(2 + math.sqrt(3))) / (3 * math.sqrt(3))
    assert make_shape("triangle").friction_radius == pytest.approx(c_tri, rel=1e-12)
    # Z: its five squares plus the other four fill a 3 x 3 block, which is point symmetric, so
    # the distance integral over Z is (27 + 1) / 2 unit-square integrals: c = 14/5 b M0
    assert make_shape("z_shape").friction_radius == pytest.approx(14 / 5 * 0.25 * M0, rel=1e-12)


def test_friction_radius_against_quadrature():
    for poly in (Polygon.from_vertices(L_SHAPE), make_shape("triangle")):
        assert poly.friction_radius == pytest.approx(grid_mean_distance(poly, 1200), rel=2e-5)


def test_pickle_round_trip():
    z = make_shape("z_shape")
    _ = z.friction_radius, z.geom  # populate caches
    z2 = pickle.loads(pickle.dumps(z))
    np.testing.assert_array_equal(z2.vertices, z.vertices)
    assert z2.friction_radius == z.friction_radius
    assert z2.contains([0.0, 0.0])


@pytest.mark.parametrize(
    ("vertices", "match"),
    [
        ([(0, 0), (1, 0)], r"got 2"),
        ([(0, 0), (1, 0), (1, 0), (0, 0)], r"got 2"),
        ([(0, 0), (1, np.nan), (1, 1)], r"nan"),
        ([(0, 0), (1, np.inf), (1, 1)], r"inf"),
        ([(0, 0), (1, 1), (1, 0), (0, 1)], r"self-intersecting.*\[1\.0, 1\.0\]"),
        ([(0, 0), (1, 0), (2, 0)], r"zero area.*\[2\.0, 0\.0\]"),
        (np.zeros((3, 3)), r"\(3, 3\)"),
        ([(0, 0), (1, 0, 2), (1, 1)], r"\(1, 0, 2\)"),
    ],
)
def test_bad_vertices(vertices, match):
    with pytest.raises(ValueError, match=match):
        Polygon.from_vertices(vertices)


def test_make_shape():
    with pytest.raises(ValueError, match=r"'circle'.*box.*triangle.*z_shape"):
        make_shape("circle")
    poly = make_shape(L_SHAPE)
    assert poly.area == pytest.approx(3.0)


# --- perimeter ----------------------------------------------------------------------------
def test_point_at_box():
    box = make_shape("box")
    p, n, i = box.point_at(0.0)
    np.testing.assert_allclose(p, [-0.35, -0.35])
    np.testing.assert_allclose(n, [0.0, 1.0])
    assert p.shape == (2,) and n.shape == (2,) and np.shape(i) == () and i == 0
    np.testing.assert_allclose(box.point_at(0.125)[0], [0.0, -0.35], atol=1e-15)
    p, n, i = box.point_at(0.375)  # middle of edge 1 (right side)
    np.testing.assert_allclose(p, [0.35, 0.0], atol=1e-15)
    np.testing.assert_allclose(n, [-1.0, 0.0], atol=1e-15)
    assert i == 1
    np.testing.assert_allclose(box.point_at(1.0)[0], [-0.35, -0.35])  # wraps
    p, n, i = box.point_at([0.25, 0.5, 0.9])
    np.testing.assert_allclose(p, [[0.35, -0.35], [0.35, 0.35], [-0.35, -0.07]], atol=1e-15)
    np.testing.assert_array_equal(i, [1, 2, 3])
    assert p.shape == (3, 2) and n.shape == (3, 2)


@pytest.mark.parametrize("s", [1.5, -0.1, np.nan])
def test_point_at_bad(s):
    with pytest.raises(ValueError, match=str(s)):
        make_shape("box").point_at([0.2, s])


def test_sample_perimeter():
    np.testing.assert_allclose(make_shape("box").sample_perimeter(4), [0.125, 0.375, 0.625, 0.875])
    with pytest.raises(ValueError, match="0"):
        make_shape("box").sample_perimeter(0)


def test_points_lie_on_boundary():
    for name in SHAPES:
        poly = make_shape(name)
        p, n, _ = poly.point_at(poly.sample_perimeter(200))
        np.testing.assert_allclose(poly.distance(p + 1e-6 * -n), 1e-6, rtol=1e-6)  # outside
        assert poly.contains(p + 1e-6 * n).all()  # inward normal points inside


# --- reachability -------------------------------------------------------------------------
def test_reachable_convex_all_true():
    for name in ("box", "triangle"):
        poly = make_shape(name)
        assert poly.reachable(poly.sample_perimeter(1000), PUSHER_RADIUS).all()
    assert make_shape("box").reachable(0.3, PUSHER_RADIUS).shape == ()


def test_reachable_z_concave_corners():
    z = make_shape("z_shape")  # perimeter 3.0; concave vertices 1 and 5
    r = PUSHER_RADIUS
    # edge 0: (0,0.5)->(0.25,0.5) ends at the concave corner; edge 1: 0.5 long, starts there
    s_near = np.array([0.20, 0.25 + 0.05]) / 3.0  # 0.05 m from the corner
    s_far = np.array([0.02, 0.25 + 0.40]) / 3.0  # 0.23 m and 0.40 m from it, same faces
    assert not z.reachable(s_near, r).any()
    assert z.reachable(s_far, r).all()
    s = z.sample_perimeter(3000)
    blocked = 1 - z.reachable(s, r).mean()
    assert blocked == pytest.approx(4 * r / z.perimeter, abs=2 / 3000)  # r on each concave face


def test_reachable_needs_an_approach_path():
    key = Polygon.from_vertices(KEYHOLE)
    floor_mid = (key.cumulative_lengths[6] + 0.5) / key.perimeter  # edge 6: the chamber floor
    p = key.point_at(floor_mid)[0] + key.offset
    np.testing.assert_allclose(p, [1.0, 0.5], atol=1e-12)
    assert not key.reachable(floor_mid, PUSHER_RADIUS)  # fits in the chamber, not through 0.2 m
    assert key.reachable(floor_mid, 0.05)
    with pytest.raises(ValueError, match="-1"):
        key.reachable(floor_mid, -1.0)


# --- derived geometry ---------------------------------------------------------------------
def test_outline():
    for name in SHAPES:
        poly = make_shape(name)
        np.testing.assert_array_equal(poly.outline(), poly.vertices)
        ring = poly.outline(0.1)
        assert ring_area(ring) > poly.area
        np.testing.assert_allclose(poly.distance(ring), 0.1, rtol=1e-9)
        mids = 0.5 * (ring + np.roll(ring, -1, axis=0))
        assert poly.distance(mids).min() >= 0.1 * math.cos(math.pi / 8) - 1e-12


@pytest.mark.parametrize("vertices", [SHAPES["z_shape"], L_SHAPE, KEYHOLE, SHAPES["box"]])
def test_convex_parts(vertices):
    poly = Polygon.from_vertices(vertices)
    parts = poly.convex_parts()
    areas = [ring_area(p) for p in parts]
    assert sum(areas) == pytest.approx(poly.area, abs=1e-9)
    assert min(areas) > 0  # CCW
    for part in parts:
        assert Polygon.from_vertices(part).is_convex
    union = shapely.union_all([shapely.Polygon(p) for p in parts])
    assert shapely.symmetric_difference(union, poly.geom).area < 1e-12
    if poly.is_convex:
        assert len(parts) == 1
    else:
        assert len(parts) < len(poly.vertices) - 2  # triangles were merged


def test_contains_and_distance():
    box = make_shape("box")
    pts = np.array([[0.0, 0.0], [0.35, 0.0], [1.0, 0.0], [1.0, 1.0]])
    np.testing.assert_array_equal(box.contains(pts), [True, False, False, False])
    np.testing.assert_allclose(box.distance(pts), [0, 0, 0.65, 0.65 * math.sqrt(2)])
    assert box.contains(np.zeros((2, 3, 2))).shape == (2, 3)


# --- friction cells -----------------------------------------------------------------------
def test_friction_cells_box_is_4x4():
    anchors, weights = make_shape("box").friction_cells()
    assert len(weights) == 16
    np.testing.assert_allclose(weights, 1 / 16)
    grid = A * (np.arange(4) + 0.5) / 4 - A / 2
    np.testing.assert_allclose(np.sort(np.unique(anchors[:, 0].round(12))), grid)
    np.testing.assert_allclose(np.sort(np.unique(anchors[:, 1].round(12))), grid)
    assert len(make_shape("box").friction_cells(64)[1]) == 64


@pytest.mark.parametrize("name", sorted(SHAPES))
def test_friction_cells_balance(name):
    poly = make_shape(name)
    anchors, weights = poly.friction_cells()
    assert len(weights) >= 16
    assert weights.sum() == pytest.approx(1.0, abs=1e-12)
    assert weights.min() > 1e-6
    np.testing.assert_allclose(weights @ anchors, [0.0, 0.0], atol=1e-12)
    assert poly.distance(anchors).max() < 1e-12  # for these shapes every anchor lies inside


def test_friction_cells_bad_count():
    with pytest.raises(ValueError, match="0"):
        make_shape("box").friction_cells(0)
