"""SensorlessPush-v0: Gymnasium API, checkers, determinism, pickling, rendering, bad input."""

import pickle
import warnings

import gymnasium as gym
import numpy as np
import pytest

import push_env
from push_env import constants as C
from push_env.fuzz import MAX_OVERLAP
from push_env.mechanics.frames import to_world
from push_env.mechanics.geometry import make_shape
from push_env.world import PushWorld

ENV_ID = push_env.ENV_ID


def make(**kw):
    return gym.make(ENV_ID, **kw)


def rollout(env, seed, actions):
    obs, info = env.reset(seed=seed)
    traj = [obs]
    poses = [info["true_pose"]]
    for a in actions:
        obs, r, term, trunc, info = env.step(a)
        traj.append(obs)
        poses.append(info["true_pose"])
        traj.append(np.array([r]))
        if term or trunc:
            break
    return np.concatenate([np.ravel(t) for t in traj]), np.array(poses)


def test_registered_and_defaults_are_the_papers():
    env = make()
    cfg = env.unwrapped.config
    assert (cfg.shape, cfg.path, cfg.step_size, cfg.floor_friction) == (
        "box",
        "s_curve",
        0.18,
        0.35,
    )
    assert env.unwrapped.path.length == pytest.approx(4.0, abs=5e-3)
    assert env.action_space == gym.spaces.Box(-1, 1, (1,), np.float32)


def test_gymnasium_checker_passes_without_warnings():
    from gymnasium.utils.env_checker import check_env

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(make(render_mode="rgb_array").unwrapped, skip_render_check=False)


def test_sb3_checker_passes_without_warnings():
    sb3 = pytest.importorskip("stable_baselines3.common.env_checker")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sb3.check_env(make().unwrapped, warn=True)


@pytest.mark.parametrize("kw", [{}, {"shape": "z_shape", "observation": "true"}])
def test_same_seed_and_actions_give_the_same_trajectory_bit_for_bit(kw):
    rng = np.random.default_rng(3)
    actions = rng.uniform(-1, 1, size=(300, 1)).astype(np.float32)
    a, pa = rollout(make(**kw, max_pushes=300), 7, actions)
    b, pb = rollout(make(**kw, max_pushes=300), 7, actions)
    assert a.tobytes() == b.tobytes()
    assert pa.tobytes() == pb.tobytes()
    c, _ = rollout(make(**kw), 8, actions)
    assert a.shape != c.shape or not np.array_equal(a, c)  # another seed, another start


def test_reset_does_not_advance_physics_and_seeds_the_start():
    env = make()
    _, i1 = env.reset(seed=1)
    _, i2 = env.reset(seed=1)
    np.testing.assert_array_equal(i1["true_pose"], i2["true_pose"])
    np.testing.assert_array_equal(i1["belief_pose"], [0.0, 0.0, 0.0])
    assert 0 < np.hypot(*i1["true_pose"][:2]) < 0.06  # 1 cm std per axis
    exact = make(start_noise=(0.0, 0.0))
    _, i3 = exact.reset(seed=1)
    np.testing.assert_array_equal(i3["true_pose"], [0.0, 0.0, 0.0])


def test_options_set_the_poses():
    env = make()
    _, info = env.reset(seed=0, options={"pose": [1, 0.2, 0.5], "true_pose": [1, 0.25, 0.4]})
    np.testing.assert_allclose(info["belief_pose"], [1, 0.2, 0.5])
    np.testing.assert_allclose(info["true_pose"], [1, 0.25, 0.4], atol=1e-12)
    with pytest.raises(ValueError, match="colour"):
        env.reset(options={"colour": 1})


def test_info_has_the_documented_keys_and_final_error_at_the_end():
    env = make(max_pushes=3)
    env.reset(seed=0)
    for _ in range(3):
        _, _, term, trunc, info = env.step(np.array([-0.75], np.float32))
    for key in (
        "true_pose",
        "belief_pose",
        "contact_point",
        "progress",
        "lateral_error",
        "overlap",
        "missed",
        "sim_time",
        "substeps",
        "reward_terms",
        "reachable",
    ):
        assert key in info, key
    assert trunc and not term
    assert info["final_error"] == pytest.approx(
        np.hypot(*(info["true_pose"][:2] - env.unwrapped.path.end))
    )
    dt = env.unwrapped.world_params.dt
    assert info["substeps"] > 50 and info["sim_time"] == pytest.approx(info["substeps"] * dt)


def test_pushing_the_back_face_makes_progress_and_the_belief_follows():
    env = make(start_noise=(0.0, 0.0))
    env.reset(seed=0)
    # s = 0.875 is the middle of the -x face (edge 3, from (-.35,.35) to (-.35,-.35)): push +x
    a = np.array([2 * 0.875 - 1], np.float32)
    _, r, _, _, info = env.step(a)
    assert info["reward_terms"]["progress"] > 0.15
    assert info["belief_pose"][0] == pytest.approx(0.18)
    assert info["true_pose"][0] == pytest.approx(0.18, abs=0.01)
    assert info["reachable"] and not info["missed"] and not info["overlap"]


