"""The Coulomb floor of the pymunk world (the default world; the joints floor, the older floor
model kept for comparison, is WorldParams(floor_model="joints")): validation, the composite
body, floor patches, com_offset, real dynamics, and the calibration names of each floor."""

from __future__ import annotations

import math

import numpy as np
import pytest

from calibrate.storage import residual_places, world_key, world_repr
from calibrate.task_models import TaskModels
from push_env.mechanics.geometry import make_shape
from push_env.world import PushWorld
from push_env.world_params import WorldParams, floor_params

BOX = make_shape("box")
COULOMB = floor_params(WorldParams(), "coulomb")
UP = np.array([0.0, 1.0])


def _push(world: PushWorld, offset: float, length: float = 0.18):
    p = world.params
    start = np.array([offset, -0.35 - p.pusher_radius - p.approach_gap])
    return world.push(start, UP, length)


def test_floor_model_is_validated():
    with pytest.raises(ValueError, match="floor_model"):
        WorldParams(floor_model="ice")
    with pytest.raises(ValueError, match="floor_model"):
        floor_params(WorldParams(), "ice")


def test_composite_body_has_the_true_mass_centre_and_moment():
    cog = np.array([0.05, -0.03])
    world = PushWorld(BOX, COULOMB, com_offset=cog)
    world.set_pose(np.array([0.3, -0.2, 0.4]))
    bodies = [world.body, *world.cells]
    mass = sum(b.mass for b in bodies)
    centre = sum(b.mass * np.array(b.local_to_world(b.center_of_gravity)) for b in bodies) / mass
    true_centre = np.array(world.body.local_to_world(world.body.center_of_gravity))
    cells = np.array([c.position for c in world.cells])
    moment = world.body.moment + sum(
        c.mass * float(((xy - true_centre) ** 2).sum())
        for c, xy in zip(world.cells, cells, strict=True)
    )
    assert mass == pytest.approx(COULOMB.mass)
    np.testing.assert_allclose(centre, true_centre, atol=1e-12)
    assert moment == pytest.approx(COULOMB.mass * (BOX.moment_per_mass + cog @ cog), rel=1e-9)
    np.testing.assert_allclose(cells, world.cell_positions(), atol=1e-12)  # on their anchors


def test_holds_static_friction_and_slides_after_the_push():
    world = PushWorld(BOX, COULOMB)
    world.set_pose(np.zeros(3))
    world.step_idle(1.0)
    np.testing.assert_allclose(world.pose, np.zeros(3), atol=1e-12)
    res = _push(world, 0.0)  # through the centre, at 0.2 m/s: it slides on past the pusher
    assert res.touched and abs(res.pose_after[0]) < 1e-6 and abs(res.pose_after[2]) < 1e-6
    assert 0.18 + 1e-3 < res.pose_after[1] < 0.19
    before = world.pose
    world.step_idle(0.5)  # the pins relax what they stretched in the push: ~15 um, converging
    np.testing.assert_allclose(world.pose, before, atol=5e-5)
    settled = world.pose
    world.step_idle(0.5)
    np.testing.assert_allclose(world.pose, settled, atol=1e-6)  # and it stays at rest


def test_floor_patches_turn_the_object():
    """More friction under the right half turns a centred push towards it (clockwise)."""
    world = PushWorld(BOX, COULOMB)
    world.set_pose(np.zeros(3))
    mu = np.where(world.cell_positions()[:, 0] > 0, 0.6, 0.2)
    world.set_cell_friction(mu)
    assert _push(world, 0.0).pose_after[2] < -math.radians(1.0)
    with pytest.raises(ValueError, match="cell_friction"):
        world.set_cell_friction(mu[:-1])


def test_com_offset_turns_a_centroid_push():
    world = PushWorld(BOX, COULOMB, com_offset=(0.08, 0.0))
    world.set_pose(np.zeros(3))
    assert _push(world, 0.0).pose_after[2] < -math.radians(1.0)  # the heavy side drags


def test_the_default_world_is_the_coulomb_floor_and_has_its_calibration():
    """The Coulomb floor is the default world; the joints floor gets keys and digests of its
    own, and the default world's shipped residual table is found."""
    assert WorldParams() == COULOMB
    joints = floor_params(WorldParams(), "joints")
    assert world_key("box", joints) != world_key("box", WorldParams())
    assert "floor_model='joints'" in world_repr(joints)
    models = TaskModels(BOX, WorldParams(), 0.18, "box")
    name = f"residual_box_{models.residual_digest}.npz"
    assert residual_places(name)[-1].is_file()  # the shipped table is found
    other = TaskModels(BOX, joints, 0.18, "box")
    other._cache["parametric"] = models.parametric  # the digest without an identification
    assert other.residual_digest != models.residual_digest


def test_each_floor_keeps_its_solver_iterations():
    from push_env import constants as C

    assert floor_params(WorldParams(), "joints").iterations == C.JOINTS_SOLVER_ITERATIONS
    assert floor_params(WorldParams(), "coulomb").iterations == C.SOLVER_ITERATIONS
    assert WorldParams().iterations == C.SOLVER_ITERATIONS


def test_solver_iterations_is_a_world_of_its_own():
    """The env's ``solver_iterations`` reaches pymunk, changes the push a little, repeats bit
    for bit, and names another calibration (never the shipped tables of another world)."""
    import gymnasium as gym

    import push_env
    from push_env import constants as C

    def pushed(iterations: int) -> np.ndarray:
        env = gym.make(push_env.ENV_ID, solver_iterations=iterations)
        env.reset(seed=3)
        env.step(np.array([0.3], dtype=np.float32))
        assert env.unwrapped.world.space.iterations == iterations
        return env.unwrapped.world.pose.copy()

    shipped = pushed(C.SOLVER_ITERATIONS)
    other = pushed(C.SOLVER_ITERATIONS + 7)
    assert np.array_equal(pushed(C.SOLVER_ITERATIONS + 7), other)
    assert not np.array_equal(shipped, other)
    assert np.abs(shipped - other).max() < 0.01  # the same physics, another solver state
    task = push_env.Task.make(solver_iterations=C.SOLVER_ITERATIONS + 7)
    assert TaskModels.of_task(task).params.iterations == C.SOLVER_ITERATIONS + 7
    assert world_repr(task.world_params) != world_repr(push_env.Task.make().world_params)


@pytest.mark.parametrize("bad", [0, -3, 2.5, True, "5"])
def test_solver_iterations_is_validated(bad):
    import gymnasium as gym

    import push_env

    with pytest.raises(ValueError, match="solver_iterations"):
        gym.make(push_env.ENV_ID, solver_iterations=bad)


def test_solver_iterations_is_pymunk_only():
    import gymnasium as gym

    import push_env

    with pytest.raises(ValueError, match="solver_iterations.*pymunk"):
        gym.make(push_env.ENV_ID, physics="quasistatic", solver_iterations=20)
