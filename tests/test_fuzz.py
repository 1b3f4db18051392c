"""A short seeded fuzz of the env (the long one is ``benchmarks/fuzz.py --pushes 100000``)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
import shapely

import push_env
from push_env.fuzz import MAX_OVERLAP, fuzz, random_options, random_polygon
from push_env.mechanics.transit import escape_point, shortest_path_around, transit_route


def test_random_polygons_are_simple_and_of_every_kind() -> None:
    rng = np.random.default_rng(0)
    polys = [random_polygon(rng) for _ in range(200)]
    assert all(shapely.Polygon(v).is_valid for v in polys)
    sizes = [np.ptp(v, axis=0).max() for v in polys]
    assert 0.15 - 1e-9 <= min(sizes) and max(sizes) <= 0.6 + 1e-9
    ccw = [shapely.Polygon(v).exterior.is_ccw for v in polys]
    convex = [shapely.Polygon(v).convex_hull.area - shapely.Polygon(v).area < 1e-9 for v in polys]
    assert 0 < sum(ccw) < len(polys) and 0 < sum(convex) < len(polys)
    assert {len(v) for v in polys} >= set(range(4, 9))


def test_random_options_cover_the_options() -> None:
    rng = np.random.default_rng(1)
    opts = [random_options(rng) for _ in range(200)]
    assert any(o["transit"] == "unicycle" for o in opts)
    assert any(o.get("push_length_action") for o in opts)
    assert any(o.get("action_type") == "discrete" for o in opts)
    assert {o["observation"] for o in opts} == {"belief", "true"}


@pytest.mark.parametrize("seed", [0, 1])
def test_fuzz_finds_nothing(seed: int) -> None:
    rep = fuzz(600, seed=seed)
    assert rep.exceptions == [], rep.exceptions[0]
    assert rep.non_finite == 0 and rep.outside_space == 0
    assert rep.max_overlap <= MAX_OVERLAP
    assert rep.pushes == 600 and rep.episodes > 10


SQUARE = [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]]


def test_transit_route_leaves_and_enters_an_obstacle_it_starts_or_ends_in() -> None:
    with pytest.raises(ValueError, match="inside"):
        shortest_path_around(SQUARE, [0.2, 0.1], [2.0, 0.0])
    route, escaped = transit_route(SQUARE, [0.2, 0.1], [-0.1, -0.3])
    assert escaped
    assert np.allclose(route[0], [0.2, 0.1]) and np.allclose(route[-1], [-0.1, -0.3])
    exit_, entry = escape_point(SQUARE, [0.2, 0.1]), escape_point(SQUARE, [-0.1, -0.3])
    assert np.allclose(exit_, [0.5 + 1e-3, 0.1]) and np.allclose(entry, [-0.1, -0.5 - 1e-3])
    assert np.allclose(route[1], exit_) and np.allclose(route[-2], entry)
    outside, escaped = transit_route(SQUARE, [2.0, 0.0], [-2.0, 0.1])
    assert not escaped and np.allclose(outside, shortest_path_around(SQUARE, [2, 0], [-2, 0.1]))


def test_unicycle_push_from_inside_the_safety_margin_does_not_raise() -> None:
    """A crash the fuzzer found: the robot inside the believed safety outline (here: put there) made
    ``step`` raise from the visibility graph; now it backs out first and says so in info."""
    env = gym.make(push_env.ENV_ID, transit="unicycle")
    env.reset(seed=0)
    world = env.unwrapped.world
    world.place_robot(np.array([-0.55, 0.0, 0.0]))  # 0.2 m behind the box's face: inside
    _, reward, _, _, info = env.step(np.array([0.9], dtype=np.float32))
    assert info["transit_escape"] and np.isfinite(reward)
    _, _, _, _, info = env.step(np.array([0.9], dtype=np.float32))
    assert not info["transit_escape"]


@pytest.mark.parametrize(
    ("case_file", "found"),
    [("fuzz_deepest_push.json", 2e-3), ("fuzz_deepest_unicycle_push.json", 1.7e-3)],
    ids=["teleport", "unicycle"],
)
def test_the_deepest_push_of_the_long_fuzz_ends_within_the_bound(case_file: str, found: float):
    """The 100,000-push fuzz's deepest pushes (2.1 mm, then 1.76 mm with the unicycle robot: a
    concave object's part touched in the stroke's last substeps), replayed: the pusher now
    holds on until the contact relaxes (``PushWorld.relax``)."""
    import json
    from pathlib import Path

    from push_env import constants as C
    from push_env.fuzz import replay

    case = json.loads((Path(__file__).parent / "data" / case_file).read_text())
    assert case["penetration_m"] > found  # as found
    env, info = replay(case)
    env.close()
    assert info["penetration"] <= C.PUSHER_RELAX_DEPTH < MAX_OVERLAP
    assert info["substeps"] > 0


def test_the_quasistatic_world_fuzzes_clean_and_a_hang_is_a_failure():
    """The fuzz runs the quasi-static world too (random concave polygons: its corner contacts),
    and a push past ``push_timeout`` is recorded as a failure instead of hanging the fuzz."""
    from push_env.fuzz import fuzz

    rep = fuzz(40, seed=3, physics="quasistatic", push_timeout=60.0)
    assert rep.pushes == 40 and rep.ok, rep.summary() + "".join(rep.exceptions)
    stuck = fuzz(3, seed=3, physics="quasistatic", push_timeout=1e-4)
    assert stuck.exceptions and all("TimeoutError" in e for e in stuck.exceptions)
    assert not stuck.ok
    with pytest.raises(ValueError, match="push_timeout"):
        fuzz(1, push_timeout=0.0)


def _fuzz_script():
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "benchmarks" / "fuzz.py"
    spec = importlib.util.spec_from_file_location("fuzz_script", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_merged_pieces_keep_their_tree_and_refuse_two_trees(tmp_path):
    """The long fuzz's pieces merge into one record that names the tree both ran on; pieces
    from different commits are refused."""
    import json

    script = _fuzz_script()
    tree = {"commit": "a" * 40, "dirty": False, "packages": {"numpy": "2"}}
    piece = {"pushes": 10, "episodes": 1, "rejected_tasks": 0, "exceptions": 0,
             "non_finite": 0, "outside_space": 0, "wall_s": 1.0, "max_overlap_m": 1e-4,
             "deepest": None}  # fmt: skip
    files = []
    for k, commit in enumerate(("a" * 40, "a" * 40, "b" * 40)):
        f = tmp_path / f"piece{k}.json"
        f.write_text(json.dumps({**piece, **tree, "commit": commit, "units": [[10, k]]}))
        files.append(str(f))
    out = tmp_path / "all.json"
    assert script._merge(files[:2], str(out)) == 0
    merged = json.loads(out.read_text())
    assert merged["commit"] == "a" * 40 and merged["dirty"] is False and merged["pushes"] == 20
    assert script._merge(files[1:], str(tmp_path / "mixed.json")) == 2
    assert not (tmp_path / "mixed.json").exists()
