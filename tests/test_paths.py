"""Tests for push_env.mechanics.paths: arc-length parametrisation and projection onto polylines."""

import math
import pickle

import numpy as np
import pytest

from push_env.mechanics.paths import PATHS, Path, make_path


def test_named_path_lengths():
    s_curve = make_path("s_curve")
    assert s_curve.length == pytest.approx(4.0, abs=1e-3)  # the paper's 4 m S path
    assert len(s_curve.waypoints) == 401
    np.testing.assert_allclose(s_curve.end, [3.5944, 0.0], atol=1e-12)
    assert make_path("straight").length == 4.0
    arc = make_path("arc")
    assert arc.length == pytest.approx(math.pi, abs=1e-4)  # 200 chords of a radius-2 quarter
    np.testing.assert_allclose(arc.start, [0, 0])
    np.testing.assert_allclose(arc.end, [2, 2], atol=1e-12)
    np.testing.assert_allclose(arc.tangent_at([0.0, arc.length]), [[1, 0], [0, 1]], atol=1e-2)
    np.testing.assert_allclose(arc.cumulative[[0, -1]], [0.0, arc.length])


def test_point_and_tangent_clamp():
    path = make_path([(0, 0), (1, 0), (1, 2)])
    assert path.length == 3.0
    np.testing.assert_allclose(path.point_at([-1.0, 0.5, 1.0, 2.0, 9.0]),
                               [[0, 0], [0.5, 0], [1, 0], [1, 1], [1, 2]])  # fmt: skip
    np.testing.assert_allclose(path.tangent_at([0.5, 1.0, 3.0]), [[1, 0], [0, 1], [0, 1]])
    assert path.point_at(0.5).shape == (2,)


def test_project_straight():
    path = make_path("straight")
    progress, lateral, closest = path.project([1.5, 0.3])
    assert isinstance(progress, float) and isinstance(lateral, float)
    assert progress == pytest.approx(1.5)
    assert lateral == pytest.approx(0.3)  # left of +x travel is positive
    np.testing.assert_allclose(closest, [1.5, 0.0])
    progress, lateral, closest = path.project([[2.0, -0.4], [-1.0, 0.5], [5.0, 0.0]])
    np.testing.assert_allclose(progress, [2.0, 0.0, 4.0])  # clamps at both ends
    np.testing.assert_allclose(lateral, [-0.4, math.hypot(1.0, 0.5), 0.0])
    np.testing.assert_allclose(closest, [[2, 0], [0, 0], [4, 0]])


def test_project_arc():
    arc = make_path("arc")
    phi = np.array([0.3, 0.8, 1.2])
    outside = np.stack([2.5 * np.sin(phi), 2 - 2.5 * np.cos(phi)], axis=1)  # radius 2.5
    progress, lateral, _ = arc.project(outside)
    np.testing.assert_allclose(progress, 2 * phi, atol=0.008)  # half a 0.0157 m chord
    np.testing.assert_allclose(lateral, -0.5, atol=1e-4)  # outside a left turn is right
    _, lateral_in, _ = arc.project([0.0, 1.0])  # towards the centre: left
    assert lateral_in == pytest.approx(1.0, abs=1e-4)
    assert arc.project(np.zeros((4, 3, 2)))[0].shape == (4, 3)


def test_project_matches_point_at():
    path = make_path("s_curve")
    s = np.linspace(0.0, path.length, 57)
    progress, lateral, closest = path.project(path.point_at(s))
    np.testing.assert_allclose(progress, s, atol=1e-9)
    np.testing.assert_allclose(lateral, 0.0, atol=1e-12)
    np.testing.assert_allclose(closest, path.point_at(s), atol=1e-12)


def test_resample():
    pts = make_path("straight").resample(1.0)
    np.testing.assert_allclose(pts, [[0, 0], [1, 0], [2, 0], [3, 0], [4, 0]])
    pts = make_path("straight").resample(1.5)
    np.testing.assert_allclose(pts[:, 0], [0, 1.5, 3.0, 4.0])
    with pytest.raises(ValueError, match="-0.5"):
        make_path("straight").resample(-0.5)


def test_zero_length_segments_dropped():
    path = Path.from_waypoints([(0, 0), (1, 0), (1, 0), (2, 0)])
    np.testing.assert_allclose(path.waypoints, [(0, 0), (1, 0), (2, 0)])
    np.testing.assert_allclose(path.cumulative, [0, 1, 2])


@pytest.mark.parametrize(
    ("waypoints", "match"),
    [
        ([(0, 0)], r"\(1, 2\)"),
        ([(0, 0), (np.nan, 1)], r"nan"),
        ([(1, 1), (1, 1), (1, 1)], r"zero length.*\[1\.0, 1\.0\]"),
        (np.zeros((3, 3)), r"\(3, 3\)"),
    ],
)
def test_bad_waypoints(waypoints, match):
    with pytest.raises(ValueError, match=match):
        Path.from_waypoints(waypoints)


def test_bad_queries_and_names():
    path = make_path("straight")
    with pytest.raises(ValueError, match="nan"):
        path.point_at([1.0, np.nan])
    with pytest.raises(ValueError, match=r"\(3,\)"):
        path.project([1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match=r"'zigzag'.*arc.*s_curve.*straight"):
        make_path("zigzag")


def test_paths_are_immutable_and_picklable():
    path = make_path("arc")
    with pytest.raises(ValueError, match="read-only"):
        path.waypoints[0, 0] = 1.0
    with pytest.raises(ValueError, match="read-only"):
        PATHS["straight"][0, 0] = 1.0
    again = pickle.loads(pickle.dumps(path))
    assert again.length == path.length


@pytest.mark.parametrize("name", sorted(PATHS))
def test_one_point_projection_and_lookup_are_the_batched_ones_bit_for_bit(name):
    """The single-point fast paths (planner and env) against the vectorized reference."""
    path = make_path(name)
    rng = np.random.default_rng(7)
    w = path.waypoints
    pts = np.concatenate(
        [
            rng.uniform(-1.0, 5.0, (400, 2)),  # anywhere
            w,  # on a vertex: two segments tie
            w + rng.normal(size=w.shape) * 1e-9,  # within rounding of a tie
            0.5 * (w[:-1] + w[1:]),  # on the path
        ]
    )
    progress, lateral, closest = path.project(pts)
    for i, p in enumerate(pts):
        s, d, c = path.project(p)
        assert (s, d) == (progress[i], lateral[i]) and np.array_equal(c, closest[i])
        assert isinstance(s, float) and isinstance(d, float) and c.shape == (2,)
    arc = rng.uniform(-1.0, path.length + 1.0, 300)
    batch = path.point_at(arc)
    for i, a in enumerate(arc):
        assert np.array_equal(path.point_at(float(a)), batch[i])
    s, d, c = path.project([np.nan, 0.0])  # no fast path for a non-finite point
    assert math.isnan(s) and math.isnan(d)


def test_final_error_is_the_distance_from_the_end_of_a_pose_or_a_point():
    path = Path(np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 2.0]]))
    assert path.final_error(np.array([1.0, 2.0])) == 0.0
    assert path.final_error(np.array([4.0, 6.0, 0.3])) == 5.0  # a pose: its heading is ignored
    assert path.final_error([1.0, 1.0]) == 1.0
