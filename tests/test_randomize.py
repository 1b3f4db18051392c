"""`randomize`: each broken assumption really changes the world, and a seed fixes it."""

import gymnasium as gym
import numpy as np
import pytest

import push_env

PUSHES = [np.array([a], np.float32) for a in (0.75, 0.70, 0.80, 0.72, 0.78, 0.74)]
OPTIONS = {"true_pose": [0.0, 0.0, 0.0]}  # the same start, so only the world differs


def final_pose(randomize, seed):
    env = gym.make(push_env.ENV_ID, randomize=randomize)
    env.reset(seed=seed, options=OPTIONS)
    for a in PUSHES:
        _, _, _, _, info = env.step(a)
    return info["true_pose"], env.unwrapped.world_truth


CASES = {
    "floor_friction": {"floor_friction": (0.2, 0.5)},
    "contact_friction": {"contact_friction": (0.1, 0.8)},
    "floor_patches": {"floor_patches": (0.3, 0.6)},
    "com_offset": {"com_offset": 0.09},  # the box's Coulomb-floor cells carry up to 0.097 m
    "push_angle_noise": {"push_angle_noise": np.radians(3.0)},
    "contact_noise": {"contact_noise": 0.02},
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_randomization_changes_the_world_and_the_seed_fixes_it(name):
    nominal, _ = final_pose({}, 0)
    a, truth_a = final_pose(CASES[name], 0)
    b, _ = final_pose(CASES[name], 0)
    c, truth_c = final_pose(CASES[name], 1)
    assert a.tobytes() == b.tobytes()  # same seed, same world, same trajectory
    assert np.max(np.abs(a - nominal)) > 1e-4  # the same pushes give a different pose
    assert np.max(np.abs(a - c)) > 1e-6  # another seed, another world


def test_a_com_ring_draws_between_its_radii_and_a_disc_as_before():
    """``com_offset`` (low, high): a ring of equal areas; a scalar: the disc, drawn as before
    (the same two uniforms: old seeds draw the same worlds)."""
    from push_env.randomize import draw_world
    from push_env.world_params import WorldParams

    waypoints = np.zeros((2, 2))
    radii = []
    for seed in range(200):
        com = draw_world({"com_offset": (0.04, 0.06)}, WorldParams(), waypoints,
                         np.random.default_rng(seed)).com_offset  # fmt: skip
        radii.append(np.hypot(*com))
    radii = np.array(radii)
    assert radii.min() >= 0.04 and radii.max() <= 0.06 + 1e-15
    # equal areas: the median radius is sqrt((lo^2 + hi^2) / 2) = 0.051, not the midpoint 0.05
    assert np.median(radii) == pytest.approx(np.sqrt((0.04**2 + 0.06**2) / 2), abs=0.002)
    rng = np.random.default_rng(3)
    u, phi = rng.uniform(), rng.uniform(0, 2 * np.pi)
    disc = draw_world({"com_offset": 0.03}, WorldParams(), waypoints, np.random.default_rng(3))
    want = 0.03 * np.sqrt(u) * np.array([np.cos(phi), np.sin(phi)])
    assert disc.com_offset.tobytes() == want.tobytes()
    with pytest.raises(ValueError, match="com_offset"):
        gym.make(push_env.ENV_ID, randomize={"com_offset": (0.06, 0.04)})


def test_com_offset_moves_the_centre_of_pressure_under_the_com():
    env = gym.make(push_env.ENV_ID, randomize={"com_offset": 0.09})
    env.reset(seed=3)
    world = env.unwrapped.world
    com = env.unwrapped.world_truth["com_offset"]
    centre = (world.cell_weights[:, None] * world.cell_anchors).sum(0)
    np.testing.assert_allclose(centre, com, atol=1e-12)
    assert 0 < np.hypot(*com) <= 0.09


def test_unknown_or_bad_randomize_raises():
    with pytest.raises(ValueError, match="gravity"):
        gym.make(push_env.ENV_ID, randomize={"gravity": 1})
    with pytest.raises(ValueError, match="floor_friction"):
        gym.make(push_env.ENV_ID, randomize={"floor_friction": (0.5, 0.2)})
    with pytest.raises(ValueError, match="floor_patches"):
        gym.make(push_env.ENV_ID, randomize={"floor_patches": (0.3, 1.5)})


def test_presets_are_valid_worlds_and_all_is_their_union():
    from push_env.randomize import OUT_OF_PRIOR, PRESETS, randomize_preset

    broken = {"floor", "contact", "com", "actuation", "patches"}
    assert set(PRESETS) == broken | {"all"} | set(OUT_OF_PRIOR)
    assert set(OUT_OF_PRIOR) == {
        "com_5cm", "com_8cm", "contact_0.1", "contact_0.7", "floor_0.15", "floor_0.6",
        "actuation_2x",
    }  # fmt: skip
    union = {k: v for name in broken for k, v in PRESETS[name].items()}
    assert PRESETS["all"] == union  # the broken assumptions at once, not the far worlds
    for name in PRESETS:
        env = gym.make(push_env.ENV_ID, randomize=randomize_preset(name))
        env.reset(seed=0)
    with pytest.raises(ValueError, match="unknown randomize preset"):
        randomize_preset("everything")
