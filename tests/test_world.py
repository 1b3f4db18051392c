"""Physics of the pymunk world against quasi-static theory (docs/mechanics.md), on the 0.7 m box."""

import dataclasses
import math

import numpy as np
import pytest

from push_env.mechanics.geometry import make_shape
from push_env.world import PushWorld
from push_env.world_params import PushResult, WorldParams

BOX = make_shape("box")
R = WorldParams().pusher_radius
GAP = WorldParams().approach_gap


def _push_face(world, y_offset, length=0.18):
    """Push the box's -x face at height y_offset (world frame, box at the origin) along +x."""
    start = np.array([-0.35 - R - GAP, y_offset])
    return world.push(start, np.array([1.0, 0.0]), length)


def test_push_through_centre_translates_without_rotation():
    world = PushWorld(BOX)
    world.set_pose(np.zeros(3))
    res = _push_face(world, 0.0)
    dx, dy, dth = res.pose_after
    assert res.touched and not res.missed and not res.overlap
    # 0.18 m of push plus the slide after the pusher stops (about 5-6 mm at 0.2 m/s)
    assert 0.18 <= dx <= 0.19
    # the Coulomb floor's 36 cells are solved one after another (SOLVER_ITERATIONS Gauss-Seidel
    # iterations), which breaks the mirror symmetry a little: measured 1.3e-5 m and 3.3e-5 rad
    # (0.002 deg) with 5 iterations, 1.3e-6 m and 3.7e-6 rad with 10, 2e-9 rad with 20
    assert abs(dy) < 5e-5
    assert abs(dth) < 1e-4


@pytest.mark.parametrize("offset, exact_deg", [(0.1, -6.5), (0.2, -11.14)])
def test_off_centre_sticking_push_rotates_like_coulomb_friction(offset, exact_deg):
    # Exact quasi-static Coulomb solutions of a sticking 0.18 m push:
    # -6.5 deg at 0.1 m off centre, -11.14 deg at 0.2 m. The joint grid rotates ~8-9 % more than
    # exact Coulomb, and the box slides ~5 mm after the pusher stops: allow 15 % more, 3 % less.
    world = PushWorld(BOX, WorldParams(contact_friction=5.0))  # sticking contact
    world.set_pose(np.zeros(3))
    rot = math.degrees(_push_face(world, offset).pose_after[2])
    assert 1.15 * exact_deg < rot < 0.97 * exact_deg, rot


def test_sliding_contact_changes_the_rotation():
    # With the default mu_contact = 0.35 the contact slides at 0.2 m offset (the box turns past
    # the friction cone), which is physics the sticking models do not have. The exact
    # quasi-static solution (mechanics.quasistatic, 100 cells across) turns 11.653 deg sliding
    # and 11.150 deg sticking (mu_c = 5): sliding adds 0.50 deg.
    rots = []
    for mu_c in (0.35, 5.0):
        world = PushWorld(BOX, WorldParams(contact_friction=mu_c))
        world.set_pose(np.zeros(3))
        rots.append(math.degrees(_push_face(world, 0.2).pose_after[2]))
    assert rots[0] - rots[1] == pytest.approx(-0.50, abs=0.1), rots


def test_unpushed_box_does_not_drift():
    world = PushWorld(BOX)
    pose = np.array([1.0, -0.5, 0.3])
    world.set_pose(pose)
    world.step_idle(5.0)
    np.testing.assert_allclose(world.pose, pose, atol=1e-9)


def test_box_stops_when_pusher_stops():
    world = PushWorld(BOX)
    world.set_pose(np.zeros(3))
    res = _push_face(world, 0.05)
    assert world.at_rest
    after = world.pose
    world.step_idle(2.0)
    # the floor's stiction is an iterative solve: with 5 iterations the object left "at rest"
    # (below REST_SPEED) still creeps 1.6e-6 m and 1.7e-6 rad in 2 s, with 10 iterations 7e-10 m
    np.testing.assert_allclose(world.pose, after, atol=1e-5)
    assert res.sim_time < 0.18 / 0.2 + 0.5  # the push, then a short settle