def test_observation_true_mode_reports_the_simulated_pose():
    env = make(observation="true")
    obs, info = env.reset(seed=4)
    np.testing.assert_allclose(obs[:2], info["true_pose"][:2], atol=1e-6)
    env_b = make()
    obs_b, info_b = env_b.reset(seed=4)
    np.testing.assert_allclose(obs_b[:2], info_b["belief_pose"][:2], atol=1e-6)


def test_unreachable_contact_is_penalised_not_a_crash():
    env = make(shape="z_shape")
    env.reset(seed=0)
    poly = env.unwrapped.polygon
    s = poly.sample_perimeter(400)
    bad = s[~poly.reachable(s, env.unwrapped.world_params.pusher_radius)]
    assert len(bad) > 0
    before = env.unwrapped.true_pose
    _, r, _, _, info = env.step(np.array([2 * bad[0] - 1], np.float32))
    assert not info["reachable"]
    assert info["reward_terms"]["unreachable"] < 0
    np.testing.assert_array_equal(info["true_pose"], before)


def test_terminates_when_the_observed_pose_reaches_the_end():
    env = make(path="straight", start_noise=(0.0, 0.0), step_size=0.4)
    env.reset(seed=0)
    a = np.array([2 * 0.875 - 1], np.float32)
    for _k in range(20):
        _, _, term, trunc, info = env.step(a)
        if term:
            break
    assert term and not trunc
    assert 9 <= info["pushes"] <= 11
    assert "final_error" in info


def test_push_length_action_and_discrete_action():
    env = make(push_length_action=True)
    assert env.action_space.shape == (2,)
    env.reset(seed=0)
    _, _, _, _, info = env.step(np.array([0.75, 0.0], np.float32))  # half a step
    assert info["belief_pose"][0] == pytest.approx(0.09)
    d = make(action_type="discrete", n_actions=8)
    assert d.action_space == gym.spaces.Discrete(8)
    d.reset(seed=0)
    d.step(7)


def test_discrete_contact_and_stroke():
    env = make(action_type="discrete", n_actions=4, n_push_lengths=4)
    assert env.action_space == gym.spaces.Discrete(16)
    assert env.unwrapped.task.codec.push_length_action
    contact = make(action_type="discrete", n_actions=4)
    # contact 3 of 4 is s = 0.875, as in the test above; stroke 1 of 4 is half a step
    env.reset(seed=0)
    contact.reset(seed=0)
    _, _, _, _, info = env.step(3 * 4 + 1)
    assert info["belief_pose"][0] == pytest.approx(0.09)
    # the full stroke is the contact-only action, bit for bit
    env.reset(seed=0)
    a = env.step(3 * 4 + 3)
    b = contact.step(3)
    np.testing.assert_array_equal(a[0], b[0])
    np.testing.assert_array_equal(a[4]["true_pose"], b[4]["true_pose"])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        from gymnasium.utils.env_checker import check_env

        check_env(env.unwrapped)


@pytest.mark.parametrize(
    "kw, match",
    [
        ({"action_type": "discrete", "n_push_lengths": 0}, "n_push_lengths.*0"),
        ({"action_type": "discrete", "n_push_lengths": 2.0}, "n_push_lengths.*2.0"),
        ({"n_push_lengths": 4}, "n_push_lengths applies to action_type='discrete'.*4"),
    ],
)
def test_bad_stroke_counts_are_clear_errors(kw, match):
    with pytest.raises(ValueError, match=match):
        make(**kw)


def test_env_pickles_mid_episode_and_continues_identically():
    env = make()
    env.reset(seed=2)
    env.step(np.array([0.7], np.float32))
    clone = pickle.loads(pickle.dumps(env))
    a = env.step(np.array([0.74], np.float32))
    b = clone.step(np.array([0.74], np.float32))
    # pymunk does not pickle its solver's warm-start impulses (the accumulated impulses of the
    # Coulomb floor's 2 x 36 joints at rest), so a clone continues only up to them (measured:
    # 1.6e-5 m after one push with 5 solver iterations, 7e-7 m with 10; 1 ulp on the joints
    # floor, the older floor model): the fewer the iterations, the more a step owes to the warm
    # start.
    # A fresh env with the same seed and actions is bit-identical (test above).
    np.testing.assert_allclose(a[0], b[0], atol=5e-5)  # float32 observation
    np.testing.assert_allclose(a[4]["true_pose"], b[4]["true_pose"], atol=5e-5)


