"""The quasi-static world (push_env/quasistatic_world.py) and the env on it,
``gym.make("SensorlessPush-v0", physics="quasistatic")``."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import push_env
from push_env.mechanics.geometry import make_shape
from push_env.quasistatic_world import QuasiStaticWorld
from push_env.world import PushWorld
from push_env.world_params import WorldParams

BOX = make_shape("box")
P = WorldParams()
UP = np.array([0.0, 1.0])
START = np.array([0.0, -0.35 - P.pusher_radius - P.approach_gap])


def test_push_through_the_centre_moves_the_box_the_stroke_forward():
    world = QuasiStaticWorld(BOX)
    world.set_pose(np.zeros(3))
    res = world.push(START, UP, 0.18)
    assert res.touched and not res.missed and not res.overlap and world.at_rest
    np.testing.assert_allclose(res.pose_after, [0.0, 0.18, 0.0], atol=1e-9)  # no slide after
    assert res.travel == pytest.approx(P.approach_gap + 0.18)
    assert res.sim_time == pytest.approx(res.travel / P.push_speed)


def test_off_centre_push_turns_like_the_pymunk_world():
    """Same sign and nearly the same rotation as the pymunk world at quasi-static speed (whose
    joints floor over-rotates by up to ~12 % here, tests/test_fidelity.py)."""
    qs = QuasiStaticWorld(BOX)
    qs.set_pose(np.zeros(3))
    pm = PushWorld(BOX, WorldParams(push_speed=0.02))
    pm.set_pose(np.zeros(3))
    start = START + np.array([0.15, 0.0])
    a, b = qs.push(start, UP, 0.18).pose_after, pm.push(start, UP, 0.18).pose_after
    assert a[2] > 0.05 and a[2] == pytest.approx(b[2], rel=0.15)  # right of centre: CCW


def test_overlap_miss_and_floor_patches():
    world = QuasiStaticWorld(BOX)
    world.set_pose(np.zeros(3))
    res = world.push(START + np.array([0.0, 0.1]), UP, 0.18)  # starts inside the disc's reach
    # backed off, it pushes to the planned end, start + (gap + stroke): 0.1 + stroke beyond touch
    assert res.overlap and res.pose_after[1] == pytest.approx(0.1 + 0.18, abs=1e-9)
    miss = world.push(np.array([3.0, 0.0]), UP, 0.18)
    assert miss.missed and np.array_equal(miss.pose_after, miss.pose_before)
    world.set_pose(np.zeros(3))
    world.set_cell_friction(np.where(world.cell_positions()[:, 0] > 0, 0.6, 0.2))
    assert world.push(START, UP, 0.18).pose_after[2] < -0.02  # the rough right half drags (CW)
    with pytest.raises(ValueError, match="cell_friction"):
        world.set_cell_friction(np.ones(3))


def _rollout(seed: int, **kw) -> list[np.ndarray]:
    env = gym.make(push_env.ENV_ID, physics="quasistatic", **kw)
    obs, info = env.reset(seed=seed)
    out = [obs, info["true_pose"]]
    env.action_space.seed(seed)
    for _ in range(4):
        obs, reward, term, trunc, info = env.step(env.action_space.sample())
        out += [obs, info["true_pose"], np.array([reward])]
    env.close()
    return out


def test_env_is_deterministic_and_has_the_pymunk_envs_keys():
    randomize = {"com_offset": 0.03, "floor_patches": (0.5, 0.3), "contact_noise": 0.01}
    a, b = _rollout(3, randomize=randomize), _rollout(3, randomize=randomize)
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    pm = gym.make(push_env.ENV_ID)
    qs = gym.make(push_env.ENV_ID, physics="quasistatic")
    assert pm.observation_space == qs.observation_space and pm.action_space == qs.action_space
    keys = []
    for env in (pm, qs):
        env.reset(seed=0)
        keys.append(set(env.step(np.zeros(1, np.float32))[-1]))
    assert keys[0] == keys[1]
    assert isinstance(qs.unwrapped.world, QuasiStaticWorld)


def test_env_passes_the_checker():
    check_env(gym.make(push_env.ENV_ID, physics="quasistatic").unwrapped, skip_render_check=True)


def test_bad_physics_and_unicycle_are_refused():
    with pytest.raises(ValueError, match="physics"):
        gym.make(push_env.ENV_ID, physics="bullet")
    with pytest.raises(ValueError, match="unicycle"):
        gym.make(push_env.ENV_ID, physics="quasistatic", transit="unicycle")


def _nearest_vectorized(vertices: np.ndarray, centre: np.ndarray) -> tuple[np.ndarray, float]:
    """The outline's nearest point as the reference computed it before the per-push Outline
    (every edge at once, the first edge on a tie)."""
    a = vertices
    e = np.roll(vertices, -1, axis=0) - a
    t = np.clip(((centre - a) * e).sum(1) / (e * e).sum(1), 0.0, 1.0)
    q = a + t[:, None] * e
    d = np.hypot(*(centre - q).T)
    k = int(np.argmin(d))
    return q[k], float(d[k])


@pytest.mark.parametrize("shape", ["box", "triangle", "z_shape"])
def test_the_prepared_outline_finds_the_same_contact_bit_for_bit(shape: str) -> None:
    """The quasi-static world's speed-up (edges prepared once per push) must not move a
    contact by one bit: a concave corner of the Z is a tie between two edges, and a last-bit
    change there picks the other edge (measured: 2 cm off after one push)."""
    from push_env.mechanics.quasistatic import contact_on_outline

    v = make_shape(shape).vertices
    rng = np.random.default_rng(0)
    centres = np.concatenate([rng.uniform(-0.8, 0.8, (500, 2)), v, 0.5 * (v + np.roll(v, 1, 0))])
    for c in centres:
        point, dist = contact_on_outline(v, c)
        ref_point, ref_dist = _nearest_vectorized(v, c)
        assert dist == ref_dist and np.array_equal(point, ref_point), c


def test_a_disc_in_the_zs_concave_corner_pushes_the_edge_it_moves_into():
    """A push of the Z agent's (seed 1013, the quasi-static world) that put the disc in the Z's
    concave corner, touching two edges: the nearest one, which it moved away from, made the
    push creep on by the sweep's ~1e-17 m forever. The contact is now the edge it pushes; the
    push ends, the object moved and turned, and the disc touches it."""
    import signal

    def stuck(signum, frame):  # a regression would loop forever: fail instead
        raise TimeoutError("the push did not end within 30 s")

    world = QuasiStaticWorld(make_shape("z_shape"), WorldParams())
    world.set_pose(np.array([3.413903187736515, -0.2651489711227505, 0.9396825296002123]))
    start = np.array([3.099467238428906, -0.758882888268087])
    direction = np.array([0.6589848653931984, 0.752156198660031])
    previous = signal.signal(signal.SIGALRM, stuck)
    signal.alarm(30)
    try:
        res = world.push(start, direction, 0.18)
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)
    assert res.touched and not res.missed
    moved = res.pose_after - res.pose_before
    assert np.hypot(*moved[:2]) > 0.1 and abs(moved[2]) > np.radians(5)
    assert world.penetration(res.pusher_end) < 1e-6