def test_push_length_is_measured_past_first_contact():
    # The same push started further away ends at the same pose: the stroke is length past contact.
    poses = []
    for extra in (0.0, 0.1):
        world = PushWorld(BOX)
        world.set_pose(np.zeros(3))
        start = np.array([-0.35 - R - GAP - extra, 0.0])
        poses.append(world.push(start, np.array([1.0, 0.0]), 0.18).pose_after)
    np.testing.assert_allclose(poses[0], poses[1], atol=2e-3)


def test_missed_push_leaves_the_object():
    world = PushWorld(BOX)
    world.set_pose(np.zeros(3))
    start = np.array([-0.35 - R - GAP, 0.35 + R + 0.05])  # passes above the box
    res = world.push(start, np.array([1.0, 0.0]), 0.18)
    assert res.missed and not res.touched and not res.overlap
    assert res.pushed == 0.0 and res.substeps == 0 and res.penetration == 0.0
    np.testing.assert_array_equal(res.pose_after, np.zeros(3))
    assert res.pose_after is not res.pose_before


def test_a_push_result_is_built_by_keyword_and_frozen():
    res = PushWorld(BOX).push(np.array([-0.5, 0.0]), np.array([1.0, 0.0]), 0.05)
    kwargs = {f.name: getattr(res, f.name) for f in dataclasses.fields(res)}
    with pytest.raises(TypeError, match="positional"):
        PushResult(*list(kwargs.values())[:11])
    assert PushResult(**kwargs).touched
    with pytest.raises(dataclasses.FrozenInstanceError):
        res.touched = False


def test_overlapping_start_is_backed_off_and_keeps_the_end_point():
    world = PushWorld(BOX)
    world.set_pose(np.zeros(3))
    start = np.array([-0.35 - R + 0.05, 0.0])  # the disc starts 5 cm inside the box
    res = world.push(start, np.array([1.0, 0.0]), 0.18)
    assert res.overlap and res.touched
    assert res.pusher_start[0] < -0.35 - R  # backed off until clear
    planned_end = start[0] + GAP + 0.18
    assert abs(res.pusher_end[0] - planned_end) < 2e-3
    assert res.pose_after[0] > 0.18  # pushed further than planned: the box was nearer


def test_same_pushes_give_bit_identical_poses():
    out = []
    for _ in range(2):
        world = PushWorld(make_shape("z_shape"))
        world.set_pose(np.array([0.0, 0.0, 0.1]))
        for y in (0.1, -0.2, 0.05):
            world.push(np.array([-0.8, y]), np.array([1.0, 0.0]), 0.18)
        out.append(world.pose)
    assert np.array_equal(out[0], out[1])


@pytest.mark.parametrize("name", ["box", "triangle", "z_shape"])
def test_friction_cells_centre_under_the_com(name):
    world = PushWorld(make_shape(name))
    weights = np.array([j.max_force for j in world.joints])
    centre = (weights[:, None] * world.cell_anchors).sum(0) / weights.sum()
    assert len(world.joints) >= 16
    assert np.hypot(*centre) < 3e-3
    total = weights.sum()
    assert total == pytest.approx(0.35 * 5.0 * 9.81)


def test_cell_friction_shape_is_checked():
    with pytest.raises(ValueError, match="cell_friction"):
        PushWorld(BOX, cell_friction=np.ones(3))


def test_fast_step_loop_equals_plain_space_step():
    from push_env import world as W

    poses = []
    for fast in (True, False):
        w = PushWorld(BOX)
        w.set_pose(np.zeros(3))
        w.pusher.position = (-0.35 - R - 0.01, 0.1)
        w.pusher.velocity = (0.2, 0.0)
        if fast:
            W._run_steps(w.space, w.params.dt, 150)
        else:
            for _ in range(150):
                w.space.step(w.params.dt)
        poses.append(w.pose)
    assert poses[0].tobytes() == poses[1].tobytes()
    assert poses[0][0] > 0.1  # it did push