def test_rgb_array_render_and_render_does_not_touch_physics():
    env = make(render_mode="rgb_array")
    env.reset(seed=0)
    frame = env.render()
    assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3
    pose = env.unwrapped.true_pose
    for _ in range(3):
        env.render()
    np.testing.assert_array_equal(env.unwrapped.true_pose, pose)
    env.step(np.array([0.75], np.float32))
    assert not np.array_equal(env.render(), frame)


def test_vector_env():
    envs = gym.make_vec(ENV_ID, num_envs=2, vectorization_mode="sync")
    obs, _ = envs.reset(seed=0)
    assert obs.shape == (2, envs.single_observation_space.shape[0])
    obs, r, term, trunc, _ = envs.step(np.array([[0.75], [0.0]], np.float32))
    assert r.shape == (2,)
    envs.close()


@pytest.mark.parametrize(
    "kw, match",
    [
        ({"shape": [(0, 0), (1, 0)]}, "at least 3"),
        ({"shape": [(0, 0), (1, 1), (1, 0), (0, 1)]}, "self-intersect|simple"),
        ({"shape": "hexagon"}, "hexagon"),
        ({"path": "zigzag"}, "zigzag"),
        ({"path": [(0, 0)]}, "at least 2"),
        ({"path": [(1, 1), (1, 1)]}, "length"),
        ({"step_size": 0.0}, "step_size"),
        ({"step_size": float("inf")}, "step_size"),
        ({"step_size": float("nan")}, "step_size"),
        ({"floor_friction": -0.1}, "floor_friction"),
        ({"contact_friction": -1}, "contact_friction"),
        ({"mass": -5}, "mass"),
        ({"mass": 0}, "mass"),
        ({"max_pushes": 0}, "max_pushes"),
        ({"observation": "camera"}, "camera"),
        ({"belief_model": "oracle"}, "oracle"),
        ({"render_mode": "ascii"}, "ascii"),
        ({"start_noise": (0.01, -1)}, "start_noise"),
    ],
)
def test_bad_arguments_raise_a_clear_value_error(kw, match):
    with pytest.raises(ValueError, match=match):
        make(**kw)


def test_unknown_keyword_is_rejected():
    with pytest.raises(TypeError, match="stepsize"):
        make(stepsize=0.2)


@pytest.mark.parametrize("action", [[np.nan], [np.inf], [0.1, 0.2]])
def test_bad_actions_raise_a_clear_value_error(action):
    env = make()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action"):
        env.step(np.array(action, np.float32))


def test_belief_model_option_takes_a_model_object():
    class Frozen:
        name = "frozen"

        def predict(self, pose, contact, direction, length):
            return np.asarray(pose, dtype=float)

    model = Frozen()
    env = make(start_noise=(0.0, 0.0), belief_model=model)
    assert env.unwrapped.task.belief_model is model
    assert env.unwrapped.config.to_dict()["belief_model"] == "frozen"
    env.reset(seed=0)
    _, _, _, _, info = env.step(np.array([0.75], np.float32))
    np.testing.assert_array_equal(info["belief_pose"], [0.0, 0.0, 0.0])
    assert info["true_pose"][0] > 0.15  # the world moved, the belief did not


@pytest.mark.parametrize("bad", [object(), "papr", 3])
def test_bad_belief_model_raises_naming_it(bad):
    with pytest.raises(ValueError, match="belief_model"):
        make(belief_model=bad)


def test_a_policy_cannot_change_the_env_belief_model():
    assert not hasattr(make().unwrapped, "set_belief_model")


def test_start_noise_zero_is_the_exact_start() -> None:
    env = gym.make(push_env.ENV_ID, start_noise=0)
    _, info = env.reset(seed=3)
    assert np.array_equal(info["true_pose"], info["belief_pose"])
    with pytest.raises(ValueError, match="start_noise"):
        gym.make(push_env.ENV_ID, start_noise=0.01)  # a lone non-zero value is ambiguous


def test_a_com_offset_the_floor_cannot_carry_is_refused_at_make() -> None:
    small = [[0, 0], [0.15, 0], [0.15, 0.15], [0, 0.15]]
    with pytest.raises(ValueError, match=r"randomize\['com_offset'\] = 0.05"):
        gym.make(push_env.ENV_ID, shape=small, randomize={"com_offset": 0.05})
    env = gym.make(push_env.ENV_ID, shape=small, randomize={"com_offset": 0.02})
    for seed in range(20):  # every draw within the limit builds its world
        env.reset(seed=seed)


def test_info_says_where_the_pusher_stopped_and_how_deep_it_sat() -> None:
    env = gym.make(push_env.ENV_ID)
    _, info = env.reset(seed=0)
    assert np.all(np.isnan(info["pusher_end"])) and info["penetration"] == 0.0
    _, _, _, _, info = env.step(np.array([-0.5], dtype=np.float32))  # the back face's middle
    assert np.all(np.isfinite(info["pusher_end"]))
    assert 0.0 <= info["penetration"] <= MAX_OVERLAP  # it stopped, and the contact resolved


@pytest.mark.parametrize("length", [0.002, 0.003, 0.01])
def test_the_pusher_stops_before_it_backs_off(monkeypatch, length: float) -> None:
    """A stroke that ends a few millimetres past first touch leaves the kinematic disc up to
    one substep (3.3 mm) inside the object; standing still for PUSHER_STOP_STEPS substeps lets
    the contact resolve. ``penetration`` measures it either way."""
    world = PushWorld(make_shape("box"))
    p = world.params
    start = np.array([0.1, -0.35 - p.pusher_radius - p.approach_gap])
    up = np.array([0.0, 1.0])
    monkeypatch.setattr(C, "PUSHER_STOP_STEPS", 0)
    world.set_pose(np.zeros(3))
    assert world.push(start, up, length).penetration > MAX_OVERLAP
    monkeypatch.undo()
    world.set_pose(np.zeros(3))
    assert world.push(start, up, length).penetration <= MAX_OVERLAP


def test_rendered_frames_keep_the_object_and_pusher_in_view() -> None:
    """A Z far from its path (the belief drifted) used to be cut off by the path's frame."""
    env = gym.make(push_env.ENV_ID, shape="z_shape", render_mode="rgb_array")
    env.reset(seed=0, options={"true_pose": [0.0, 2.5, 0.4]})
    env.step(np.array([0.3], dtype=np.float32))
    frame = env.render()
    base = env.unwrapped
    xmin, xmax, ymin, ymax = base._render_bounds
    pts = [to_world(base.true_pose, base.task.polygon.vertices)]
    r = base.task.pusher_radius
    pts.append(np.asarray(base._pusher_xy)[None] + np.array([[r, r], [-r, -r]]))
    pts = np.concatenate(pts)
    assert np.all((pts[:, 0] > xmin) & (pts[:, 0] < xmax) & (pts[:, 1] > ymin) & (pts[:, 1] < ymax))
    assert frame.shape[1] == 800


def test_shaped_reward_pays_a_full_push_toward_the_goal_more_than_a_1_mm_push_in_place():
    """Potential-based progress and lateral error: pushing 1 mm in place earns about nothing,
    a full push toward the goal its progress."""
    rewards = {}
    for stroke in (-1.0, 1.0):  # 1 mm, a full step, at the back face
        env = make(path="straight", push_length_action=True, start_noise=0)
        env.reset(seed=0)
        _, r, _, _, info = env.step(np.array([0.75, stroke], np.float32))
        rewards[stroke] = r
        assert set(info["reward_terms"]) == {"progress", "lateral", "unreachable", "final_error"}
    assert abs(rewards[-1.0]) < 0.01 and rewards[1.0] > 0.15 > rewards[-1.0] + 0.1


def test_shaped_reward_charges_ending_on_the_belief_while_the_object_is_far():
    """The belief reaches the end in one push; the object is there too, or 1.4 m behind (out
    of the pusher's way)."""
    out = {}
    for name, true in (("reached", (3.8, 0.0, 0.0)), ("far", (2.4, 0.0, 0.0))):
        env = make(path="straight", start_noise=0, final_weight=1.0)
        env.reset(seed=0, options={"pose": (3.8, 0.0, 0.0), "true_pose": true})
        _, r, term, _, info = env.step(np.array([0.75], np.float32))
        assert term
        assert info["reward_terms"]["final_error"] == -info["final_error"]
        out[name] = (r, info["final_error"])
    (r_reached, e_reached), (r_far, e_far) = out["reached"], out["far"]
    assert e_far > 1.5 > 0.05 > e_reached and r_far < -1.5 < 0.1 < r_reached


def test_reward_mode_progress_is_the_reward_before_shaping():
    env = make(reward_mode="progress", start_noise=0, lateral_weight=2.0)
    env.reset(seed=0)
    for _ in range(3):
        _, r, _, _, info = env.step(np.array([0.75], np.float32))
        terms = info["reward_terms"]
        assert set(terms) == {"progress", "lateral", "unreachable"}
        assert terms["lateral"] == -2.0 * info["lateral_error"]
        assert r == terms["progress"] + terms["lateral"] + terms["unreachable"]
    shaped = make(start_noise=0, lateral_weight=2.0)
    _, info = shaped.reset(seed=0)
    for _ in range(3):  # shaped: the change of the lateral error is charged
        before = info["lateral_error"]
        _, r, _, _, info = shaped.step(np.array([0.75], np.float32))
        assert info["reward_terms"]["lateral"] == -2.0 * (info["lateral_error"] - before)
    with pytest.raises(ValueError, match="reward_mode"):
        make(reward_mode="sparse")
